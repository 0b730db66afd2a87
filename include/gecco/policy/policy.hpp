#pragma once
// Policies: a batched function from observations to raw actions, plus the policy file
// (policies/*.yaml) that says which observation layout it reads, how its actions become joint
// targets, which joint order it uses, which command it follows and which actuator it needs.
//
//   auto lp = policy::loadPolicy("policies/isaaclab_anymal_c_flat.yaml", robot.config);
//   ObservationBuilder obs = lp.observation;       // one per worker thread
//   auto net = lp.policy->clone();                 // one per worker thread
//   obs.build(ctx_i, O, i) for each env row i;  net->act(O, A);  lp.action_map.apply(A.row(i)...)
//
// Threading: a Policy object is used by one thread at a time; clone() gives another thread its own.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/config.hpp"
#include "gecco/core/types.hpp"
#include "gecco/policy/action_map.hpp"
#include "gecco/policy/checkpoint_metadata.hpp"
#include "gecco/policy/observation.hpp"
#include "gecco/robot/config.hpp"

namespace gecco::policy {

/// What the policy follows: a contact plan (GeCCo) or a base velocity command (IsaacLab baselines).
enum class CommandKind { ContactPlan, Velocity };
const char* commandKindName(CommandKind c);

class Policy {
 public:
  virtual ~Policy() = default;

  /// Observation values per row (n).
  virtual int inputSize() const = 0;
  /// Action values per row (m).
  virtual int outputSize() const = 0;
  /// The most rows evaluated in one inner call (1 for static batch-1 ONNX exports). act() accepts
  /// any number of rows regardless and splits internally; runners may use this to size batches.
  virtual int maxBatch() const = 0;

  /// obs: B x n, one row per environment slot; actions: resized to B x m. Row i of the output
  /// belongs to row i of the input (and, for recurrent policies, to recurrent slot i).
  virtual void act(const MatX& obs, MatX& actions) = 0;

  /// Recurrent state: the number of environment slots to keep state for (default: none kept).
  virtual void setNumEnvs(int num_envs) {}
  /// Clears the recurrent state of the given slots (episode start). Stateless policies ignore it.
  virtual void reset(const std::vector<int>& env_ids) {}
  virtual bool isRecurrent() const { return false; }

