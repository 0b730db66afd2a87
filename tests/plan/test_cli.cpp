// gecco-bench plan show / check, run as a user would.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "gecco/eval/episode.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/plan_io.hpp"
#include "gecco/terrain/preview.hpp"
#include "gecco/terrain/terrain.hpp"

#include <opencv2/imgcodecs.hpp>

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

// The drawing's content: at every foothold of the library's plan for that key, the pixel has its
// foot's colour (the legend's literals: LF red, RF orange, LH blue, RH cyan).
TEST(PlanCli, ShowDrawsEveryFootholdInItsFootsColour) {
  const fs::path png = dir() / "stones_dots.png";
  fs::remove(png);
  // Suite seed 9, seed index 1, trial 4 of bench/paper.yaml (the command's default suite).
  const CliRun r = run("plan show stepping_stones --suite-seed 9 --seed 1 --trial 4 --no-labels --png " + png.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << png;
  const gecco::TrialKey key{9, "stepping_stones", 1, 4};
  const auto t = gecco::terrain::generate(gecco::terrain::loadTerrainSpec("stepping_stones"), key);
  // The plan the trial runs (the drawing is under test here, not the planner).
  gecco::eval::Suite suite = gecco::eval::loadSuite(fs::path(GECCO_SOURCE_DIR) / "bench/paper.yaml");
  suite.seed = 9;
  const auto plan = gecco::eval::trialPlan(suite, key, t, {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"});
  gecco::terrain::PreviewOptions o;
  o.pixels_per_metre = 150.0;  // the command's default
  o.title = "x";
  const gecco::terrain::PreviewCanvas canvas(t, o);
  ASSERT_EQ(img.cols, canvas.image().width);
  ASSERT_EQ(img.rows, canvas.image().height);
  auto colour = [](const std::string& foot) -> cv::Vec3b {  // BGR
    if (foot.rfind("LF", 0) == 0) return {0, 0, 200};
    if (foot.rfind("RF", 0) == 0) return {0, 140, 255};
    if (foot.rfind("LH", 0) == 0) return {220, 60, 0};
    return {220, 190, 0};
  };
  // The dots in drawing order (a foot that stays put is drawn once): a later dot covers an earlier
  // one, and the hind feet step into the fore feet's footholds, so the colour expected at a
  // foothold is that of the last dot covering it. Centres within a pixel of another colour's rim
  // are left out.
  struct Dot {
    gecco::Vec2 px;
    cv::Vec3b bgr;
  };
  std::vector<Dot> drawn;
  for (std::size_t s = 0; s < plan.stages.size(); ++s)
    for (std::size_t i = 0; i < plan.numFeet(); ++i) {
      const auto& c = plan.stages[s].feet[i].center_W;
      if (s > 0 && c == plan.stages[s - 1].feet[i].center_W) continue;
      drawn.push_back({canvas.toPixel(gecco::Vec2(c.x(), c.y())), colour(plan.foot_names[i])});
    }
  const double r_px = 0.022 * 150.0;
  std::size_t checked = 0, right = 0;
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    cv::Vec3b want = drawn[k].bgr;
    bool ambiguous = false;
    for (std::size_t j = k + 1; j < drawn.size(); ++j) {
      const double d = (drawn[j].px - drawn[k].px).norm();
      if (d < r_px - 1.5) want = drawn[j].bgr;
      else if (d < r_px + 1.5 && drawn[j].bgr != want) ambiguous = true;
    }
    if (ambiguous) continue;
    ++checked;
    const gecco::Vec2& p = drawn[k].px;
    if (img.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x()))) == want) ++right;
  }
  ASSERT_GT(checked, 40u) << drawn.size() << " dots drawn";
  EXPECT_EQ(right, checked);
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
