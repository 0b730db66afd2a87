// Trial traces: a traced trial is the runner's trial (an independent run of the same spec through
// the batched runner gives the same record), and the trace's rows agree with that record.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "trace";

fs::path write(const std::string& name, const std::string& text) { return test::writeFile(kOut, name, text); }

// The shipped reference controllers (no ../shared needed), on a terrain where some trials end
// early: stepping stones at 4 s, the velocity policy falls into the gaps.
Suite traceSuite() {
  const std::string src = GECCO_SOURCE_DIR;
  return loadSuite(write("trace.yaml", "name: trace\nseed: 11\nseeds: 2\ntrials: 2\nrobot: " + src +
                                           "/robots/anymal_c/robot.yaml\nterrains: [flat, stepping_stones_easy]\n"
                                           "policies:\n  contact: " + src + "/policies/contact_ref.yaml\n  velocity: " +
                                           src + "/policies/velocity_ref.yaml\n"
                                           "planner:\n  gait: trot\n  duration: 2\n  initial_duration: 10\n"
                                           "time_limit: 4.0\nsuccess_distance: 1.0\n"));
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// The share of policy steps (rows after the first) with some leg touching other than with its
// foot, counted from the trace: the record's leg_contact must say the same.
double legShare(const TrialTrace& tr) {
  if (tr.steps.size() < 2) return 0.0;
  std::size_t touching = 0;
  for (std::size_t k = 1; k < tr.steps.size(); ++k)
    for (const FootTrace& f : tr.steps[k].feet)
      if (f.leg_force > 1.0) {
        ++touching;
        break;
      }
  return double(touching) / double(tr.steps.size() - 1);
}

}  // namespace

TEST(TraceTrial, ATracedTrialGivesTheRecordTheBatchedRunnerGivesAndItsRowsEndThere) {
  const Suite s = traceSuite();
  const auto all = enumerateTrials(s);
  SuiteEnvironmentFactory runner_factory(s);
  RunnerOptions o;
  o.threads = 2;
  o.batch_size = 3;
  const auto results = runTrials(all, runner_factory, o);
  ASSERT_EQ(results.size(), 16u);
  SuiteEnvironmentFactory f(s);
  int ended_early = 0, successes = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const TrialTrace tr = traceTrial(f, all[i]);
    EXPECT_EQ(trialToJson(tr.result), trialToJson(results[i])) << all[i].key.str();
    ASSERT_FALSE(tr.steps.empty());
    // One row after the reset and one per policy step; the last is the state the trial ended in.
    EXPECT_EQ(tr.steps.size(), static_cast<std::size_t>(std::llround(results[i].time / tr.policy_dt)) + 1);
    EXPECT_DOUBLE_EQ(tr.steps.front().time, 0.0);
    EXPECT_DOUBLE_EQ(tr.steps.back().time, results[i].time);
    EXPECT_NEAR(tr.steps.back().progress, results[i].distance, 1e-12);
    EXPECT_EQ(tr.steps.back().body_contact, results[i].outcome == Outcome::BodyContact);
    if (results[i].time < s.time_limit - 1e-9) ++ended_early;
    if (results[i].success) ++successes;
    EXPECT_DOUBLE_EQ(legShare(tr), results[i].leg_contact) << all[i].key.str();
    const bool plan = tr.policy == "contact";
    if (plan) {
      EXPECT_EQ(tr.steps.back().stage, results[i].stages_reached);
    }
    for (const TraceStep& st : tr.steps) {
      ASSERT_EQ(st.feet.size(), 4u);
      EXPECT_EQ(st.stage >= 0, plan);
      EXPECT_EQ(std::isfinite(st.command.x()), !plan);
      for (const FootTrace& ft : st.feet) EXPECT_EQ(ft.target_W.allFinite(), plan);
    }
  }
  // Successes and failures both, so the checks above see rows that end in each way.
  EXPECT_GT(ended_early, 0);
  EXPECT_GT(successes, 0);
  EXPECT_LT(successes, 16);
}

