// The regression gate: the decision rule on hand-built tables, and the CLI's exit codes.
#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/report.hpp"
#include "report_fixture.hpp"
#include "support/errors.hpp"

using namespace gecco;
using namespace gecco::report;
namespace fs = std::filesystem;

namespace {

eval::RunHeader gateHeader(std::uint32_t trials) { return test::runHeader("gate", "g1", "narrow_beam", trials); }

// Every cell succeeds on trials where (seed * 7 + trial) % 10 < 8 (80 %); `fail(terrain, policy,
// seed, trial)` can force extra failures (a weakened policy). `suite_seed` changes every key.
template <typename Fail>
std::vector<eval::TrialResult> gateTrials(const eval::RunHeader& h, Fail fail, std::uint64_t suite_seed = 5) {
  std::vector<eval::TrialResult> v;
  for (const auto& t : h.terrains)
    for (const auto& p : h.policies)
      for (std::uint32_t s = 0; s < h.seeds; ++s)
        for (std::uint32_t k = 0; k < h.trials; ++k) {
          eval::TrialResult r;
          r.terrain = t;
          r.policy = p;
          r.seed_index = s;
          r.trial_index = k;
          r.key = TrialKey{suite_seed, t, s, k}.hash();
          r.success = (s * 7 + k) % 10 < 8 && !fail(t, p, s, k);
          r.outcome = r.success ? eval::Outcome::Success : eval::Outcome::BodyContact;
          r.distance = r.success ? 5.0 : 2.0;
          r.time = 10.0;
          v.push_back(r);
        }
  return v;
}

auto noFail = [](const std::string&, const std::string&, std::uint32_t, std::uint32_t) { return false; };

// Summary of a single cell built from explicit per-trial outcomes (ref, cand) pairs.
std::pair<Summary, Summary> pairTable(int both, int ref_only, int cand_only, int neither) {
  eval::RunHeader h = gateHeader(0);
  h.terrains = {"flat"};
  h.policies = {"p"};
  h.seeds = 1;
  std::vector<eval::TrialResult> ref, cand;
  std::uint32_t k = 0;
  auto add = [&](int count, bool r_ok, bool c_ok) {
    for (int i = 0; i < count; ++i, ++k) {
      eval::TrialResult t;
      t.terrain = "flat";
      t.policy = "p";
      t.trial_index = k;
      t.key = TrialKey{1, "flat", 0, k}.hash();
      t.success = r_ok;
      t.outcome = r_ok ? eval::Outcome::Success : eval::Outcome::TimeLimit;
      ref.push_back(t);
      t.success = c_ok;
      t.outcome = c_ok ? eval::Outcome::Success : eval::Outcome::TimeLimit;
      cand.push_back(t);
    }
  };
  add(both, true, true);
  add(ref_only, true, false);
  add(cand_only, false, true);
  add(neither, false, false);
  h.trials = k;
  return {summarize(h, ref), summarize(h, cand)};
}

}  // namespace

TEST(Gate, IdenticalCandidatePasses) {
  const auto h = gateHeader(100);
  const Summary ref = summarize(h, gateTrials(h, noFail));
  const GateResult r = compareSummaries(ref, ref, {});
  EXPECT_FALSE(r.regression());
  ASSERT_EQ(r.cells.size(), 4u);
  for (const auto& c : r.cells) {
    EXPECT_TRUE(c.paired);
    EXPECT_EQ(c.shared, 300);
    EXPECT_EQ(c.b, 0);
    EXPECT_EQ(c.c, 0);
    EXPECT_EQ(c.p, 1.0);
    EXPECT_EQ(c.delta, 0.0);
    EXPECT_EQ(c.verdict, Verdict::Ok);
  }
}

