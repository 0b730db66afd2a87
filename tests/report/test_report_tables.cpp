// The report's table model (report/tables.hpp): every number of report.md, report.html and
// table.tex as the text they all show, from the hand-countable fixture run and hand-built summaries.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <tuple>

#include "gecco/report/html.hpp"
#include "gecco/report/report.hpp"
#include "gecco/report/tables.hpp"
#include "report_fixture.hpp"

using namespace gecco;
using namespace gecco::report;

namespace {

Summary fixtureSummary() { return summarize(test::fixtureHeader(), test::fixtureTrials()); }

const CellRow& cell(const ReportTables& t, const std::string& terrain, const std::string& policy) {
  const CellRow* c = t.find(terrain, policy);
  EXPECT_NE(c, nullptr) << terrain << "/" << policy;
  static const CellRow none;
  return c ? *c : none;
}

// One cell with a reference variant and one other, whose outcome is set by hand.
Summary withVariant(const VariantOutcome& other) {
  Summary s;
  s.variants = {"bullet", other.variant};
  s.reference_variant = "bullet";
  s.variant_params = {"bullet: bullet 3.24 | p", other.variant + ": bullet 3.24 | q"};
  CellSensitivity c;
  c.terrain = "rough";
  c.policy = "gecco";
  VariantOutcome ref;
  ref.variant = "bullet";
  ref.n = ref.paired = 60;
  ref.successes = 30;
  ref.rate = 0.5;
  c.variants = {ref, other};
  s.sensitivity = {c};
  return s;
}

VariantOutcome flips(int lost, int gained, double p) {
  VariantOutcome v;
  v.variant = "soft";
  v.n = v.paired = 60;
  v.successes = 30 - lost + gained;
  v.rate = v.successes / 60.0;
  v.lost = lost;
  v.gained = gained;
  v.p = p;
  v.flip_rate = double(lost + gained) / 60.0;
  return v;
}

}  // namespace

TEST(ReportTables, ACellsRatesArePercentWithOneDecimalAndThePooledRateCarriesItsCounts) {
  const ReportTables t = reportTables(fixtureSummary());
  const CellRow& c = cell(t, "stairs_up", "gecco");  // seeds 8, 7, 9 of 10
  EXPECT_EQ(c.n, "30");
  EXPECT_EQ(c.mean, "80.0");
  EXPECT_EQ(c.stddev, "10.0");
  EXPECT_EQ(c.mean_std, "80.0 ± 10.0");
  EXPECT_EQ(c.pooled.text(" %"), "80.0 % (24/30)");
  EXPECT_EQ(c.pooled.text(""), "80.0 (24/30)");
  EXPECT_EQ(c.wilson, "[62.7, 90.5]");  // Wilson 95 % of 24/30, by hand
  EXPECT_EQ(c.per_seed, "80.0 / 70.0 / 90.0");
  // 24 trials of 5 m in 10 s, 6 of 1 m in 4 s; a failure had a leg down in a quarter of its steps.
  EXPECT_EQ(c.distance, "4.20");
  EXPECT_EQ(c.time, "8.80");
  EXPECT_EQ(c.leg_contact, "5.0");
  EXPECT_EQ(cell(t, "stairs_up", "baseline").wilson, "[3.5, 25.6]");
}

TEST(ReportTables, ACellsFailuresAreNamedWithTheirCountsAndADashWithoutAny) {
  const ReportTables t = reportTables(fixtureSummary());
  EXPECT_EQ(cell(t, "stairs_up", "baseline").failures, "body_contact 24, time_limit 3");
  EXPECT_EQ(cell(t, "flat", "gecco").failures, "-");
}

TEST(ReportTables, WithOneSeedTheStdIsUndefinedAndTheMeanStandsAlone) {
  eval::RunHeader h = test::fixtureHeader();
  h.seeds = 1;
  std::vector<eval::TrialResult> first_seed;
  for (const auto& r : test::fixtureTrials())
    if (r.seed_index == 0) first_seed.push_back(r);
  const CellRow& c = cell(reportTables(summarize(h, first_seed)), "stairs_up", "gecco");
  EXPECT_EQ(c.stddev, "");
  EXPECT_EQ(c.mean_std, "80.0");
}

TEST(ReportTables, TheSuccessTableHasNoCellForATerrainAndPolicyThatDidNotRun) {
  std::vector<eval::TrialResult> flat_only;
  for (const auto& r : test::fixtureTrials())
    if (r.terrain == "flat") flat_only.push_back(r);
  const ReportTables t = reportTables(summarize(test::fixtureHeader(), flat_only));
  EXPECT_EQ(t.terrains, (std::vector<std::string>{"stairs_up", "flat"}));
  EXPECT_EQ(t.find("stairs_up", "gecco"), nullptr);
  EXPECT_NE(t.find("flat", "gecco"), nullptr);
}

