#pragma once
// Episodes: one trial of one policy on one terrain, as an eval::Environment for the runner, and
// the factory that makes them from a Suite.
//
// Per policy step (50 Hz): observation from the state read after the last physics step -> policy
// (batched by the runner) -> action map -> joint targets held for `decimation` physics steps ->
// state -> tracker / velocity command -> terminations.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/velocity_command.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::eval {

/// The world and timing every episode of a suite shares.
struct EpisodeSettings {
  sim::WorldOptions world;
  int decimation = 4;  ///< physics steps per policy step (IsaacLab: 4 x 5 ms)
  double policyDt() const { return world.dt * decimation; }
};

/// Everything a suite needs, loaded once and shared read-only by all worker threads.
class SuiteEnvironmentFactory : public EnvironmentFactory {
 public:
  explicit SuiteEnvironmentFactory(const Suite& suite);
  /// With explicit episode settings (benchmarks: profiling, other time steps).
  SuiteEnvironmentFactory(const Suite& suite, const EpisodeSettings& settings);
  ~SuiteEnvironmentFactory() override;

  std::unique_ptr<Environment> makeEnvironment(const TrialSpec& trial) override;
  std::unique_ptr<BatchPolicy> makePolicy(int policy_index) override;

  const Suite& suite() const { return suite_; }
  const robot::Robot& robot() const { return robot_; }
  const EpisodeSettings& settings() const { return settings_; }
  const policy::LoadedPolicy& policy(int i) const { return *policies_[static_cast<std::size_t>(i)]; }
  const terrain::TerrainSpec& terrainSpec(int i) const { return terrains_[static_cast<std::size_t>(i)]; }
  /// The robot with policy i's actuator (policy files override robot.yaml's actuator).
  const robot::Robot& policyRobot(int i) const { return policy_robots_[static_cast<std::size_t>(i)]; }
  /// Policy i's actuator, built once (an LSTM network is read from its file here); every episode's
  /// World gets a clone.
  const sim::Actuator& actuatorPrototype(int i) const { return *actuators_[static_cast<std::size_t>(i)]; }
  /// The physics of a trial of variant `variant_index` (TrialSpec::variant_index; -1: the suite's
  /// one physics, settings().world).
  const sim::WorldOptions& worldOptions(int variant_index) const;
  /// The physics a trial's World is built with: its variant's, with the axes of the suite's
  /// perturbations that act on the physics (friction_ground, payload, motor_strength) as drawn for
  /// the trial (eval::drawPerturbation).
  sim::WorldOptions trialWorldOptions(const TrialSpec& trial, const TrialPerturbation& drawn) const;
  /// The simulator parameters line stored in result files (with variants: the reference variant's).
  std::string simParameters() const;
  /// Per variant, in Suite::variants order: "name: <engine version> | <WorldOptions::describe()>"
  /// (empty without variants).
  std::vector<std::string> variantParameters() const;

  /// Totals over every finished or abandoned episode (thread-safe).
  struct Totals {
    long long physics_steps = 0;
    double physics_seconds = 0.0;   ///< inside Bullet's stepSimulation (with world.profile_physics)
    double actuator_seconds = 0.0;  ///< inside the actuator model (with world.profile_physics)
    long long episodes = 0;
  };
  Totals totals() const;
  void addTotals(long long steps, double physics_seconds, double actuator_seconds);

 private:
  /// Refuses perturbations no trial could run: a latency whose sum with a policy's own delay
  /// exceeds policy::Delays::kMaxPolicySteps, a noise term written by hand that no policy observes.
  void checkPerturbations() const;

  Suite suite_;
  robot::Robot robot_;
  EpisodeSettings settings_;
  std::vector<sim::WorldOptions> variant_worlds_;  // per Suite::variants
  std::vector<terrain::TerrainSpec> terrains_;
  std::vector<std::unique_ptr<policy::LoadedPolicy>> policies_;
  std::vector<robot::Robot> policy_robots_;  // robot with the policy's actuator, per policy
  std::vector<std::unique_ptr<sim::Actuator>> actuators_;  // per policy
  mutable std::mutex totals_mutex_;
  Totals totals_;
};

/// Where a trial starts: the course start with the trial's jitter, drawn from the "start" stream of
/// its key (the ground point under the base origin, and the heading).
plan::StartPose trialStart(const Suite& suite, const terrain::Course& course, const TrialKey& key);

/// The contact plan a contact-plan trial follows: the suite's planner, the trial's step length and
/// start (trialStart), the robot's feet in `foot_names` order. Episodes, `plan show` and `plan reach`
/// all take their plan from here, so the plan drawn is the plan run.
plan::ContactPlan trialPlan(const Suite& suite, const TrialKey& key, const terrain::Terrain& terrain,
                            const std::vector<std::string>& foot_names);

/// Runs one trial alone, recording every policy step (the same trial, to the bit, as in a run).
TrialTrace traceTrial(SuiteEnvironmentFactory& factory, const TrialSpec& trial);

}  // namespace gecco::eval
