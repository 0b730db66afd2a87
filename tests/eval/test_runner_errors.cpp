// An error thrown mid-run by a policy or by an environment stops the run with that error (rethrown
// on the calling thread, whatever worker it came from), and every trial that finished before it is
// kept: delivered to on_result and, written the way `gecco-bench run` writes them, in trials.jsonl.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/policy/policy.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;
namespace gp = gecco::policy;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "runner_errors";

// Holds the default pose (action 0) and throws on the policy call numbered `g_throw_at` (counted over
// every clone: the runner clones one per worker and queue).
std::atomic<int> g_calls{0};
std::atomic<int> g_throw_at{0};

struct HoldThenThrow : gp::Policy {
  int inputSize() const override { return 48; }
  int outputSize() const override { return 12; }
  int maxBatch() const override { return 64; }
  void act(const MatX& obs, MatX& a) override {
    const int call = ++g_calls;
    if (call == g_throw_at.load()) throw Error("hold_then_throw: policy call " + std::to_string(call) + " failed");
    a = MatX::Zero(obs.rows(), 12);
  }
  std::unique_ptr<gp::Policy> clone() const override { return std::make_unique<HoldThenThrow>(*this); }
  std::string describe() const override { return "hold_then_throw"; }
};

// 0.5 s trials (25 policy steps, ended by the time limit: holding the pose goes nowhere), 1 x 6 on flat.
Suite holdSuite() {
  if (!gp::hasPolicyKind("hold_then_throw_test"))
    gp::registerPolicyKind("hold_then_throw_test", [](const robot::Robot&, const gp::LoadedPolicy&) {
      return std::unique_ptr<gp::Policy>(std::make_unique<HoldThenThrow>());
    });
  const std::string src = GECCO_SOURCE_DIR;
  test::writeFile(kOut, "hold.yaml",
                  "kind: hold_then_throw_test\ncommand: velocity\nlayout: " + src +
                      "/policies/layouts/isaaclab_velocity_flat_48.yaml\naction: {scale: 0.5}\n"
                      "joint_order: [LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE, LF_KFE, LH_KFE, "
                      "RF_KFE, RH_KFE]\n");
  return loadSuite(test::writeFile(kOut, "suite.yaml",
                                   "name: errors\nseed: 3\nseeds: 1\ntrials: 6\nrobot: " + src +
                                       "/robots/anymal_c/robot.yaml\nterrains: [flat]\npolicies:\n  hold: " +
                                       (kOut / "hold.yaml").string() + "\ntime_limit: 0.5\n"));
}

RunHeader headerFor(const Suite& s) {
  RunHeader h;
  h.suite_name = s.name;
  h.suite_digest = "test";
  h.revision = "test";
  h.sim_params = "test";
  h.terrains = {"flat"};
  h.policies = {"hold"};
  h.seeds = 1;
  h.trials = 6;
  return h;
}

// The environment of trial `bad_trial` throws in act() on its `at`-th policy step.
struct ThrowingEnvironment : Environment {
  std::unique_ptr<Environment> inner;
  int steps = 0, at = 0;
  int observationSize() const override { return inner->observationSize(); }
  int actionSize() const override { return inner->actionSize(); }
  void observe(Eigen::Ref<VecX> obs) override { inner->observe(obs); }
  void act(const Eigen::Ref<const VecX>& a) override {
    if (++steps == at) throw Error("environment: the simulator failed at step " + std::to_string(steps));
    inner->act(a);
  }
  bool done() const override { return inner->done(); }
  TrialResult result() const override { return inner->result(); }
};

struct ThrowingFactory : EnvironmentFactory {
  SuiteEnvironmentFactory& inner;
  std::uint32_t bad_trial;
  ThrowingFactory(SuiteEnvironmentFactory& f, std::uint32_t bad) : inner(f), bad_trial(bad) {}
  std::unique_ptr<Environment> makeEnvironment(const TrialSpec& t) override {
    auto env = inner.makeEnvironment(t);
    if (t.key.trial_index != bad_trial) return env;
    auto e = std::make_unique<ThrowingEnvironment>();
    e->inner = std::move(env);
    e->at = 10;
    return e;
  }
  std::unique_ptr<BatchPolicy> makePolicy(int i) override { return inner.makePolicy(i); }
};

// Runs as `gecco-bench run` does: each finished trial appended to trials.jsonl as it ends.
std::string runInto(const fs::path& dir, const Suite& s, EnvironmentFactory& f, const RunnerOptions& base,
                    std::vector<TrialResult>& delivered) {
  fs::remove_all(dir);
  ResultsWriter w(dir, headerFor(s), false);
  RunnerOptions o = base;
  o.on_result = [&](const TrialResult& r) {
    delivered.push_back(r);
    w.append(r);
  };
  try {
    runTrials(enumerateTrials(s), f, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(RunnerErrors, APolicyThatThrowsMidRunStopsTheRunWithItsMessageAndKeepsFinishedTrials) {
  const Suite s = holdSuite();
  SuiteEnvironmentFactory f(s);
  RunnerOptions o;
  o.threads = 1;
  o.batch_size = 1;
  g_calls = 0;
  g_throw_at = 4 * 25 + 3;  // one trial at a time, 25 calls each: 4 trials end, the 5th is cut short
  std::vector<TrialResult> got;
  const std::string msg = runInto(kOut / "policy_run", s, f, o, got);
  EXPECT_EQ(msg, "hold_then_throw: policy call 103 failed");
  ASSERT_EQ(got.size(), 4u);
  for (std::uint32_t t = 0; t < 4; ++t) {
    EXPECT_EQ(got[t].trial_index, t);
    EXPECT_EQ(got[t].outcome, Outcome::TimeLimit);
    EXPECT_NEAR(got[t].time, 0.5, 1e-9);
  }
  const ResultsFile rf = readResults(kOut / "policy_run");
  EXPECT_FALSE(rf.truncated_tail);
  ASSERT_EQ(rf.trials.size(), 4u);
  EXPECT_EQ(trialToJson(rf.trials[3]), trialToJson(got[3]));
}

TEST(RunnerErrors, AnEnvironmentThatThrowsOnAWorkerThreadIsRethrownAndTheOtherTrialsAreKept) {
  const Suite s = holdSuite();
  SuiteEnvironmentFactory inner(s);
  ThrowingFactory f(inner, 3);
  RunnerOptions o;
  o.threads = 2;
  o.batch_size = 1;
  g_calls = 0;
  g_throw_at = -1;
  std::vector<TrialResult> got;
  const std::string msg = runInto(kOut / "env_run", s, f, o, got);
  EXPECT_EQ(msg, "environment: the simulator failed at step 10");
  // Trial 3 never finishes; which others did depends on the two workers' timing, but each one that
  // did is in the file, whole, and is a 0.5 s time-limit trial.
  const ResultsFile rf = readResults(kOut / "env_run");
  EXPECT_FALSE(rf.truncated_tail);
  EXPECT_EQ(rf.trials.size(), got.size());
  EXPECT_LE(got.size(), 5u);
  for (const auto& t : got) {
    EXPECT_NE(t.trial_index, 3u);
    EXPECT_EQ(t.outcome, Outcome::TimeLimit);
  }
  EXPECT_GE(got.size(), 1u);  // trial 0 (first in the queue) ends at step 25, long before trial 3's step 10
}
