// Resume and merge compare the header's simulator line: results made under other physics settings
// are not the same run, whatever the suite digest says.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_merge.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/eval/suite.hpp"
#include "support/errors.hpp"
#include "support/shared_data.hpp"

#include <fstream>
#include <unistd.h>

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / "results_simline" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

RunHeader header(const std::string& sim, Shard shard = {0, 1}) {
  RunHeader h;
  h.suite_name = "unit";
  h.suite_digest = "digest-A";
  h.revision = "rev-1";
  h.sim_params = sim;
  h.shard = shard;
  h.terrains = {"flat"};
  h.policies = {"p"};
  h.seeds = 1;
  h.trials = 2;
  return h;
}

TrialResult trial(std::uint32_t t) {
  TrialResult r;
  r.terrain = "flat";
  r.policy = "p";
  r.trial_index = t;
  r.key = TrialKey{7, "flat", 0, t}.hash();
  r.success = true;
  r.outcome = Outcome::Success;
  r.distance = 1.0 + t;
  r.time = 2.0;
  return r;
}

}  // namespace

TEST(ResultsSimLine, ResumeUnderAnotherSimulatorLineIsRefusedNamingBoth) {
  const fs::path d = freshDir("resume");
  {
    ResultsWriter w(d, header("dt=0.005 iterations=10"), false);
    w.append(trial(0));
  }
  const std::string msg = test::errorOf([&] { ResultsWriter(d, header("dt=0.0025 iterations=10"), true); });
  EXPECT_NE(msg.find("cannot resume"), std::string::npos) << msg;
  EXPECT_NE(msg.find("simulator parameters 'dt=0.005 iterations=10', this run has 'dt=0.0025 iterations=10'"),
            std::string::npos)
      << msg;
  // Refused before anything was written: the trial is still there, alone.
  EXPECT_EQ(readResults(d).trials.size(), 1u);
  // The same line resumes.
  ResultsWriter again(d, header("dt=0.005 iterations=10"), true);
  EXPECT_EQ(again.resumed().size(), 1u);
}

TEST(ResultsSimLine, MergeOfPartsUnderDifferentSimulatorLinesIsRefusedNamingBoth) {
  const fs::path a = freshDir("part0"), b = freshDir("part1"), out = freshDir("merged");
  {
    ResultsWriter w(a, header("dt=0.005", {0, 2}), false);
    w.append(trial(0));
  }
  {
    ResultsWriter w(b, header("dt=0.004", {1, 2}), false);
    w.append(trial(1));
  }
  const std::string msg = test::errorOf([&] { merge({a, b}, out); });
  EXPECT_NE(msg.find("is from a different simulator parameters ('dt=0.004')"), std::string::npos) << msg;
  EXPECT_NE(msg.find("('dt=0.005'); refusing to join them"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out / kTrialsFileName));
}

TEST(SimLine, TheLstmActuatorIsDescribedWithoutTheGainsItDoesNotUse) {
  GECCO_REQUIRE_SHARED();
  // The IsaacLab policy's ANYdrive LSTM beside the velocity reference's PD: gains on the PD's part
  // only (robot.yaml's kp 80 / kd 2 defaults are no part of the network's law).
  const std::string src = GECCO_SOURCE_DIR;
  const fs::path suite = freshDir("lstm_" + std::to_string(::getpid())).string() + ".yaml";
  std::ofstream(suite) << "name: lstm\nseed: 1\nseeds: 1\ntrials: 1\nrobot: " << src
                       << "/robots/anymal_c/robot.yaml\nterrains: [flat]\npolicies:\n  learned: " << src
                       << "/policies/isaaclab_anymal_c_flat.yaml\n  velocity: " << src << "/policies/velocity_ref.yaml\n";
  const std::string line = SuiteEnvironmentFactory(loadSuite(suite)).simParameters();
  EXPECT_NE(line.find(" | learned: actuator=lstm effort=80 | velocity: actuator="), std::string::npos) << line;
  const std::string velocity = line.substr(line.find(" | velocity: "));
  EXPECT_NE(velocity.find(" kp="), std::string::npos) << line;
}
