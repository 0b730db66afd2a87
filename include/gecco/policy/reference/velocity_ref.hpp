#pragma once
// velocity-ref: a blind trot that follows IsaacLab's base velocity command (vx, vy, wz), standing in
// for the paper's velocity-tracking baselines. It reads what the 48-value velocity observation
// holds (no terrain, no foot contacts): base velocities, projected gravity, the command, joint
// positions and velocities. Foot positions come from forward kinematics of the measured joints.
//
// A clock alternates the two diagonal pairs (swing, then stance). Footholds are Raibert's: under the
// hip, plus half the stance's travel at the desired velocity, plus a feedback on the velocity error
// (the heuristic that turns a trot into a velocity servo). Stance feet are driven backwards in the
// base frame along the commanded base motion; a per-environment integral of the velocity error
// removes the steady-state lag of the PD joints. The ground height is taken to be the stance feet's
// (there is no terrain knowledge), the body is kept level at a nominal height.
#include <vector>

#include "gecco/core/config.hpp"
#include "gecco/core/types.hpp"
#include "gecco/plan/velocity_command.hpp"
#include "gecco/policy/reference/leg_kinematics.hpp"

namespace gecco::policy::reference {

struct VelocityRefInput {
  Vec3 v_B = Vec3::Zero();
  Vec3 w_B = Vec3::Zero();
  Vec3 g_B = Vec3(0, 0, -1);
  plan::VelocityCommand command;
  VecX q, qd;  ///< robot policy order, absolute, rad
};

struct VelocityRefParams {
  double dt = 0.02;
  double base_height = 0.52;       ///< base origin above the stance feet's mean (sphere centres), m
  double swing_time = 0.3;         ///< s; the stance of a pair lasts as long (no flight, no 4-stance)
  double clearance = 0.08;         ///< swing apex above the ground estimate, m
  double raibert_gain = 0.15;      ///< s: foothold shift per m/s of velocity error
  double velocity_gain = 1.0;      ///< stance drive: reference velocity = command + this x error
  double drive_time = 0.04;        ///< s: the stance feet are commanded this far ahead along the reference motion
  double velocity_integral = 2.0;  ///< 1/s: integral gain on the velocity error
  double max_integral = 0.6;       ///< m/s cap of the integral term
  double pose_gain = 1.5;          ///< stance correction gain towards height and level attitude
  double max_translation = 0.05;   ///< m per step
  double max_rotation = 0.1;       ///< rad per step
  double max_step = 0.25;          ///< cap on a foothold's distance from under the hip, m
  double feedforward_stiffness = 80;  ///< the actuator's kp (0 disables the feedforward)
  double settle_time = 0.6;        ///< stand still after a reset, s
  double stand_speed = 0.05;       ///< below this commanded speed (and yaw rate) the robot stands
};

VelocityRefParams parseVelocityRefParams(const ConfigNode& node, VelocityRefParams def = {});

class VelocityRefController {
 public:
  VelocityRefController(const QuadrupedKinematics& kin, VelocityRefParams params);
  void reset();
  VecX step(const VelocityRefInput& in);
  bool swinging(int leg) const { return legs_[leg].swing; }

 private:
  struct LegState {
    bool swing = false;
    double t = 0.0;
    Vec3 d0 = Vec3::Zero();
    double apex = 0.08;
  };
  const QuadrupedKinematics* kin_;
  VelocityRefParams p_;
  std::vector<LegState> legs_;
  std::vector<Vec3> nominal_B_;  ///< feet at the default pose, base frame
  int steps_ = 0;
  double clock_ = 0.0;           ///< s since walking started
  bool walking_ = false;
  Vec3 integral_ = Vec3::Zero(); ///< (vx, vy, wz) error integral
};

}  // namespace gecco::policy::reference
