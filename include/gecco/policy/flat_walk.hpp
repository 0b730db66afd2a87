#pragma once
// A velocity policy walking on flat ground in sim::World, the acceptance of Newton's replay test for
// IsaacLab's ANYmal C policies: command (vx, vy, wz) for a while, policy at 50 Hz with a zero-order
// hold of the joint targets over `decimation` physics steps, and three questions: did any moving body
// come below 0.1 m, how far did the base travel along its initial heading, how fast was it going.
//
// The rollout is deliberately plain (no termination, no tracker) so that it isolates the robot,
// the observation, the action map and the actuator; `gecco-bench policy walk` runs it.
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"

namespace gecco::policy {

struct FlatWalkOptions {
  double seconds = 10.0;
  Vec3 command = Vec3(1.0, 0.0, 0.0);     ///< (vx, vy, wz)
  double spawn_yaw = 0.0;                 ///< rad
  int decimation = 4;                     ///< physics steps per policy step (5 ms each: 50 Hz)
  /// Replaces the policy's actuator (to compare actuator models); nullopt = the policy's own.
  std::optional<robot::ActuatorConfig> actuator;
  sim::WorldOptions world;
  double ground_half_extent = 50.0;       ///< the ground is a box this large (m), top at z = 0
};

/// One policy step of the rollout (before the action).
struct WalkSample {
  double t = 0.0;
  Vec3 p_WB = Vec3::Zero();
  double yaw = 0.0;
  /// Lowest body-frame origin of any moving body (base, hips, thighs, shanks with the feet merged
  /// in): Newton's "no body below 0.1 m".
  double min_origin_z = 0.0;
  /// Lowest collision-shape centre (RobotState::body_min_z) of the bodies that carry no foot.
  double min_shape_z_no_feet = 0.0;
};

struct FlatWalkResult {
  std::vector<WalkSample> samples;  ///< one per policy step, plus the final state
  std::string actuator;             ///< the actuator's describe()
  std::string world;                ///< WorldOptions::describe()
  bool invalid_action = false;      ///< the policy returned NaN/inf (the rollout stopped there)
  // Summaries of `samples` (the test recomputes them from the samples).
  double distance_along_heading = 0.0;  ///< (p_end - p_start) . initial heading, m
  double lateral_drift = 0.0;           ///< |(p_end - p_start) x initial heading|, m
  double forward_speed_last_half = 0.0; ///< along-heading displacement over the second half / its time, m/s
  double yaw_change = 0.0;              ///< wrapped final yaw - initial yaw, rad
  double min_origin_z = 0.0;
  double min_shape_z_no_feet = 0.0;
};

/// Runs the rollout. The robot spawns at robot.yaml's spawn height in its default pose.
FlatWalkResult runFlatWalk(const robot::Robot& robot, LoadedPolicy& policy,
                           const FlatWalkOptions& options = {});

}  // namespace gecco::policy
