// Summary numbers against hand counts of the fixture run (report_fixture.hpp).
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gecco/core/error.hpp"
#include "gecco/report/summary.hpp"
#include "report_fixture.hpp"
#include "support/errors.hpp"

using namespace gecco;
using namespace gecco::report;

TEST(Summary, StairsGeccoCellMatchesHandCounts) {
  const Summary s = summarize(test::fixtureHeader(), test::fixtureTrials());
  ASSERT_EQ(s.cells.size(), 4u);
  const CellSummary* c = s.find("stairs_up", "gecco");
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->seeds.size(), 3u);
  EXPECT_EQ(c->seeds[1].successes, 7);
  EXPECT_DOUBLE_EQ(c->seeds[1].rate, 0.7);
  EXPECT_NEAR(c->mean_rate, 0.8, 1e-12);  // (0.8 + 0.7 + 0.9) / 3
  EXPECT_NEAR(c->std_rate, 0.1, 1e-12);   // sqrt((0 + 0.01 + 0.01) / 2)
  EXPECT_EQ(c->n, 30);
  EXPECT_EQ(c->successes, 24);
  EXPECT_DOUBLE_EQ(c->pooled_rate, 0.8);
  // Wilson 24/30: centre (24 + 1.920729) / 33.841459 = 0.765942, half 0.139003.
  EXPECT_NEAR(c->wilson95.lo, 0.626943, 1e-6);
  EXPECT_NEAR(c->wilson95.hi, 0.904949, 1e-6);
  EXPECT_NEAR(c->mean_distance, (24 * 5.0 + 6 * 1.0) / 30, 1e-12);  // 4.2
  EXPECT_NEAR(c->mean_time, (24 * 10.0 + 6 * 4.0) / 30, 1e-12);     // 8.8
  // Failures: seed 0 fails t = 8, 9; seed 1 t = 7, 8, 9; seed 2 t = 9 -> 3 time limits, 3 contacts.
  EXPECT_EQ(c->failures.at("time_limit"), 3);
  EXPECT_EQ(c->failures.at("body_contact"), 3);
  EXPECT_EQ(c->failures.count("success"), 0u);
  EXPECT_EQ(c->trials.size(), 30u);
}

TEST(Summary, OtherCellsMatchHandCounts) {
  const Summary s = summarize(test::fixtureHeader(), test::fixtureTrials());
  const CellSummary* b = s.find("stairs_up", "baseline");
  EXPECT_NEAR(b->mean_rate, 0.1, 1e-12);
  EXPECT_NEAR(b->std_rate, std::sqrt(0.03), 1e-12);  // deviations 0.2, -0.1, -0.1
  const CellSummary* fg = s.find("flat", "gecco");
  EXPECT_EQ(fg->mean_rate, 1.0);
  EXPECT_EQ(fg->std_rate, 0.0);
  EXPECT_TRUE(fg->failures.empty());
  const CellSummary* fb = s.find("flat", "baseline");
  EXPECT_NEAR(fb->mean_rate, 29.0 / 30.0, 1e-12);
  EXPECT_NEAR(fb->std_rate, std::sqrt(3.0 / 900.0), 1e-12);
  EXPECT_EQ(fb->failures.at("time_limit"), 1);
}

TEST(Summary, CellsFollowTheSuiteOrder) {
  const Summary s = summarize(test::fixtureHeader(), test::fixtureTrials());
  EXPECT_EQ(s.cells[0].terrain, "stairs_up");
  EXPECT_EQ(s.cells[0].policy, "gecco");
  EXPECT_EQ(s.cells[1].policy, "baseline");
  EXPECT_EQ(s.cells[2].terrain, "flat");
  EXPECT_EQ(s.total_trials, 120);
  EXPECT_EQ(s.expected_trials, 120);
}

TEST(Summary, OneSeedHasNoStandardDeviation) {
  auto h = test::fixtureHeader();
  std::vector<eval::TrialResult> seed0;
  for (const auto& t : test::fixtureTrials())
    if (t.seed_index == 0) seed0.push_back(t);
  const Summary s = summarize(h, seed0);
  EXPECT_TRUE(std::isnan(s.find("stairs_up", "gecco")->std_rate));
  EXPECT_DOUBLE_EQ(s.find("stairs_up", "gecco")->mean_rate, 0.8);
}

