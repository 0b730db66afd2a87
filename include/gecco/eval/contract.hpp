#pragma once
// The contract between the harness and a checkpoint: what the network will get before any trial
// runs. Rates (physics dt x decimation), the actuator model with every parameter, the joint
// dynamics per joint, the delays, the joint mapping checkpoint index -> robot joint with default
// positions, action scales and offsets, and the observation layout with the value of every term at
// reset on flat ground (a sim::World on a flat box, reset at spawn, state read, observation built).
// When a sim-to-sim transfer fails, these are the numbers to compare with the trainer's.
//
// `gecco-bench policy contract` prints text(); `gecco-bench run` prints line() per policy and
// stores it in the results header (RunHeader::contracts).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"

namespace gecco::eval {

struct ContractOptions {
  sim::WorldOptions world;
  int decimation = 4;                     ///< physics steps per policy step
  Vec3 command = Vec3::Zero();            ///< velocity command (vx, vy, wz) in the reset observation
  double spawn_yaw = 0.0;                 ///< rad
};

struct PolicyContract {
  std::string policy;                     ///< the policy's name
  std::filesystem::path policy_file, checkpoint;
  std::string robot;                      ///< robot name
  std::filesystem::path robot_file;
  std::string kind;
  std::string command_kind;               ///< "velocity" or "contact_plan"

  double physics_dt = 0.0;                ///< s
  int decimation = 0;
  double policyDt() const { return physics_dt * decimation; }
  double policyHz() const { return 1.0 / policyDt(); }

  sim::ActuatorInfo actuator;             ///< the actuator the World runs
  std::string actuator_source;            ///< where its settings came from
  std::string joint_dynamics;             ///< robot::JointDynamics::describe()
  policy::Delays delays;                  ///< physics steps

  struct Joint {
    int index = 0;                        ///< checkpoint (policy) index
    std::string checkpoint_joint;         ///< the name the checkpoint uses
    int robot_index = 0;                  ///< robot.yaml joint_order index
    std::string robot_joint;
    double default_pos = 0.0;             ///< rad, robot.yaml's default pose
    double scale = 0.0, offset = 0.0;     ///< q_des = offset + scale * a
    double armature = 0.0, friction = 0.0, damping = 0.0;
  };
  std::vector<Joint> joints;              ///< checkpoint order
  std::string action_clip;                ///< "none" or "[lo, hi]"

  struct Term {
    std::string name;
    int begin = 0, size = 0;
    VecX values;                          ///< what the network gets (after offset, clip, scale)
  };
  std::vector<Term> observation;
  int observation_size = 0;
  std::string reset_note;                 ///< how the reset observation was made (pose, command, ...)

  std::vector<std::pair<std::string, std::string>> metadata;  ///< the checkpoint's metadata_props
  std::vector<std::string> from_metadata;                     ///< LoadedPolicy::from_metadata

  /// The full contract, several lines (policy contract).
  std::string text() const;
  /// One line without observation values or absolute paths (run's log and results header).
  std::string line() const;
};

/// Builds the contract of a loaded policy on a robot: a World with the policy's actuator and joint
/// dynamics on a flat box, reset at robot.yaml's spawn pose, and the reset observation (a
/// contact-plan layout sees every foot on its first target: zero error, satisfied). Throws
/// gecco::Error as the run would (bad delays, an actuator that cannot be built).
PolicyContract policyContract(const robot::Robot& robot, const policy::LoadedPolicy& policy,
                              const ContractOptions& options = {});

/// The observation a trial of `policy` on flat ground builds at its first policy step, as
/// policyContract lists it term by term: the World reset at robot.yaml's spawn pose (yaw
/// options.spawn_yaw), at rest, the command options.command, the last action 0, and for a
/// contact-plan layout every foot on its first target. What `policy check` runs through the network.
VecX resetObservation(const robot::Robot& robot, const policy::LoadedPolicy& policy, const ContractOptions& options = {});

class SuiteEnvironmentFactory;
/// Every policy's contract in a suite's order, with the suite's world settings and decimation.
std::vector<PolicyContract> suiteContracts(const SuiteEnvironmentFactory& factory);

}  // namespace gecco::eval
