#pragma once
#include "gecco/core/types.hpp"
#include "gecco/terrain/geometry.hpp"

namespace gecco::plan {

/// IsaacLab's base velocity command: (vx, vy) in the base frame (heading-aligned), wz yaw rate.
struct VelocityCommand {
  double vx = 0.0;  ///< m/s
  double vy = 0.0;  ///< m/s
  double wz = 0.0;  ///< rad/s
};

/// Velocity commands that walk a velocity-tracking policy along a course (the baselines' "plan").
///
/// Heading: IsaacLab's heading control (UniformVelocityCommand with heading_command = True):
///   wz = clip(heading_stiffness * wrap(heading_target - yaw), -max_yaw_rate, max_yaw_rate),
/// stiffness 0.5 and limit 1 rad/s as in IsaacLab. The heading target is the course heading.
///
/// Lateral correction (ours; IsaacLab has none, its commands are open-loop): the robot is pulled
/// back onto the course line y = 0 through the LATERAL velocity, not through the heading, so that the
/// body keeps facing along the course (which the beam and the stones need):
///   v_left = clip(-lateral_gain * offset, -max_lateral_speed, max_lateral_speed)
/// in the world, with the forward speed along the course, both rotated into the base's yaw frame to
/// give (vx, vy). lateral_gain = 0 turns it off (then vx = speed, vy = 0 exactly).
struct CourseCommandParams {
  double speed = 0.5;              ///< m/s along the course
  double heading_stiffness = 0.5;  ///< IsaacLab heading_control_stiffness
  double max_yaw_rate = 1.0;       ///< rad/s, IsaacLab's ang_vel_z range
  double lateral_gain = 1.0;       ///< 1/s
  double max_lateral_speed = 0.3;  ///< m/s
  double stop_after = -1.0;        ///< m of progress after which the command is zero; < 0: never
};

class CourseCommand {
 public:
  CourseCommand(const terrain::Course& course, const CourseCommandParams& params = {})
      : course_(course), params_(params) {}
  /// The command for the base at p_WB with orientation q_WB (evaluated every policy step).
  VelocityCommand operator()(const Vec3& p_WB, const Quat& q_WB) const;
  const CourseCommandParams& params() const { return params_; }

 private:
  terrain::Course course_;
  CourseCommandParams params_;
};

}  // namespace gecco::plan
