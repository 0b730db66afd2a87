// The policy contract: what a checkpoint gets before any trial. Pinned for the IsaacLab flat policy
// against the facts its README and IsaacLab's ANYmal C config state (not against the code's output),
// and for a rough 235-value layout, whose height scan on flat ground at spawn is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../policy/policy_test_support.hpp"
#include "gecco/core/error.hpp"
#include "gecco/eval/contract.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "support/shared_data.hpp"

namespace gp = gecco::policy;
namespace ge = gecco::eval;
using namespace gecco;
using gp::testing::sourceFile;

namespace {

// ../shared/checkpoints/isaaclab_anymal_c_flat/README.md
const std::vector<std::string> kIsaacOrder = {"LF_HAA", "LH_HAA", "RF_HAA", "RH_HAA", "LF_HFE", "LH_HFE",
                                              "RF_HFE", "RH_HFE", "LF_KFE", "LH_KFE", "RF_KFE", "RH_KFE"};
const std::vector<double> kIsaacDefaults = {0, 0, 0, 0, 0.4, -0.4, 0.4, -0.4, -0.8, 0.8, -0.8, 0.8};

robot::Robot projectRobot() { return robot::loadRobot(sourceFile("robots/anymal_c/robot.yaml")); }

const ge::PolicyContract::Term* term(const ge::PolicyContract& c, const std::string& name) {
  for (const auto& t : c.observation)
    if (t.name == name) return &t;
  return nullptr;
}

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

}  // namespace

TEST(PolicyContract, TheIsaacLabFlatPolicyGetsWhatItsReadmeSays) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const robot::Robot robot = projectRobot();
  const gp::LoadedPolicy lp = gp::loadPolicy(sourceFile("policies/isaaclab_anymal_c_flat.yaml"), robot.config);
  const ge::PolicyContract c = ge::policyContract(robot, lp);

  // 4 physics steps of 0.005 s per policy step: 50 Hz.
  EXPECT_DOUBLE_EQ(c.physics_dt, 0.005);
  EXPECT_EQ(c.decimation, 4);
  EXPECT_NEAR(c.policyHz(), 50.0, 1e-9);

  // The ANYdrive LSTM followed by IsaacLab's DC clip: 120 N m saturation, 80 N m limit, 7.5 rad/s.
  EXPECT_EQ(c.actuator.kind, sim::ActuatorKind::Lstm);
  EXPECT_EQ(std::filesystem::path(c.actuator.network).filename(), "anydrive_v3_lstm.onnx");
  EXPECT_DOUBLE_EQ(c.actuator.saturation_effort, 120.0);
  EXPECT_DOUBLE_EQ(c.actuator.effort_limit, 80.0);
  EXPECT_DOUBLE_EQ(c.actuator.velocity_limit, 7.5);
  // Its line in a results header, as the committed runs of bench/validation.yaml carry it: the
  // network by its file name only, so that checkouts in other folders resume and merge each other.
  EXPECT_TRUE(has(c.line(), " | actuator lstm network=anydrive_v3_lstm.onnx layers=2 hidden=8 in_scale=(2, 0.25) "
                            "out_scale=20 saturation_effort=120 effort_limit=80 velocity_limit=7.5 | "))
      << c.line();
  EXPECT_TRUE(has(c.text(), "actuator (the policy file over robot.yaml): lstm network=" + c.actuator.network + " "))
      << c.text();
  EXPECT_EQ(c.joint_dynamics, "none");
  EXPECT_EQ(c.delays.actuation, 0);
  EXPECT_EQ(c.delays.observation, 0);

  // Joint map: the breadth-first order, by name, with IsaacLab's default pose; q_des = default + 0.5 a.
  ASSERT_EQ(c.joints.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const auto& j = c.joints[i];
    EXPECT_EQ(j.checkpoint_joint, kIsaacOrder[i]);
    EXPECT_EQ(j.robot_joint, kIsaacOrder[i]);
    EXPECT_DOUBLE_EQ(j.default_pos, kIsaacDefaults[i]) << kIsaacOrder[i];
    EXPECT_DOUBLE_EQ(j.offset, kIsaacDefaults[i]) << kIsaacOrder[i];
    EXPECT_DOUBLE_EQ(j.scale, 0.5);
    EXPECT_EQ(j.armature, 0.0);
    EXPECT_EQ(j.friction, 0.0);
  }
  EXPECT_EQ(c.action_clip, "none");

  // 48 values in the README's order, and their values at reset on flat ground: at rest, upright,
  // in the default pose, no command, no previous action.
  EXPECT_EQ(c.observation_size, 48);
  const std::vector<std::pair<std::string, int>> order = {{"base_lin_vel", 3},      {"base_ang_vel", 3},
                                                          {"projected_gravity", 3}, {"velocity_commands", 3},
                                                          {"joint_pos_rel", 12},    {"joint_vel", 12},
                                                          {"last_action", 12}};
  ASSERT_EQ(c.observation.size(), order.size());
  int begin = 0;
  for (std::size_t t = 0; t < order.size(); ++t) {
    EXPECT_EQ(c.observation[t].name, order[t].first);
    EXPECT_EQ(c.observation[t].size, order[t].second);
    EXPECT_EQ(c.observation[t].begin, begin);
    begin += order[t].second;
  }
  const auto* g = term(c, "projected_gravity");
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(g->values[0], 0.0, 1e-12);
  EXPECT_NEAR(g->values[1], 0.0, 1e-12);
  EXPECT_NEAR(g->values[2], -1.0, 1e-12);
  for (const char* zero : {"base_lin_vel", "base_ang_vel", "velocity_commands", "joint_pos_rel", "joint_vel",
                           "last_action"})
    EXPECT_LT(term(c, zero)->values.cwiseAbs().maxCoeff(), 1e-12) << zero;
  EXPECT_TRUE(c.metadata.empty());

  // The one-line form that run prints and stores.
  const std::string line = c.line();
  EXPECT_TRUE(has(line, "isaaclab_anymal_c_flat: dt 0.005 s x 4 = 50 Hz")) << line;
  EXPECT_TRUE(has(line, "LF_HAA->LF_HAA LH_HAA->LH_HAA RF_HAA->RF_HAA")) << line;
  EXPECT_TRUE(has(line, "observation 48: base_lin_vel 3, base_ang_vel 3, projected_gravity 3")) << line;
  EXPECT_TRUE(has(line, "delays actuation 0, observation 0 physics steps")) << line;
  EXPECT_FALSE(has(line, "/")) << "no directory may enter a results header: " << line;
  const std::string text = c.text();
  EXPECT_TRUE(has(text, "physics dt 0.005 s x decimation 4 = policy step 0.02 s (50 Hz)")) << text;
}

