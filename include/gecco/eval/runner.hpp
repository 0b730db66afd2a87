#pragma once
// The batched runner: worker threads, each stepping a batch of environments of ONE policy in
// lockstep so that one policy call serves the whole batch. A finished environment's slot is refilled
// with the next trial of the same policy. Every trial's result depends only on its TrialSpec, so
// results are bit-identical for any thread count, batch size or shard split (pinned by tests).
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trial_result.hpp"
#include "gecco/policy/observation.hpp"

namespace gecco::eval {

/// One trial in progress, seen by the runner as: observe, act, done, result.
class Environment {
 public:
  virtual ~Environment() = default;
  virtual int observationSize() const = 0;
  virtual int actionSize() const = 0;
  /// Writes this policy step's observation.
  virtual void observe(Eigen::Ref<VecX> obs) = 0;
  /// Applies one policy action: runs the physics steps of one policy period, updates trackers and
  /// checks terminations.
  virtual void act(const Eigen::Ref<const VecX>& action) = 0;
  virtual bool done() const = 0;
  virtual TrialResult result() const = 0;
  /// What the observation was computed from, for tests and traces to inspect (never given to a
  /// policy: a policy sees its observation row only); nullptr when the environment has none.
  virtual const policy::ObservationContext* context() const { return nullptr; }
};

/// A batched policy as the runner needs it (adapters wrap the policy module's policies).
class BatchPolicy {
 public:
  virtual ~BatchPolicy() = default;
  /// obs: B x n rows, one per active slot; actions: B x m (resized here).
  virtual void act(const MatX& obs, MatX& actions) = 0;
  /// The environments in rows `rows` start new trials (recurrent state, controller state).
  virtual void reset(const std::vector<int>& rows) = 0;
};

/// What the runner needs from the world: environments for trials and policies for workers.
class EnvironmentFactory {
 public:
  virtual ~EnvironmentFactory() = default;
  virtual std::unique_ptr<Environment> makeEnvironment(const TrialSpec& trial) = 0;
  /// A fresh policy instance for one worker thread (instances are never shared between threads).
  virtual std::unique_ptr<BatchPolicy> makePolicy(int policy_index) = 0;
};

struct RunnerOptions {
  int threads = 1;
  int batch_size = 16;
  /// Called (serialised, from worker threads) as each trial finishes.
  std::function<void(const TrialResult&)> on_result;
  /// Set to true from outside to stop at the next policy step; unfinished trials are dropped.
  std::atomic<bool>* stop = nullptr;
};

/// Runs `trials`; returns the results in the order of `trials` (for callers that want them all).
std::vector<TrialResult> runTrials(const std::vector<TrialSpec>& trials, EnvironmentFactory& factory,
                                   const RunnerOptions& options);

}  // namespace gecco::eval
