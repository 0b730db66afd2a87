// The runner's scheduling on a synthetic environment: results must not depend on threads or batch.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <cstring>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/eval/runner.hpp"

using namespace gecco;
using namespace gecco::eval;

namespace {

// A 1-D "robot" whose length of trial and dynamics come from the trial key only.
class ToyEnv : public Environment {
 public:
  explicit ToyEnv(const TrialSpec& t) : spec_(t) {
    Rng r = Rng::forKey(t.key, "toy");
    gain_ = r.uniform(0.5, 1.5);
    steps_left_ = static_cast<int>(r.uniformInt(3, 40));
  }
  int observationSize() const override { return 2; }
  int actionSize() const override { return 1; }
  void observe(Eigen::Ref<VecX> obs) override { obs << x_, gain_; }
  void act(const Eigen::Ref<const VecX>& a) override {
    x_ += 0.01 * a[0] + 1e-3 * std::sin(x_ * 37.0);
    --steps_left_;
  }
  bool done() const override { return steps_left_ <= 0; }
  TrialResult result() const override {
    TrialResult r;
    r.terrain = spec_.key.terrain;
    r.policy = "p" + std::to_string(spec_.policy_index);
    r.seed_index = spec_.key.seed_index;
    r.trial_index = spec_.key.trial_index;
    r.key = spec_.key.hash();
    r.distance = x_;
    r.success = x_ > 0.2;
    r.outcome = r.success ? Outcome::Success : Outcome::TimeLimit;
    return r;
  }

 private:
  TrialSpec spec_;
  double x_ = 0.0, gain_ = 1.0;
  int steps_left_ = 0;
};

class ToyPolicy : public BatchPolicy {
 public:
  explicit ToyPolicy(int index) : index_(index) {}
  void act(const MatX& obs, MatX& actions) override {
    actions.resize(obs.rows(), 1);
    for (Eigen::Index r = 0; r < obs.rows(); ++r) actions(r, 0) = (index_ + 1) * obs(r, 1) * std::cos(obs(r, 0));
  }
  void reset(const std::vector<int>& rows) override { resets += static_cast<int>(rows.size()); }
  int resets = 0;

 private:
  int index_;
};

class ToyFactory : public EnvironmentFactory {
 public:
  std::unique_ptr<Environment> makeEnvironment(const TrialSpec& t) override {
    if (t.key.terrain == "broken") throw gecco::Error("terrain 'broken' cannot be generated");
    return std::make_unique<ToyEnv>(t);
  }
  std::unique_ptr<BatchPolicy> makePolicy(int i) override { return std::make_unique<ToyPolicy>(i); }
};

Suite toySuite() {
  Suite s;
  s.name = "toy";
  s.seed = 11;
  s.num_seeds = 3;
  s.trials_per_seed = 25;
  s.terrains = {{"flat", ""}, {"stairs", ""}};
  s.policies = {{"a", "", {}}, {"b", "", {}}};
  return s;
}

std::vector<TrialResult> run(int threads, int batch) {
  ToyFactory f;
  RunnerOptions o;
  o.threads = threads;
  o.batch_size = batch;
  return runTrials(enumerateTrials(toySuite()), f, o);
}

void expectIdentical(const std::vector<TrialResult>& a, const std::vector<TrialResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_EQ(a[i].policy, b[i].policy);
    // Bit-identical, not approximately equal.
    EXPECT_EQ(std::memcmp(&a[i].distance, &b[i].distance, sizeof(double)), 0) << i;
    EXPECT_EQ(a[i].success, b[i].success);
  }
}

}  // namespace

TEST(RunnerScheduling, EveryTrialRunsExactlyOnce) {
  const auto trials = enumerateTrials(toySuite());
  std::set<std::pair<std::uint64_t, std::string>> seen;
  int calls = 0;
  ToyFactory f;
  RunnerOptions o;
  o.threads = 2;
  o.batch_size = 4;
  o.on_result = [&](const TrialResult& r) {
    ++calls;
    seen.insert({r.key, r.policy});
  };
  runTrials(trials, f, o);
  EXPECT_EQ(calls, static_cast<int>(trials.size()));
  EXPECT_EQ(seen.size(), trials.size());
}

TEST(RunnerScheduling, ResultsIdenticalForThreadsAndBatchSizes) {
  const auto ref = run(1, 1);
  expectIdentical(ref, run(2, 1));
  expectIdentical(ref, run(1, 16));
  expectIdentical(ref, run(2, 16));
  expectIdentical(ref, run(2, 7));
}

TEST(RunnerScheduling, PoliciesMeetTheSameKeys) {
  const auto res = run(2, 8);
  std::multiset<std::uint64_t> a, b;
  for (const auto& r : res) (r.policy == "p0" ? a : b).insert(r.key);
  EXPECT_EQ(a, b);
}

TEST(RunnerScheduling, FactoryErrorPropagatesWithoutDeadlock) {
  Suite s = toySuite();
  s.terrains = {{"flat", ""}, {"broken", ""}};
  ToyFactory f;
  RunnerOptions o;
  o.threads = 2;
  o.batch_size = 4;
  EXPECT_THROW(runTrials(enumerateTrials(s), f, o), gecco::Error);
}

TEST(RunnerScheduling, StopFlagEndsEarly) {
  std::atomic<bool> stop{false};
  int calls = 0;
  ToyFactory f;
  RunnerOptions o;
  o.threads = 1;
  o.batch_size = 2;
  o.stop = &stop;
  o.on_result = [&](const TrialResult&) {
    if (++calls == 10) stop = true;
  };
  runTrials(enumerateTrials(toySuite()), f, o);
  EXPECT_GE(calls, 10);
  EXPECT_LT(calls, 20);
}

TEST(Suite, ShardsPartitionTheTrials) {
  const auto all = enumerateTrials(toySuite());
  std::size_t total = 0;
  std::set<std::size_t> ords;
  for (int i = 0; i < 3; ++i) {
    for (const auto& t : shardTrials(all, Shard{static_cast<std::uint32_t>(i), 3})) {
      ords.insert(t.ordinal);
      ++total;
    }
  }
  EXPECT_EQ(total, all.size());
  EXPECT_EQ(ords.size(), all.size());
  EXPECT_EQ(Shard::parse("2/3"), (Shard{2, 3}));
  EXPECT_THROW(Shard::parse("3/3"), gecco::Error);
  EXPECT_THROW(Shard::parse("a/3"), gecco::Error);
  EXPECT_THROW(Shard::parse("1"), gecco::Error);
}

TEST(Suite, KeysIgnoreThePolicy) {
  const auto all = enumerateTrials(toySuite());
  // Canonical order: terrain, policy, seed, trial; the same (terrain, seed, trial) under both policies
  // has the same key.
  const std::size_t per_policy = 3 * 25;
  for (std::size_t i = 0; i < per_policy; ++i) {
    EXPECT_EQ(all[i].key.hash(), all[i + per_policy].key.hash());
    EXPECT_NE(all[i].policy_index, all[i + per_policy].policy_index);
  }
}