TEST(PolicyContract, AHeightScanOnFlatGroundAtSpawnReadsSpawnHeightMinusTheOffset) {
  // IsaacLab's rough layout: 187 rays; value = base z - hit z - 0.5, clipped to [-1, 1]. At spawn the
  // base is at 0.6 m (robot.yaml, IsaacLab init_state) over ground at z = 0: every ray reads 0.1.
  const auto f = gp::testing::outDir() / "contract_rough.yaml";
  gp::testing::writeText(f, "kind: test_constant\nlayout: " +
                                sourceFile("policies/layouts/isaaclab_velocity_rough_235.yaml").string() +
                                "\ncommand: velocity\njoint_order: [LF_HAA, LF_HFE, LF_KFE, LH_HAA, LH_HFE, LH_KFE, "
                                "RF_HAA, RF_HFE, RF_KFE, RH_HAA, RH_HFE, RH_KFE]\n");
  const robot::Robot robot = projectRobot();
  const gp::LoadedPolicy lp = gp::loadPolicy(f, robot.config);
  ge::ContractOptions o;
  o.command = Vec3(1.0, 0.0, 0.5);
  const ge::PolicyContract c = ge::policyContract(robot, lp, o);
  EXPECT_EQ(c.observation_size, 235);
  const auto* scan = term(c, "height_scan");
  ASSERT_NE(scan, nullptr);
  EXPECT_EQ(scan->begin, 48);
  ASSERT_EQ(scan->size, 187);
  for (int k = 0; k < 187; ++k) EXPECT_NEAR(scan->values[k], 0.6 - 0.0 - 0.5, 1e-9) << k;
  const auto* cmd = term(c, "velocity_commands");
  EXPECT_DOUBLE_EQ(cmd->values[0], 1.0);
  EXPECT_DOUBLE_EQ(cmd->values[2], 0.5);
  // Leg-by-leg checkpoint order mapped by name onto the robot's breadth-first order.
  EXPECT_EQ(c.joints[1].checkpoint_joint, "LF_HFE");
  EXPECT_EQ(c.joints[1].robot_index, 4);
  EXPECT_DOUBLE_EQ(c.joints[1].default_pos, 0.4);
  EXPECT_TRUE(has(c.line(), "LF_HAA->LF_HAA LF_HFE->LF_HFE")) << c.line();
}

