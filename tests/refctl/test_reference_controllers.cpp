// The reference controllers in the simulator, through the same data path as the runner
// (episode.hpp): policy files load as registered kinds, velocity-ref trots at the commanded speed,
// contact-ref holds a plan's footholds, and both are deterministic.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "episode.hpp"
#include "gecco/core/error.hpp"
#include "gecco/plan/gait.hpp"
#include "gecco/policy/reference/common.hpp"

using namespace gecco;
using namespace refctl_test;

namespace {

void print(const char* what, const EpisodeResult& r) {
  std::printf("%s: stages %d/%d finished %d fell %d (%s) t %.2f base (%.3f %.3f %.3f) vx %.3f\n", what,
              r.stages_completed, r.num_stages, r.finished, r.fell, r.fall_reason.c_str(), r.time,
              r.final_base.x(), r.final_base.y(), r.final_base.z(), r.mean_vx_late);
}

// One stage holding the feet where the default pose puts them at the spawn (x +-0.4527, y +-0.3012).
plan::ContactPlan holdSpawnFootholds(int duration) {
  plan::ContactPlan pl;
  for (const auto& f : anymal().config.feet) pl.foot_names.push_back(f.name);
  plan::Stage st;
  for (const auto& name : pl.foot_names) {
    const plan::FootRole role = plan::footRole(name);
    plan::FootTarget t;
    t.center_W = Vec3(role.fore ? 0.4527 : -0.4527, role.left ? 0.3012 : -0.3012, 0.03);
    t.duration = duration;
    st.feet.push_back(t);
  }
  pl.stages.push_back(st);
  return pl;
}

}  // namespace

TEST(ReferencePolicies, PolicyFilesLoadAsRegisteredKindsWithTheCheckpointSizes) {
  for (const auto& [file, kind] : {std::pair<std::string, std::string>{"contact_ref.yaml", "contact_trot"},
                                   {"contact_crawl.yaml", "contact_crawl"},
                                   {"contact_ref_stairs.yaml", "contact_trot"}}) {
    const auto contact = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/" + file, anymal().config);
    EXPECT_EQ(contact.spec.kind, kind);
    EXPECT_EQ(contact.policy->inputSize(), 77);
    EXPECT_EQ(contact.policy->outputSize(), 12);
    EXPECT_TRUE(contact.policy->isRecurrent());  // per-environment phase state
    EXPECT_EQ(contact.spec.command, policy::CommandKind::ContactPlan);
  }
  const auto velocity = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/velocity_ref.yaml", anymal().config);
  EXPECT_EQ(velocity.spec.kind, "velocity_ref");
  EXPECT_EQ(velocity.policy->inputSize(), 48);
  EXPECT_EQ(velocity.policy->outputSize(), 12);
  EXPECT_EQ(velocity.spec.command, policy::CommandKind::Velocity);
}

TEST(ReferencePolicies, AnUnknownParameterIsAnErrorNamingTheKey) {
  const std::string dir = GECCO_TEST_OUTPUT_DIR "/refctl";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/bad_contact_ref.yaml";
  std::ofstream(file) << "kind: contact_crawl\nlayout: " GECCO_SOURCE_DIR "/policies/layouts/gecco_actor_77.yaml\n"
                      << "command: contact_plan\naction: {scale: 0.5, offset: default_pose}\n"
                      << "params:\n  swing_tme: 0.4\n";
  try {
    policy::loadPolicy(file, anymal().config);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("swing_tme"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 6);
  }
}

TEST(ReferencePolicies, AContactLayoutWithoutTheErrorTermIsRefused) {
  const std::string dir = GECCO_TEST_OUTPUT_DIR "/refctl";
  std::filesystem::create_directories(dir);
  // contact-ref on the velocity layout: it lacks the contact terms the controller reads.
  const std::string file = dir + "/contact_ref_on_velocity_layout.yaml";
  std::ofstream(file) << "kind: contact_crawl\nlayout: " GECCO_SOURCE_DIR
                         "/policies/layouts/isaaclab_velocity_flat_48.yaml\n"
                      << "command: contact_plan\naction: {scale: 0.5, offset: default_pose}\n";
  EXPECT_THROW(policy::loadPolicy(file, anymal().config), Error);
}

TEST(VelocityRef, TrotsForwardOnFlatGroundAtTheCommandedSpeed) {
  for (double v : {0.5, 0.8}) {
    EpisodeSetup s;
    s.policy_file = "policies/velocity_ref.yaml";
    s.command = plan::VelocityCommand{v, 0.0, 0.0};
    s.max_time = 10.0;
    const EpisodeResult r = runEpisode(s);
    print("velocity_ref", r);
    EXPECT_FALSE(r.fell) << r.fall_reason;
    EXPECT_NEAR(r.mean_vx_late, v, 0.2 * v) << "command " << v;
  }
}

TEST(VelocityRef, TheSameTrialTwiceIsBitIdentical) {
  EpisodeSetup s;
  s.policy_file = "policies/velocity_ref.yaml";
  s.command = plan::VelocityCommand{0.6, 0.0, 0.1};
  s.max_time = 4.0;
  const EpisodeResult a = runEpisode(s), b = runEpisode(s);
  EXPECT_EQ(a.digest, b.digest);
  EXPECT_EQ(a.final_base, b.final_base);
}