TEST(SummaryJson, RoundTripsAndHoldsHandComputedNumbers) {
  const Summary s = summarize(test::fixtureHeader(), test::fixtureTrials());
  const auto file = test::outputDir("summary_json") / "summary.json";
  std::ofstream(file) << summaryToJson(s);

  // Parsed as plain JSON, the way a CI script would.
  nlohmann::json j;
  std::ifstream(file) >> j;
  EXPECT_EQ(j["suite"], "fixture");
  EXPECT_EQ(j["suite_digest"], "d1");
  EXPECT_EQ(j["revision"], "r1");
  EXPECT_EQ(j["counts"]["trials"], 120);
  EXPECT_EQ(j["std_ddof"], 1);
  const auto& c0 = j["cells"][0];
  EXPECT_EQ(c0["terrain"], "stairs_up");
  EXPECT_NEAR(c0["mean_rate"].get<double>(), 0.8, 1e-12);
  EXPECT_NEAR(c0["std_rate"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(c0["wilson95"][0].get<double>(), 0.626943, 1e-6);
  EXPECT_EQ(c0["failures"]["body_contact"], 3);
  const std::string bits = c0["success_bits"];
  EXPECT_EQ(bits.size(), 30u);
  EXPECT_EQ(std::count(bits.begin(), bits.end(), '1'), 24);
  EXPECT_EQ(j["trial_keys"]["stairs_up"].get<std::string>().size(), 30u * 17 - 1);

  const Summary r = readSummaryJson(file);
  ASSERT_EQ(r.cells.size(), s.cells.size());
  for (std::size_t i = 0; i < s.cells.size(); ++i) {
    EXPECT_EQ(r.cells[i].terrain, s.cells[i].terrain);
    EXPECT_EQ(r.cells[i].policy, s.cells[i].policy);
    EXPECT_EQ(r.cells[i].n, s.cells[i].n);
    EXPECT_EQ(r.cells[i].mean_rate, s.cells[i].mean_rate);
    EXPECT_EQ(r.cells[i].trials, s.cells[i].trials);  // every trial key and success bit
    EXPECT_EQ(r.cells[i].failures, s.cells[i].failures);
    EXPECT_EQ(r.cells[i].mean_leg_contact, s.cells[i].mean_leg_contact);
  }
  EXPECT_EQ(r.terrains, s.terrains);
  EXPECT_EQ(r.seeds, 3u);
  EXPECT_NEAR(c0["mean_leg_contact"].get<double>(), 0.05, 1e-12);
}

// Records and summaries written before the legs' contact share existed do not carry it: the cell's
// mean is over the trials that do, and a cell with none says "not known", not 0.
TEST(Summary, TheLegsContactShareIsAveragedOverTheTrialsThatHaveItAndUnknownWithoutAny) {
  auto trials = test::fixtureTrials();
  for (auto& t : trials) {
    if (t.terrain != "stairs_up") continue;
    if (t.policy == "baseline") t.leg_contact = std::nan("");
    else if (t.seed_index == 0) t.leg_contact = std::nan("");  // gecco keeps seeds 1 and 2
  }
  const Summary s = summarize(test::fixtureHeader(), trials);
  // gecco, seeds 1 and 2: 3 + 1 failures at 0.25 among 20 trials.
  EXPECT_NEAR(s.find("stairs_up", "gecco")->mean_leg_contact, 4 * 0.25 / 20, 1e-12);
  EXPECT_TRUE(std::isnan(s.find("stairs_up", "baseline")->mean_leg_contact));

  // A summary.json without the key (an older binary's) reads as unknown.
  const auto file = test::outputDir("summary_old") / "summary.json";
  nlohmann::json j = nlohmann::json::parse(summaryToJson(s));
  for (auto& c : j["cells"]) c.erase("mean_leg_contact");
  std::ofstream(file) << j.dump(2);
  for (const auto& c : readSummaryJson(file).cells) EXPECT_TRUE(std::isnan(c.mean_leg_contact)) << c.terrain;
}

TEST(SummaryJson, BadFilesNameTheFileAndKey) {
  const auto d = test::outputDir("summary_json_bad");
  auto errorOf = [](const std::filesystem::path& p) { return test::errorOf([&] { readSummaryJson(p); }); };
  // "n" may begin null; the "o" after it cannot: the error is at column 4.
  std::ofstream(d / "garbage.json") << "{ not json";
  EXPECT_NE(errorOf(d / "garbage.json").find("garbage.json:1: JSON syntax error at column 4"), std::string::npos)
      << errorOf(d / "garbage.json");
  std::ofstream(d / "foreign.json") << R"({"name": "x"})";
  EXPECT_NE(errorOf(d / "foreign.json").find("not a gecco-bench summary"), std::string::npos);

  std::string text = summaryToJson(summarize(test::fixtureHeader(), test::fixtureTrials()));
  std::string no_n = text;
  no_n.replace(no_n.find("\"n\":"), 4, "\"N\":");
  std::ofstream(d / "no_n.json") << no_n;
  EXPECT_NE(errorOf(d / "no_n.json").find("key 'cells[0].n': missing"), std::string::npos) << errorOf(d / "no_n.json");
  // A bad value names its line, counted here from the text: the line of the first seed's "n".
  std::string bad_n = text;
  const std::size_t second = bad_n.find("\"n\":", bad_n.find("\"n\":") + 1);
  bad_n.replace(second, 4, "\"n\": \"many\",\"x\":");
  const auto line = 1 + std::count(bad_n.begin(), bad_n.begin() + static_cast<std::ptrdiff_t>(second), '\n');
  std::ofstream(d / "bad_n.json") << bad_n;
  EXPECT_NE(errorOf(d / "bad_n.json").find("bad_n.json:" + std::to_string(line) + ": key 'cells[0].seeds[0].n': expected an integer"),
            std::string::npos)
      << errorOf(d / "bad_n.json");
  EXPECT_NE(errorOf(d / "missing.json").find("missing.json"), std::string::npos);
}

// A trial key is exactly 16 hex digits. strtoull's own grammar is wider: "0x" and "+" prefixes, and
// a "-" that wraps to another key, which would pair the gate's trials with the wrong ones.
TEST(SummaryJson, ATrialKeyWithASignOrPrefixIsRefusedNamingTheKey) {
  const auto d = test::outputDir("summary_json_keys");
  const std::string text = summaryToJson(summarize(test::fixtureHeader(), test::fixtureTrials()));
  nlohmann::json j = nlohmann::json::parse(text);
  const std::string keys = j["trial_keys"]["stairs_up"];
  const std::string first = keys.substr(0, 16);
  for (const std::string& bad : {"0x" + first.substr(2), "-" + first.substr(1), "+" + first.substr(1),
                                " " + first.substr(1)}) {
    nlohmann::json k = j;
    k["trial_keys"]["stairs_up"] = bad + keys.substr(16);
    const auto file = d / "bad_key.json";
    std::ofstream(file) << k.dump(2);
    try {
      readSummaryJson(file);
      ADD_FAILURE() << "accepted the trial key '" << bad << "'";
    } catch (const gecco::Error& e) {
      // A leading space splits into a 15-digit word, which is refused the same way.
      const std::string word = bad[0] == ' ' ? bad.substr(1) : bad;
      EXPECT_NE(std::string(e.what()).find("key 'trial_keys.stairs_up': '" + word + "' is not a 16-digit hex trial key"),
                std::string::npos)
          << e.what();
    }
  }
}

// The paper's ablation metric, against hand counts: gecco follows the plan, baseline does not.
// Stairs: trial t of every seed reached 3 t stages of a plan of 40 + t stages (t = 0..9);
// flat: every trial 50 of 60.
TEST(Summary, TheStageMetricIsTheMeanOverTrialsOfStagesReachedAndOfTheirShareOfThePlan) {
  auto trials = test::fixtureTrials();
  eval::PlanLengths plans;
  plans.plan_policies = {"gecco"};
  for (auto& t : trials) {
    const int i = static_cast<int>(t.trial_index);
    const bool stairs = t.terrain == "stairs_up";
    t.stages_reached = t.policy == "gecco" ? (stairs ? 3 * i : 50) : 0;
    plans.stages[{t.terrain, t.key}] = stairs ? 40 + i : 60;
  }
  const Summary s = summarize(test::fixtureHeader(), trials, &plans);
  const CellSummary* c = s.find("stairs_up", "gecco");
  EXPECT_NEAR(c->mean_stages, 13.5, 1e-12);        // 3 x mean(0..9)
  EXPECT_NEAR(c->mean_plan_stages, 44.5, 1e-12);   // 40 + 4.5
  double share = 0.0;
  for (int i = 0; i < 10; ++i) share += 3.0 * i / (40.0 + i);
  EXPECT_NEAR(c->stage_share, share / 10.0, 1e-12);
  EXPECT_NEAR(s.find("flat", "gecco")->stage_share, 50.0 / 60.0, 1e-12);
  EXPECT_TRUE(std::isnan(s.find("stairs_up", "baseline")->mean_stages));
  EXPECT_TRUE(std::isnan(s.find("flat", "baseline")->stage_share));

  // summary.json carries it for the plan cells only, and reads it back.
  const nlohmann::json j = nlohmann::json::parse(summaryToJson(s));
  for (const auto& cj : j["cells"]) EXPECT_EQ(cj.contains("stages"), cj["policy"] == "gecco") << cj["policy"];
  const auto file = test::outputDir("summary_stages") / "summary.json";
  std::ofstream(file) << summaryToJson(s);
  const Summary back = readSummaryJson(file);
  EXPECT_NEAR(back.find("stairs_up", "gecco")->mean_stages, 13.5, 1e-12);
  EXPECT_TRUE(std::isnan(back.find("flat", "baseline")->mean_stages));

  // A trial whose plan length is unknown leaves the cell's metric unknown, not a partial mean.
  plans.stages.erase({trials.front().terrain, trials.front().key});
  const Summary partial = summarize(test::fixtureHeader(), trials, &plans);
  EXPECT_TRUE(std::isnan(partial.find(trials.front().terrain, trials.front().policy)->mean_stages));
  // Without plan lengths (a run folder without run.json) no cell has it.
  for (const auto& cell : summarize(test::fixtureHeader(), trials).cells) EXPECT_TRUE(std::isnan(cell.mean_stages));
}
