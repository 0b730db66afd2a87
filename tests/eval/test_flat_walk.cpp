// The flat-ground walk check beyond the IsaacLab flat layout: a height-scan layout gets a scanner on
// the flat ground, the observation delay shows the robot as it was N physics steps earlier, and the
// policy file's joint dynamics and delays reach the simulated robot.
#include <gtest/gtest.h>

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "../policy/policy_test_support.hpp"
#include "gecco/eval/flat_walk.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/sim/world.hpp"
#include "support/shared_data.hpp"

namespace gp = gecco::policy;
namespace ge = gecco::eval;
using namespace gecco;
using gp::testing::sourceFile;

namespace {

/// Zero actions (the robot holds its default pose), and every observation it was given.
class RecordingPolicy final : public gp::Policy {
 public:
  RecordingPolicy(int n, int m, std::shared_ptr<std::vector<VecX>> seen) : n_(n), m_(m), seen_(std::move(seen)) {}
  int inputSize() const override { return n_; }
  int outputSize() const override { return m_; }
  int maxBatch() const override { return 1; }
  void act(const MatX& obs, MatX& actions) override {
    for (Eigen::Index r = 0; r < obs.rows(); ++r) seen_->push_back(obs.row(r).transpose());
    actions.setZero(obs.rows(), m_);
  }
  std::unique_ptr<gp::Policy> clone() const override { return std::make_unique<RecordingPolicy>(*this); }
  std::string describe() const override { return "test_recording"; }

 private:
  int n_, m_;
  std::shared_ptr<std::vector<VecX>> seen_;
};

std::shared_ptr<std::vector<VecX>>& recorded() {
  static auto v = std::make_shared<std::vector<VecX>>();
  return v;
}

void registerRecorder() {
  gp::registerPolicyKind("test_recording", [](const robot::Robot& robot, const gp::LoadedPolicy& lp) {
    return std::unique_ptr<gp::Policy>(std::make_unique<RecordingPolicy>(
        lp.spec.layout.size(), static_cast<int>(robot.config.joint_order.size()), recorded()));
  });
}

std::filesystem::path policyFile(const std::string& name, const std::string& kind, const std::string& layout,
                                 const std::string& extra = "") {
  const auto f = gp::testing::outDir() / (name + ".yaml");
  gp::testing::writeText(f, "kind: " + kind + "\nlayout: " + sourceFile("policies/layouts/" + layout + ".yaml").string() +
                                "\ncommand: velocity\n" + extra);
  return f;
}

robot::Robot projectRobot() { return robot::loadRobot(sourceFile("robots/anymal_c/robot.yaml")); }

}  // namespace

TEST(FlatWalk, ARoughLayoutGetsAHeightScanOfTheFlatGround) {
  registerRecorder();
  recorded()->clear();
  const robot::Robot robot = projectRobot();
  gp::LoadedPolicy lp = gp::loadPolicy(policyFile("walk_rough", "test_recording", "isaaclab_velocity_rough_235"),
                                       robot.config);
  ge::FlatWalkOptions o;
  o.seconds = 1.0;
  const ge::FlatWalkResult r = ge::runFlatWalk(robot, lp, o);
  ASSERT_FALSE(r.invalid_action);
  ASSERT_EQ(r.samples.size(), 51u);
  ASSERT_EQ(recorded()->size(), 50u);
  // value = base z - hit z - 0.5 (the layout's offset), clip [-1, 1], ground top at z = 0: each ray
  // reads the base height of that policy step minus 0.5.
  for (std::size_t k = 0; k < 50; ++k) {
    const VecX& obs = (*recorded())[k];
    ASSERT_EQ(obs.size(), 235);
    const double want = std::clamp(r.samples[k].p_WB.z() - 0.0 - 0.5, -1.0, 1.0);
    for (int i = 48; i < 235; ++i) ASSERT_NEAR(obs[i], want, 1e-9) << "step " << k << " ray " << i - 48;
  }
  EXPECT_NEAR((*recorded())[0][48], 0.6 - 0.5, 1e-9);  // at spawn
}

