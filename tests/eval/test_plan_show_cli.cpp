// `plan show` and `terrain preview/export` name a suite trial the way `trace` and results lines do
// (--seed is the seed index; the suite's seed and planner by default): the plan drawn is the plan
// the trial ran, checked stage by stage against the targets its trace recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <unistd.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gecco/plan/plan_io.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;
using namespace gecco;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "plan_show_cli";
const std::string kSmoke = std::string(GECCO_SOURCE_DIR) + "/bench/smoke.yaml";

std::string cli(const std::string& args, int* code) {
  fs::create_directories(kOut);
  // Per process and call: ctest -j runs this binary's tests in parallel processes.
  static int calls = 0;
  const fs::path o = kOut / ("out_" + std::to_string(::getpid()) + "_" + std::to_string(++calls) + ".txt");
  *code = test::shell("GECCO_SHARED_DIR='" + std::string(GECCO_SHARED_DIR) + "' " + std::string(GECCO_BENCH_EXE) + " " +
                      args + " >" + o.string() + " 2>&1");
  return test::readFile(o);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

}  // namespace

TEST(PlanShowCli, ASuiteTrialsPlanIsThePlanItsTraceFollowedStageByStage) {
  for (const std::string terrain : {"flat", "stairs_up"}) {
    SCOPED_TRACE(terrain);
    const fs::path js = kOut / (terrain + "_plan.json"), csv = kOut / (terrain + "_trace.csv");
    int code = 0;
    std::string out = cli("plan show " + terrain + " --suite " + kSmoke + " --seed 1 --trial 2 --json " + js.string(), &code);
    ASSERT_EQ(code, 0) << out;
    out = cli("trace " + kSmoke + " --terrain " + terrain + " --policy contact_ref --seed 1 --trial 2 --out " + csv.string(),
              &code);
    ASSERT_EQ(code, 0) << out;
    const plan::ContactPlan p = plan::loadPlan(js);

    // The trace's rows: the stage the tracker was on and every foot's target, to 0.1 mm.
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    const auto head = split(line);
    std::map<std::string, std::size_t> col;
    for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
    ASSERT_EQ(p.foot_names.size(), 4u);
    std::set<int> stages;
    std::size_t rows = 0;
    while (std::getline(in, line)) {
      const auto c = split(line);
      const int s = std::stoi(c[col.at("stage")]);
      if (s < 0 || s >= static_cast<int>(p.stages.size())) {
        ADD_FAILURE() << "stage " << s << " of a plan with " << p.stages.size();
        break;
      }
      stages.insert(s);
      ++rows;
      for (std::size_t f = 0; f < p.foot_names.size(); ++f) {
        const auto& name = p.foot_names[f];
        const Vec3 want = p.stages[static_cast<std::size_t>(s)].feet[f].center_W;
        const Vec3 got(std::stod(c[col.at(name + "_target_x")]), std::stod(c[col.at(name + "_target_y")]),
                       std::stod(c[col.at(name + "_target_z")]));
        ASSERT_LT((got - want).cwiseAbs().maxCoeff(), 6e-5) << name << " at stage " << s << ", " << line;
      }
    }
    EXPECT_GT(rows, 10u);
    // The trial walked through several stages, each of them the plan's.
    EXPECT_GT(stages.size(), 3u);
  }
}

// The numbers of issue 26, measured on the paper suite's stairs_up s0/t0 trial: 61 stages at a
// 0.183 m step, printed truncated (the old defaults, suite seed 0 and the single-step gait, drew
// 133 at 0.171 m).
TEST(PlanShowCli, DefaultsAreThePaperSuitesPlannerAndSeed) {
  int code = 0;
  const std::string out = cli("plan show stairs_up --seed 0 --trial 0", &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("stairs_up/s0/t0"), std::string::npos) << out;
  EXPECT_NE(out.find("trot, step 0.183"), std::string::npos) << out;
  EXPECT_NE(out.find(" m: 61 stages"), std::string::npos) << out;
  const std::string old = cli("plan show stairs_up --suite-seed 0 --gait single_step", &code);
  ASSERT_EQ(code, 0) << old;
  EXPECT_NE(old.find("single_step, step 0.171"), std::string::npos) << old;
  EXPECT_NE(old.find(" m: 133 stages"), std::string::npos) << old;
}

TEST(PlanShowCli, ASuiteWithoutAPlannerBlockIsToldItGetsTheDefaultSingleStepPlanner) {
  // The same suite with and without `planner:`: only the one without hears of the default, and its plan
  // is the single-step gait's (docs/terrains_and_plans.md), not the trot every shipped suite sets.
  fs::create_directories(kOut);
  const std::string src = GECCO_SOURCE_DIR;
  const std::string body = "name: noplanner\nseed: 3\nseeds: 1\ntrials: 1\nrobot: " + src +
                           "/robots/anymal_c/robot.yaml\nterrains: [flat]\npolicies:\n  contact: " + src +
                           "/policies/contact_ref.yaml\n";
  const fs::path without = kOut / ("noplanner_" + std::to_string(::getpid()) + ".yaml");
  const fs::path with = kOut / ("trotplanner_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(without) << body;
  std::ofstream(with) << body << "planner:\n  gait: trot\n";
  int code = 0;
  const std::string told = cli("plan show flat --suite " + without.string(), &code);
  ASSERT_EQ(code, 0) << told;
  EXPECT_NE(told.find("[info] suite noplanner has no planner: block: its plans are the default evaluation planner's "
                      "(single_step gait, step 0.15-0.20 m"),
            std::string::npos)
      << told;
  EXPECT_NE(told.find("evaluation plan, single_step, step"), std::string::npos) << told;
  const std::string quiet = cli("plan show flat --suite " + with.string(), &code);
  ASSERT_EQ(code, 0) << quiet;
  EXPECT_EQ(quiet.find("has no planner"), std::string::npos) << quiet;
  EXPECT_NE(quiet.find("evaluation plan, trot, step"), std::string::npos) << quiet;
}

TEST(TerrainCli, SeedIsTheSeedIndexAndTheSuiteSeedIsTheSuites) {
  // One file name for all: the OBJ names its material file after itself.
  auto exportObj = [](const std::string& flags, const std::string& name) {
    const fs::path obj = kOut / name / "rough.obj";
    fs::create_directories(obj.parent_path());
    int code = 0;
    const std::string out = cli("terrain export rough " + flags + " --out " + obj.string(), &code);
    EXPECT_EQ(code, 0) << out;
    return test::readFile(obj);
  };
  const std::string by_default = exportObj("--seed 1 --trial 2", "default");
  // Compared as booleans: a mismatch would print two whole meshes.
  EXPECT_TRUE(by_default == exportObj("--suite-seed 2026 --seed 1 --trial 2", "explicit"));  // bench/paper.yaml: 2026
  EXPECT_FALSE(by_default == exportObj("--suite-seed 1 --seed 0 --trial 2", "old_meaning"));
  EXPECT_FALSE(by_default == exportObj("--seed 0 --trial 2", "seed0"));
  int code = 0;
  const std::string title = cli("terrain preview rough --seed 1 --trial 2 --png " + (kOut / "rough.png").string(), &code);
  EXPECT_EQ(code, 0) << title;
}
