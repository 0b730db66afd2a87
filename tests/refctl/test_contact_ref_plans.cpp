// contact-ref's trot path (params.trot) on the plans the project's planners make: a trot skeleton
// on flat ground and the fixed evaluation planner's trot plan on the flat course. DISABLED: the
// trot path does not walk these yet (the body drifts sideways in the diagonal stances and tips);
// they pin what it must do. REFCTL_POLICY selects a policy file with `trot: true` for studies;
// REFCTL_TERRAIN, REFCTL_TIME, REFCTL_WIDTH change the scenario.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "episode.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/gait.hpp"
#include "gecco/terrain/terrain.hpp"

using namespace gecco;
using namespace refctl_test;

namespace {

void print(const char* what, const EpisodeResult& r) {
  std::printf("%s: stages %d/%d finished %d fell %d (%s) t %.2f base (%.3f %.3f %.3f) vx %.3f\n", what,
              r.stages_completed, r.num_stages, r.finished, r.fell, r.fall_reason.c_str(), r.time,
              r.final_base.x(), r.final_base.y(), r.final_base.z(), r.mean_vx_late);
}

// policies/contact_ref.yaml with the trot path switched on.
std::string trotPolicyFile() {
  const std::string dir = GECCO_TEST_OUTPUT_DIR "/refctl";
  std::filesystem::create_directories(dir);
  std::ifstream in(GECCO_SOURCE_DIR "/policies/contact_ref.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string layout = "layout: layouts/";
  text.replace(text.find(layout), layout.size(), "layout: " GECCO_SOURCE_DIR "/policies/layouts/");
  text.replace(text.find("params:\n"), 8, "params:\n  trot: true\n");
  const std::string file = dir + "/contact_ref_trot.yaml";
  std::ofstream(file) << text;
  return file;
}

EpisodeResult runEvaluationPlan(const std::string& terrain_name, std::uint32_t trial, double max_time) {
  TrialKey key;
  key.suite_seed = 2026;
  key.terrain = terrain_name;
  key.trial_index = trial;
  const terrain::Terrain t = terrain::generate(terrain::loadTerrainSpec(terrain_name), key);
  plan::EvaluationPlannerParams pp;
  pp.gait = plan::Gait::Trot;
  std::vector<std::string> feet;
  for (const auto& f : anymal().config.feet) feet.push_back(f.name);
  plan::StartPose start;
  start.p_W = t.course.start;
  start.yaw = t.course.heading;
  EpisodeSetup s;
  s.policy_file = trotPolicyFile();
  s.terrain = t.geometry;
  s.plan = plan::planForTrial(key, t.course, t.surface, pp, start, feet);
  s.start = t.course.start;
  s.yaw = t.course.heading;
  s.max_time = max_time;
  return runEpisode(s);
}

}  // namespace

TEST(ContactRefPlans, DISABLED_FollowsTheEvaluationTrotPlanOnTheFlatCourse) {
  const char* tn = std::getenv("REFCTL_TERRAIN");
  const double tmax = std::getenv("REFCTL_TIME") ? std::atof(std::getenv("REFCTL_TIME")) : 6.0;
  const EpisodeResult r = runEvaluationPlan(tn ? tn : "flat", 0, tmax);
  print("contact_ref evaluation trot", r);
  EXPECT_FALSE(r.fell) << r.fall_reason;
  EXPECT_GT(r.stages_completed, 8);
}

TEST(ContactRefPlans, DISABLED_TrotSkeletonOnFlatGroundCompletesThePlan) {
  plan::GaitLayout g;
  g.gait = plan::Gait::Trot;
  g.stance_width = std::getenv("REFCTL_WIDTH") ? std::atof(std::getenv("REFCTL_WIDTH")) : 0.2;
  g.distance = 1.5;
  g.duration = 5;
  EpisodeSetup s;
  s.policy_file = trotPolicyFile();
  s.plan = plan::layoutGait(g);
  s.max_time = 12.0;
  const EpisodeResult r = runEpisode(s);
  print("contact_ref trot skeleton", r);
  EXPECT_FALSE(r.fell) << r.fall_reason;
  EXPECT_TRUE(r.finished);
}