TEST(Gate, PolicyThatLoses30PercentOnOneTerrainIsFlagged) {
  const auto h = gateHeader(100);
  const Summary ref = summarize(h, gateTrials(h, noFail));
  // gecco on narrow_beam now fails 3 of every 8 trials it used to pass: 80 % -> 50 %.
  const Summary weak = summarize(h, gateTrials(h, [](const std::string& t, const std::string& p, std::uint32_t s,
                                                      std::uint32_t k) {
                                   return t == "narrow_beam" && p == "gecco" && (s * 7 + k) % 10 < 3;
                                 }));
  const GateResult r = compareSummaries(ref, weak, {0.05, 0.05, {}});
  EXPECT_TRUE(r.regression());
  EXPECT_EQ(r.regressions(), 1);
  for (const auto& c : r.cells) {
    if (c.terrain == "narrow_beam" && c.policy == "gecco") {
      EXPECT_EQ(c.verdict, Verdict::Regression);
      EXPECT_EQ(c.b, 90);  // 30 % of 300
      EXPECT_EQ(c.c, 0);
      EXPECT_NEAR(c.ref_rate, 0.8, 1e-12);
      EXPECT_NEAR(c.cand_rate, 0.5, 1e-12);
      EXPECT_NEAR(c.delta, -0.3, 1e-12);
      EXPECT_NEAR(c.p, std::ldexp(2.0, -90), 1e-40);  // 2 * 0.5^90
    } else {
      EXPECT_EQ(c.verdict, Verdict::Ok) << c.terrain << "/" << c.policy;
    }
  }
}

TEST(Gate, RegressionNeedsBothALargeDropAndSignificance) {
  // 20 trials, reference all pass. 6 lost: drop 30 pp, McNemar p = 2 / 2^6 = 0.03125 < 0.05.
  auto [r6, c6] = pairTable(14, 6, 0, 0);
  auto g6 = compareSummaries(r6, c6, {0.05, 0.05, {}});
  EXPECT_EQ(g6.cells[0].verdict, Verdict::Regression);
  EXPECT_NEAR(g6.cells[0].p, 0.03125, 1e-15);
  // 5 lost: drop 25 pp but p = 2 / 2^5 = 0.0625: not significant, so not a regression.
  auto [r5, c5] = pairTable(15, 5, 0, 0);
  auto g5 = compareSummaries(r5, c5, {0.05, 0.05, {}});
  EXPECT_EQ(g5.cells[0].verdict, Verdict::Ok);
  EXPECT_NEAR(g5.cells[0].p, 0.0625, 1e-15);
  // 1000 trials, 40 lost: p is tiny but the drop (4 pp) is within the 5 pp tolerance.
  auto [r40, c40] = pairTable(900, 40, 0, 60);
  auto g40 = compareSummaries(r40, c40, {0.05, 0.05, {}});
  EXPECT_EQ(g40.cells[0].verdict, Verdict::Ok);
  EXPECT_LT(g40.cells[0].p, 1e-10);
  EXPECT_EQ(compareSummaries(r40, c40, {0.03, 0.05, {}}).cells[0].verdict, Verdict::Regression);
  // Discordant pairs both ways: b = 9, c = 1 on 10 -> delta -40 pp, p = 22 / 1024.
  auto [rm, cm] = pairTable(0, 9, 1, 0);
  auto gm = compareSummaries(rm, cm, {0.05, 0.05, {}});
  EXPECT_NEAR(gm.cells[0].delta, -0.8, 1e-12);
  EXPECT_NEAR(gm.cells[0].p, 22.0 / 1024.0, 1e-15);
  EXPECT_EQ(gm.cells[0].verdict, Verdict::Regression);
  // The mirror image is an improvement, which never fails the gate.
  auto gi = compareSummaries(cm, rm, {0.05, 0.05, {}});
  EXPECT_EQ(gi.cells[0].verdict, Verdict::Improvement);
  EXPECT_FALSE(gi.regression());
}

TEST(Gate, WithoutSharedTrialKeysFallsBackToTwoProportionTest) {
  const auto h = gateHeader(100);
  const Summary ref = summarize(h, gateTrials(h, noFail, 5));
  const Summary other_seed = summarize(h, gateTrials(h, noFail, 6));  // every key differs
  const GateResult r = compareSummaries(ref, other_seed, {});
  for (const auto& c : r.cells) {
    EXPECT_FALSE(c.paired);
    EXPECT_EQ(c.shared, 0);
    EXPECT_EQ(c.n_ref, 300);
    EXPECT_NEAR(c.p, twoProportionP(c.k_ref, c.n_ref, c.k_cand, c.n_cand), 1e-15);
  }
  const std::string md = gateMarkdown(r, "ref", ref, "cand", other_seed);
  EXPECT_NE(md.find("two-proportion z test"), std::string::npos) << md;
  EXPECT_NE(md.find("*unpaired*"), std::string::npos) << md;
}

