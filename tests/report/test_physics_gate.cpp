// Physics sensitivity in summaries and in the gate (docs/ci.md, docs/physics_variants.md): a
// reference run of two physics variants whose flips are set by hand, candidates that lose a known
// number of trials, the verdicts and exit codes with and without --strict-physics.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/html.hpp"
#include "gecco/report/report.hpp"
#include "gecco/report/summary.hpp"

using namespace gecco;
using namespace gecco::report;
namespace fs = std::filesystem;

namespace {

eval::RunHeader header(bool variants) {
  eval::RunHeader h;
  h.suite_name = "phys";
  h.suite_digest = "p1";
  h.revision = "r1";
  h.sim_params = "dt=0.005";
  h.terrains = {"stairs_up"};
  h.policies = {"contact_ref"};
  h.seeds = 1;
  h.trials = 100;
  if (variants) {
    h.variants = {"bullet", "soft"};
    h.reference_variant = "bullet";
    h.variant_params = {"bullet: bullet 3.24 | p", "soft: bullet 3.24 | q"};
  }
  return h;
}

// 100 trials; trial t passes when t >= 20 (80 %) and t is not in [first_lost, first_lost + lost).
std::vector<eval::TrialResult> trials(const std::string& variant, int lost, int first_lost = 20) {
  std::vector<eval::TrialResult> v;
  for (std::uint32_t t = 0; t < 100; ++t) {
    eval::TrialResult r;
    r.terrain = "stairs_up";
    r.policy = "contact_ref";
    r.variant = variant;
    r.trial_index = t;
    r.key = TrialKey{1, "stairs_up", 0, t}.hash();
    r.success = t >= 20 && !(int(t) >= first_lost && int(t) < first_lost + lost);
    r.outcome = r.success ? eval::Outcome::Success : eval::Outcome::BodyContact;
    v.push_back(r);
  }
  return v;
}

// The reference: bullet at 80 %; soft loses 8 of bullet's passes and gains 2 of its failures.
Summary reference() {
  auto all = trials("bullet", 0);
  auto soft = trials("soft", 8);
  soft[0].success = soft[1].success = true;
  soft[0].outcome = soft[1].outcome = eval::Outcome::Success;
  all.insert(all.end(), soft.begin(), soft.end());
  return summarize(header(true), all);
}

Summary candidate(int lost) { return summarize(header(false), trials("", lost)); }

}  // namespace

TEST(PhysicsSensitivity, TheSummaryCountsFlipsAgainstTheReferenceVariant) {
  const Summary s = reference();
  ASSERT_EQ(s.cells.size(), 1u);
  EXPECT_EQ(s.cells[0].n, 100);          // the reference physics' trials only
  EXPECT_EQ(s.cells[0].successes, 80);
  ASSERT_EQ(s.sensitivity.size(), 1u);
  const auto& v = s.sensitivity[0].variants;
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].lost + v[0].gained, 0);
  EXPECT_EQ(v[1].variant, "soft");
  EXPECT_EQ(v[1].successes, 74);         // 80 - 8 + 2
  EXPECT_EQ(v[1].paired, 100);
  EXPECT_EQ(v[1].lost, 8);
  EXPECT_EQ(v[1].gained, 2);
  EXPECT_DOUBLE_EQ(v[1].flip_rate, 0.10);
  // Exact McNemar on (8, 2): 2 * P(X <= 2), X ~ Bin(10, 1/2) = 2 * (1 + 10 + 45) / 1024.
  EXPECT_NEAR(v[1].p, 2.0 * 56.0 / 1024.0, 1e-15);
  // summary.json keeps them.
  const Summary back = parseSummaryJson(summaryToJson(s), "mem.json");
  ASSERT_EQ(back.sensitivity.size(), 1u);
  EXPECT_EQ(back.reference_variant, "bullet");
  EXPECT_EQ(back.sensitivity[0].variants[1].lost, 8);
  EXPECT_EQ(back.sensitivity[0].variants[1].gained, 2);
  EXPECT_EQ(back.variant_params, s.variant_params);
}

TEST(PhysicsSensitivity, ASummaryWithoutVariantsHasNoSensitivityAndItsJsonIsUnchanged) {
  const Summary s = candidate(0);
  EXPECT_TRUE(s.sensitivity.empty());
  EXPECT_EQ(summaryToJson(s).find("physics_variants"), std::string::npos);
  EXPECT_EQ(reportMarkdown(s).find("Physics sensitivity"), std::string::npos);
  EXPECT_EQ(sensitivityMarkdown(s), "");
}

