#pragma once
// RobotConfig: robot.yaml, the harness-side description of a robot that the URDF does not carry:
// the policy joint order, default pose, feet, termination bodies, nominal heights and the actuator.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/robot/model.hpp"

namespace gecco {
class ConfigNode;
}

namespace gecco::robot {

struct FootConfig {
  std::string name;                 ///< e.g. LF_FOOT
  std::string frame;                ///< URDF link whose frame carries the contact sphere
  Vec3 offset_F = Vec3::Zero();     ///< sphere centre in that frame
  double radius = 0.03;             ///< m
};

/// What counts as a foot touching the terrain (its contact flag and normal force, which the
/// observation's foot_contact and the contact plan's "satisfied" read).
enum class FootContact {
  Sphere,  ///< contact points within the contact sphere (radius + the World's 1 cm tolerance)
  Link,    ///< contact points on any collision shape of the foot's frame link, as IsaacLab's
           ///< contact sensor on the FOOT body (ANYmal C: the sphere and the shank tube above it)
};

struct ActuatorConfig {
  /// "pd", "dc_motor", "lstm" (torques computed once per physics step and applied for that step) or
  /// "implicit_pd" (the PD law solved inside the physics step, as PhysX drives and MuJoCo position
  /// actuators under an implicit integrator are: stable at gains the explicit law cannot take).
  std::string type = "pd";
  double kp = 80.0;                 ///< pd, dc_motor, implicit_pd: N m / rad
  double kd = 2.0;                  ///< pd, dc_motor, implicit_pd: N m s / rad
  double effort_limit = 80.0;       ///< N m, every joint; with per-joint limits, the largest of them
  /// Per-joint limits, N m, in robot.yaml's joint_order (`effort_limit:` as a map joint name or
  /// pattern -> N m, e.g. the Go2's "*_calf_joint": 45.43); empty: effort_limit for every joint.
  VecX effort_limits;
  /// Joint i's limit (robot.yaml joint_order).
  double effortLimit(int i) const { return effort_limits.size() > 0 ? effort_limits[i] : effort_limit; }
  /// "80" for one limit for every joint, else "FL_hip_joint:23.7,FR_hip_joint:23.7,...".
  std::string describeEffort(const std::vector<std::string>& joint_order) const;
  double saturation_effort = 120.0; ///< dc_motor and lstm's output clip
  double velocity_limit = 7.5;      ///< rad/s (dc_motor and lstm's output clip)
  std::filesystem::path network;    ///< lstm: ONNX file of the actuator network
  double input_scale_pos = 2.0;     ///< lstm: multiplies (q_des - q)
  double input_scale_vel = 0.25;    ///< lstm: multiplies qd
  double output_scale = 20.0;       ///< lstm: multiplies the network output
};

/// The actuator types parseActuatorConfig accepts.
const std::vector<std::string>& actuatorTypes();

/// Joint dynamics the URDF does not carry, one value per joint in joint_order (all zero: none, the
/// simulation is then exactly what it was before these existed).
struct JointDynamics {
  VecX armature;  ///< kg m^2: reflected rotor inertia, added to the joint's diagonal of the mass matrix
  VecX friction;  ///< N m: Coulomb friction (static and sliding alike), as MuJoCo's frictionloss
  VecX damping;   ///< N m s / rad: viscous damping, integrated implicitly
  bool any() const;
  /// One line: "none", or each non-zero quantity with its value (or per-joint values when they differ).
  std::string describe(const std::vector<std::string>& joint_order) const;
};

/// Reads a `joint_dynamics:` map on top of `defaults` (sized for joint_order, or empty = zeros).
/// Each key is a number for every joint, a list in joint_order, or a map joint name (or a pattern
/// with '*', e.g. "*_KFE") -> number; joints a map does not name keep their default.
JointDynamics parseJointDynamics(const ConfigNode& node, const std::vector<std::string>& joint_order,
                                 const JointDynamics& defaults = {});

/// robot.yaml `planner:`: the evaluation planner's robot-sized values (plan::EvaluationPlannerParams),
/// which a suite's `planner:` keys override. A key left out is derived where robot.yaml holds what
/// it follows from (plan::robotPlannerDefaults: stance_length by forward kinematics of the default
/// pose, base_height = nominal_base_height, contact_height = the feet's radius) and is an error
/// otherwise. Explicit keys exist so that a robot keeps values chosen before any rule (ANYmal C's).
struct PlannerNominal {
  std::optional<double> step_length_min;  ///< m
  std::optional<double> step_length_max;  ///< m
  std::optional<double> stance_width;     ///< m, left-right foothold distance
  std::optional<double> stance_length;    ///< m, fore-hind foothold distance
  std::optional<double> base_height;      ///< m, base origin above the mean foothold
  std::optional<double> contact_height;   ///< m, target centre above the surface
};

struct RobotConfig {
  std::filesystem::path file;             ///< the robot.yaml it was read from
  std::string name;
  std::filesystem::path urdf;             ///< resolved relative to robot.yaml
  std::vector<std::filesystem::path> package_paths;
  std::string base;                       ///< base link name
  std::vector<std::string> joint_order;   ///< the policy joint order
  VecX default_joint_pos;                 ///< in joint_order, rad
  std::vector<FootConfig> feet;
  std::vector<std::string> termination_bodies;  ///< bodies whose terrain contact ends a trial
  double spawn_height = 0.6;              ///< base height above the ground at reset, m
  double nominal_base_height = 0.5;       ///< standing base height, m (planners, controllers)
  double foot_contact_threshold = 1.0;    ///< N: a foot touches when its normal force exceeds this
  FootContact foot_contact = FootContact::Sphere;
  ActuatorConfig actuator;
  JointDynamics joint_dynamics;           ///< sized for joint_order (zeros unless robot.yaml says)
  PlannerNominal planner;                 ///< robot.yaml `planner:` (every key optional here)
  /// Line in robot.yaml of every name-valued key ("base", "joint_order[3]", "feet[1].frame", ...), so
  /// that validateAgainstModel can name the line of a name the URDF lacks; also of "planner" and each
  /// of its keys, "feet[i].radius" and "nominal_base_height" when given, which the planner's
  /// defaults are taken from (and "" for the file's first line).
  std::map<std::string, int> key_lines;
};

/// Reads an `actuator:` map (robot.yaml, or a policy yaml overriding the robot's actuator) on top
/// of `defaults`; keys absent from the map keep their default. A relative `network` path is resolved
/// against the file the node comes from. `joint_order` (robot.yaml's) names the joints an
/// `effort_limit:` map may name; without it only a number is accepted.
ActuatorConfig parseActuatorConfig(const ConfigNode& node, const ActuatorConfig& defaults = {},
                                   const std::vector<std::string>& joint_order = {});
/// Reads `effort_limit:` (the node itself) into `a`: a number (> 0) for every joint, or a map joint
/// name or pattern with '*' -> N m over `a`'s current limits (exact names before patterns, as
/// joint_dynamics; a key naming no joint of `joint_order` is an error). A list is refused: its order
/// would be ambiguous in a policy file whose joint_order differs from robot.yaml's.
void parseEffortLimit(const ConfigNode& node, const std::vector<std::string>& joint_order, ActuatorConfig* a);

/// Reads and validates robot.yaml (unknown keys, wrong types, bad ranges are ConfigErrors).
RobotConfig loadRobotConfig(const std::filesystem::path& file);
/// Checks a config against a model: every joint, foot frame, base and termination body exists.
/// Throws ConfigError naming robot.yaml and the offending key.
void validateAgainstModel(const RobotConfig& config, const RobotModel& model);

/// A robot ready to simulate: model + config, validated together, plus the policy<->model joint map.
struct Robot {
  RobotModel model;
  RobotConfig config;
  std::vector<int> policy_to_body;  ///< policy joint i -> body index whose joint it is
};
/// A policy-order joint vector re-indexed by body (entry b = body b's joint, 0 for the base), the
/// form bodyPosesInBase takes.
VecX policyToBodyOrder(const Robot& robot, const VecX& q_policy);
/// Contact-sphere centre of foot `i` in the base frame at policy-order joint positions `q_policy`.
Vec3 footPositionInBase(const Robot& robot, std::size_t i, const VecX& q_policy);

/// Loads robot.yaml, its URDF, and validates them together.
Robot loadRobot(const std::filesystem::path& robot_yaml);

}  // namespace gecco::robot