TEST(Gate, BadInputIsRefused) {
  const auto h = gateHeader(10);
  const Summary ref = summarize(h, gateTrials(h, noFail));
  auto no_beam = gateTrials(h, noFail);
  no_beam.erase(std::remove_if(no_beam.begin(), no_beam.end(),
                               [](const eval::TrialResult& t) { return t.terrain == "narrow_beam"; }),
                no_beam.end());
  EXPECT_NE(test::errorOf([&] { compareSummaries(ref, summarize(h, no_beam), {}); })
                .find("no trials for reference cell(s) narrow_beam/gecco, narrow_beam/baseline"),
            std::string::npos);
  auto h2 = h;
  h2.suite_name = "other";
  EXPECT_NE(test::errorOf([&] { compareSummaries(ref, summarize(h2, gateTrials(h2, noFail)), {}); }).find("suite 'other'"),
            std::string::npos);
  EXPECT_NE(test::errorOf([&] { compareSummaries(ref, ref, {1.5, 0.05, {}}); }).find("--tolerance"), std::string::npos);
  EXPECT_NE(test::errorOf([&] { compareSummaries(ref, ref, {0.05, 0.0, {}}); }).find("--alpha"), std::string::npos);
}

TEST(Gate, MarkdownVerdictListsEveryCell) {
  auto [r6, c6] = pairTable(14, 6, 0, 0);
  const GateResult g = compareSummaries(r6, c6, {0.05, 0.05, {}});
  const std::string md = gateMarkdown(g, "ref.json", r6, "run/", c6);
  EXPECT_NE(md.find("FAIL (1 of 1 cells regressed)"), std::string::npos) << md;
  EXPECT_NE(md.find("| flat | p | 100.0 % | 70.0 % | -30.0 pp | 20 | 6 | 0 | 0.0312 | 30.0 pp | **REGRESSION** |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("more than 5.0 percentage points"), std::string::npos);
}

// --- the CLI: exit codes 0 / 1 / 2 -------------------------------------------------------------

namespace {

using test::writeRun;

struct CliRun {
  int code;
  std::string out;
};

CliRun cli(const std::string& args) {
  // One capture file per process: ctest runs the tests of this file in parallel processes.
  const fs::path log = fs::path(GECCO_TEST_OUTPUT_DIR) / "report" / ("cli_out_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string("\"") + GECCO_BENCH_EXE + "\" " + args + " > \"" + log.string() + "\" 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

}  // namespace

TEST(GateCli, ExitCodesZeroOneTwo) {
  const fs::path base = test::outputDir("gate_cli");
  const auto h = gateHeader(50);
  const fs::path ref = writeRun(base / "ref", h, gateTrials(h, noFail));
  const fs::path same = writeRun(base / "same", h, gateTrials(h, noFail));
  const fs::path weak = writeRun(base / "weak", h, gateTrials(h, [](const std::string& t, const std::string& p,
                                                                       std::uint32_t s, std::uint32_t k) {
                                      return t == "stairs_up" && p == "baseline" && (s * 7 + k) % 10 < 3;
                                    }));
  CliRun r = cli("report " + ref.string());
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(ref / "summary.json"));
  std::ofstream(base / "a_file") << "x";
  r = cli("report " + ref.string() + " --out " + (base / "a_file" / "sub").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("cannot create report folder"), std::string::npos) << r.out;

  r = cli("compare --reference " + (ref / "summary.json").string() + " --candidate " + same.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;

  r = cli("compare --reference " + (ref / "summary.json").string() + " --candidate " + weak.string() +
          " --markdown " + (base / "verdict.md").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("| stairs_up | baseline | 80.0 % | 50.0 % | -30.0 pp | 150 | 45 | 0 |"), std::string::npos)
      << r.out;
  EXPECT_TRUE(fs::exists(base / "verdict.md"));

  // A looser tolerance lets the same drop pass.
  r = cli("compare --reference " + (ref / "summary.json").string() + " --candidate " + weak.string() +
          " --tolerance 0.35");
  EXPECT_EQ(r.code, 0) << r.out;

  // Bad input: a missing reference, a corrupt candidate, a candidate without a reference cell,
  // another suite.
  r = cli("compare --reference " + (base / "nope.json").string() + " --candidate " + same.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nope.json"), std::string::npos) << r.out;

  const fs::path corrupt = base / "corrupt";
  fs::create_directories(corrupt);
  {
    std::ifstream in(same / "trials.jsonl");
    std::ofstream out(corrupt / "trials.jsonl");
    std::string line;
    for (int i = 0; std::getline(in, line); ++i) out << (i == 5 ? line.substr(0, 10) : line) << "\n";
  }
  r = cli("compare --reference " + (ref / "summary.json").string() + " --candidate " + corrupt.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("trials.jsonl:6: corrupt trial record"), std::string::npos) << r.out;

  auto partial = gateTrials(h, noFail);
  partial.erase(std::remove_if(partial.begin(), partial.end(),
                               [](const eval::TrialResult& t) { return t.policy == "baseline"; }),
                partial.end());
  const fs::path part = writeRun(base / "partial", h, partial);
  r = cli("compare --reference " + (ref / "summary.json").string() + " --candidate " + part.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("stairs_up/baseline"), std::string::npos) << r.out;

  auto h_other = h;
  h_other.suite_name = "smoke";
  const fs::path other = writeRun(base / "other", h_other, gateTrials(h_other, noFail));
  r = cli("compare --reference " + (ref / "summary.json").string() + " --candidate " + other.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("suite 'smoke'"), std::string::npos) << r.out;
}

TEST(MergeCli, JoinsShardsAndRefusesMismatchedOnes) {
  const fs::path base = test::outputDir("merge_cli");
  const auto h = gateHeader(4);
  const auto all = gateTrials(h, noFail);
  std::vector<std::string> parts;
  for (std::uint32_t i = 0; i < 3; ++i) {
    auto hs = h;
    hs.shard = {i, 3};
    std::vector<eval::TrialResult> mine;
    for (std::size_t k = 0; k < all.size(); ++k)
      if (hs.shard.owns(k)) mine.push_back(all[k]);
    parts.push_back(writeRun(base / ("part" + std::to_string(i)), hs, mine).string());
  }
  CliRun r = cli("merge " + parts[0] + " " + parts[1] + " " + parts[2] + " --out " + (base / "merged").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto merged = eval::readResults(base / "merged");
  ASSERT_EQ(merged.trials.size(), all.size());
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(eval::trialToJson(merged.trials[k]), eval::trialToJson(all[k]));
  EXPECT_TRUE(fs::exists(base / "merged" / "summary.json"));

  r = cli("merge " + parts[0] + " " + parts[1] + " --out " + (base / "merged2").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("shard 2/3 is missing"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(base / "merged2" / "trials.jsonl"));

  std::ofstream(base / "a_file") << "x";
  r = cli("merge " + parts[0] + " " + parts[1] + " " + parts[2] + " --out " + (base / "a_file" / "sub").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("cannot create output folder"), std::string::npos) << r.out;
}

TEST(Gate, IncompleteCandidateIsJudgedOnItsSharedTrialsAndSaysSo) {
  const auto h = gateHeader(100);
  const Summary ref = summarize(h, gateTrials(h, noFail));
  auto two_seeds = gateTrials(h, noFail);
  two_seeds.erase(std::remove_if(two_seeds.begin(), two_seeds.end(),
                                 [](const eval::TrialResult& t) { return t.seed_index == 2; }),
                  two_seeds.end());
  const Summary cand = summarize(h, two_seeds);
  const GateResult r = compareSummaries(ref, cand, {});
  EXPECT_EQ(r.cells[0].shared, 200);
  const std::string md = gateMarkdown(r, "ref", ref, "cand", cand);
  EXPECT_NE(md.find("incomplete (800 of 1200 trials)"), std::string::npos) << md;
  EXPECT_NE(md.find("stairs_up/gecco: paired on the 200 trials both runs share"), std::string::npos) << md;
}

TEST(Gate, PolicyOptionGatesOneCheckpointAgainstAReferenceOfSeveral) {
  const auto h = gateHeader(20);
  const Summary ref = summarize(h, gateTrials(h, noFail));
  auto only_gecco = gateTrials(h, noFail);
  only_gecco.erase(std::remove_if(only_gecco.begin(), only_gecco.end(),
                                  [](const eval::TrialResult& t) { return t.policy != "gecco"; }),
                   only_gecco.end());
  auto h1 = h;
  h1.policies = {"gecco"};
  const Summary cand = summarize(h1, only_gecco);
  EXPECT_THROW(compareSummaries(ref, cand, {}), gecco::Error);  // baseline cells missing
  GateOptions opt;
  opt.policies = {"gecco"};
  const GateResult r = compareSummaries(ref, cand, opt);
  ASSERT_EQ(r.cells.size(), 2u);
  EXPECT_EQ(r.cells[0].policy, "gecco");
  EXPECT_FALSE(r.regression());
  opt.policies = {"nonexistent"};
  EXPECT_NE(test::errorOf([&] { compareSummaries(ref, cand, opt); }).find("--policy 'nonexistent'"), std::string::npos);
}