TEST(PhysicsSensitivity, ReportMarkdownListsStableAndUnstableCells) {
  const std::string md = reportMarkdown(reference());
  EXPECT_NE(md.find("## Physics sensitivity: outcome flips against `bullet`"), std::string::npos) << md;
  EXPECT_NE(md.find("| stairs_up | contact_ref | soft | 74.0 % (74/100) | 100 | 8 | 2 |"), std::string::npos) << md;
  // Flip rate 10 % > 5 %: not physics-stable.
  EXPECT_NE(md.find("Physics-stable (every variant's flip rate <= 5 %): none."), std::string::npos) << md;
  EXPECT_NE(md.find("Not physics-stable (largest flip rate): stairs_up/contact_ref (10.0 %)."), std::string::npos) << md;
}

// report.md wrote McNemar's p with four decimals (scientific below 1e-4) and report.html with four
// significant digits: the same cell read 0.5000 on one page and 0.5 on the other.
TEST(PhysicsSensitivity, ReportMdAndReportHtmlShowAVariantsMcNemarPAlike) {
  for (const auto& [lost, p] : {std::pair<int, const char*>{2, "0.5000"}, {20, "1.9e-06"}}) {
    auto all = trials("bullet", 0);
    const auto soft = trials("soft", lost);
    all.insert(all.end(), soft.begin(), soft.end());
    const Summary s = summarize(header(true), all);
    const std::string md = reportMarkdown(s), html = reportHtml(s, {}, HtmlOptions{});
    EXPECT_NE(md.find(std::string("| ") + p + " |"), std::string::npos) << md;
    EXPECT_NE(html.find(std::string("<td class=\"num\">") + p + "</td>"), std::string::npos) << html;
  }
}

TEST(PhysicsSensitivity, ALossWithinThePhysicsFlipsDoesNotFailUnlessStrict) {
  const Summary ref = reference();
  // 7 lost, none gained: -7 pp beyond the 5 pp tolerance, McNemar p = 2 / 128 < 0.05: a regression,
  // and 7 <= the 8 trials the soft contact alone lost.
  const Summary cand = candidate(7);
  GateOptions opt;
  GateResult r = compareSummaries(ref, cand, opt);
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0].verdict, Verdict::Regression);
  EXPECT_TRUE(r.cells[0].within_physics);
  EXPECT_EQ(r.cells[0].physics_variant, "soft");
  EXPECT_EQ(r.cells[0].physics_lost, 8);
  EXPECT_FALSE(r.regression());
  EXPECT_EQ(r.withinPhysics(), 1);
  const std::string md = gateMarkdown(r, "ref", ref, "cand", cand);
  EXPECT_NE(md.find("PASS"), std::string::npos) << md;
  EXPECT_NE(md.find("within physics sensitivity: 7 lost net of 100; soft lost 8 of 100"), std::string::npos) << md;
  opt.strict_physics = true;
  r = compareSummaries(ref, cand, opt);
  EXPECT_TRUE(r.regression());
  EXPECT_NE(gateMarkdown(r, "ref", ref, "cand", cand).find("FAIL"), std::string::npos);
}

TEST(PhysicsSensitivity, ALossBeyondThePhysicsFlipsFails) {
  const Summary ref = reference();
  GateResult r = compareSummaries(ref, candidate(9), GateOptions{});
  EXPECT_EQ(r.cells[0].verdict, Verdict::Regression);
  EXPECT_FALSE(r.cells[0].within_physics);
  EXPECT_TRUE(r.regression());
  // The same loss against a reference without variants: no physics numbers, a plain regression.
  const Summary plain = summarize(header(false), trials("", 0));
  r = compareSummaries(plain, candidate(7), GateOptions{});
  EXPECT_EQ(r.cells[0].physics_lost, -1);
  EXPECT_FALSE(r.cells[0].within_physics);
  EXPECT_TRUE(r.regression());
}

TEST(PhysicsSensitivity, TheGateCommandExitsByTheRule) {
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "physics_gate";
  fs::remove_all(dir);
  fs::create_directories(dir / "cand");
  std::ofstream(dir / "ref.json") << summaryToJson(reference());
  eval::writeResultsFile(dir / "cand" / "trials.jsonl", header(false), trials("", 7));
  const std::string exe = GECCO_BENCH_EXE;
  const std::string args = " --reference " + (dir / "ref.json").string() + " --candidate " + (dir / "cand").string() +
                           " > /dev/null 2>&1";
  auto code = [](const std::string& cmd) {
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  EXPECT_EQ(code(exe + " gate" + args), 0);
  EXPECT_EQ(code(exe + " gate --strict-physics" + args), 1);
  EXPECT_EQ(code(exe + " compare" + args), 0);
  EXPECT_EQ(code(exe + " compare --strict-physics" + args), 1);
}
