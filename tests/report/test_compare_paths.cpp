// The gate's paths no run-based test reaches, on summaries built by hand: candidate cells the
// reference lacks (untested), differing suite digests (a note, still paired), and a drop of
// exactly the tolerance (OK) against one trial more (a regression).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "gecco/report/compare.hpp"
#include "gecco/report/summary.hpp"

using namespace gecco;
using namespace gecco::report;

namespace {

// A cell of n trials with keys 1..n; the first `passed` succeed.
CellSummary cell(const std::string& terrain, const std::string& policy, int n, int passed) {
  CellSummary c;
  c.terrain = terrain;
  c.policy = policy;
  c.n = n;
  c.successes = passed;
  c.pooled_rate = double(passed) / n;
  c.mean_rate = c.pooled_rate;
  for (int k = 1; k <= n; ++k) c.trials[static_cast<std::uint64_t>(k)] = k <= passed;
  return c;
}

Summary summary(const std::string& digest, std::vector<CellSummary> cells) {
  Summary s;
  s.suite_name = "gate";
  s.suite_digest = digest;
  s.revision = "r";
  for (const auto& c : cells) {
    if (std::find(s.terrains.begin(), s.terrains.end(), c.terrain) == s.terrains.end()) s.terrains.push_back(c.terrain);
    if (std::find(s.policies.begin(), s.policies.end(), c.policy) == s.policies.end()) s.policies.push_back(c.policy);
    s.total_trials += c.n;
  }
  s.cells = std::move(cells);
  return s;
}

}  // namespace

TEST(GatePaths, ADropOfExactlyTheToleranceIsOkAndOneTrialMoreRegresses) {
  // 200 shared trials, the reference passes all. 10 lost: delta = -10/200 = -0.05 = -tolerance, and
  // McNemar p = 2 / 2^10 = 0.00195 < alpha, so only the tolerance keeps it OK. 11 lost: -0.055.
  const Summary ref = summary("d", {cell("flat", "p", 200, 200)});
  GateOptions o;
  o.tolerance = 0.05;
  o.alpha = 0.05;
  const GateResult at = compareSummaries(ref, summary("d", {cell("flat", "p", 200, 190)}), o);
  ASSERT_EQ(at.cells.size(), 1u);
  EXPECT_EQ(at.cells[0].b, 10);
  EXPECT_EQ(at.cells[0].c, 0);
  EXPECT_NEAR(at.cells[0].p, 2.0 / 1024.0, 1e-15);
  EXPECT_NEAR(at.cells[0].delta, -0.05, 1e-15);
  EXPECT_EQ(at.cells[0].verdict, Verdict::Ok);
  EXPECT_FALSE(at.regression());
  const GateResult past = compareSummaries(ref, summary("d", {cell("flat", "p", 200, 189)}), o);
  EXPECT_EQ(past.cells[0].verdict, Verdict::Regression);
  EXPECT_EQ(past.regressions(), 1);
}

TEST(GatePaths, CandidateCellsTheReferenceLacksOrThatAreNotGatedAreListedAsUntested) {
  const Summary ref = summary("d", {cell("flat", "p", 20, 20), cell("flat", "q", 20, 20)});
  const Summary cand =
      summary("d", {cell("flat", "p", 20, 20), cell("flat", "q", 20, 20), cell("rough", "p", 20, 3)});
  GateResult r = compareSummaries(ref, cand, {});
  EXPECT_EQ(r.untested, (std::vector<std::string>{"rough/p"}));
  EXPECT_EQ(r.cells.size(), 2u);
  EXPECT_FALSE(r.regression());  // an untested cell, however bad, is not judged
  const std::string md = gateMarkdown(r, "ref", ref, "cand", cand);
  EXPECT_NE(md.find("`rough/p`"), std::string::npos) << md;
  // --policy p: q's cells are not judged and show as untested instead.
  GateOptions only_p;
  only_p.policies = {"p"};
  r = compareSummaries(ref, cand, only_p);
  EXPECT_EQ(r.untested, (std::vector<std::string>{"flat/q", "rough/p"}));
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0].policy, "p");
}

TEST(GatePaths, DifferingSuiteDigestsAreNotedAndTheCellsStillPairByTrialKey) {
  const Summary ref = summary("aaaa", {cell("flat", "p", 40, 40)});
  const Summary cand = summary("bbbb", {cell("flat", "p", 40, 20)});
  const GateResult r = compareSummaries(ref, cand, {});
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("The runs differ in their suite digest (reference `aaaa`, candidate `bbbb`)"), std::string::npos)
      << r.notes[0];
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_TRUE(r.cells[0].paired);
  EXPECT_EQ(r.cells[0].shared, 40);
  EXPECT_EQ(r.cells[0].b, 20);
  EXPECT_EQ(r.cells[0].verdict, Verdict::Regression);
  // The same digest gives no note.
  EXPECT_TRUE(compareSummaries(ref, summary("aaaa", {cell("flat", "p", 40, 20)}), {}).notes.empty());
}

// The gate pairs trials across binaries (a committed reference against a new revision) and across
// physics (another engine): neither fails it, and the verdict says both, with both values.
TEST(GatePaths, AnotherRevisionOrSimulatorLineIsReportedNotRefused) {
  Summary ref = summary("d", {cell("flat", "p", 20, 20)});
  Summary cand = summary("d", {cell("flat", "p", 20, 20)});
  ref.sim_params = "bullet 324; dt=0.005";
  cand.revision = "r2";
  cand.sim_params = "mujoco 2.2.2; dt=0.005";
  const GateResult r = compareSummaries(ref, cand, GateOptions{});
  EXPECT_FALSE(r.regression());
  auto note = [&](const std::string& needle) {
    return std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) { return n.find(needle) != std::string::npos; });
  };
  EXPECT_TRUE(note("revision")) << ::testing::PrintToString(r.notes);
  EXPECT_TRUE(note("`r`") && note("`r2`")) << ::testing::PrintToString(r.notes);
  EXPECT_TRUE(note("simulator parameters")) << ::testing::PrintToString(r.notes);
  EXPECT_TRUE(note("`mujoco 2.2.2; dt=0.005`")) << ::testing::PrintToString(r.notes);
  // The same run's summary against itself: no note at all.
  EXPECT_TRUE(compareSummaries(ref, ref, GateOptions{}).notes.empty());
}