TEST(ReportTables, TheCountsLineNamesTheGridAndSetsOffAnIncompleteRunOnly) {
  Summary s = fixtureSummary();
  ReportTables t = reportTables(s);
  EXPECT_EQ(t.counts.text(" x ", "**", "**"), "120 trials (2 terrains x 2 policies x 3 seeds x 10 trials)");
  s.expected_trials = 150;
  t = reportTables(s);
  EXPECT_TRUE(t.counts.incomplete);
  EXPECT_EQ(t.counts.text(" × ", "<b>", "</b>"),
            "120 trials (2 terrains × 2 policies × 3 seeds × 10 trials) — <b>incomplete: 120 of 150 trials</b>");
  // A level search runs part of its grid by design: said, not set off.
  s.level_search = LevelSearchSummary{};
  t = reportTables(s);
  EXPECT_FALSE(t.counts.incomplete);
  EXPECT_EQ(t.counts.text(" x ", "**", "**"),
            "120 trials (2 terrains x 2 policies x 3 seeds x 10 trials) — a level search: 120 of the full grid's 150 trials");
  s.seeds = 0;
  EXPECT_EQ(reportTables(s).counts.text(" x ", "", "").find("120 trials —"), 0u);
}

TEST(ReportTables, AnUnknownSimulatorReadsAsADash) {
  Summary s = fixtureSummary();
  EXPECT_EQ(reportTables(s).simulator, "dt=0.005");
  s.sim_params.clear();
  EXPECT_EQ(reportTables(s).simulator, "-");
}

// The robot's line under the title, of report.md and report.html and in the gate's notes.
TEST(ReportTables, TheRobotLineNamesItsMassAndBothDigestsOrWhyTheyAreUnknown) {
  eval::RobotIdentity r;
  r.name = "go2";
  r.mass_kg = 16.087;
  r.robot_yaml = "robots/go2/robot.yaml";
  r.robot_yaml_sha256 = std::string(64, '1');
  r.urdf = "robots/go2/go2.urdf";
  r.urdf_sha256 = std::string(64, '2');
  const RobotText t = robotText(r);
  EXPECT_EQ(t.mass, "16.087 kg");
  EXPECT_EQ(t.text(), "go2, 16.087 kg | robots/go2/robot.yaml sha256 " + std::string(64, '1') +
                          " | robots/go2/go2.urdf sha256 " + std::string(64, '2'));
  const eval::RobotIdentity old = eval::robotFromSimParams("decimation=4 robot=anymal_c (robot.yaml) x", "old");
  EXPECT_EQ(robotText(old).mass, "");  // not weighed: the URDF is not known to be the run's
  EXPECT_EQ(robotText(old).text(), "anymal_c (robot.yaml and URDF digests unknown: old)");
  EXPECT_EQ(robotText(eval::RobotIdentity{}).text(), "unknown");

  // report.md (its '|' escaped for a Markdown line) and report.html both show the model's line.
  Summary s = fixtureSummary();
  s.robot = r;
  const std::string line = reportTables(s).robot.text();
  std::string md_line = line;
  for (std::size_t at = md_line.find('|'); at != std::string::npos; at = md_line.find('|', at + 2))
    md_line.replace(at, 1, "\\|");
  EXPECT_NE(reportMarkdown(s).find("- robot: " + md_line + "\n"), std::string::npos) << reportMarkdown(s);
  EXPECT_NE(reportHtml(s, {}, HtmlOptions{}).find("<li>robot: " + line + "</li>"), std::string::npos);
}

TEST(ReportTables, McNemarsPHasFourDecimalsAndTurnsScientificBelowOneIn10000) {
  EXPECT_EQ(pValueText(1.0), "1.0000");
  EXPECT_EQ(pValueText(0.5), "0.5000");
  EXPECT_EQ(pValueText(1e-4), "0.0001");
  EXPECT_EQ(pValueText(1.907e-6), "1.9e-06");
}

TEST(ReportTables, ASettingInPercentKeepsTheDecimalsItHas) {
  EXPECT_EQ(settingPercentText(0.8), "80");
  EXPECT_EQ(settingPercentText(0.875), "87.5");
  EXPECT_EQ(settingPercentText(0.57), "57");
  EXPECT_EQ(settingPercentText(0.1234), "12.34");
}

TEST(ReportTables, AnUndefinedPercentageIsADashWithoutItsUnit) {
  EXPECT_EQ(percentText(std::nan("")), "-");
  EXPECT_EQ((RateText{"-", "", "0/0"}.text(" %")), "- (0/0)");
  EXPECT_EQ(RateText{}.text(" %"), "-");
  EXPECT_EQ((RateText{"90.0", "[59.6, 98.2]", "9/10"}.text(" %")), "90.0 % [59.6, 98.2] (9/10)");
}

