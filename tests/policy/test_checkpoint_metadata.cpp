// ONNX metadata_props as mjlab's exporter writes them: a checkpoint that carries its joint order,
// default pose, action scale and drive gains runs from a policy file that names only the checkpoint,
// the layout and the command; a policy file that contradicts it is refused with both values; metadata
// that does not parse is refused naming the file and the key.
//
// The checkpoint is the MuJoCo Warp ANYmal C policy of ../shared with metadata added here; the values
// written are the ones its README states (leg-by-leg joint order, IsaacLab's default pose, scale 0.5,
// PD 300 / 10), formatted as mjlab's exporter formats lists (3 decimals, comma-separated).
#include <gtest/gtest.h>

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gecco/core/error.hpp"
#include "gecco/policy/checkpoint_metadata.hpp"
#include "gecco/policy/onnx_policy.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "policy_test_support.hpp"
#include "support/errors.hpp"
#include "support/shared_data.hpp"

namespace gp = gecco::policy;
using namespace gecco;
using gp::testing::outDir;
using gp::testing::sourceFile;

namespace {

const std::filesystem::path kMjw =
    std::filesystem::path(GECCO_SHARED_DIR) / "checkpoints/mjw_anymal_c_flat/mjw_anymal.onnx";

// From ../shared/checkpoints/mjw_anymal_c_flat/README.md.
const std::vector<std::string> kLegByLeg = {"LF_HAA", "LF_HFE", "LF_KFE", "LH_HAA", "LH_HFE", "LH_KFE",
                                            "RF_HAA", "RF_HFE", "RF_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
const std::map<std::string, double> kDefaultPose = {
    {"LF_HAA", 0.0}, {"LH_HAA", 0.0},  {"RF_HAA", 0.0}, {"RH_HAA", 0.0},  {"LF_HFE", 0.4}, {"RF_HFE", 0.4},
    {"LH_HFE", -0.4}, {"RH_HFE", -0.4}, {"LF_KFE", -0.8}, {"RF_KFE", -0.8}, {"LH_KFE", 0.8}, {"RH_KFE", 0.8}};

using Props = std::vector<std::pair<std::string, std::string>>;

std::string csv3(const std::vector<double>& v) {
  std::string s;
  char b[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(b, sizeof b, "%.3f", v[i]);
    s += (i ? "," : "") + std::string(b);
  }
  return s;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

/// What mjlab's exporter would attach to this checkpoint.
Props mjlabProps() {
  std::vector<double> pose;
  for (const auto& j : kLegByLeg) pose.push_back(kDefaultPose.at(j));
  return {{"run_path", "tests/mjw_anymal"},
          {"joint_names", joined(kLegByLeg)},
          {"joint_stiffness", csv3(std::vector<double>(12, 300.0))},
          {"joint_damping", csv3(std::vector<double>(12, 10.0))},
          {"default_joint_pos", csv3(pose)},
          {"command_names", "twist"},
          {"observation_names", "base_lin_vel,base_ang_vel,projected_gravity,command,joint_pos,joint_vel,actions"},
          {"action_scale", csv3(std::vector<double>(12, 0.5))}};
}

Props with(Props p, const std::string& key, const std::string& value) {
  for (auto& kv : p)
    if (kv.first == key) kv.second = value;
  return p;
}

/// A copy of the MuJoCo Warp checkpoint with `props` as its metadata, written through the ONNX protobuf.
std::filesystem::path checkpointWith(const std::string& name, const Props& props) {
  onnx::ModelProto model;
  {
    std::ifstream in(kMjw, std::ios::binary);
    EXPECT_TRUE(in.good()) << kMjw;
    EXPECT_TRUE(model.ParseFromIstream(&in));
  }
  model.clear_metadata_props();
  for (const auto& kv : props) {
    auto* e = model.add_metadata_props();
    e->set_key(kv.first);
    e->set_value(kv.second);
  }
  const auto file = outDir() / (name + ".onnx");
  std::ofstream out(file, std::ios::binary);
  model.SerializeToOstream(&out);
  return file;
}

std::filesystem::path policyFile(const std::string& name, const std::filesystem::path& ckpt,
                                 const std::string& extra = "") {
  const auto p = outDir() / (name + ".yaml");
  gp::testing::writeText(p, "kind: onnx\ncheckpoint: " + ckpt.string() + "\nlayout: " +
                                sourceFile("policies/layouts/isaaclab_velocity_flat_48.yaml").string() +
                                "\ncommand: velocity\n" + extra);
  return p;
}

robot::RobotConfig projectRobot() {
  return robot::loadRobotConfig(sourceFile("robots/anymal_c/robot.yaml"));
}

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

}  // namespace

TEST(CheckpointMetadata, APolicyFileNamingOnlyCheckpointLayoutAndCommandTakesTheRestFromTheMetadata) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const auto ckpt = checkpointWith("mjlab_meta", mjlabProps());
  const robot::RobotConfig rc = projectRobot();
  const gp::LoadedPolicy lp = gp::loadPolicy(policyFile("mjlab_meta_only", ckpt), rc);

  EXPECT_EQ(lp.spec.joint_order, kLegByLeg);
  ASSERT_EQ(lp.checkpoint_to_robot.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const auto it = std::find(rc.joint_order.begin(), rc.joint_order.end(), kLegByLeg[i]);
    EXPECT_EQ(lp.checkpoint_to_robot[i], it - rc.joint_order.begin()) << kLegByLeg[i];
  }
  for (int i = 0; i < 12; ++i) {
    EXPECT_DOUBLE_EQ(lp.action_map.scale()[i], 0.5) << i;
    EXPECT_DOUBLE_EQ(lp.action_map.offset()[i], kDefaultPose.at(kLegByLeg[i])) << kLegByLeg[i];
  }
  // A MuJoCo position actuator's gains: a drive the simulator solves, 300 / 10.
  EXPECT_EQ(lp.actuator.type, "implicit_pd");
  EXPECT_DOUBLE_EQ(lp.actuator.kp, 300.0);
  EXPECT_DOUBLE_EQ(lp.actuator.kd, 10.0);
  EXPECT_DOUBLE_EQ(lp.actuator.effort_limit, rc.actuator.effort_limit);
  EXPECT_EQ(lp.metadata.run_path, "tests/mjw_anymal");
  // What the metadata set, as data (the policy contract reads it to name the actuator's source).
  EXPECT_TRUE(lp.metadata_supplied.joint_order);
  EXPECT_TRUE(lp.metadata_supplied.action_scale);
  EXPECT_TRUE(lp.metadata_supplied.actuator);
  EXPECT_EQ(lp.metadata.observation_names.size(), 7u);

  // And it runs: a zero observation through the network gives 12 finite actions, which the action
  // map turns into targets around the default pose.
  MatX obs = MatX::Zero(1, 48), act;
  lp.policy->act(obs, act);
  ASSERT_EQ(act.cols(), 12);
  EXPECT_TRUE(gp::allFinite(act.row(0)));
  VecX q(12);
  lp.action_map.apply(act.row(0).transpose(), q);
  for (int i = 0; i < 12; ++i)
    EXPECT_NEAR(q[lp.checkpoint_to_robot[i]], kDefaultPose.at(kLegByLeg[i]) + 0.5 * act(0, i), 1e-12);
}

TEST(CheckpointMetadata, APolicyFileThatAgreesWithTheMetadataLoadsAsBefore) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const auto ckpt = checkpointWith("mjlab_agree", mjlabProps());
  const gp::LoadedPolicy lp = gp::loadPolicy(
      policyFile("mjlab_agree", ckpt,
                 "joint_order: [" + joined(kLegByLeg) +
                     "]\naction: {scale: 0.5, offset: default_pose}\nactuator: {type: implicit_pd, kp: 300, kd: 10}\n"),
      projectRobot());
  EXPECT_EQ(lp.spec.joint_order, kLegByLeg);
  EXPECT_EQ(lp.actuator.type, "implicit_pd");
  EXPECT_DOUBLE_EQ(lp.actuator.kp, 300.0);
  const auto& f = lp.from_metadata;
  EXPECT_NE(std::find(f.begin(), f.end(), "joint_order agrees with joint_names"), f.end());
  EXPECT_NE(std::find(f.begin(), f.end(), "action.scale agrees with action_scale"), f.end());
  // Confirmed, not supplied: the policy file stays the source of each.
  EXPECT_FALSE(lp.metadata_supplied.joint_order);
  EXPECT_FALSE(lp.metadata_supplied.action_scale);
  EXPECT_FALSE(lp.metadata_supplied.actuator);
}

