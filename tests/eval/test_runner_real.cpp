// The runner on real episodes (Bullet, terrains, the real IsaacLab flat checkpoint from ../shared):
// determinism across threads, batch sizes and shards, resume after a kill, invalid actions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/summary.hpp"
#include "test_files.hpp"
#include "support/shared_data.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "runner_real";

fs::path write(const std::string& name, const std::string& text) { return test::writeFile(kOut, name, text); }

// Short trials on three terrain kinds (boxes, stairs, heightfield): 2 s of walking each.
std::string suiteText(const std::string& name, const std::string& policies) {
  return "name: " + name + "\nseed: 5\nseeds: 2\ntrials: 3\nrobot: " + std::string(GECCO_SOURCE_DIR) +
         "/robots/anymal_c/robot.yaml\nterrains: [flat, stairs_up, rough]\npolicies:\n" + policies +
         "time_limit: 2.0\nsuccess_distance: 1.5\nvelocity_command:\n  speed: 1.0\n";
}

std::string flatPolicy() { return "  isaac: " + std::string(GECCO_SOURCE_DIR) + "/policies/isaaclab_anymal_c_flat.yaml\n"; }

void useShared() { setenv("GECCO_SHARED_DIR", GECCO_SHARED_DIR, 1); }

std::vector<std::string> lines(std::vector<TrialResult> r, const Suite& s) {
  std::vector<std::string> t, p;
  for (const auto& x : s.terrains) t.push_back(x.name);
  for (const auto& x : s.policies) p.push_back(x.name);
  sortCanonical(r, t, p);
  std::vector<std::string> out;
  for (const auto& x : r) out.push_back(trialToJson(x));
  return out;
}

std::vector<TrialResult> runWith(const Suite& s, int threads, int batch, const std::vector<TrialSpec>& trials) {
  Suite copy = s;
  copy.batch_size = batch;
  SuiteEnvironmentFactory f(copy);
  RunnerOptions o;
  o.threads = threads;
  o.batch_size = batch;
  return runTrials(trials, f, o);
}

// A run of `s` on one thread, batch 1, gives `n` distinct trial lines (so the equality below is not
// vacuous), and every other thread count, batch size and a 3-way sharding gives the same lines.
std::vector<std::string> expectBitIdenticalForThreadsBatchSizesAndShards(const Suite& s, std::size_t n) {
  const auto all = enumerateTrials(s);
  const auto ref = lines(runWith(s, 1, 1, all), s);
  EXPECT_EQ(ref.size(), n);
  std::set<std::string> distinct(ref.begin(), ref.end());
  EXPECT_EQ(distinct.size(), ref.size());
  EXPECT_EQ(lines(runWith(s, 2, 16, all), s), ref);
  EXPECT_EQ(lines(runWith(s, 2, 1, all), s), ref);
  EXPECT_EQ(lines(runWith(s, 1, 16, all), s), ref);
  std::vector<TrialResult> sharded;
  for (int i = 0; i < 3; ++i) {
    const auto part = runWith(s, 2, 4, shardTrials(all, Shard{static_cast<std::uint32_t>(i), 3}));
    sharded.insert(sharded.end(), part.begin(), part.end());
  }
  EXPECT_EQ(lines(sharded, s), ref);
  return ref;
}

}  // namespace

TEST(RunnerReal, ResultsAreBitIdenticalForThreadsBatchSizesAndShards) {
  GECCO_REQUIRE_SHARED();
  useShared();
  const Suite s = loadSuite(write("det.yaml", suiteText("det", flatPolicy())));
  expectBitIdenticalForThreadsBatchSizesAndShards(s, 18);
}

