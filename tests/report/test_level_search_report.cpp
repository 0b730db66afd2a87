// The level search's report (report/level_search.hpp): from a run's cells, what the bisection
// decided per policy and terrain, the rates and Wilson intervals of the levels run, the
// monotonicity breaks and the trials against the full grid, checked against hand-computed values.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "gecco/core/error.hpp"
#include "gecco/report/html.hpp"
#include "gecco/report/level_search.hpp"
#include "gecco/report/report.hpp"
#include "gecco/report/summary.hpp"

using namespace gecco;
using namespace gecco::report;

namespace {

// One terrain, two policies, friction levels 1, 0.5, 0.2, 0.1, 0.05 (5 levels: the bisection visits
// level 2, then 0 after a fail or 3 after a pass, then 1 or 4 if still open), 1 seed x 10 trials per level.
eval::RunHeader header() {
  eval::RunHeader h;
  h.suite_name = "t";
  h.terrains = {"flat"};
  h.policies = {"a", "b"};
  h.seeds = 1;
  h.trials = 10;
  h.levels = {"friction_ground=1", "friction_ground=0.5", "friction_ground=0.2", "friction_ground=0.1",
              "friction_ground=0.05"};
  return h;
}

void add(std::vector<eval::TrialResult>& v, const std::string& policy, const std::string& level, int successes,
         int n = 10) {
  for (int i = 0; i < n; ++i) {
    eval::TrialResult r;
    r.terrain = "flat";
    r.policy = policy;
    r.level = level;
    r.trial_index = std::uint32_t(i);
    r.key = 1000 + std::uint64_t(i);
    r.success = i < successes;
    v.push_back(r);
  }
}

}  // namespace

TEST(LevelSearchReport, ThePassingLevelItsRateAndTheNextHarderOnesComeFromTheCellsTheBisectionVisited) {
  std::vector<eval::TrialResult> t;
  // a: 0.2 passes (9/10), then 0.1 fails (7/10): passing 0.2; 0.05 (2/10) is recorded but the
  // bisection never needed it (a full grid's record).
  add(t, "a", "friction_ground=0.2", 9);
  add(t, "a", "friction_ground=0.05", 2);
  add(t, "a", "friction_ground=0.1", 7);
  // b: 0.2 fails (3/10), 1 fails (6/10): none passes; 0.5 not needed but run (a full grid's record):
  // 9/10 at 0.5 above 6/10 at 1 is a break of monotonicity.
  add(t, "b", "friction_ground=0.2", 3);
  add(t, "b", "friction_ground=1", 6);
  add(t, "b", "friction_ground=0.5", 9);
  const eval::RunHeader h = header();
  const Summary s = summarize(h, t);
  const LevelSearchSummary ls =
      summarizeLevelSearch(h, s, {"friction_ground", 0.8}, {1.0, 0.5, 0.2, 0.1, 0.05});
  ASSERT_EQ(ls.pairs.size(), 2u);
  const PairSearch& a = ls.pairs[0];
  EXPECT_TRUE(a.done);
  EXPECT_EQ(a.passing, 2);
  EXPECT_EQ(a.visited, (std::vector<int>{2, 3}));
  EXPECT_FALSE(a.levels[4].visited);
  EXPECT_TRUE(a.levels[4].complete);
  EXPECT_EQ(a.levels[3].successes, 7);
  // Wilson 95 % of 7/10 and 9/10, by hand: [0.3968, 0.8922] and [0.5958, 0.9821].
  EXPECT_NEAR(a.levels[3].wilson95.lo, 0.3968, 1e-4);
  EXPECT_NEAR(a.levels[3].wilson95.hi, 0.8922, 1e-4);
  EXPECT_NEAR(a.levels[2].wilson95.lo, 0.5958, 1e-4);
  EXPECT_NEAR(a.levels[2].wilson95.hi, 0.9821, 1e-4);
  EXPECT_EQ(a.levels[0].n, 0);
  EXPECT_FALSE(a.levels[0].visited);
  const PairSearch& b = ls.pairs[1];
  EXPECT_TRUE(b.done);
  EXPECT_EQ(b.passing, -1);
  EXPECT_EQ(b.visited, (std::vector<int>{2, 0}));
  EXPECT_EQ(b.breaks, (std::vector<std::pair<int, int>>{{0, 1}}));
  EXPECT_EQ(ls.trials, 60);
  EXPECT_EQ(ls.full_grid, 5 * 2 * 10);

  const auto j = nlohmann::json::parse(levelSearchJson(ls));
  EXPECT_EQ(j.at("pairs")[0].at("passing"), "friction_ground=0.2");
  EXPECT_TRUE(j.at("pairs")[1].at("passing").is_null());
  EXPECT_EQ(j.at("pairs")[1].at("not_monotone")[0], nlohmann::json::array({"friction_ground=1", "friction_ground=0.5"}));
  EXPECT_EQ(j.at("pairs")[0].at("levels").size(), 3u);
  const std::string md = levelSearchMarkdown(ls, "");
  EXPECT_NE(md.find("| a | flat | `0.2` | 90.0 % [59.6, 98.2] (9/10) | `0.1` | 70.0 % [39.7, 89.2] (7/10) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| b | flat | none | - | `1` | 60.0 %"), std::string::npos) << md;
  EXPECT_NE(md.find("b on flat: 90.0 % at `0.5` above 60.0 % at the easier `1`"), std::string::npos) << md;
  EXPECT_NE(md.find("Trials: 60 of a full grid's 100"), std::string::npos) << md;
}

