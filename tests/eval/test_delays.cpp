// A policy file's delays in real episodes: what the observation shows, checked against the states of
// an independent World stepped with the same targets, and bad delays refused with their file and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/terrain.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "delays";

fs::path policyWithDelay(const std::string& name, const std::string& delay_yaml) {
  return test::writeFile(kOut, name + ".yaml",
                         "name: " + name + "\nkind: test_constant\nlayout: " + std::string(GECCO_SOURCE_DIR) +
                             "/policies/layouts/isaaclab_velocity_flat_48.yaml\ncommand: velocity\n"
                             "action: {scale: 0.5, offset: default_pose}\n" + delay_yaml);
}

Suite oneFlatTrial(const fs::path& policy) {
  const fs::path suite = test::writeFile(
      kOut, "suite_" + policy.stem().string() + ".yaml",
      "name: delays\nseed: 7\nseeds: 1\ntrials: 1\nrobot: " + std::string(GECCO_SOURCE_DIR) +
          "/robots/anymal_c/robot.yaml\nterrains: [flat]\npolicies:\n  p: " + policy.string() +
          "\ntime_limit: 3.0\nvelocity_command:\n  speed: 0.5\n");
  return loadSuite(suite);
}

// A World built, given its terrain and reset as the trial's episode does its own, but without the
// episode's delay lines and read whenever the test likes: the independent reference.
std::unique_ptr<sim::World> referenceWorld(const Suite& s, SuiteEnvironmentFactory& f, const TrialSpec& trial) {
  const terrain::Terrain ter = terrain::generate(f.terrainSpec(0), trial.key);
  const plan::StartPose start = trialStart(s, ter.course, trial.key);
  const auto& rc = f.robot().config;
  auto w = std::make_unique<sim::World>(f.policyRobot(0), f.settings().world, f.actuatorPrototype(0).clone());
  w->addTerrain(ter.geometry);
  w->reset(start.p_W + Vec3(0, 0, rc.spawn_height), quatFromYaw(start.yaw), rc.default_joint_pos);
  return w;
}

// Knees (LF, LH, RF, RH_KFE) driven 2 rad further into flexion, hips 1 rad forward / back, times
// `depth`: at depth 1 a crouch deeper than the legs are long.
VecX crouch(double depth) {
  VecX action = VecX::Zero(12);
  for (int j : {4, 6}) action[j] = 2.0;
  for (int j : {5, 7}) action[j] = -2.0;
  for (int j : {8, 10}) action[j] = -4.0;
  for (int j : {9, 11}) action[j] = 4.0;
  return depth * action;
}

}  // namespace

// The observed state at policy step k is the robot's state after physics step max(0, 4k - N): the
// episode with an observation delay of N against a World built and driven as the episode's, whose
// state is read after every physics step. Delays inside one policy step and across several.
TEST(ObservationDelay, TheObservedStateIsTheOneNPhysicsStepsEarlier) {
  for (int delay : {0, 1, 2, 4, 7, 9}) {
    SCOPED_TRACE("observation delay " + std::to_string(delay));
    const Suite s = oneFlatTrial(policyWithDelay("obs_delay_" + std::to_string(delay),
                                                 "delay: {observation: " + std::to_string(delay) + "}\n"));
    SuiteEnvironmentFactory f(s);
    const TrialSpec trial = enumerateTrials(s).at(0);
    auto env = f.makeEnvironment(trial);
    const auto ref = referenceWorld(s, f, trial);
    sim::World& w = *ref;
    std::vector<robot::RobotState> states{w.state()};

    // A fixed action that moves every joint, so that the states differ from step to step.
    VecX action(12);
    for (int j = 0; j < 12; ++j) action[j] = 0.4 * std::sin(0.7 * j + 0.3);
    VecX q_des(12);
    f.policy(0).action_map.apply(action, q_des);
    const int dec = f.settings().decimation;
    for (int k = 0; k < 12 && !env->done(); ++k) {
      const robot::RobotState& seen = *env->context()->state;
      const robot::RobotState& expected = states[static_cast<std::size_t>(std::max(0, k * dec - delay))];
      EXPECT_EQ(seen.q, expected.q) << "policy step " << k;
      EXPECT_EQ(seen.qd, expected.qd) << "policy step " << k;
      EXPECT_EQ(seen.p_WB, expected.p_WB) << "policy step " << k;
      EXPECT_EQ(seen.v_WBcom_B, expected.v_WBcom_B) << "policy step " << k;
      env->act(action);
      w.setJointTargets(q_des);
      for (int p = 0; p < dec; ++p) {
        w.step();
        states.push_back(w.state());
      }
    }
    // The delayed snapshots do not steal the termination check's contact memory, nor move the robot:
    // the episode's current state is the reference's last one.
    EXPECT_FALSE(env->done());
  }
}