TEST(FlatWalk, ADelayedObservationShowsTheRobotAsItWasThatManyPhysicsStepsEarlier) {
  const robot::Robot robot = projectRobot();
  const double dt = sim::WorldOptions{}.dt;
  for (const int decimation : {1, 4}) {
    for (const int delay : {0, 1, 3, 4, 6, 9}) {
      sim::World world(robot, {}, sim::makeActuator(robot.config.actuator, 12));
      world.addTerrain(ge::flatGround());
      world.reset(Vec3(0, 0, robot.config.spawn_height), Quat::Identity(), robot.config.default_joint_pos);
      ge::ObservationDelayLine line(delay, decimation);
      robot::RobotState now;
      world.readState(now);
      line.reset(now);
      for (int k = 0; k < 8; ++k) {
        const double t_now = k * decimation * dt;
        ASSERT_NEAR(now.time, t_now, 1e-12);
        const robot::RobotState& seen = line.observed(now);
        // Before `delay` steps have run, the reset state.
        EXPECT_NEAR(seen.time, std::max(0.0, t_now - delay * dt), 1e-12)
            << "decimation " << decimation << ", delay " << delay << ", policy step " << k;
        if (t_now - delay * dt > 0) {
          EXPECT_LT(seen.p_WB.z(), robot.config.spawn_height);  // it is falling
        }
        world.setJointTargets(robot.config.default_joint_pos);
        for (int i = 0; i < decimation; ++i) {
          world.step();
          line.afterPhysicsStep(world);
        }
        world.readState(now);
      }
    }
  }
}

TEST(FlatWalk, ThePolicyFilesJointDynamicsAndDelaysReachTheSimulatedRobot) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const robot::Robot robot = projectRobot();
  const std::string base =
      "kind: onnx\ncheckpoint: " + std::string(GECCO_SHARED_DIR) +
      "/checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx\naction: {scale: 0.5}\njoint_order: [" +
      "LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE, LF_KFE, LH_KFE, RF_KFE, RH_KFE]\n";
  auto walk = [&](const std::string& name, const std::string& extra) {
    gp::LoadedPolicy lp = gp::loadPolicy(policyFile(name, "onnx", "isaaclab_velocity_flat_48", base + extra), robot.config);
    ge::FlatWalkOptions o;
    o.seconds = 2.0;
    return ge::runFlatWalk(robot, lp, o);
  };
  const ge::FlatWalkResult plain = walk("walk_plain", "");
  const ge::FlatWalkResult armature = walk("walk_armature", "joint_dynamics: {armature: 0.06}\n");
  const ge::FlatWalkResult act_delay = walk("walk_act_delay", "delay: {actuation: 2}\n");
  const ge::FlatWalkResult obs_delay = walk("walk_obs_delay", "delay: {observation: 2}\n");
  EXPECT_EQ(plain.joint_dynamics, "none");
  EXPECT_EQ(armature.joint_dynamics, "armature=0.06 kg m^2");
  EXPECT_EQ(act_delay.delays.actuation, 2);
  EXPECT_EQ(obs_delay.delays.observation, 2);
  // Each one changes the motion (the same policy, the same start): it was applied, not only named.
  for (const auto* r : {&armature, &act_delay, &obs_delay}) {
    ASSERT_EQ(r->samples.size(), plain.samples.size());
    EXPECT_NE(r->samples.back().p_WB, plain.samples.back().p_WB);
    // Nothing moves before the first physics step.
    EXPECT_EQ(r->samples.front().p_WB, plain.samples.front().p_WB);
  }
}

TEST(FlatWalk, RefusesDelaysLongerThanTenPolicySteps) {
  const robot::Robot robot = projectRobot();
  gp::LoadedPolicy lp = gp::loadPolicy(
      policyFile("walk_long_delay", "test_constant", "isaaclab_velocity_flat_48", "delay: {actuation: 41}\n"),
      robot.config);
  EXPECT_THROW(ge::runFlatWalk(robot, lp, {}), gecco::ConfigError);
}