// The same on MuJoCo (one mjModel per trial terrain, one mjData per environment): a small suite of a
// box terrain and a heightfield, 8 trials of 1.5 s.
TEST(RunnerReal, MujocoResultsAreBitIdenticalForThreadsBatchSizesAndShards) {
  GECCO_REQUIRE_SHARED();
  useShared();
  const Suite s = loadSuite(write("det_mujoco.yaml",
                                  "name: det_mujoco\nseed: 5\nseeds: 2\ntrials: 2\nengine: mujoco\nrobot: " +
                                      std::string(GECCO_SOURCE_DIR) +
                                      "/robots/anymal_c/robot.yaml\nterrains: [flat, rough]\npolicies:\n" + flatPolicy() +
                                      "time_limit: 1.5\nsuccess_distance: 1.0\nvelocity_command:\n  speed: 1.0\n"));
  ASSERT_EQ(s.engine, sim::Engine::Mujoco);
  const auto ref = expectBitIdenticalForThreadsBatchSizesAndShards(s, 8);
  // The engine ran: MuJoCo's trials are not Bullet's.
  Suite bullet = s;
  bullet.engine = sim::Engine::Bullet;
  EXPECT_NE(lines(runWith(bullet, 2, 16, enumerateTrials(bullet)), bullet), ref);
}

TEST(RunnerReal, TheRealPolicyWalksOnFlatAndFailsOnStairsBlind) {
  GECCO_REQUIRE_SHARED();
  useShared();
  const Suite s = loadSuite(write("walk.yaml", suiteText("walk", flatPolicy())));
  const auto res = runWith(s, 2, 8, enumerateTrials(s));
  for (const auto& r : res) {
    if (r.terrain == "flat") {
      EXPECT_TRUE(r.success) << trialToJson(r);
      EXPECT_GE(r.distance, 1.5);
    }
    if (r.terrain == "stairs_up") {
      // A blind flat-ground policy runs into the first riser: it never reaches 1.5 m.
      EXPECT_FALSE(r.success) << trialToJson(r);
    }
    EXPECT_NE(r.outcome, Outcome::InvalidState) << trialToJson(r);
  }
}

TEST(RunnerReal, KilledRunResumedEqualsAnUninterruptedRun) {
  GECCO_REQUIRE_SHARED();
  useShared();
  const fs::path suite = write("resume.yaml", suiteText("resume", flatPolicy()));
  const std::string exe = GECCO_BENCH_EXE;
  const fs::path full = kOut / "run_full", killed = kOut / "run_killed";
  fs::remove_all(full);
  fs::remove_all(killed);
  ASSERT_EQ(test::shell(exe + " -q run " + suite.string() + " --out " + full.string() + " -j 2 --no-report > /dev/null 2>&1"), 0);
  // Dies abruptly (std::_Exit, like kill -9) after 7 of 18 trials were written.
  EXPECT_EQ(test::shell(exe + " -q run " + suite.string() + " --out " + killed.string() +
               " -j 2 --no-report --debug-exit-after 7 > /dev/null 2>&1"),
            137);
  const auto partial = readResults(killed);
  EXPECT_EQ(partial.trials.size(), 7u);
  // Running again without --resume refuses to touch the finished work.
  EXPECT_NE(test::shell(exe + " -q run " + suite.string() + " --out " + killed.string() + " > /dev/null 2>&1"), 0);
  EXPECT_EQ(readResults(killed).trials.size(), 7u);
  ASSERT_EQ(test::shell(exe + " -q run " + suite.string() + " --out " + killed.string() +
               " -j 1 --resume --no-report > /dev/null 2>&1"),
            0);
  const auto a = readResults(full), b = readResults(killed);
  ASSERT_EQ(a.trials.size(), 18u);
  ASSERT_EQ(b.trials.size(), 18u);
  for (std::size_t i = 0; i < a.trials.size(); ++i) EXPECT_EQ(trialToJson(a.trials[i]), trialToJson(b.trials[i]));
}