TEST(LevelSearchReport, AnUnfinishedSearchHasNoPassingLevelAndSaysSo) {
  std::vector<eval::TrialResult> t;
  add(t, "a", "friction_ground=0.2", 9);
  add(t, "a", "friction_ground=0.05", 1, 4);  // 4 of its 10 trials: not complete, the search is pending there
  const eval::RunHeader h = header();
  const LevelSearchSummary ls = summarizeLevelSearch(h, summarize(h, t), {"friction_ground", 0.8}, {1.0, 0.5, 0.2, 0.1, 0.05});
  EXPECT_FALSE(ls.pairs[0].done);
  EXPECT_EQ(ls.pairs[0].passing, -1);
  EXPECT_FALSE(ls.pairs[0].levels[4].complete);
  EXPECT_TRUE(nlohmann::json::parse(levelSearchJson(ls)).at("pairs")[0].at("passing").is_null());
  EXPECT_NE(levelSearchMarkdown(ls, "").find("(search not finished)"), std::string::npos);
  EXPECT_THROW(summarizeLevelSearch(h, summarize(h, t), {"friction_ground", 0.8}, {1.0, 0.5}), Error);
}

namespace {

// The report.md and report.html of a run whose level search is `spec` over header()'s levels.
std::pair<std::string, std::string> bothPages(const std::vector<eval::TrialResult>& t, const eval::LevelSearchSpec& spec) {
  const eval::RunHeader h = header();
  Summary s = summarize(h, t);
  s.level_search = summarizeLevelSearch(h, s, spec, {1.0, 0.5, 0.2, 0.1, 0.05});
  return {reportMarkdown(s, ""), reportHtml(s, {}, HtmlOptions{})};
}

}  // namespace

// A threshold of 87.5 % read "88 %" in report.md (no decimals) and "87.5 %" in report.html.
TEST(LevelSearchReport, ReportMdAndReportHtmlStateTheThresholdAlikeWithTheDecimalsItHas) {
  std::vector<eval::TrialResult> t;
  add(t, "a", "friction_ground=0.2", 9);
  add(t, "a", "friction_ground=0.1", 9);
  add(t, "a", "friction_ground=0.05", 8);
  add(t, "b", "friction_ground=0.2", 9);
  add(t, "b", "friction_ground=0.1", 9);
  add(t, "b", "friction_ground=0.05", 8);
  const auto [md, html] = bothPages(t, {"friction_ground", 0.875});
  EXPECT_NE(md.find("a level passes at success >= 87.5 %"), std::string::npos) << md;
  EXPECT_NE(html.find("is at least 87.5 %"), std::string::npos) << html;
  const auto [md80, html80] = bothPages(t, {"friction_ground", 0.8});
  EXPECT_NE(md80.find("a level passes at success >= 80 %"), std::string::npos) << md80;
  EXPECT_NE(html80.find("is at least 80 %"), std::string::npos) << html80;
}

// report.html listed a level with some of its trials as if complete, said "(not finished)" where
// report.md said "(search not finished)", and "-" where report.md said "(hardest passed)".
TEST(LevelSearchReport, ReportMdAndReportHtmlMarkPartialLevelsUnfinishedSearchesAndTheHardestPassedAlike) {
  std::vector<eval::TrialResult> t;
  // a: pending at 0.05 (4 of 10 trials); b: 0.2, 0.1 and 0.05 pass, the hardest level passes.
  add(t, "a", "friction_ground=0.2", 9);
  add(t, "a", "friction_ground=0.05", 1, 4);
  add(t, "b", "friction_ground=0.2", 9);
  add(t, "b", "friction_ground=0.1", 9);
  add(t, "b", "friction_ground=0.05", 9);
  const auto [md, html] = bothPages(t, {"friction_ground", 0.8});
  EXPECT_NE(md.find("| a | flat | · | · | 90.0 | · | 25.0 (partial) |"), std::string::npos) << md;
  EXPECT_NE(html.find("0.2: 90.0; 0.05: 25.0 (partial)"), std::string::npos) << html;
  EXPECT_NE(md.find("| a | flat | (search not finished) | - | - | - |"), std::string::npos) << md;
  EXPECT_NE(html.find("<td>(search not finished)</td>"), std::string::npos) << html;
  EXPECT_NE(md.find("| b | flat | `0.05` | 90.0 % [59.6, 98.2] (9/10) | (hardest passed) | - |"), std::string::npos) << md;
  EXPECT_NE(html.find("<td>0.05</td><td class=\"num\">90.0 [59.6, 98.2] (9/10)</td><td>(hardest passed)</td>"),
            std::string::npos)
      << html;
}
