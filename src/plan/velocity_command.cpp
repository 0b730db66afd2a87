#include "gecco/plan/velocity_command.hpp"

#include <algorithm>
#include <cmath>

#include "gecco/plan/evaluation_planner.hpp"

namespace gecco::plan {

VelocityCommand CourseCommand::operator()(const Vec3& p_WB, const Quat& q_WB) const {
  const CourseCommandParams& P = params_;
  VelocityCommand cmd;
  if (P.stop_after >= 0.0 && courseProgress(course_, p_WB) >= P.stop_after) return cmd;
  const double yaw = yawOf(q_WB);
  cmd.wz = std::clamp(P.heading_stiffness * wrapAngle(course_.heading - yaw), -P.max_yaw_rate, P.max_yaw_rate);
  if (P.lateral_gain == 0.0) {
    cmd.vx = P.speed;
    return cmd;
  }
  const double v_left = std::clamp(-P.lateral_gain * courseOffset(course_, p_WB), -P.max_lateral_speed,
                                   P.max_lateral_speed);
  // World-frame desired velocity (course axes) into the base yaw frame.
  const double rel = course_.heading - yaw;
  const double c = std::cos(rel), s = std::sin(rel);
  cmd.vx = c * P.speed - s * v_left;
  cmd.vy = s * P.speed + c * v_left;
  return cmd;
}

}  // namespace gecco::plan