TEST(RunnerReal, NonFiniteActionsEndOnlyTheirTrialAsInvalidAction) {
  GECCO_REQUIRE_SHARED();
  useShared();
  const fs::path pol = write("nan_policy.yaml",
                             "name: nan_rows\nkind: test_constant\nlayout: " + std::string(GECCO_SOURCE_DIR) +
                                 "/policies/layouts/isaaclab_velocity_flat_48.yaml\ncommand: velocity\n"
                                 "action: {scale: 0.5, offset: default_pose}\nparams: {value: 0.0, nan_rows: [1]}\n");
  Suite s = loadSuite(write("nan.yaml", suiteText("nan", "  nanpol: " + pol.string() + "\n")));
  s.terrains.resize(1);  // flat
  s.num_seeds = 1;
  const auto trials = enumerateTrials(s);  // 3 trials, batch 3: row 1 returns NaN
  const auto res = runWith(s, 1, 3, trials);
  ASSERT_EQ(res.size(), 3u);
  EXPECT_EQ(res[1].outcome, Outcome::InvalidAction);
  EXPECT_EQ(res[0].outcome, Outcome::TimeLimit);  // standing still in the default pose until the limit
  EXPECT_EQ(res[2].outcome, Outcome::TimeLimit);
  EXPECT_NEAR(res[0].time, 2.0, 1e-9);
}

