// Report files generated into GECCO_TEST_OUTPUT_DIR and parsed back.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/report/report.hpp"
#include "report_fixture.hpp"

using namespace gecco;
using namespace gecco::report;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> readCsv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) row.push_back(f);
    if (!line.empty() && line.back() == ',') row.push_back("");
    rows.push_back(row);
  }
  return rows;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fixtureRun(const std::string& name) {
  return test::writeRun(test::outputDir(name), test::fixtureHeader(), test::fixtureTrials());
}

}  // namespace

TEST(ReportFiles, RunReportWritesEveryFileFromTrialsJsonl) {
  const fs::path run = fixtureRun("run_report");
  const Summary s = writeRunReport(run);
  for (const char* f : {"report.md", "summary.csv", "summary.json", "table.tex", "success_rates.png"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  EXPECT_EQ(s.total_trials, 120);

  // summary.json holds the hand-computed numbers (see test_summary.cpp for their derivation).
  nlohmann::json j;
  std::ifstream(run / "summary.json") >> j;
  const auto& c = j["cells"][1];  // stairs_up / baseline: seeds 3, 0, 0 of 10
  EXPECT_EQ(c["policy"], "baseline");
  EXPECT_NEAR(c["mean_rate"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(c["std_rate"].get<double>(), std::sqrt(0.03), 1e-12);
  EXPECT_NEAR(c["pooled_rate"].get<double>(), 0.1, 1e-12);
  // Wilson 3/30: centre (3 + 1.920729) / 33.841459 = 0.145405; half = 0.0579159 * sqrt(2.7 + 0.960365).
  EXPECT_NEAR(c["wilson95"][0].get<double>(), 0.145405 - 0.0579159 * std::sqrt(3.660365), 1e-6);
  EXPECT_EQ(c["failures"]["body_contact"], 24);  // 27 failures, 3 of them at t = 9
  EXPECT_EQ(c["failures"]["time_limit"], 3);
}

TEST(ReportFiles, CsvHasTheDocumentedColumnsAndValues) {
  const fs::path d = test::outputDir("csv");
  writeReport(summarize(test::fixtureHeader(), test::fixtureTrials()), d);
  const auto rows = readCsv(d / "summary.csv");
  ASSERT_EQ(rows.size(), 5u);  // header + 4 cells
  const std::vector<std::string> expected_head = {
      "terrain",   "policy",        "n",         "successes",  "seeds",           "mean_rate",
      "std_rate",  "pooled_rate",   "wilson_lo", "wilson_hi",  "mean_distance",   "mean_time",
      "mean_leg_contact", "mean_stages", "mean_plan_stages", "stage_share", "seed_rates", "fail_body_contact", "fail_stage_stall", "fail_time_limit",
      "fail_invalid_state", "fail_invalid_action", "fail_plan_exhausted"};
  EXPECT_EQ(rows[0], expected_head);
  auto col = [&](const std::string& name) {
    return std::size_t(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
  };
  const auto& r = rows[1];
  ASSERT_EQ(r.size(), expected_head.size());
  EXPECT_EQ(r[col("terrain")], "stairs_up");
  EXPECT_EQ(r[col("policy")], "gecco");
  EXPECT_EQ(r[col("n")], "30");
  EXPECT_EQ(r[col("successes")], "24");
  EXPECT_EQ(r[col("seeds")], "3");
  EXPECT_NEAR(std::stod(r[col("mean_rate")]), 0.8, 1e-6);
  EXPECT_NEAR(std::stod(r[col("std_rate")]), 0.1, 1e-6);
  EXPECT_NEAR(std::stod(r[col("wilson_hi")]), 0.904949, 1e-6);
  EXPECT_NEAR(std::stod(r[col("mean_distance")]), 4.2, 1e-4);
  EXPECT_NEAR(std::stod(r[col("mean_leg_contact")]), 0.05, 1e-4);  // 6 failures at 0.25 of 30 trials
  EXPECT_EQ(r[col("seed_rates")], "0.800000;0.700000;0.900000");
  EXPECT_EQ(r[col("fail_body_contact")], "3");
  EXPECT_EQ(r[col("fail_time_limit")], "3");
  EXPECT_EQ(r[col("fail_stage_stall")], "0");
  EXPECT_EQ(r[col("mean_stages")], "");  // summarised without the run's plans: unknown
}

TEST(ReportFiles, TheStageMetricHasItsSectionAndColumnsForPlanCellsOnly) {
  auto trials = test::fixtureTrials();
  eval::PlanLengths plans;
  plans.plan_policies = {"gecco"};
  for (auto& t : trials) {
    t.stages_reached = t.policy == "gecco" ? 45 : 0;
    plans.stages[{t.terrain, t.key}] = 50;
  }
  const fs::path d = test::outputDir("stages");
  writeReport(summarize(test::fixtureHeader(), trials, &plans), d);
  const std::string md = slurp(d / "report.md");
  EXPECT_NE(md.find("| stairs_up | gecco | 30 | 45.0 | 50.0 | 90.0 % |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| stairs_up | baseline | 30 | 0.0"), std::string::npos) << md;
  const auto rows = readCsv(d / "summary.csv");
  auto col = [&](const std::string& name) {
    return std::size_t(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
  };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const bool plan = rows[i][col("policy")] == "gecco";
    EXPECT_EQ(rows[i][col("mean_stages")], plan ? "45.0000" : "") << i;
    EXPECT_EQ(rows[i][col("stage_share")], plan ? "0.900000" : "") << i;
  }
  // Without a plan-following cell the section is not there at all.
  writeReport(summarize(test::fixtureHeader(), test::fixtureTrials()), d);
  EXPECT_EQ(slurp(d / "report.md").find("Contact stages reached"), std::string::npos);
}

TEST(ReportFiles, OneSeedLeavesStdEmptyInCsvAndNullInJson) {
  std::vector<eval::TrialResult> seed0;
  for (const auto& t : test::fixtureTrials())
    if (t.seed_index == 0) seed0.push_back(t);
  const fs::path d = test::outputDir("one_seed");
  writeReport(summarize(test::fixtureHeader(), seed0), d);
  const auto rows = readCsv(d / "summary.csv");
  EXPECT_EQ(rows[1][6], "");
  nlohmann::json j;
  std::ifstream(d / "summary.json") >> j;
  EXPECT_TRUE(j["cells"][0]["std_rate"].is_null());
  EXPECT_NE(slurp(d / "report.md").find("incomplete: 40 of 120 trials"), std::string::npos);
}

TEST(ReportFiles, TexTableIsBooktabsWithBestMeanInBold) {
  const fs::path d = test::outputDir("tex");
  writeReport(summarize(test::fixtureHeader(), test::fixtureTrials()), d);
  const std::string tex = slurp(d / "table.tex");
  EXPECT_NE(tex.find("\\toprule"), std::string::npos);
  EXPECT_NE(tex.find("\\midrule"), std::string::npos);
  EXPECT_NE(tex.find("\\bottomrule"), std::string::npos);
  EXPECT_NE(tex.find("Terrain & gecco & baseline \\\\"), std::string::npos) << tex;
  EXPECT_NE(tex.find("Stairs-Up & \\textbf{80.0} $\\pm$ 10.0 & 10.0 $\\pm$ 17.3 \\\\"), std::string::npos) << tex;
  EXPECT_NE(tex.find("Flat & \\textbf{100.0} $\\pm$ 0.0 & 96.7 $\\pm$ 5.8 \\\\"), std::string::npos) << tex;
  EXPECT_NE(tex.find("3$\\times$10 trials"), std::string::npos);
}

// Three rows: a tie at 100 %, both at 0 %, and a strict best: only the strict best is bold.
TEST(ReportFiles, TexTableBoldsOnlyAStrictlyBestNonZeroMean) {
  eval::RunHeader h = test::fixtureHeader();
  h.terrains = {"flat", "stairs_up", "rough"};
  h.seeds = 1;
  h.trials = 2;
  const std::map<std::pair<std::string, std::string>, int> wins = {
      {{"flat", "gecco"}, 2},      {{"flat", "baseline"}, 2},     {{"stairs_up", "gecco"}, 0},
      {{"stairs_up", "baseline"}, 0}, {{"rough", "gecco"}, 1}, {{"rough", "baseline"}, 0}};
  std::vector<eval::TrialResult> trials;
  for (const auto& [cell, k] : wins)
    for (std::uint32_t t = 0; t < 2; ++t) {
      eval::TrialResult r;
      r.terrain = cell.first;
      r.policy = cell.second;
      r.trial_index = t;
      r.key = TrialKey{11, cell.first, 0, t}.hash();
      r.success = static_cast<int>(t) < k;
      r.outcome = r.success ? eval::Outcome::Success : eval::Outcome::BodyContact;
      r.distance = r.success ? 5.0 : 1.0;
      r.time = 4.0;
      trials.push_back(r);
    }
  const fs::path d = test::outputDir("tex_ties");
  writeReport(summarize(h, trials), d);
  const std::string tex = slurp(d / "table.tex");
  EXPECT_NE(tex.find("Flat & 100.0 & 100.0 \\\\"), std::string::npos) << tex;
  EXPECT_NE(tex.find("Stairs-Up & 0.0 & 0.0 \\\\"), std::string::npos) << tex;
  EXPECT_NE(tex.find("Rough & \\textbf{50.0} & 0.0 \\\\"), std::string::npos) << tex;
  EXPECT_EQ(tex.find("\\textbf{0.0}"), std::string::npos) << tex;
  EXPECT_EQ(tex.find("\\textbf{100.0}"), std::string::npos) << tex;
}

TEST(ReportFiles, MarkdownHasTheRateTableAndFailureReasons) {
  const fs::path d = test::outputDir("md");
  writeReport(summarize(test::fixtureHeader(), test::fixtureTrials()), d);
  const std::string md = slurp(d / "report.md");
  EXPECT_NE(md.find("| stairs_up | 80.0 ± 10.0 | 10.0 ± 17.3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| stairs_up | gecco | 30 | 80.0 % (24/30) | [62.7, 90.5] | 80.0 / 70.0 / 90.0 | 4.20 | 8.80 | "
                    "5.0 | body_contact 3, time_limit 3 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("![success rates](success_rates.png)"), std::string::npos);
}

TEST(ReportFiles, ChartIsAPngOfTheExpectedShape) {
  const fs::path d = test::outputDir("png");
  writeReport(summarize(test::fixtureHeader(), test::fixtureTrials()), d);
  // PNG signature, then the IHDR chunk: width and height as big-endian 32-bit at bytes 16 and 20.
  const std::string png = slurp(d / "success_rates.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    return (unsigned(std::uint8_t(png[at])) << 24) | (unsigned(std::uint8_t(png[at + 1])) << 16) |
           (unsigned(std::uint8_t(png[at + 2])) << 8) | unsigned(std::uint8_t(png[at + 3]));
  };
  EXPECT_GE(be32(16), 900u);
  EXPECT_GE(be32(20), 600u);
}

TEST(ReportFiles, TheChartLabelsEachTerrainByItsNameAsWritten) {
  // The same cells under `stairs_up` and under `Stairs-Up`: a chart that showed the name as written
  // differs between the two; one that prettified names drew "Stairs-Up" twice, pixel for pixel.
  const Summary written = summarize(test::fixtureHeader(), test::fixtureTrials());
  Summary prettified = written;
  for (auto& t : prettified.terrains)
    if (t == "stairs_up") t = "Stairs-Up";
  for (auto& c : prettified.cells)
    if (c.terrain == "stairs_up") c.terrain = "Stairs-Up";
  ASSERT_NE(prettified.find("Stairs-Up", written.policies.front()), nullptr);
  const fs::path d = test::outputDir("chart_names");
  writeBarChart(written, d / "written.png");
  writeBarChart(prettified, d / "prettified.png");
  EXPECT_NE(slurp(d / "written.png"), slurp(d / "prettified.png"));
}

TEST(ReportFiles, UnwritableReportFolderIsAClearError) {
  const fs::path d = test::outputDir("unwritable");
  std::ofstream(d / "file") << "x";
  try {
    writeReport(summarize(test::fixtureHeader(), test::fixtureTrials()), d / "file" / "out");
    FAIL() << "no error";
  } catch (const gecco::Error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "file" / "out").string()), std::string::npos) << e.what();
  }
}

TEST(ReportFiles, DisplayNamesFollowThePaper) {
  EXPECT_EQ(displayName("stepping_stones_easy"), "Stepping-Stones-Easy");
  EXPECT_EQ(displayName("stairs_up"), "Stairs-Up");
  EXPECT_EQ(displayName("flat"), "Flat");
}
