// run.json: what `run` records of its own command line, read back by `run --resume`, `report
// --gallery` and `trace --run`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "gecco/core/error.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/run_record.hpp"

namespace fs = std::filesystem;
using namespace gecco;

namespace {
fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / "run_record" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(RunRecord, EveryOverrideComesBackAndPathsBecomeAbsolute) {
  const fs::path d = fresh("round_trip");
  const std::string src = GECCO_SOURCE_DIR;
  eval::RunRecord r;
  r.suite = src + "/bench/smoke.yaml";
  r.shard = "2/3";
  r.overrides.policies = {"mine=" + src + "/policies/../policies/velocity_ref.yaml"};
  r.overrides.only = {"mine"};
  r.overrides.terrains = {"flat", src + "/terrains/rough.yaml"};
  r.overrides.trials_per_seed = 7;
  r.overrides.num_seeds = 2;
  r.overrides.batch_size = 4;
  r.overrides.time_limit = 2.5;
  r.overrides.engine = "mujoco";
  eval::writeRunRecord(d, r);
  EXPECT_FALSE(fs::exists(d / "run.json.tmp"));
  const auto back = eval::readRunRecord(d);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->suite, src + "/bench/smoke.yaml");
  EXPECT_EQ(back->shard, "2/3");
  // lexically normal: the ".." is gone, the name stays.
  EXPECT_EQ(back->overrides.policies, std::vector<std::string>{"mine=" + src + "/policies/velocity_ref.yaml"});
  EXPECT_EQ(back->overrides.only, std::vector<std::string>{"mine"});
  EXPECT_EQ(back->overrides.terrains, (std::vector<std::string>{"flat", src + "/terrains/rough.yaml"}));
  EXPECT_EQ(back->overrides.trials_per_seed, 7);
  EXPECT_EQ(back->overrides.num_seeds, 2);
  EXPECT_EQ(back->overrides.batch_size, 4);
  EXPECT_EQ(back->overrides.time_limit, 2.5);
  EXPECT_EQ(back->overrides.engine, "mujoco");  // `run --engine`: without it a resume ran the suite's engine
  EXPECT_FALSE(back->overrides.robot.size());
  // The suite as it ran: the overrides are applied, and the run's digest proves it.
  eval::Suite ran = eval::loadSuite(r.suite);
  eval::applyOverrides(ran, r.overrides);
  eval::RunHeader h;
  h.suite_name = ran.name;
  h.suite_digest = ran.digest();
  h.terrains = {"flat", "rough"};
  h.policies = {"mine"};
  eval::writeResultsFile(d / eval::kTrialsFileName, h, {});
  const eval::Suite s = eval::suiteOfRun(d);
  ASSERT_EQ(s.policies.size(), 1u);
  EXPECT_EQ(s.policies[0].name, "mine");
  EXPECT_EQ(s.trials_per_seed, 7);
  EXPECT_EQ(s.time_limit, 2.5);
  EXPECT_EQ(s.engine, sim::Engine::Mujoco);
  EXPECT_EQ(s.digest(), h.suite_digest);
  // A run of another suite (here: its digest) is not this record's suite: refused, naming both.
  h.suite_digest = "0123456789abcdef";
  eval::writeResultsFile(d / eval::kTrialsFileName, h, {});
  try {
    eval::suiteOfRun(d);
    ADD_FAILURE() << "a suite of another digest was taken for the run's";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("has digest " + ran.digest() + " and the run has 0123456789abcdef"), std::string::npos) << msg;
    EXPECT_NE(msg.find((d / "run.json").string()), std::string::npos) << msg;
  }
}

TEST(RunRecord, RelativePathsAreRecordedAbsoluteAsTheRunFoundThem) {
  // As a user types them: a suite named relative to the project (found under GECCO_SOURCE_DIR from
  // this test's working folder, which has no bench/), a policy file relative to the working folder,
  // a terrain file with "..". The record must name the same files from any folder.
  const fs::path d = fresh("relative_" + std::to_string(::getpid()));
  const std::string src = GECCO_SOURCE_DIR;
  ASSERT_FALSE(fs::exists("bench/smoke.yaml")) << "run this test from a folder other than the checkout";
  std::ofstream(d / "mine.yaml") << "placeholder: the record does not read it\n";
  const std::string mine_rel = fs::relative(d / "mine.yaml", fs::current_path()).string();
  ASSERT_TRUE(fs::path(mine_rel).is_relative());
  eval::RunRecord r;
  r.suite = "bench/smoke.yaml";
  r.overrides.policies = {"mine=" + mine_rel};
  r.overrides.terrains = {"flat", fs::relative(fs::path(src) / "terrains" / "rough.yaml", fs::current_path()).string()};
  eval::writeRunRecord(d, r);
  const auto back = eval::readRunRecord(d);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->suite, src + "/bench/smoke.yaml");
  EXPECT_EQ(back->overrides.policies,
            std::vector<std::string>{"mine=" + fs::weakly_canonical(d / "mine.yaml").string()});
  EXPECT_EQ(back->overrides.terrains,
            (std::vector<std::string>{"flat", fs::weakly_canonical(fs::path(src) / "terrains" / "rough.yaml").string()}));
}

TEST(RunRecord, AFolderWithoutOneHasNoneAndAForeignFileIsAnErrorNamingIt) {
  const fs::path d = fresh("none");
  EXPECT_FALSE(eval::readRunRecord(d).has_value());
  std::ofstream(d / "run.json") << "{\"format\": \"something-else\", \"suite\": \"x\"}\n";
  try {
    eval::readRunRecord(d);
    ADD_FAILURE() << "a foreign run.json was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "run.json").string() + ": not a gecco-bench run.json"), std::string::npos)
        << e.what();
  }
  std::ofstream(d / "run.json") << "{\"format\": \"gecco-bench-run-args\", \"suite\": \"x\", \"suite\": \"y\"}\n";
  EXPECT_THROW(eval::readRunRecord(d), ConfigError);  // a key given twice
}