// On the paper's 0.20 m climb contact_ref's legs come to rest on the nosings (README, fourteenth
// round); on flat ground they never touch. The record counts the steps the trace shows.
TEST(TraceTrial, TheLegsTouchTheStairsButNotFlatGroundAndTheRecordCountsTheSteps) {
  const std::string src = GECCO_SOURCE_DIR;
  const Suite s = loadSuite(write("legs.yaml", "name: legs\nseed: 2026\nseeds: 1\ntrials: 3\nrobot: " + src +
                                                   "/robots/anymal_c/robot.yaml\nterrains: [flat, stairs_up]\n"
                                                   "policies:\n  contact: " + src + "/policies/contact_ref.yaml\n"
                                                   "planner:\n  gait: trot\n  duration: 2\n  initial_duration: 10\n"
                                                   "time_limit: 8.0\nsuccess_distance: 5.0\n"));
  SuiteEnvironmentFactory f(s);
  double flat = 0.0, stairs = 0.0;
  for (int t = 0; t < 3; ++t) {
    const TrialTrace a = traceTrial(f, findTrial(s, "flat", "contact", 0, t));
    const TrialTrace b = traceTrial(f, findTrial(s, "stairs_up", "contact", 0, t));
    EXPECT_DOUBLE_EQ(a.result.leg_contact, legShare(a));
    EXPECT_DOUBLE_EQ(b.result.leg_contact, legShare(b));
    flat += a.result.leg_contact;
    stairs += b.result.leg_contact;
  }
  EXPECT_EQ(flat, 0.0);
  EXPECT_GT(stairs, 0.0);
}

// The results header's simulator line names the robot file and its contact definition, which the
// suite digest covers only as a hash.
TEST(SimParameters, NameTheRobotFileAndItsFootContactDefinition) {
  Suite s = traceSuite();
  EXPECT_NE(SuiteEnvironmentFactory(s).simParameters().find("robot=anymal_c (robot.yaml) foot_contact=sphere"),
            std::string::npos);
  std::string text = test::readFile(s.robot);
  const auto at = text.find("urdf: anymal_c.urdf");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("urdf: anymal_c.urdf").size(), "urdf: " + (s.robot.parent_path() / "anymal_c.urdf").string());
  SuiteOverrides o;
  o.robot = write("robot_link.yaml", text + "foot_contact: link\n").string();
  applyOverrides(s, o);
  EXPECT_NE(SuiteEnvironmentFactory(s).simParameters().find("robot=anymal_c (robot_link.yaml) foot_contact=link"),
            std::string::npos);
}

TEST(TraceCsv, TheHeaderNamesEveryColumnAndEveryRowFillsThem) {
  const Suite s = traceSuite();
  SuiteEnvironmentFactory f(s);
  const TrialTrace tr = traceTrial(f, findTrial(s, "stepping_stones_easy", "contact", 1, 0));
  std::stringstream csv;
  writeTraceCsv(tr, csv);
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const auto header = splitCsv(line);
  // 21 base columns, 10 per foot, q and q_des per joint.
  EXPECT_EQ(header.size(), 21u + 10u * 4u + 2u * 12u);
  EXPECT_EQ(header[0], "time");
  EXPECT_NE(std::find(header.begin(), header.end(), "RH_FOOT_target_z"), header.end());
  EXPECT_NE(std::find(header.begin(), header.end(), "LF_FOOT_leg_force"), header.end());
  EXPECT_NE(std::find(header.begin(), header.end(), "LF_KFE_q_des"), header.end());
  std::size_t rows = 0;
  const auto col = std::find(header.begin(), header.end(), "LF_FOOT_target_x") - header.begin();
  while (std::getline(csv, line)) {
    const auto cells = splitCsv(line);
    ASSERT_EQ(cells.size(), header.size()) << "row " << rows;
    EXPECT_FALSE(cells[static_cast<std::size_t>(col)].empty()) << "row " << rows;
    ++rows;
  }
  EXPECT_EQ(rows, tr.steps.size());
}

