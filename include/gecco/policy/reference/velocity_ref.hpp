#pragma once
// velocity_ref (policy kind "velocity_ref", policies/velocity_ref.yaml): a blind Raibert trot that
// follows a base velocity command, from the observation a velocity-tracking checkpoint gets
// (IsaacLab's 48-value flat layout: no terrain, no foot contacts). Diagonal pairs swing in turn on a
// fixed clock; footholds are Raibert-corrected; the stance feet are driven along the commanded
// motion by the trot core's stance drive, with an integral of the velocity error removing the PD
// joints' lag. The ground is taken to be the stance feet's mean height; the body is kept level.
#include <vector>

#include "gecco/policy/reference/trot_core.hpp"

namespace gecco::policy::reference {

/// What a policy file may change (params:, through velocityRefParamTable). Sizes (m) are the
/// design robot's times legScale unless the policy file gives them (as contact_ref's).
struct VelocityRefParams {
  double base_height = 0.52;         ///< m, base above the stance feet (robot.yaml's nominal height less the foot radius)
  double feedforward_stiffness = 0;  ///< N m/rad, the actuator's kp (0: no feedforward)
  double swing_time = 0.3;           ///< s; a pair's stance lasts as long (no flight, no four-foot stance)
  double clearance = 0.08;           ///< m, swing apex above the ground estimate
  double raibert_gain = 0.15;        ///< s, foothold shift per m/s of velocity error
  double velocity_gain = 1.0;        ///< stance drive: reference = command + this x error
  double velocity_integral = 2.0;    ///< 1/s
  double max_integral = 0.6;         ///< m/s
  double max_step = 0.25;            ///< m, a foothold's cap from under the hip
  double settle_time = 0.6;          ///< s, stand still after a reset
  double stand_speed = 0.05;         ///< m/s (and rad/s): below this commanded speed and yaw rate the robot stands
  double drive_max_translation = 0.05;  ///< m per step, the stance drive's cap
};
const std::vector<Param<VelocityRefParams>>& velocityRefParamTable();

class VelocityRefController : protected TrotCore {
 public:
  VelocityRefController(const QuadrupedKinematics& kin, VelocityRefParams params, ControlTiming timing);
  void reset();
  VecX step(const ReferenceInput& in);
  bool swinging(int leg) const { return legs_[leg].swing; }
  const VelocityRefParams& params() const { return p_; }

 private:
  struct LegState {
    bool swing = false;
    double t = 0.0;
    Vec3 d0 = Vec3::Zero();
    double apex = 0.08;
  };
  VelocityRefParams p_;
  std::vector<LegState> legs_;
  double clock_ = 0.0;  ///< s since walking started
  bool walking_ = false;
};

}  // namespace gecco::policy::reference