TEST(CheckpointMetadata, AContradictingPolicyFileIsRefusedWithBothValuesInOneMessage) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const auto ckpt = checkpointWith("mjlab_contra", mjlabProps());
  const robot::RobotConfig rc = projectRobot();

  std::string msg = test::errorOf([&] { gp::loadPolicy(policyFile("contra_scale", ckpt, "action: {scale: 0.25}\n"), rc); });
  EXPECT_TRUE(has(msg, "contra_scale.yaml")) << msg;
  EXPECT_TRUE(has(msg, "action.scale")) << msg;
  EXPECT_TRUE(has(msg, "says 0.25")) << msg;
  EXPECT_TRUE(has(msg, "mjlab_contra.onnx")) << msg;
  EXPECT_TRUE(has(msg, "'action_scale'")) << msg;
  EXPECT_TRUE(has(msg, "0.500,0.500")) << msg;

  // IsaacLab's breadth-first order against the checkpoint's leg-by-leg order.
  msg = test::errorOf([&] {
    gp::loadPolicy(policyFile("contra_order", ckpt, "joint_order: [" + joined(rc.joint_order) + "]\n"), rc);
  });
  EXPECT_TRUE(has(msg, "contra_order.yaml")) << msg;
  EXPECT_TRUE(has(msg, "joint_order")) << msg;
  EXPECT_TRUE(has(msg, "[LF_HAA, LH_HAA, RF_HAA")) << msg;
  EXPECT_TRUE(has(msg, "'joint_names'")) << msg;
  EXPECT_TRUE(has(msg, "LF_HAA,LF_HFE,LF_KFE")) << msg;

  msg = test::errorOf([&] { gp::loadPolicy(policyFile("contra_kp", ckpt, "actuator: {type: implicit_pd, kp: 150}\n"), rc); });
  EXPECT_TRUE(has(msg, "contra_kp.yaml")) << msg;
  EXPECT_TRUE(has(msg, "actuator.kp")) << msg;
  EXPECT_TRUE(has(msg, "says 150")) << msg;
  EXPECT_TRUE(has(msg, "'joint_stiffness'")) << msg;
  EXPECT_TRUE(has(msg, "300.000")) << msg;

  // A default pose other than robot.yaml's: the observation and the offset would be wrong.
  std::vector<double> pose;
  for (const auto& j : kLegByLeg) pose.push_back(j == "LF_HFE" ? 0.5 : kDefaultPose.at(j));
  const auto other_pose = checkpointWith("mjlab_pose", with(mjlabProps(), "default_joint_pos", csv3(pose)));
  msg = test::errorOf([&] { gp::loadPolicy(policyFile("contra_pose", other_pose), rc); });
  EXPECT_TRUE(has(msg, "robot.yaml")) << msg;
  EXPECT_TRUE(has(msg, "default_joint_pos")) << msg;
  EXPECT_TRUE(has(msg, "mjlab_pose.onnx")) << msg;
  EXPECT_TRUE(has(msg, "LF_HFE 0.4 against 0.500")) << msg;
}

