// The reference controllers in the simulator, through the same data path as the runner
// (episode.hpp): policy files load as registered kinds, velocity-ref trots at the commanded speed,
// and both are deterministic.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "episode.hpp"
#include "gecco/core/error.hpp"
#include "gecco/plan/gait.hpp"
#include "gecco/policy/reference/trot_core.hpp"

using namespace gecco;
using namespace refctl_test;

namespace {

void print(const char* what, const EpisodeResult& r) {
  std::printf("%s: stages %d/%d finished %d fell %d (%s) t %.2f base (%.3f %.3f %.3f) vx %.3f\n", what,
              r.stages_completed, r.num_stages, r.finished, r.fell, r.fall_reason.c_str(), r.time,
              r.final_base.x(), r.final_base.y(), r.final_base.z(), r.mean_vx_late);
}

}  // namespace

TEST(ReferencePolicies, PolicyFilesLoadAsRegisteredKindsWithTheCheckpointSizes) {
  for (const auto& [file, kind] : {std::pair<std::string, std::string>{"contact_ref.yaml", "contact_ref"},
                                   {"contact_ref_stairs.yaml", "contact_ref_stairs"}}) {
    const auto contact = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/" + file, anymal(), runOptions());
    EXPECT_EQ(contact.spec.kind, kind);
    EXPECT_EQ(contact.policy->inputSize(), 77);
    EXPECT_EQ(contact.policy->outputSize(), 12);
    EXPECT_TRUE(contact.policy->isRecurrent());  // per-environment phase state
    EXPECT_EQ(contact.spec.command, policy::CommandKind::ContactPlan);
  }
  const auto velocity = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/velocity_ref.yaml", anymal(), runOptions());
  EXPECT_EQ(velocity.spec.kind, "velocity_ref");
  EXPECT_EQ(velocity.policy->inputSize(), 48);
  EXPECT_EQ(velocity.policy->outputSize(), 12);
  EXPECT_EQ(velocity.spec.command, policy::CommandKind::Velocity);
}

TEST(ReferencePolicies, AnUnknownParameterIsAnErrorNamingTheKey) {
  const std::string dir = GECCO_TEST_OUTPUT_DIR "/refctl";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/bad_contact_ref.yaml";
  std::ofstream(file) << "kind: contact_ref\nlayout: " GECCO_SOURCE_DIR "/policies/layouts/gecco_actor_77.yaml\n"
                      << "command: contact_plan\naction: {scale: 0.5, offset: default_pose}\n"
                      << "params:\n  swing_tme: 0.4\n";
  try {
    policy::loadPolicy(file, anymal(), runOptions());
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
  std::ofstream(file) << "kind: contact_ref\nlayout: " GECCO_SOURCE_DIR
                         "/policies/layouts/isaaclab_velocity_flat_48.yaml\n"
                      << "command: contact_plan\naction: {scale: 0.5, offset: default_pose}\n";
  try {
    policy::loadPolicy(file, anymal(), runOptions());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no term 'foot_contact'"), std::string::npos) << e.what();
  }
}

TEST(ReferencePolicies, AReferenceControllerLoadedWithoutRunSettingsIsRefusedNamingThem) {
  // The period and gravity come from the run, never from a literal inside the controller.
  try {
    policy::loadPolicy(GECCO_SOURCE_DIR "/policies/contact_ref.yaml", anymal());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("LoadOptions::run"), std::string::npos) << e.what();
  }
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