TEST(RunnerReal, BadInputFailsWithOneMessageAndKeepsFinishedWork) {
  GECCO_REQUIRE_SHARED();
  useShared();
  const std::string exe = GECCO_BENCH_EXE;
  const fs::path err = kOut / "err.txt";
  // A suite naming an unknown terrain.
  const fs::path bad = write("bad_terrain.yaml", "name: b\nterrains: [flat, lava_field]\npolicies:\n" + flatPolicy());
  EXPECT_EQ(test::shell(exe + " run " + bad.string() + " --out " + (kOut / "never").string() + " 2> " + err.string()), 2);
  std::string msg = test::readFile(err);
  EXPECT_NE(msg.find("lava_field"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad_terrain.yaml:2"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(kOut / "never"));
  // An unwritable output folder (a path below a regular file) fails before any trial runs.
  const fs::path file = write("a_file", "x");
  EXPECT_EQ(test::shell(exe + " run " + write("ok.yaml", suiteText("ok", flatPolicy())).string() + " --out " +
               (file / "sub").string() + " 2> " + err.string()),
            2);
  // A foreign file in place of results: --resume refuses it and leaves it as it was.
  const fs::path foreign = kOut / "foreign";
  fs::create_directories(foreign);
  std::ofstream(foreign / "trials.jsonl") << "this is not a results file\n";
  EXPECT_EQ(test::shell(exe + " run " + (kOut / "ok.yaml").string() + " --out " + foreign.string() + " --resume 2> " + err.string()), 2);
  std::string content = test::readFile(foreign / "trials.jsonl");
  EXPECT_EQ(content, "this is not a results file\n");
}

// ---------------------------------------------------------------------------------------------
// The gate on real runs: a deliberately weakened policy (the real checkpoint with noise added to
// its actions) is flagged; an identical re-run passes.
namespace {

class NoisyPolicy final : public policy::Policy {
 public:
  NoisyPolicy(std::unique_ptr<policy::Policy> inner, double stddev) : inner_(std::move(inner)), stddev_(stddev) {}
  int inputSize() const override { return inner_->inputSize(); }
  int outputSize() const override { return inner_->outputSize(); }
  int maxBatch() const override { return inner_->maxBatch(); }
  void act(const MatX& obs, MatX& actions) override {
    inner_->act(obs, actions);
    for (Eigen::Index r = 0; r < actions.rows(); ++r)
      for (Eigen::Index c = 0; c < actions.cols(); ++c) actions(r, c) += rng_.normal(0.0, stddev_);
  }
  std::unique_ptr<policy::Policy> clone() const override {
    return std::make_unique<NoisyPolicy>(inner_->clone(), stddev_);
  }
  std::string describe() const override { return "noisy " + inner_->describe(); }

 private:
  std::unique_ptr<policy::Policy> inner_;
  double stddev_;
  Rng rng_{12345};
};

void registerNoisyKind() {
  if (policy::hasPolicyKind("test_noisy_onnx")) return;
  policy::registerPolicyKind("test_noisy_onnx", [](const robot::Robot& robot, const policy::LoadedPolicy& lp) {
    const policy::PolicySpec& spec = lp.spec;
    policy::PolicySpec inner = spec;
    inner.kind = "onnx";
    const double stddev = spec.params ? spec.params->getDouble("stddev", 1.0, 0.0) : 1.0;
    inner.params.reset();
    return std::make_unique<NoisyPolicy>(policy::loadPolicy(inner, robot).policy->clone(), stddev);
  });
}

report::Summary summarizeRun(const Suite& s, const std::vector<TrialResult>& results) {
  RunHeader h;
  h.suite_name = s.name;
  h.suite_digest = s.digest();
  for (const auto& t : s.terrains) h.terrains.push_back(t.name);
  for (const auto& p : s.policies) h.policies.push_back(p.name);
  h.seeds = static_cast<std::uint32_t>(s.num_seeds);
  h.trials = static_cast<std::uint32_t>(s.trials_per_seed);
  return report::summarize(h, results);
}

}  // namespace

TEST(RunnerReal, GateFlagsANoisyCheckpointAndPassesAnIdenticalRerun) {
  GECCO_REQUIRE_SHARED();
  useShared();
  registerNoisyKind();
  const std::string isaac = std::string(GECCO_SOURCE_DIR) + "/policies/isaaclab_anymal_c_flat.yaml";
  // The shipped policy file with the noise kind: same checkpoint, layout, actions and actuator.
  std::string text = test::readFile(isaac);
  text.replace(text.find("kind: onnx"), 10, "kind: test_noisy_onnx\nparams: {stddev: 1.5}");
  const fs::path noisy = write("noisy_isaac.yaml", text);
  // The layout path in the shipped file is relative to policies/: make it absolute here.
  {
    std::string t = text;
    const auto at = t.find("layout: layouts/");
    t.replace(at, 16, "layout: " + std::string(GECCO_SOURCE_DIR) + "/policies/layouts/");
    std::ofstream(noisy) << t;
  }
  auto suiteFor = [&](const std::string& name, const std::string& file) {
    Suite s = loadSuite(write(name + ".yaml",
                              "name: gate\nseed: 9\nseeds: 3\ntrials: 8\nrobot: " + std::string(GECCO_SOURCE_DIR) +
                                  "/robots/anymal_c/robot.yaml\nterrains: [flat]\npolicies:\n  isaac: " + file +
                                  "\ntime_limit: 4.0\nsuccess_distance: 1.5\nvelocity_command:\n  speed: 1.0\n"));
    return s;
  };
  const Suite ref_suite = suiteFor("gate_ref", isaac), weak_suite = suiteFor("gate_weak", noisy.string());
  const auto all = enumerateTrials(ref_suite);
  const auto reference = summarizeRun(ref_suite, runWith(ref_suite, 2, 4, all));
  const auto rerun = summarizeRun(ref_suite, runWith(ref_suite, 1, 1, all));
  const auto weak = summarizeRun(weak_suite, runWith(weak_suite, 2, 4, enumerateTrials(weak_suite)));

  const report::GateResult same = report::compareSummaries(reference, rerun, {});
  EXPECT_FALSE(same.regression());
  ASSERT_EQ(same.cells.size(), 1u);
  EXPECT_EQ(same.cells[0].b + same.cells[0].c, 0);  // identical trial by trial

  const report::GateResult worse = report::compareSummaries(reference, weak, {});
  ASSERT_EQ(worse.cells.size(), 1u);
  EXPECT_TRUE(worse.regression()) << "reference " << worse.cells[0].ref_rate << " candidate "
                                  << worse.cells[0].cand_rate << " p " << worse.cells[0].p;
  EXPECT_GT(worse.cells[0].ref_rate, 0.9);  // the real checkpoint walks 1.5 m in 4 s
  EXPECT_LT(worse.cells[0].cand_rate, 0.75) << "the noise no longer weakens the policy much";
  std::printf("gate: reference %.3f, noisy %.3f, lost %lld, p %.2g\n", worse.cells[0].ref_rate,
              worse.cells[0].cand_rate, static_cast<long long>(worse.cells[0].b), worse.cells[0].p);
}
