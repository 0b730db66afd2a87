// contact-ref (policies/contact_ref.yaml, kind contact_ref) through the real trial runner: the
// fixed evaluation planner's trot plan on the flat course, short trials.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

// A flat suite with the trot planner; 12 s of walking per trial.
Suite flatTrotSuite(int trials, double time_limit) {
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "refctl";
  fs::create_directories(dir);
  const fs::path file = dir / "contact_ref_flat.yaml";
  std::ofstream(file) << "name: contact_ref_flat\nseed: 2026\nseeds: 1\ntrials: " << trials
                      << "\nrobot: " GECCO_SOURCE_DIR "/robots/anymal_c/robot.yaml\nterrains: [flat]\n"
                         "policies:\n  contact_ref: " GECCO_SOURCE_DIR "/policies/contact_ref.yaml\n"
                         "planner: {gait: trot, duration: 2, initial_duration: 10}\n"
                         "success_distance: 5.0\ntime_limit: "
                      << time_limit << "\nstall_time: 8.0\nstart_xy_jitter: 0.05\nstart_yaw_jitter: 0.05\n";
  return loadSuite(file);
}

std::vector<TrialResult> run(const Suite& s, const std::vector<TrialSpec>& trials) {
  SuiteEnvironmentFactory f(s);
  RunnerOptions o;
  o.threads = 1;
  o.batch_size = 1;
  return runTrials(trials, f, o);
}

}  // namespace

TEST(ContactRef, WalksTheEvaluationTrotPlanOnFlatWithoutFalling) {
  const Suite s = flatTrotSuite(2, 12.0);
  const auto res = run(s, enumerateTrials(s));
  ASSERT_EQ(res.size(), 2u);
  for (const auto& r : res) {
    // 12 s is too short for the 5 m course: the trial must end on the time limit, not on a fall
    // or a stall, having progressed through many stages (each moves a diagonal pair 0.15-0.2 m).
    EXPECT_EQ(r.outcome, Outcome::TimeLimit) << trialToJson(r);
    EXPECT_GE(r.stages_reached, 8) << trialToJson(r);
    // Half a step length of body travel per stage: the body really follows the plan.
    EXPECT_GT(r.distance, 0.4 * r.stages_reached * r.step_length) << trialToJson(r);
  }
}

TEST(ContactRef, TheSameTrialTwiceGivesTheSameResult) {
  const Suite s = flatTrotSuite(1, 4.0);
  const auto trials = enumerateTrials(s);
  const auto a = run(s, trials), b = run(s, trials);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_GT(a[0].stages_reached, 0);
  EXPECT_EQ(trialToJson(a[0]), trialToJson(b[0]));
}