TEST(CheckpointMetadata, MetadataThatDoesNotParseIsRefusedNamingFileAndKey) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const robot::RobotConfig rc = projectRobot();
  struct Case {
    std::string name, key, value, problem;
  };
  const std::vector<Case> cases = {
      {"bad_count", "default_joint_pos", "0.000,0.400,-0.800", "3 values for the 12 joints"},
      {"bad_number", "joint_stiffness", "300.000,abc,300.000,300.000,300.000,300.000,300.000,300.000,300.000,"
                                        "300.000,300.000,300.000",
       "entry 2 'abc' is not a number"},
      {"bad_nan", "action_scale", "nan", "not a finite number"},
      {"bad_empty", "joint_damping", "10.000,,10.000", "entry 2 is empty"},
      {"bad_scale_count", "action_scale", "0.5,0.5", "2 values: expected 1 or one per joint"},
      {"bad_name_twice", "joint_names", "LF_HAA,LF_HAA,LF_KFE,LH_HAA,LH_HFE,LH_KFE,RF_HAA,RF_HFE,RF_KFE,RH_HAA,"
                                        "RH_HFE,RH_KFE",
       "joint 'LF_HAA' is named twice"},
  };
  for (const auto& c : cases) {
    const auto ckpt = checkpointWith(c.name, with(mjlabProps(), c.key, c.value));
    const std::string msg = test::errorOf([&] { gp::loadPolicy(policyFile(c.name, ckpt), rc); });
    EXPECT_TRUE(has(msg, c.name + ".onnx")) << c.name << ": " << msg;
    EXPECT_TRUE(has(msg, "ONNX metadata '" + c.key + "'")) << c.name << ": " << msg;
    EXPECT_TRUE(has(msg, c.problem)) << c.name << ": " << msg;
  }
  Props twice = mjlabProps();
  twice.emplace_back("action_scale", "0.25");
  const std::string msg =
      test::errorOf([&] { gp::loadPolicy(policyFile("bad_twice", checkpointWith("bad_twice", twice)), rc); });
  EXPECT_TRUE(has(msg, "bad_twice.onnx: ONNX metadata 'action_scale': the key is given twice")) << msg;
}

TEST(CheckpointMetadata, PerJointGainsThatDifferAreRefusedRatherThanAveraged) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  std::vector<double> kp(12, 300.0);
  kp[5] = 150.0;
  const auto ckpt = checkpointWith("mjlab_kp_per_joint", with(mjlabProps(), "joint_stiffness", csv3(kp)));
  const std::string msg = test::errorOf([&] { gp::loadPolicy(policyFile("kp_per_joint", ckpt), projectRobot()); });
  EXPECT_TRUE(has(msg, "mjlab_kp_per_joint.onnx: ONNX metadata 'joint_stiffness': per-joint gains differ")) << msg;
  EXPECT_TRUE(has(msg, "150.000")) << msg;
}