  /// An independent copy (own network instance and state) for another thread.
  virtual std::unique_ptr<Policy> clone() const = 0;
  /// One line for `policy info` and logs.
  virtual std::string describe() const = 0;
};

/// The action part of a policy file (before it meets a robot).
struct ActionSpec {
  std::vector<double> scale;        ///< size 1 (broadcast) or one per checkpoint joint
  bool scale_given = false;         ///< the file wrote action.scale (else 1, or the checkpoint's metadata)
  bool offset_is_default_pose = true;
  bool offset_given = false;        ///< the file wrote action.offset
  std::vector<double> offset;       ///< when not the default pose: checkpoint order
  std::optional<std::pair<double, double>> clip;
};

/// Latencies a checkpoint was trained with, in physics steps (IsaacLab's DelayedPDActuator, and the
/// sensor latency many sim-to-real setups train with). 0: none.
struct Delays {
  int actuation = 0;    ///< joint targets reach the actuator this many physics steps after the policy sets them
  int observation = 0;  ///< the observation shows the robot as it was this many physics steps earlier
  /// The most either may be, in policy steps: a longer latency is a configuration mistake.
  static constexpr int kMaxPolicySteps = 10;
};

/// A policy file, parsed and validated (paths resolved, layout loaded).
struct PolicySpec {
  std::filesystem::path file;
  std::string name;
  std::string kind;                       ///< "onnx" or a registered kind
  std::filesystem::path checkpoint;       ///< resolved; empty for kinds without one
  ObservationLayout layout;
  ActionSpec action;
  std::vector<std::string> joint_order;   ///< checkpoint joint order; empty = the robot's
  std::optional<ConfigNode> action_node;       ///< where `action:` was written, for errors
  std::optional<ConfigNode> joint_order_node;  ///< where `joint_order:` was written, for errors
  CommandKind command = CommandKind::Velocity;
  /// Overrides robot.yaml's actuator (only the keys given; the rest come from robot.yaml).
  std::optional<ConfigNode> actuator_node;
  /// Overrides robot.yaml's joint_dynamics (only the keys given).
  std::optional<ConfigNode> joint_dynamics_node;
  Delays delays;
  std::optional<ConfigNode> delay_node;   ///< where `delay:` was written, for errors
  /// Kind-specific settings, validated by the kind's factory.
  std::optional<ConfigNode> params;
  int threads = 1;                        ///< inference threads per network (the runner parallelises)
};

/// How the caller will run the policy: for kinds that model the robot (the reference controllers).
struct RunSettings {
  double control_dt = 0.0;  ///< s per policy step (eval: EpisodeSettings::policyDt())
  double gravity = 0.0;     ///< m/s^2 (eval: the world's gravity)
};

/// Everything needed to run a policy on one robot.
struct LoadedPolicy {
  PolicySpec spec;
  std::unique_ptr<Policy> policy;
  ObservationBuilder observation;         ///< copy one per worker thread
  ActionMap action_map;
  robot::ActuatorConfig actuator;         ///< robot.yaml's, overridden by the policy file
  robot::JointDynamics joint_dynamics;    ///< robot.yaml's, overridden by the policy file
  std::vector<int> checkpoint_to_robot;   ///< checkpoint joint i -> robot policy-order index
  /// The checkpoint's own ONNX metadata (empty for other kinds or a checkpoint without any).
  CheckpointMetadata metadata;
  /// What the metadata supplied or confirmed, one phrase each ("joint_order from joint_names", ...).
  std::vector<std::string> from_metadata;
  /// What the metadata set rather than only confirmed, as data (the phrases say it to people).
  struct MetadataSupplied {
    bool joint_order = false;   ///< from joint_names
    bool action_scale = false;  ///< from action_scale
    bool actuator = false;      ///< drive gains (joint_stiffness, joint_damping) or the implicit drive's type
  };
  MetadataSupplied metadata_supplied;
  /// LoadOptions::run, as given (empty: the caller did not say how it runs the policy).
  std::optional<RunSettings> run;
};

/// Creates a policy of a registered kind from what loading built: `loaded` holds the validated
/// spec (`spec.params`: the kind's own settings, which the factory should allowKeys), the layout's
/// builder, the action map, the joint map, the effective actuator and the run settings; `robot` is
/// the robot it will drive (model and config). `loaded.policy` is still empty.
using PolicyFactory = std::function<std::unique_ptr<Policy>(const robot::Robot& robot, const LoadedPolicy& loaded)>;

/// Adds a policy kind (e.g. registerPolicyKind("my_controller", ...)). Replacing "onnx" is refused.
/// Thread-safe. Note: a static registrar object in a static library is dropped by the linker
/// unless something references its file; register from code that is called (policy.cpp's registry).
void registerPolicyKind(const std::string& kind, PolicyFactory factory);
bool hasPolicyKind(const std::string& kind);
std::vector<std::string> policyKinds();

struct LoadOptions {
  /// Replaces the file's checkpoint path (command line --checkpoint). Refused (Error) for a file
  /// whose kind is not onnx and that names no checkpoint: nothing would run it.
  std::optional<std::filesystem::path> checkpoint;
  /// How the policy will be run (the reference controllers need it; checkpoints ignore it).
  std::optional<RunSettings> run;
  /// Builds the policy in place of the file's kind (the Python module's callables), so that a
  /// policy made in code gets the file's layout, joint order, action map, actuator, delays and
  /// checkpoint metadata by the same rules as the CLI's, and the same size checks.
  PolicyFactory make_policy;
};

/// Reads and validates a policy file (no checkpoint is opened). Paths in it are relative to the
/// file; `${NAME}` expands to the environment variable NAME, and ${GECCO_SHARED_DIR} defaults to
/// `../shared` beside the project checkout (where the shared checkpoints live).
PolicySpec loadPolicySpec(const std::filesystem::path& file, const LoadOptions& options = {});

/// Loads a policy for a robot: the spec, the network (sizes checked against the layout and the
/// action map: a mismatch is an error naming both numbers), the joint map (by name), the builder,
/// the action map and the effective actuator.
///
/// An ONNX checkpoint's metadata (checkpoint_metadata.hpp) fills in what the policy file leaves
/// out: joint_order from joint_names, action.scale from action_scale, and, when the file's actuator
/// names neither type nor gains, an implicit_pd drive with kp, kd from joint_stiffness,
/// joint_damping (effort limit from robot.yaml). default_joint_pos must agree with robot.yaml's
/// default pose, which joint_pos_rel and the default_pose action offset use. Where the file (or
/// robot.yaml, for the pose) says something the metadata contradicts, loading fails with one
/// message naming both files, both keys and both values.
LoadedPolicy loadPolicy(const std::filesystem::path& file, const robot::Robot& robot, const LoadOptions& options = {});
LoadedPolicy loadPolicy(PolicySpec spec, const robot::Robot& robot, const LoadOptions& options = {});
/// The same for a robot given by its config alone: its URDF is read here (without meshes).
LoadedPolicy loadPolicy(const std::filesystem::path& file, const robot::RobotConfig& robot,
                        const LoadOptions& options = {});
LoadedPolicy loadPolicy(PolicySpec spec, const robot::RobotConfig& robot, const LoadOptions& options = {});

/// Refuses delays longer than Delays::kMaxPolicySteps policy steps of `decimation` physics steps,
/// naming the policy file's line and key.
void checkDelays(const PolicySpec& spec, int decimation);

/// `${NAME}` expansion used for paths in policy files (see loadPolicySpec).
std::string expandPathVariables(const std::string& text, const ConfigNode& where);
/// The shared folder: $GECCO_SHARED_DIR, else projectRoot()/../shared.
std::filesystem::path sharedDir();

}  // namespace gecco::policy