TEST(ReportTables, TheReferenceVariantsRowHasNoFlipsAndTheOtherItsPAndFlipRate) {
  const ReportTables t = reportTables(withVariant(flips(2, 1, 1.0)));
  ASSERT_TRUE(t.sensitivity);
  ASSERT_EQ(t.sensitivity->rows.size(), 2u);
  const VariantRow& ref = t.sensitivity->rows[0];
  EXPECT_TRUE(ref.reference);
  EXPECT_EQ(ref.success.text(" %"), "50.0 % (30/60)");
  EXPECT_EQ(ref.paired, "60");
  for (const std::string* v : {&ref.lost, &ref.gained, &ref.p, &ref.flip_rate}) EXPECT_EQ(*v, "-");
  const VariantRow& soft = t.sensitivity->rows[1];
  EXPECT_FALSE(soft.reference);
  EXPECT_EQ(soft.success.text(" %"), "48.3 % (29/60)");
  EXPECT_EQ(soft.lost, "2");
  EXPECT_EQ(soft.gained, "1");
  EXPECT_EQ(soft.p, "1.0000");
  EXPECT_EQ(soft.flip_rate, "5.0");
  EXPECT_EQ(t.sensitivity->variants, withVariant(flips(2, 1, 1.0)).variant_params);
}

TEST(ReportTables, ACellIsPhysicsStableUpToAFlipRateOfExactlyFivePercent) {
  // 3 of 60 is 5 % exactly; 4 of 60 is not stable.
  const ReportTables stable = reportTables(withVariant(flips(2, 1, 1.0)));
  EXPECT_EQ(stable.sensitivity->stable, (std::vector<std::string>{"rough/gecco (5.0 %)"}));
  EXPECT_TRUE(stable.sensitivity->unstable.empty());
  const ReportTables unstable = reportTables(withVariant(flips(3, 1, 0.625)));
  EXPECT_EQ(unstable.sensitivity->unstable, (std::vector<std::string>{"rough/gecco (6.7 %)"}));
  EXPECT_FALSE(reportTables(fixtureSummary()).sensitivity);
}

TEST(ReportTables, AReferenceControllerHasNoCheckpointFieldsAndAQuietCheckpointReadsAsDashAndNone) {
  Summary s = fixtureSummary();
  policy::PolicyIdentity refctl;
  refctl.role = "baseline";
  refctl.kind = "velocity_ref";
  policy::PolicyIdentity onnx;
  onnx.role = "gecco";
  onnx.kind = "onnx";
  onnx.has_checkpoint = true;
  onnx.checkpoint = "${GECCO_SHARED_DIR}/x.onnx";
  onnx.checkpoint_bytes = 1234;
  s.identities = {onnx, refctl};
  IdentityTable t = reportTables(s).identities;
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].bytes, "1234");
  EXPECT_EQ(t.rows[0].producer, "-");
  EXPECT_EQ(t.rows[0].metadata, "none");
  EXPECT_FALSE(t.rows[1].has_checkpoint);
  EXPECT_EQ(t.rows[1].checkpoint, "");
  EXPECT_EQ(t.note, "");  // recorded by the run: nothing to say
  onnx.producer = "pytorch";
  onnx.producer_version = "2.1";
  onnx.metadata = {{"joint_names", "a"}, {"action_scale", "0.5"}};
  s.identities = {onnx};
  t = reportTables(s).identities;
  EXPECT_EQ(t.rows[0].producer, "pytorch 2.1");
  EXPECT_EQ(t.rows[0].metadata, "joint_names, action_scale");
}

TEST(ReportTables, IdentitiesNotRecordedOrComputedAtReportTimeSayWhyInTheNote) {
  Summary s = fixtureSummary();
  EXPECT_EQ(reportTables(s).identities.note, "Not recorded: the run's header predates policy identities.");
  s.identities_note = "no suite file 'x.yaml'.";
  EXPECT_EQ(reportTables(s).identities.note, "Not recorded: no suite file 'x.yaml'.");
  policy::PolicyIdentity later;
  later.role = "gecco";
  later.recorded = policy::IdentitySource::Report;
  s.identities = {later};
  EXPECT_EQ(reportTables(s).identities.note, "Computed at report time, not by the run: no suite file 'x.yaml'.");
}

