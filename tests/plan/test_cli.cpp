// gecco-bench plan show / check, run as a user would.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "gecco/eval/episode.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/plan_io.hpp"
#include "gecco/terrain/terrain.hpp"

namespace fs = std::filesystem;

namespace {
struct CliRun {
  int code;
  std::string out;
};
CliRun run(const std::string& args) {
  const std::string cmd = std::string(GECCO_BENCH_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
fs::path dir() {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / "plan_cli";
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(PlanCli, ShowWritesPngAndTheSamePlanAsTheLibrary) {
  const fs::path png = dir() / "stones.png", js = dir() / "stones.json";
  fs::remove(png);
  const CliRun r = run("plan show stepping_stones --suite-seed 9 --seed 1 --trial 4 --png " + png.string() + " --json " +
                       js.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(fs::file_size(png), 1000u);
  // The saved plan is the one the library makes for that key with the paper suite's planner, from
  // the trial's start.
  const gecco::eval::Suite suite = gecco::eval::loadSuite(fs::path(GECCO_SOURCE_DIR) / "bench/paper.yaml");
  const gecco::TrialKey key{9, "stepping_stones", 1, 4};
  const auto t = gecco::terrain::generate(gecco::terrain::loadTerrainSpec("stepping_stones"), key);
  EXPECT_EQ(gecco::plan::loadPlan(js),
            gecco::plan::planForTrial(key, t.course, t.surface, suite.planner, gecco::eval::trialStart(suite, t.course, key)));
  // And it can be drawn back from the file.
  EXPECT_EQ(run("plan show stepping_stones --seed 1 --trial 4 --plan " + js.string() + " --png " + png.string()).code, 0);
}

TEST(PlanCli, CheckReportsBadFilesWithFileLineKey) {
  const fs::path bad = dir() / "bad.yaml";
  std::ofstream(bad) << "foot_names: [LF_FOOT, RF_FOOT]\nstages:\n  - feet:\n      LF_FOOT: {center: [0, 0, 0]}\n";
  const CliRun r = run("plan check " + bad.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad.string() + ":4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RF_FOOT"), std::string::npos) << r.out;
  EXPECT_EQ(run("plan show no_such_terrain --png x.png").code, 2);
  EXPECT_NE(run("plan show flat --gait gallop").out.find("unknown gait"), std::string::npos);
}