TEST(FindTrial, UnknownNamesAndIndicesOutsideTheSuiteAreNamedInTheMessage) {
  const Suite s = traceSuite();
  auto message = [&](const std::string& t, const std::string& p, int seed, int trial) {
    try {
      findTrial(s, t, p, seed, trial);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("lava", "contact", 0, 0).find("no terrain 'lava' (it has: flat, stepping_stones_easy)"),
            std::string::npos);
  EXPECT_NE(message("flat", "gecco", 0, 0).find("no policy 'gecco' (it has: contact, velocity)"), std::string::npos);
  EXPECT_NE(message("flat", "contact", 2, 0).find("seed 2 is outside 0..1"), std::string::npos);
  EXPECT_NE(message("flat", "contact", 0, 5).find("trial 5 is outside 0..1"), std::string::npos);
  const TrialSpec t = findTrial(s, "stepping_stones_easy", "velocity", 1, 1);
  EXPECT_EQ(t.key.terrain, "stepping_stones_easy");
  EXPECT_EQ(t.policy_index, 1);
  EXPECT_EQ(t.key.seed_index, 1u);
  EXPECT_EQ(t.key.trial_index, 1u);
}

TEST(TraceCommand, WritesTheCsvAndTheRecordAndRefusesBadInputWithoutAFile) {
  const std::string exe = GECCO_BENCH_EXE;
  const fs::path suite = kOut / "trace.yaml";
  traceSuite();  // writes it
  const fs::path csv = kOut / "cmd.csv", log = kOut / "cmd.txt";
  fs::remove(csv);
  ASSERT_EQ(test::shell(exe + " trace " + suite.string() + " --terrain flat --policy velocity --seed 1 --trial 1 --out " +
               csv.string() + " > " + log.string()),
            0);
  std::ifstream in(log);
  std::string record;
  std::getline(in, record);
  EXPECT_NE(record.find("\"terrain\":\"flat\",\"policy\":\"velocity\",\"seed\":1,\"trial\":1"), std::string::npos) << record;
  // The file's content against the same trial run by the batched runner in this process: its
  // record is the command's, and the rows run from the reset (t = 0) to where that trial ended.
  const Suite s = loadSuite(suite);
  SuiteEnvironmentFactory f(s);
  RunnerOptions o;
  const auto runner = runTrials({findTrial(s, "flat", "velocity", 1, 1)}, f, o);
  ASSERT_EQ(runner.size(), 1u);
  EXPECT_EQ(record, trialToJson(runner[0]));
  std::ifstream rows_in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(rows_in, line));
  const auto header = splitCsv(line);
  ASSERT_GE(header.size(), 3u);
  ASSERT_EQ(header[0], "time");
  ASSERT_EQ(header[2], "progress");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(rows_in, line)) rows.push_back(splitCsv(line));
  ASSERT_GE(rows.size(), 2u);
  const double dt = std::stod(rows[1][0]) - std::stod(rows[0][0]);
  EXPECT_NEAR(dt, 0.02, 1e-9);  // the 50 Hz policy step
  EXPECT_EQ(rows.size(), static_cast<std::size_t>(std::llround(runner[0].time / 0.02)) + 1);
  EXPECT_DOUBLE_EQ(std::stod(rows.front()[0]), 0.0);
  EXPECT_NEAR(std::stod(rows.back()[0]), runner[0].time, 1e-9);
  EXPECT_NEAR(std::stod(rows.back()[2]), runner[0].distance, 6e-5);  // written to 0.1 mm
  const fs::path never = kOut / "never.csv";
  EXPECT_EQ(test::shell(exe + " trace " + suite.string() + " --terrain flat --policy velocity --trial 9 --out " +
               never.string() + " 2> " + log.string()),
            2);
  std::string msg = test::readFile(log);
  EXPECT_NE(msg.find("trial 9 is outside 0..1"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(never));
}