// An actuation delay in the policy file reaches the World's targets and nothing else: the episode's
// state (what the undelayed observation shows) is, bit for bit, that of an independent World without
// a delay line whose targets stay at the reset pose for 3 physics steps and are the action's after.
// Wired as an observation delay instead, the episode's states would be undelayed physics seen late.
TEST(ActuationDelay, APolicyFilesDelayActsOnTheTargetsAndTheObservationShowsTheStateNow) {
  for (int delay : {0, 3, 6}) {
    SCOPED_TRACE("actuation delay " + std::to_string(delay));
    const Suite s = oneFlatTrial(policyWithDelay("act_delay_" + std::to_string(delay),
                                                 "delay: {actuation: " + std::to_string(delay) + "}\n"));
    SuiteEnvironmentFactory f(s);
    const TrialSpec trial = enumerateTrials(s).at(0);
    auto env = f.makeEnvironment(trial);
    const auto ref = referenceWorld(s, f, trial);
    sim::World& w = *ref;
    ASSERT_EQ(w.actuationDelay(), 0);
    const auto& rc = f.robot().config;

    const VecX action = VecX::Constant(12, 0.3);
    VecX q_des(12);
    f.policy(0).action_map.apply(action, q_des);
    const int dec = f.settings().decimation;
    int physics_step = 0;
    for (int k = 0; k < 12 && !env->done(); ++k) {
      const robot::RobotState& seen = *env->context()->state;
      const robot::RobotState now = w.state();
      EXPECT_EQ(seen.q, now.q) << "policy step " << k;
      EXPECT_EQ(seen.qd, now.qd) << "policy step " << k;
      EXPECT_EQ(seen.p_WB, now.p_WB) << "policy step " << k;
      env->act(action);
      for (int p = 0; p < dec; ++p, ++physics_step) {
        w.setJointTargets(physics_step < delay ? rc.default_joint_pos : q_des);
        w.step();
      }
    }
  }
}

// A termination contact shorter than a policy step still ends the trial, delayed observation or
// not: the World latches it between readings, and the delay line's snapshots, taken inside the
// policy step, must not consume that memory. A crouch of depth 0.8 drops ANYmal onto its base, which
// bounces off the ground inside one policy step and comes to rest on its knees, clear of it. The
// step it ends at is read off an independent World stepped with the same targets and read after
// every physics step (checked: the touch is over before the policy step's last physics step, and
// no later policy step boundary shows one, so only the latch can end the trial there). Delays of
// 1 to 4 physics steps put the snapshot at each of the policy step's four physics steps.
TEST(ObservationDelay, ABaseContactShorterThanAPolicyStepEndsTheTrialAtThatStepWithOrWithoutADelay) {
  const VecX action = crouch(0.8);
  const Suite s0 = oneFlatTrial(policyWithDelay("bounce_ref", ""));
  SuiteEnvironmentFactory f0(s0);
  const int dec = f0.settings().decimation;
  const auto& rc = f0.robot().config;
  std::vector<int> bodies;
  for (const auto& name : rc.termination_bodies) bodies.push_back(f0.policyRobot(0).model.bodyIndex(name));
  const auto ref = referenceWorld(s0, f0, enumerateTrials(s0).at(0));
  VecX q_des(12);
  f0.policy(0).action_map.apply(action, q_des);
  ref->setJointTargets(q_des);
  std::vector<bool> touching{false};  // per physics step, [0] the reset
  const int steps = static_cast<int>(std::lround(s0.time_limit / f0.settings().world.dt));
  for (int n = 1; n <= steps; ++n) {
    ref->step();
    const robot::RobotState st = ref->state();
    bool on = false;
    for (int b : bodies) on = on || st.body_contact_force[static_cast<std::size_t>(b)] > rc.foot_contact_threshold;
    touching.push_back(on);
  }
  const auto first = std::find(touching.begin(), touching.end(), true) - touching.begin();
  ASSERT_LT(first, static_cast<long>(touching.size())) << "the crouch must put the base on the ground";
  const int end_step = static_cast<int>((first + dec - 1) / dec);  // the policy step holding that physics step
  for (int k = end_step; k * dec <= steps; ++k)
    ASSERT_FALSE(touching[static_cast<std::size_t>(k * dec)]) << "the base touches at the end of policy step " << k
                                                              << ": a reading there sees it without the latch";
  std::printf("the base touches at physics step %ld; the trial must end after policy step %d (%.2f s)\n", first,
              end_step, end_step * f0.settings().policyDt());

  for (int delay : {0, 1, 2, 3, 4}) {
    SCOPED_TRACE("observation delay " + std::to_string(delay));
    const Suite s = oneFlatTrial(policyWithDelay("bounce_obs_" + std::to_string(delay),
                                                 "delay: {observation: " + std::to_string(delay) + "}\n"));
    SuiteEnvironmentFactory f(s);
    auto env = f.makeEnvironment(enumerateTrials(s).at(0));
    int k = 0;
    while (!env->done() && k < 200) {
      env->act(action);
      ++k;
    }
    ASSERT_TRUE(env->done());
    EXPECT_EQ(outcomeName(env->result().outcome), std::string("body_contact"));
    EXPECT_EQ(k, end_step);
    EXPECT_NEAR(env->result().time, end_step * f.settings().policyDt(), 1e-9);
  }
}

TEST(BadInput, ADelayLongerThanTenPolicyStepsNamesThePolicyFileAndKey) {
  const fs::path p = policyWithDelay("too_long", "delay:\n  actuation: 41\n");
  try {
    SuiteEnvironmentFactory f(oneFlatTrial(p));
    ADD_FAILURE() << "a 41-step delay was accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string() + ":7"), std::string::npos) << msg;
    EXPECT_NE(msg.find("delay.actuation"), std::string::npos) << msg;
    EXPECT_NE(msg.find("10 policy steps"), std::string::npos) << msg;
  }
  SuiteEnvironmentFactory ok(oneFlatTrial(policyWithDelay("just_fits", "delay: {actuation: 40, observation: 40}\n")));
}

TEST(BadInput, ANegativeOrUnknownDelayKeyNamesThePolicyFileAndKey) {
  for (const char* bad : {"delay: {observation: -1}\n", "delay: {sensor: 2}\n", "delay: 3\n"}) {
    const fs::path p = policyWithDelay("bad_delay", bad);
    try {
      policy::loadPolicySpec(p);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_NE(std::string(e.what()).find("delay"), std::string::npos) << e.what();
    }
  }
}
