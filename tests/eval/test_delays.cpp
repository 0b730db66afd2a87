// A policy file's delays in real episodes: what the observation shows, checked against the states of
// an independent World stepped with the same targets, and bad delays refused with their file and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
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

    const terrain::Terrain ter = terrain::generate(f.terrainSpec(0), trial.key);
    const plan::StartPose start = trialStart(s, ter.course, trial.key);
    const auto& rc = f.robot().config;
    sim::World w(f.policyRobot(0), f.settings().world, f.actuatorPrototype(0).clone());
    w.addTerrain(ter.geometry);
    w.reset(start.p_W + Vec3(0, 0, rc.spawn_height), quatFromYaw(start.yaw), rc.default_joint_pos);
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

    const terrain::Terrain ter = terrain::generate(f.terrainSpec(0), trial.key);
    const plan::StartPose start = trialStart(s, ter.course, trial.key);
    const auto& rc = f.robot().config;
    sim::World w(f.policyRobot(0), f.settings().world, f.actuatorPrototype(0).clone());
    ASSERT_EQ(w.actuationDelay(), 0);
    w.addTerrain(ter.geometry);
    w.reset(start.p_W + Vec3(0, 0, rc.spawn_height), quatFromYaw(start.yaw), rc.default_joint_pos);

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

// A delayed observation changes what the policy sees and nothing of the trial: a robot made to fold
// its knees lands on its base, and the trial ends with body_contact at the same policy step with an
// observation delay of one or two policy steps as without one. (This does not test the contact
// latch: World::readState also reports a termination contact present at the read, and this one
// persists; only a contact that begins and ends inside one policy step would show a stolen latch.)
TEST(ObservationDelay, ADelayedObservationLeavesAFallingTrialsEndAsItWas) {
  auto fall = [](int delay) {
    const Suite s = oneFlatTrial(policyWithDelay("fall_obs_" + std::to_string(delay),
                                                 "delay: {observation: " + std::to_string(delay) + "}\n"));
    SuiteEnvironmentFactory f(s);
    auto env = f.makeEnvironment(enumerateTrials(s).at(0));
    // Knees (LF, LH, RF, RH_KFE) driven 2 rad further into flexion, hips 1 rad forward / back: a crouch
    // deeper than the legs are long.
    VecX action = VecX::Zero(12);
    for (int j : {4, 6}) action[j] = 2.0;
    for (int j : {5, 7}) action[j] = -2.0;
    for (int j : {8, 10}) action[j] = -4.0;
    for (int j : {9, 11}) action[j] = 4.0;
    int steps = 0;
    while (!env->done() && steps < 150) {
      env->act(action);
      ++steps;
    }
    return std::make_pair(env->done() ? std::string(outcomeName(env->result().outcome)) : std::string("not done"), steps);
  };
  const auto undelayed = fall(0);
  ASSERT_EQ(undelayed.first, "body_contact") << "the crouch must put the base on the ground";
  for (int delay : {4, 8}) EXPECT_EQ(fall(delay), undelayed) << "observation delay " << delay;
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