TEST(ContactCrawl, HoldsThePlansFootholdsAndCompletesTheStage) {
  EpisodeSetup s;
  s.policy_file = "policies/contact_crawl.yaml";
  s.plan = holdSpawnFootholds(300);
  s.max_time = 10.0;
  const EpisodeResult r = runEpisode(s);
  print("contact_crawl stand", r);
  EXPECT_FALSE(r.fell) << r.fall_reason;
  EXPECT_TRUE(r.finished);
  EXPECT_NEAR(r.final_base.z(), anymal().config.nominal_base_height, 0.03);
}

TEST(ContactCrawl, TheSameTrialTwiceIsBitIdentical) {
  plan::GaitLayout g;
  g.gait = plan::Gait::SingleStep;
  g.stance_width = 0.6;
  g.distance = 1.0;
  EpisodeSetup s;
  s.policy_file = "policies/contact_crawl.yaml";
  s.plan = plan::layoutGait(g);
  s.max_time = 4.0;
  const EpisodeResult a = runEpisode(s), b = runEpisode(s);
  EXPECT_GT(a.steps, 50);
  EXPECT_EQ(a.digest, b.digest);
  EXPECT_EQ(a.stages_completed, b.stages_completed);
  EXPECT_EQ(a.final_base, b.final_base);
}

TEST(ReferenceHelpers, BalancePointStopsAtTheMarginOnTheWayToTheCentroid) {
  using gecco::policy::reference::balancePoint;
  // Right triangle (0,0) (1,0) (0,1): centroid (1/3, 1/3), inradius 1 - 1/sqrt(2) ~ 0.293.
  const std::vector<Vec2> tri = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)};
  // From outside below the x axis along x = 1/3: the first point 0.1 above y = 0 is (1/3, 0.1).
  const Vec2 p = balancePoint(tri, Vec2(1.0 / 3, -0.5), 0.1);
  EXPECT_NEAR(p.x(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(p.y(), 0.1, 1e-12);
  // Already 0.1 inside every edge: stays put.
  const Vec2 inside(0.25, 0.25);
  EXPECT_NEAR((balancePoint(tri, inside, 0.1) - inside).norm(), 0.0, 1e-12);
  // A margin beyond the centroid's own distance to the nearest edge (the hypotenuse,
  // (1 - 2/3)/sqrt(2)): 80 % of that distance is used instead.
  const Vec2 q = balancePoint(tri, Vec2(1.0 / 3, -0.5), 1.0);
  EXPECT_NEAR(q.x(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(q.y(), 0.8 * (1.0 / 3) / std::sqrt(2.0), 1e-12);
  // Vertex order does not matter.
  const std::vector<Vec2> cw = {Vec2(0, 0), Vec2(0, 1), Vec2(1, 0)};
  EXPECT_NEAR((balancePoint(cw, Vec2(1.0 / 3, -0.5), 0.1) - p).norm(), 0.0, 1e-12);
}

TEST(ReferenceHelpers, WeightSplitBalancesForceAndMomentsAboutTheCom) {
  using gecco::policy::reference::distributeWeight;
  const std::vector<Vec3> feet = {Vec3(0.45, 0.1, -0.5), Vec3(-0.45, 0.1, -0.5), Vec3(0.45, -0.1, -0.5),
                                  Vec3(-0.45, -0.1, -0.5)};
  const auto f = distributeWeight(feet, Vec3::Zero(), 400.0);
  for (double v : f) EXPECT_NEAR(v, 100.0, 1e-6);  // symmetric: equal shares
  // Three feet, COM inside: sum and both moments balance (a statically determinate split).
  const std::vector<Vec3> three = {feet[0], feet[1], feet[3]};
  const Vec3 com(-0.1, 0.02, 0);
  const auto g = distributeWeight(three, com, 500.0);
  double sum = 0, mx = 0, my = 0;
  for (int i = 0; i < 3; ++i) {
    sum += g[i];
    mx += g[i] * (three[i].y() - com.y());
    my += g[i] * (three[i].x() - com.x());
  }
  EXPECT_NEAR(sum, 500.0, 1e-6);
  EXPECT_NEAR(mx, 0.0, 1e-6);
  EXPECT_NEAR(my, 0.0, 1e-6);
}

TEST(ReferenceHelpers, WeightSplitTakesAnAskedMomentAboutTheCom) {
  using gecco::policy::reference::distributeWeight;
  // Four feet (not symmetric about the COM) asked to carry 450 N and a moment, as when a
  // horizontal push at the feet turns the body: sum (x - cx) f and sum (y - cy) f as asked.
  const std::vector<Vec3> feet = {Vec3(0.45, 0.12, -0.5), Vec3(-0.40, 0.1, -0.5), Vec3(0.42, -0.1, -0.5),
                                  Vec3(-0.45, -0.14, -0.5)};
  const Vec3 com(0.05, -0.02, 0);
  const Vec2 lever(-12.0, 7.0);
  const auto f = distributeWeight(feet, com, 450.0, lever);
  double sum = 0, mx = 0, my = 0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(f[i], 0.0);
    sum += f[i];
    my += f[i] * (feet[i].x() - com.x());
    mx += f[i] * (feet[i].y() - com.y());
  }
  EXPECT_NEAR(sum, 450.0, 1e-6);
  EXPECT_NEAR(my, lever.x(), 1e-6);
  EXPECT_NEAR(mx, lever.y(), 1e-6);
}