// Every number of the per-cell table, as report.md's row and report.html's row show it.
TEST(ReportTables, ReportMdAndReportHtmlShowEveryCellsNumbersAlike) {
  const Summary s = fixtureSummary();
  const std::string md = reportMarkdown(s), html = reportHtml(s, {}, HtmlOptions{});
  for (const CellRow& c : reportTables(s).cells) {
    EXPECT_NE(md.find(fmt::format("| {} | {} | {} | {} % ({}) | {} | {} | {} | {} | {} | {} |", c.terrain, c.policy,
                                  c.n, c.pooled.percent, c.pooled.counts, c.wilson, c.per_seed, c.distance, c.time,
                                  c.leg_contact, c.failures)),
              std::string::npos)
        << md;
    EXPECT_NE(html.find(fmt::format("<td class=\"num\">{}</td><td class=\"num\">{} ({})</td><td class=\"num wilson\">{}"
                                    "</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                                    "<td class=\"num\">{}</td><td>{}</td>",
                                    c.mean_std, c.pooled.percent, c.pooled.counts, c.wilson, c.per_seed, c.distance,
                                    c.time, c.leg_contact, c.failures)),
              std::string::npos)
        << html;
  }
}

TEST(ReportTables, ALevelSearchRowNamesThePassingAndNextLevelsWithTheirRates) {
  LevelSearchSummary ls;
  ls.axis = "friction_ground";
  ls.threshold = 0.8;
  ls.harder_up = false;
  ls.trials = 30;
  ls.full_grid = 50;
  PairSearch p;
  p.terrain = "flat";
  p.policy = "a";
  p.done = true;
  p.passing = 1;
  for (const auto& [value, n, k, complete] : {std::tuple{1.0, 0, 0, false}, std::tuple{0.5, 10, 9, true},
                                               std::tuple{0.2, 10, 7, true}, std::tuple{0.1, 4, 1, false}}) {
    SearchLevel l;
    l.value = value;
    l.n = n;
    l.successes = k;
    l.rate = n ? double(k) / n : std::nan("");
    l.wilson95 = wilsonInterval(k, n);
    l.complete = complete;
    p.levels.push_back(l);
  }
  ls.pairs = {p};
  const LevelSearchTable t = levelSearchTable(ls);
  EXPECT_EQ(t.threshold, "80");
  EXPECT_EQ(t.harder, "decreases");
  EXPECT_EQ(t.level_values, (std::vector<std::string>{"1", "0.5", "0.2", "0.1"}));
  EXPECT_EQ(t.share, "60");
  ASSERT_EQ(t.rows.size(), 1u);
  const LevelSearchRow& r = t.rows[0];
  EXPECT_TRUE(r.passing_is_level);
  EXPECT_EQ(r.passing, "0.5");
  EXPECT_EQ(r.passing_rate.text(" %"), "90.0 % [59.6, 98.2] (9/10)");
  EXPECT_EQ(r.next, "0.2");
  EXPECT_EQ(r.next_rate.text(""), "70.0 [39.7, 89.2] (7/10)");
  EXPECT_EQ(r.levels, (std::vector<std::string>{"·", "90.0", "70.0", "25.0 (partial)"}));
  EXPECT_EQ(r.passing_index, 1);
  EXPECT_EQ(r.levels_run, "0.5: 90.0; 0.2: 70.0; 0.1: 25.0 (partial)");
}

TEST(ReportTables, AVariantRunsCountsLineNamesItsVariantsSoTheShapeMultipliesToTheTotal) {
  // 2 terrains x 2 policies x 3 seeds x 10 trials under 3 physics: 360 trial lines.
  Summary s = fixtureSummary();
  s.total_trials = 360;
  s.variants = {"bullet", "soft", "mujoco"};
  s.reference_variant = "bullet";
  EXPECT_EQ(reportTables(s).counts.text(" x ", "**", "**"),
            "360 trials (2 terrains x 2 policies x 3 physics variants x 3 seeds x 10 trials)");
  s.variants = {"bullet"};  // a reference alone multiplies by one: not named
  s.total_trials = 120;
  EXPECT_EQ(reportTables(s).counts.text(" x ", "**", "**"), "120 trials (2 terrains x 2 policies x 3 seeds x 10 trials)");
}

TEST(ReportTables, SensitivityCsvKeepsAMcNemarPFarBelowOneInAMillion) {
  // 0 lost, 44 gained: p = 2 * 0.5^44 = 1.137e-13, which six fixed decimals would write as 0.000000.
  Summary s = withVariant(flips(0, 44, 2.0 * std::pow(0.5, 44)));
  const std::string csv = sensitivityCsv(s);
  EXPECT_NE(csv.find(",0,44,1.13687e-13,"), std::string::npos) << csv;
  s = withVariant(flips(4, 4, 1.0));
  EXPECT_NE(sensitivityCsv(s).find(",4,4,1,"), std::string::npos) << sensitivityCsv(s);
}
