#pragma once
// A velocity policy walking on flat ground in sim::World, the acceptance of Newton's replay test for
// IsaacLab's ANYmal C policies: command (vx, vy, wz) for a while, policy at 50 Hz with a zero-order
// hold of the joint targets over `decimation` physics steps, and three questions: did the robot stay
// up (FlatWalkAcceptance: Newton's "no body below 0.1 m" made relative to the robot), how far did the
// base travel along its initial heading, how fast was it going.
//
// The rollout is deliberately plain (no termination, no tracker) so that it isolates the robot,
// the observation, the action map and the actuator; `gecco-bench policy walk` runs it. It gives the
// checkpoint everything its policy file asks for: the actuator (implicit_pd included), the joint
// dynamics, both delays, and a height scanner on the flat ground (so a height-scan layout runs).
// It lives in eval, not policy, because it builds a simulated world (a policy sees observations only).
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/state.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/geometry.hpp"

namespace gecco::eval {

struct FlatWalkOptions {
  double seconds = 10.0;
  Vec3 command = Vec3(1.0, 0.0, 0.0);     ///< (vx, vy, wz)
  /// > 0: the yaw-rate command is IsaacLab's heading command instead of command.z(),
  /// wz = clip(heading_stiffness * wrap(spawn_yaw - yaw), -1, 1) every policy step (its velocity
  /// task trains every environment so, stiffness 0.5, range +-1 rad/s). 0: command.z() throughout.
  double heading_stiffness = 0.0;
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
  /// The yaw-rate command the policy was given at this step (FlatWalkOptions::heading_stiffness); the
  /// final state, where no policy step follows, repeats the last one.
  double wz_command = 0.0;
};

struct FlatWalkResult {
  std::vector<WalkSample> samples;  ///< one per policy step, plus the final state
  std::string actuator;             ///< the actuator's describe()
  std::string world;                ///< WorldOptions::describe()
  std::string joint_dynamics;       ///< robot::JointDynamics::describe() of the robot that walked
  policy::Delays delays;            ///< the delays the walk applied (the policy file's)
  bool invalid_action = false;      ///< the policy returned NaN/inf (the rollout stopped there)
  // Summaries of `samples` (the test recomputes them from the samples).
  double distance_along_heading = 0.0;  ///< (p_end - p_start) . initial heading, m
  double lateral_drift = 0.0;           ///< |(p_end - p_start) x initial heading|, m
  double forward_speed_last_half = 0.0; ///< along-heading displacement over the second half / its time, m/s
  double yaw_change = 0.0;              ///< wrapped final yaw - initial yaw, rad
  double min_origin_z = 0.0;
  double min_shape_z_no_feet = 0.0;
  double min_base_z = 0.0;              ///< lowest base height over the samples, m
};

/// What an accepted flat walk is. Newton's replay test asks of ANYmal C (nominal base height 0.549 m)
/// that no body come below 0.1 m; a Go2 standing 0.32 m tall would pass that on its knees or fail it
/// walking well, so the height is scaled by the robot's nominal base height and asked of every
/// collision shape of a body that carries no foot (the shank of a robot whose foot is merged into it
/// touches the ground by design). The base must also stay above half its nominal height, which a
/// robot crawling on its hips would not. For ANYmal C the shape rule is Newton's own 0.1 m.
struct FlatWalkAcceptance {
  static constexpr double kNewtonClearance = 0.1;        ///< m, Newton's rule for ANYmal C ...
  static constexpr double kNewtonNominalHeight = 0.549;  ///< ... at this nominal base height, m
  double min_shape_height = 0.1;  ///< every non-foot body's collision shapes stay above this, m
  double min_base_height = 0.0;   ///< the base stays above this, m
  double min_distance = 9.0;      ///< along the initial heading, m (90% of the commanded distance)
  double speed = 1.0;             ///< commanded forward speed, m/s
  double speed_tolerance = 0.1;   ///< |speed over the second half - speed| at most this, m/s

  /// The acceptance for `robot` under `options` (distance and speed from the command and duration).
  static FlatWalkAcceptance forRobot(const robot::RobotConfig& robot, const FlatWalkOptions& options);
  /// One line: the thresholds.
  std::string describe() const;
};

struct FlatWalkVerdict {
  bool accepted = false;
  std::vector<std::string> failures;  ///< one line per rule broken, with the measured figure
};

/// Judges a walk (from its summaries) against `acceptance`.
FlatWalkVerdict judge(const FlatWalkResult& result, const FlatWalkAcceptance& acceptance);

/// Runs the rollout. The robot spawns at robot.yaml's spawn height in its default pose. Throws
/// gecco::Error for a policy that does not follow a velocity command, or delays longer than
/// policy::Delays::kMaxPolicySteps policy steps.
FlatWalkResult runFlatWalk(const robot::Robot& robot, policy::LoadedPolicy& policy,
                           const FlatWalkOptions& options = {});

/// The robot a policy runs on: robot.yaml's, with the policy's actuator (or `actuator` when given)
/// and the policy's joint dynamics.
robot::Robot robotForPolicy(const robot::Robot& robot, const policy::LoadedPolicy& policy,
                            const std::optional<robot::ActuatorConfig>& actuator = std::nullopt);

/// Flat ground: one box of half extent `half_extent` (m) in x and y, its top at z = 0.
terrain::Geometry flatGround(double half_extent = 50.0);

/// What a policy with an observation delay of d physics steps sees at a policy step: the robot as it
/// was d physics steps earlier (the reset state while fewer than d steps have run). The snapshots
/// are read with World::readState(out, /*consume_contact_latch=*/false), so the termination check's
/// own reading still sees every terminating contact. With d = 0 it stores nothing.
class ObservationDelayLine {
 public:
  ObservationDelayLine(int delay_physics_steps, int decimation);
  int delay() const { return delay_; }
  /// After World::reset, with the state read there.
  void reset(const robot::RobotState& reset_state);
  /// After every World::step(): snapshots the world at the physics steps a later policy step observes.
  void afterPhysicsStep(sim::World& world);
  /// The state to observe at a policy step boundary (`current` when the delay is 0).
  const robot::RobotState& observed(const robot::RobotState& current) const;

 private:
  int delay_ = 0, decimation_ = 1;
  long long steps_ = 0;
  std::vector<robot::RobotState> ring_;  // delay / decimation + 1 snapshots, head_ the newest
  std::size_t head_ = 0;
};

}  // namespace gecco::eval