TEST(TraceCommand, PngDrawsTheTrialFromTheSideAndABadPathFailsKeepingTheCsv) {
  const std::string exe = GECCO_BENCH_EXE;
  const fs::path suite = kOut / "trace.yaml";
  traceSuite();
  const fs::path csv = kOut / "png.csv", png = kOut / "side.png", log = kOut / "png.txt";
  fs::remove(png);
  ASSERT_EQ(test::shell(exe + " trace " + suite.string() + " --terrain stepping_stones_easy --policy contact --out " +
                        csv.string() + " --png " + png.string() + " > " + log.string()),
            0);
  const std::string bytes = test::readFile(png);
  ASSERT_GT(bytes.size(), 2000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_NE(test::readFile(log).find("side view: " + png.string()), std::string::npos);
  const fs::path csv2 = kOut / "png2.csv";
  fs::remove(csv2);
  EXPECT_NE(test::shell(exe + " trace " + suite.string() + " --terrain flat --policy contact --out " + csv2.string() +
                        " --png " + (kOut / "no_such_dir" / "x.png").string() + " 2> " + log.string()),
            0);
  EXPECT_NE(test::readFile(log).find("x.png"), std::string::npos) << test::readFile(log);
  EXPECT_TRUE(fs::exists(csv2));
}

// `trace --run DIR` takes the suite as the run ran it from run.json: a run with --time-limit 1.5
// traces 1.5 s trials, where the suite file alone would give its own limit.
TEST(TraceCommand, RunTakesTheSuiteAndOverridesFromTheRunFolderAndNeedsItsRecord) {
  const std::string exe = GECCO_BENCH_EXE;
  traceSuite();
  const fs::path suite = kOut / "trace.yaml", dir = kOut / "traced_run", log = kOut / "run_cmd.txt";
  fs::remove_all(dir);
  ASSERT_EQ(test::shell(exe + " -q run " + suite.string() + " --only velocity --terrain flat --trials 1 --seeds 1 "
                        "--time-limit 1.5 --out " + dir.string() + " > " + log.string() + " 2>&1"),
            0)
      << test::readFile(log);
  std::ifstream trials(dir / "trials.jsonl");
  std::string header, run_record;
  std::getline(trials, header);
  std::getline(trials, run_record);
  ASSERT_FALSE(run_record.empty());
  const fs::path csv = kOut / "run_cmd.csv";
  ASSERT_EQ(test::shell(exe + " trace --run " + dir.string() + " --terrain flat --policy velocity --out " + csv.string() +
                        " > " + log.string()),
            0)
      << test::readFile(log);
  std::ifstream in(log);
  std::string record;
  std::getline(in, record);
  EXPECT_EQ(record, run_record);
  // It walks slower than 1 m in 1.5 s: the trial ends at run.json's limit, not the suite's 4 s.
  EXPECT_NE(record.find("\"outcome\":\"time_limit\""), std::string::npos) << record;
  // The record's time is the sum of 75 policy steps of 0.02 s (1.4999999999999...; the sum, not the
  // product, so compared to within 1e-9 s): run.json's 1.5 s, not the suite's 4 s.
  const auto at = record.find("\"time\":");
  ASSERT_NE(at, std::string::npos) << record;
  EXPECT_NEAR(std::stod(record.substr(at + 7)), 1.5, 1e-9) << record;

  EXPECT_EQ(test::shell(exe + " trace " + suite.string() + " --run " + dir.string() +
                        " --terrain flat --policy velocity 2> " + log.string()),
            2);
  EXPECT_NE(test::readFile(log).find("give either a suite file or --run DIR"), std::string::npos) << test::readFile(log);
  fs::remove(dir / "run.json");
  EXPECT_EQ(test::shell(exe + " trace --run " + dir.string() + " --terrain flat --policy velocity 2> " + log.string()), 2);
  EXPECT_NE(test::readFile(log).find(dir.string() + ": no run.json"), std::string::npos) << test::readFile(log);
}