TEST(PolicyContract, ShowsThePolicyFilesJointDynamicsAndDelays) {
  const auto f = gp::testing::outDir() / "contract_dynamics.yaml";
  gp::testing::writeText(f, "kind: test_constant\nlayout: " +
                                sourceFile("policies/layouts/isaaclab_velocity_flat_48.yaml").string() +
                                "\ncommand: velocity\nactuator: {type: implicit_pd, kp: 300, kd: 10}\n"
                                "joint_dynamics: {armature: 0.06, friction: {\"*_KFE\": 0.75}}\n"
                                "delay: {actuation: 2, observation: 1}\n");
  const robot::Robot robot = projectRobot();
  const gp::LoadedPolicy lp = gp::loadPolicy(f, robot.config);
  const ge::PolicyContract c = ge::policyContract(robot, lp);
  EXPECT_EQ(c.actuator.kind, sim::ActuatorKind::ImplicitPd);
  EXPECT_DOUBLE_EQ(c.actuator.kp, 300.0);
  EXPECT_DOUBLE_EQ(c.actuator.kd, 10.0);
  EXPECT_EQ(c.actuator_source, "the policy file over robot.yaml");
  EXPECT_TRUE(has(c.line(), " | actuator implicit_pd kp=300 kd=10 effort_limit=80 (solved in the physics step) | "))
      << c.line();
  EXPECT_EQ(c.delays.actuation, 2);
  EXPECT_EQ(c.delays.observation, 1);
  for (const auto& j : c.joints) {
    EXPECT_DOUBLE_EQ(j.armature, 0.06) << j.robot_joint;
    EXPECT_DOUBLE_EQ(j.friction, j.robot_joint.find("_KFE") != std::string::npos ? 0.75 : 0.0) << j.robot_joint;
  }
  EXPECT_TRUE(has(c.text(), "actuation 2 physics steps (0.01 s), observation 1 physics steps (0.005 s)")) << c.text();

  // A delay longer than 10 policy steps is refused before any world is built.
  const auto g = gp::testing::outDir() / "contract_long_delay.yaml";
  gp::testing::writeText(g, "kind: test_constant\nlayout: " +
                                sourceFile("policies/layouts/isaaclab_velocity_flat_48.yaml").string() +
                                "\ncommand: velocity\ndelay: {observation: 41}\n");
  const gp::LoadedPolicy lg = gp::loadPolicy(g, robot.config);
  EXPECT_THROW(ge::policyContract(robot, lg), gecco::ConfigError);
}

// Where the actuator's settings came from is read from what loading recorded (LoadedPolicy::
// metadata_supplied), not from the wording of its notes: gains the metadata only confirmed leave
// the policy file as the source.
TEST(PolicyContract, TheActuatorsSourceNamesTheMetadataOnlyWhenItSuppliedTheGains) {
  const auto f = gp::testing::outDir() / "contract_source.yaml";
  gp::testing::writeText(f, "kind: test_constant\nlayout: " +
                                sourceFile("policies/layouts/isaaclab_velocity_flat_48.yaml").string() +
                                "\ncommand: velocity\n");
  const robot::Robot robot = projectRobot();
  gp::LoadedPolicy lp = gp::loadPolicy(f, robot.config);
  EXPECT_EQ(ge::policyContract(robot, lp).actuator_source, "robot.yaml");
  lp.from_metadata = {"actuator kp agrees with joint_stiffness"};
  EXPECT_EQ(ge::policyContract(robot, lp).actuator_source, "robot.yaml");
  lp.metadata_supplied.actuator = true;
  EXPECT_EQ(ge::policyContract(robot, lp).actuator_source, "the checkpoint's metadata over robot.yaml");
}