TEST(CheckpointMetadata, ANumberAgreesWithWhatRoundsToItAtThePrecisionItWasWritten) {
  // mjlab's default export writes 3 decimals: "0.075" stands for the 0.0745 it was trained with.
  const auto m = gp::parseCheckpointMetadata("x.onnx", {{"action_scale", "0.075"}, {"joint_stiffness", "300"},
                                                        {"joint_damping", "2.5e-1"}});
  ASSERT_EQ(m.action_scale.size(), 1u);
  EXPECT_TRUE(m.action_scale[0].agrees(0.0745));
  EXPECT_TRUE(m.action_scale[0].agrees(0.0754));
  EXPECT_FALSE(m.action_scale[0].agrees(0.0756));
  EXPECT_FALSE(m.action_scale[0].agrees(0.076));
  EXPECT_TRUE(m.joint_stiffness[0].agrees(300.0));
  EXPECT_FALSE(m.joint_stiffness[0].agrees(301.0));
  EXPECT_EQ(m.joint_damping[0].decimals, 2);
  EXPECT_TRUE(m.joint_damping[0].agrees(0.25));
  EXPECT_FALSE(m.joint_damping[0].agrees(0.26));
}

// Python writes 0.5 as "0.5" but 1e-05 with an exponent and no dot; "5e-1" is as precise as "0.5".
TEST(CheckpointMetadata, AnExponentWithoutADotSetsThePrecisionToo) {
  const auto m = gp::parseCheckpointMetadata("x.onnx", {{"action_scale", "5e-1"}, {"joint_damping", "1e-05"},
                                                        {"joint_stiffness", "3E2"}});
  ASSERT_EQ(m.action_scale.size(), 1u);
  EXPECT_EQ(m.action_scale[0].decimals, 1);
  EXPECT_TRUE(m.action_scale[0].agrees(0.54));
  EXPECT_FALSE(m.action_scale[0].agrees(0.56));
  EXPECT_FALSE(m.action_scale[0].agrees(0.9));  // within +-0.5 of 0.5: it passed as agreeing before
  EXPECT_EQ(m.joint_damping[0].decimals, 5);
  EXPECT_TRUE(m.joint_damping[0].agrees(0.000014));
  EXPECT_FALSE(m.joint_damping[0].agrees(0.000016));
  EXPECT_FALSE(m.joint_damping[0].agrees(0.3));
  // A positive exponent writes no decimal: the units digit is the precision, as for "300".
  EXPECT_EQ(m.joint_stiffness[0].decimals, 0);
  EXPECT_TRUE(m.joint_stiffness[0].agrees(300.4));
  EXPECT_FALSE(m.joint_stiffness[0].agrees(301.0));
}

// Found while writing fuzz_onnx (tests/fuzz_regressions/onnx/exponent_int_min.onnx): the exponent
// went through atoi and "1 - INT_MIN" overflowed (UBSan: signed integer overflow).
TEST(CheckpointMetadata, AnExponentOfAnyLengthGivesAFinitePrecision) {
  const auto m = gp::parseCheckpointMetadata(
      "x.onnx", {{"default_joint_pos", "0.0e-2147483648, 0.0e-99999999999999999999"}});
  ASSERT_EQ(m.default_joint_pos.size(), 2u);
  // 0 written with more decimals than a double has digits: it agrees with 0 only.
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(m.default_joint_pos[i].value, 0.0);
    EXPECT_GT(m.default_joint_pos[i].decimals, 800);
    EXPECT_TRUE(m.default_joint_pos[i].agrees(0.0));
    EXPECT_FALSE(m.default_joint_pos[i].agrees(1e-300));
  }
  // "5.0e+2147483648" is infinite: refused as before, not a wrapped exponent.
  EXPECT_THROW(gp::parseCheckpointMetadata("x.onnx", {{"action_scale", "5.0e+2147483648"}}), gecco::Error);
}

TEST(CheckpointMetadata, TheShippedCheckpointsCarryNoneAndLoadUnchanged) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const gp::LoadedPolicy lp =
      gp::loadPolicy(sourceFile("policies/isaaclab_anymal_c_flat.yaml"), projectRobot());
  EXPECT_TRUE(lp.metadata.empty());
  EXPECT_TRUE(lp.from_metadata.empty());
  EXPECT_EQ(lp.actuator.type, "lstm");
  EXPECT_TRUE(gp::inspectOnnx(kMjw).metadata.empty());
}
