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

struct VelocityRefParams {
  double base_height = 0.52;         ///< m, base above the stance feet (robot.yaml's nominal height less the foot radius)
  double feedforward_stiffness = 0;  ///< N m/rad, the actuator's kp (0: no feedforward)
  double swing_time = 0.3;           ///< s; a pair's stance lasts as long (no flight, no four-foot stance)
};
const std::vector<Param<VelocityRefParams>>& velocityRefParamTable();

class VelocityRefController : protected TrotCore {
 public:
  // Constants no shipped file or test changes.
  static constexpr double kClearance = 0.08;       ///< m, swing apex above the ground estimate
  static constexpr double kRaibertGain = 0.15;     ///< s, foothold shift per m/s of velocity error
  static constexpr double kVelocityGain = 1.0;     ///< stance drive: reference = command + this x error
  static constexpr double kVelocityIntegral = 2.0; ///< 1/s
  static constexpr double kMaxIntegral = 0.6;      ///< m/s
  static constexpr double kMaxStep = 0.25;         ///< m, a foothold's cap from under the hip
  static constexpr double kSettleTime = 0.6;       ///< s, stand still after a reset
  static constexpr double kStandSpeed = 0.05;      ///< below this commanded speed (and yaw rate) the robot stands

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