TEST(FlatWalk, AnMjlabStyleCheckpointWalksFromItsMetadataAsTheShippedPolicyFileWalks) {
  GECCO_REQUIRE_SHARED();
  // The MuJoCo Warp checkpoint with the metadata mjlab's exporter would attach (its README's joint
  // order, default pose, scale and PD gains, 3 decimals), run from a policy file that names only the
  // checkpoint, the layout, the command and the armature (which the exporter does not write): the
  // walk is, to the bit, the one of policies/mjw_anymal_c_flat.yaml, which states all of it by hand.
  gp::testing::useSharedDir();
  const auto src = std::filesystem::path(GECCO_SHARED_DIR) / "checkpoints/mjw_anymal_c_flat/mjw_anymal.onnx";
  onnx::ModelProto model;
  {
    std::ifstream in(src, std::ios::binary);
    ASSERT_TRUE(model.ParseFromIstream(&in)) << src;
  }
  const std::vector<std::pair<std::string, std::string>> props = {
      {"joint_names", "LF_HAA,LF_HFE,LF_KFE,LH_HAA,LH_HFE,LH_KFE,RF_HAA,RF_HFE,RF_KFE,RH_HAA,RH_HFE,RH_KFE"},
      {"default_joint_pos", "0.000,0.400,-0.800,0.000,-0.400,0.800,0.000,0.400,-0.800,0.000,-0.400,0.800"},
      {"joint_stiffness", "300.000,300.000,300.000,300.000,300.000,300.000,300.000,300.000,300.000,300.000,300.000,"
                          "300.000"},
      {"joint_damping", "10.000,10.000,10.000,10.000,10.000,10.000,10.000,10.000,10.000,10.000,10.000,10.000"},
      {"action_scale", "0.500,0.500,0.500,0.500,0.500,0.500,0.500,0.500,0.500,0.500,0.500,0.500"}};
  for (const auto& kv : props) {
    auto* e = model.add_metadata_props();
    e->set_key(kv.first);
    e->set_value(kv.second);
  }
  const auto ckpt = gp::testing::outDir() / "walk_mjlab_meta.onnx";
  {
    std::ofstream out(ckpt, std::ios::binary);
    ASSERT_TRUE(model.SerializeToOstream(&out));
  }
  const auto file = policyFile("walk_mjlab_meta", "onnx", "isaaclab_velocity_flat_48",
                               "checkpoint: " + ckpt.string() + "\njoint_dynamics: {armature: 0.06}\n");
  const robot::Robot robot = projectRobot();
  gp::LoadedPolicy from_metadata = gp::loadPolicy(file, robot.config);
  gp::LoadedPolicy by_hand = gp::loadPolicy(sourceFile("policies/mjw_anymal_c_flat.yaml"), robot.config);
  const ge::FlatWalkResult a = ge::runFlatWalk(robot, from_metadata, {});
  const ge::FlatWalkResult b = ge::runFlatWalk(robot, by_hand, {});
  EXPECT_EQ(a.actuator, "implicit_pd kp=300 kd=10 effort_limit=80 (solved in the physics step)");
  EXPECT_EQ(a.actuator, b.actuator);
  EXPECT_EQ(a.joint_dynamics, b.joint_dynamics);
  ASSERT_EQ(a.samples.size(), 501u);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) ASSERT_EQ(a.samples[k].p_WB, b.samples[k].p_WB) << "step " << k;
  EXPECT_GT(a.distance_along_heading, 9.0);
}

TEST(FlatWalk, WithoutAHeadingStiffnessThePolicyIsGivenTheCommandAsWritten) {
  registerRecorder();
  recorded()->clear();
  const robot::Robot robot = projectRobot();
  gp::LoadedPolicy lp =
      gp::loadPolicy(policyFile("walk_command", "test_recording", "isaaclab_velocity_flat_48"), robot.config);
  ge::FlatWalkOptions o;
  o.seconds = 0.5;
  o.spawn_yaw = 0.7;
  o.command = Vec3(0.5, 0.1, 0.3);
  const ge::FlatWalkResult r = ge::runFlatWalk(robot, lp, o);
  ASSERT_EQ(recorded()->size(), 25u);
  ASSERT_EQ(r.samples.size(), 26u);
  for (std::size_t k = 0; k < recorded()->size(); ++k) {
    const VecX& obs = (*recorded())[k];
    EXPECT_EQ(obs[9], 0.5);
    EXPECT_EQ(obs[10], 0.1);
    EXPECT_EQ(obs[11], 0.3) << "step " << k;
    EXPECT_EQ(r.samples[k].wz_command, 0.3);
  }
}

TEST(FlatWalk, RefusesANegativeHeadingStiffness) {
  registerRecorder();
  const robot::Robot robot = projectRobot();
  gp::LoadedPolicy lp =
      gp::loadPolicy(policyFile("walk_bad_heading", "test_recording", "isaaclab_velocity_flat_48"), robot.config);
  ge::FlatWalkOptions o;
  o.heading_stiffness = -0.5;
  EXPECT_THROW(ge::runFlatWalk(robot, lp, o), gecco::Error);
}
