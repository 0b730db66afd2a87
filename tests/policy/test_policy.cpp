// Policy files, ONNX inference, observation layouts and action maps.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gecco/core/error.hpp"
#include "gecco/policy/onnx_policy.hpp"
#include "gecco/policy/policy.hpp"
#include "policy_test_support.hpp"
#include "support/errors.hpp"
#include "support/shared_data.hpp"

namespace gp = gecco::policy;
using namespace gecco;
using gp::testing::anymalConfig;
using gp::testing::outDir;
using gp::testing::sourceFile;

namespace {

const std::filesystem::path kFlatPolicy = sourceFile("policies/isaaclab_anymal_c_flat.yaml");

nlohmann::json referenceIo() {
  std::ifstream in(std::filesystem::path(GECCO_SHARED_DIR) /
                   "checkpoints/isaaclab_anymal_c_flat/reference_io.json");
  return nlohmann::json::parse(in);
}

/// A policy file next to the test outputs, with the layouts of the source tree.
std::filesystem::path writePolicyFile(const std::string& name, const std::string& body) {
  const auto p = outDir() / (name + ".yaml");
  // `command` is required; the error cases here are about other keys.
  gp::testing::writeText(p, body.find("command:") == std::string::npos ? body + "command: velocity\n" : body);
  return p;
}

std::string layoutPath(const std::string& name) {
  return sourceFile("policies/layouts/" + name + ".yaml").string();
}

}  // namespace

TEST(PolicyFile, ShippedFlatPolicyReproducesReferenceIoThroughTheHarnessPath) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const auto robot = anymalConfig();
  gp::LoadedPolicy lp = gp::loadPolicy(kFlatPolicy, robot);
  ASSERT_EQ(lp.policy->inputSize(), 48);
  ASSERT_EQ(lp.policy->outputSize(), 12);
  const auto ref = referenceIo();
  const auto& cases = ref.at("cases");
  ASSERT_GE(cases.size(), 6u);
  // One row at a time and all cases in one batch: both must match the TorchScript reference.
  MatX all(cases.size(), 48);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto obs = cases[c].at("obs").get<std::vector<double>>();
    ASSERT_EQ(obs.size(), 48u);
    for (int j = 0; j < 48; ++j) all(c, j) = obs[j];
  }
  MatX batched;
  lp.policy->act(all, batched);
  ASSERT_EQ(batched.rows(), static_cast<Eigen::Index>(cases.size()));
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto want = cases[c].at("actions").get<std::vector<double>>();
    MatX one;
    lp.policy->act(all.row(c), one);
    for (int j = 0; j < 12; ++j) {
      EXPECT_NEAR(one(0, j), want[j], 1e-5) << cases[c].at("name") << " action " << j;
      EXPECT_NEAR(batched(c, j), want[j], 1e-5) << cases[c].at("name") << " action " << j;
    }
  }
  // The checkpoint declares a dynamic batch: one forward per call.
  auto* onnx = dynamic_cast<gp::OnnxPolicy*>(lp.policy.get());
  ASSERT_NE(onnx, nullptr);
  EXPECT_TRUE(onnx->batched());
  EXPECT_EQ(onnx->graph().input_name, "obs");
  EXPECT_EQ(onnx->graph().output_name, "actions");
}

TEST(PolicyFile, ShippedFlatPolicyMapsActionsToDefaultPlusHalfAction) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const auto robot = anymalConfig();
  gp::LoadedPolicy lp = gp::loadPolicy(kFlatPolicy, robot);
  EXPECT_EQ(lp.spec.command, gp::CommandKind::Velocity);
  EXPECT_EQ(lp.actuator.type, "lstm");
  VecX a(12), q(12);
  for (int i = 0; i < 12; ++i) a[i] = 0.1 * (i + 1);
  lp.action_map.apply(a, q);
  for (int i = 0; i < 12; ++i) EXPECT_DOUBLE_EQ(q[i], robot.default_joint_pos[i] + 0.05 * (i + 1));
}

TEST(PolicyFile, ClonesRunIndependentlyAndAgree) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  gp::LoadedPolicy lp = gp::loadPolicy(kFlatPolicy, anymalConfig());
  auto other = lp.policy->clone();
  // Interleaved, with different inputs and batch sizes: a clone that shared the network's buffers
  // or blob shapes with its source would hand one its neighbour's rows or a stale shape.
  MatX obs_a = MatX::Constant(3, 48, 0.2), obs_b(5, 48), a_first, b_out, a_again;
  Rng rng(11);
  for (Eigen::Index i = 0; i < obs_b.size(); ++i) obs_b.data()[i] = rng.uniform(-1, 1);
  lp.policy->act(obs_a, a_first);
  other->act(obs_b, b_out);
  lp.policy->act(obs_a, a_again);
  // The uninterleaved reference: a separately loaded policy given each input alone.
  gp::LoadedPolicy ref = gp::loadPolicy(kFlatPolicy, anymalConfig());
  MatX ref_a, ref_b;
  ref.policy->act(obs_a, ref_a);
  ref.policy->clone()->act(obs_b, ref_b);
  ASSERT_EQ(a_first.rows(), 3);
  ASSERT_EQ(b_out.rows(), 5);
  EXPECT_EQ(a_first, ref_a);
  EXPECT_EQ(a_again, ref_a);
  EXPECT_EQ(b_out, ref_b);
  EXPECT_GT((b_out.topRows(3) - a_first).cwiseAbs().maxCoeff(), 1e-3);  // the inputs did differ
}

TEST(PolicyFile, CheckpointOverrideReplacesThePath) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  gp::LoadOptions opt;
  opt.checkpoint = outDir() / "does_not_exist.onnx";
  const std::string msg = test::errorOf([&] { gp::loadPolicy(kFlatPolicy, anymalConfig(), opt); });
  EXPECT_NE(msg.find("does_not_exist.onnx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("checkpoint not found"), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------------
// ONNX: static and dynamic batches

TEST(OnnxPolicy, StaticBatchOneExportIsEvaluatedRowByRowWithTheSameResults) {
  const auto mlp = gp::testing::randomMlp({10, 16, 16, 3}, false, 7);
  const auto stat = outDir() / "static_b1.onnx";
  const auto dyn = outDir() / "dynamic.onnx";
  gp::testing::writeOnnx(mlp, stat, 11, 1);
  gp::testing::writeOnnx(mlp, dyn, 11, 0);
  auto ps = gp::OnnxPolicy::load(stat, 10, 3);
  auto pd = gp::OnnxPolicy::load(dyn, 10, 3);
  EXPECT_FALSE(ps->batched());
  EXPECT_EQ(ps->maxBatch(), 1);
  EXPECT_TRUE(pd->batched());
  EXPECT_GT(pd->maxBatch(), 1);
  Rng rng(3);
  MatX obs(5, 10);
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = rng.uniform(-1, 1);
  MatX as, ad;
  ps->act(obs, as);
  pd->act(obs, ad);
  ASSERT_EQ(as.rows(), 5);
  for (int r = 0; r < 5; ++r) {
    const VecX want = gp::testing::forward(mlp, obs.row(r).transpose());
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(as(r, j), want[j], 1e-5);
      EXPECT_NEAR(ad(r, j), want[j], 1e-5);
    }
  }
}

TEST(OnnxPolicy, LibraryWriterProducesNetworksOpenCvEvaluatesLikeEigen) {
  const auto mlp = gp::testing::randomMlp({6, 8, 4}, true, 11);
  gp::MlpWeights w{mlp.W, mlp.b, "mish"};
  for (long long opset : {11, 13, 17}) {
    const auto f = outDir() / ("writer_mish_" + std::to_string(opset) + ".onnx");
    gp::OnnxExportOptions o;
    o.opset = opset;
    gp::writeMlpOnnx(w, f, o);
    auto p = gp::OnnxPolicy::load(f, 6, 4);
    EXPECT_EQ(p->graph().opset, opset);
    MatX obs = MatX::Constant(1, 6, 0.7), a;
    p->act(obs, a);
    const VecX want = gp::testing::forward(mlp, obs.row(0).transpose());
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(a(0, j), want[j], 1e-5) << "opset " << opset;
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input: one clear error, no crash

TEST(PolicyErrors, MissingCheckpointNamesTheFile) {
  const auto f = writePolicyFile("missing_ckpt", "kind: onnx\ncheckpoint: nowhere/missing.onnx\nlayout: " +
                                                     layoutPath("isaaclab_velocity_flat_48") + "\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicy(f, anymalConfig()); });
  EXPECT_NE(msg.find("missing.onnx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

// A policy file copied out of policies/ keeps `layout: layouts/...`, relative to its old folder:
// the error names the copy, the line and the key, not only a path that is nowhere.
TEST(PolicyErrors, AMissingLayoutNamesThePolicyFileLineAndKey) {
  // The checkpoint only has to exist: the spec is refused at its layout before the network is read.
  const std::filesystem::path ckpt = outDir() / "copied_out_checkpoint.onnx";
  std::ofstream(ckpt) << "not read";
  const auto f = writePolicyFile("copied_out", "kind: onnx\ncheckpoint: " + ckpt.string() +
                                                   "\nlayout: layouts/isaaclab_velocity_flat_48.yaml\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicySpec(f); });
  EXPECT_NE(msg.find(f.string() + ":3: key 'layout'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("observation layout not found"), std::string::npos) << msg;
  EXPECT_NE(msg.find("relative to the folder of " + f.string()), std::string::npos) << msg;
}

TEST(PolicyErrors, AnUnknownKindSuggestsTheClosestKnownOne) {
  const auto f = writePolicyFile("typo_kind", "kind: onxx\nlayout: " + layoutPath("isaaclab_velocity_flat_48") + "\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicySpec(f); });
  EXPECT_NE(msg.find("did you mean 'onnx'?"), std::string::npos) << msg;
}

TEST(PolicyErrors, AFileThatIsNotOnnxIsRefused) {
  const auto bogus = outDir() / "not_a_model.onnx";
  gp::testing::writeText(bogus, "this is a text file, not a protobuf\n");
  const auto f = writePolicyFile("not_onnx", "kind: onnx\ncheckpoint: not_a_model.onnx\nlayout: " +
                                                 layoutPath("isaaclab_velocity_flat_48") + "\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicy(f, anymalConfig()); });
  EXPECT_NE(msg.find("not an ONNX model"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not_a_model.onnx"), std::string::npos) << msg;
}

// Found reading the graph checks while writing fuzz_onnx (tests/fuzz_regressions/onnx): a digit
// string beyond int in a dimension made std::stoi / std::stoll throw out_of_range, a message
// without the file.
TEST(PolicyErrors, ADimensionBeyondIntIsRefusedNamingTheFileAndTheTensor) {
  const auto file = outDir() / "huge_dim.onnx";
  auto rewrite = [&](const std::function<void(onnx::GraphProto&)>& edit) {
    gp::testing::writeOnnx(gp::testing::randomMlp({4, 3}, false, 7), file);
    onnx::ModelProto m;
    {
      std::ifstream in(file, std::ios::binary);
      ASSERT_TRUE(m.ParseFromIstream(&in));
    }
    edit(*m.mutable_graph());
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    ASSERT_TRUE(m.SerializeToOstream(&out));
  };
  auto dims = [](onnx::ValueInfoProto* v) { return v->mutable_type()->mutable_tensor_type()->mutable_shape(); };

  rewrite([&](onnx::GraphProto& g) { dims(g.mutable_input(0))->mutable_dim(1)->set_dim_value(99999999999LL); });
  std::string msg = test::errorOf([&] { gp::inspectOnnx(file); });
  EXPECT_NE(msg.find("huge_dim.onnx: the ONNX graph's input 'obs' declares 99999999999 values"), std::string::npos)
      << msg;

  rewrite([&](onnx::GraphProto& g) { dims(g.mutable_output(0))->mutable_dim(1)->set_dim_param("4294967296"); });
  msg = test::errorOf([&] { gp::inspectOnnx(file); });
  EXPECT_NE(msg.find("output 'actions' declares 4294967296 values"), std::string::npos) << msg;

  // A batch beyond int64 is still a fixed batch (not dynamic), and the sizes still read.
  rewrite([&](onnx::GraphProto& g) { dims(g.mutable_input(0))->mutable_dim(0)->set_dim_param("99999999999999999999"); });
  const gp::OnnxGraphInfo info = gp::inspectOnnx(file);
  EXPECT_FALSE(info.dynamic_batch);
  EXPECT_EQ(info.input_size, 4);
  EXPECT_EQ(info.output_size, 3);
}

TEST(PolicyErrors, WrongInputSizeSaysBothNumbers) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const auto f = writePolicyFile(
      "wrong_inputs", "kind: onnx\ncheckpoint: " + std::string(GECCO_SHARED_DIR) +
                          "/checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx\nlayout: " +
                          layoutPath("gecco_actor_77") + "\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicy(f, anymalConfig()); });
  EXPECT_NE(msg.find("48"), std::string::npos) << msg;
  EXPECT_NE(msg.find("77"), std::string::npos) << msg;
}

TEST(PolicyErrors, WrongOutputSizeSaysBothNumbers) {
  const auto net = outDir() / "ten_outputs.onnx";
  gp::testing::writeOnnx(gp::testing::randomMlp({48, 8, 10}, false, 5), net);
  const auto f = writePolicyFile("wrong_outputs", "kind: onnx\ncheckpoint: ten_outputs.onnx\nlayout: " +
                                                      layoutPath("isaaclab_velocity_flat_48") + "\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicy(f, anymalConfig()); });
  EXPECT_NE(msg.find("returns 10"), std::string::npos) << msg;
  EXPECT_NE(msg.find("12"), std::string::npos) << msg;
}

TEST(PolicyErrors, UnknownTermInALayoutNamesFileLineAndKey) {
  const auto layout = outDir() / "bad_layout.yaml";
  gp::testing::writeText(layout,
                         "name: bad\nterms:\n  - {name: base_lin_vel, size: 3}\n"
                         "  - {name: base_lin_acc, size: 3}\n");
  try {
    gp::loadObservationLayout(layout);
    FAIL() << "no error";
  } catch (const gecco::ConfigError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key(), "terms[1].name");
    EXPECT_NE(std::string(e.what()).find("bad_layout.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("base_lin_acc"), std::string::npos);
  }
}

TEST(PolicyErrors, JointOrderNamingAnUnknownJointIsRefused) {
  const auto robot = anymalConfig();
  std::string order = "[LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE, LF_KFE, LH_KFE, RF_KFE, XX_KNEE]";
  const auto f = writePolicyFile("bad_joints", "kind: test_constant\nlayout: " +
                                                   layoutPath("isaaclab_velocity_flat_48") +
                                                   "\njoint_order: " + order + "\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicy(f, robot); });
  EXPECT_NE(msg.find("XX_KNEE"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad_joints.yaml"), std::string::npos) << msg;
}

TEST(PolicyErrors, UnknownKeysAndKindsAreConfigErrors) {
  const auto f1 = writePolicyFile("bad_key", "kind: onnx\nchekpoint: x.onnx\nlayout: x.yaml\n");
  const std::string m1 = test::errorOf([&] { gp::loadPolicySpec(f1); });
  EXPECT_NE(m1.find("chekpoint"), std::string::npos) << m1;
  const auto f2 = writePolicyFile("bad_kind", "kind: tensorflow\nlayout: x.yaml\n");
  const std::string m2 = test::errorOf([&] { gp::loadPolicySpec(f2); });
  EXPECT_NE(m2.find("tensorflow"), std::string::npos) << m2;
}

TEST(PolicyErrors, LayoutSizeThatDisagreesWithTheRobotIsRefused) {
  const auto layout = outDir() / "short_joints.yaml";
  gp::testing::writeText(layout, "terms:\n  - {name: joint_pos_rel, size: 11}\n");
  const auto spec = gp::loadObservationLayout(layout);
  try {
    gp::ObservationBuilder b(spec, anymalConfig());
    FAIL() << "no error";
  } catch (const gecco::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("12"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Invalid actions and registered kinds

TEST(PolicyKinds, TestConstantKindReturnsNanOnChosenRowsAndAllFiniteFlagsThem) {
  const auto f = writePolicyFile("nan_rows", "kind: test_constant\nlayout: " +
                                                 layoutPath("isaaclab_velocity_flat_48") +
                                                 "\nparams: {value: 0.25, nan_rows: [1], inf_rows: [3]}\n");
  auto lp = gp::loadPolicy(f, anymalConfig());
  MatX obs = MatX::Zero(4, 48), a;
  lp.policy->act(obs, a);
  const auto ok = gp::finiteRows(a);
  EXPECT_EQ(ok, (std::vector<bool>{true, false, true, false}));
  EXPECT_TRUE(gp::allFinite(a.row(0)));
  EXPECT_DOUBLE_EQ(a(2, 5), 0.25);
}

TEST(PolicyKinds, RegisteredKindIsCreatedFromItsPolicyFile) {
  struct Echo : gp::Policy {
    int n;
    explicit Echo(int n_) : n(n_) {}
    int inputSize() const override { return n; }
    int outputSize() const override { return 12; }
    int maxBatch() const override { return 4; }
    void act(const MatX& obs, MatX& a) override { a = obs.leftCols(12); }
    std::unique_ptr<gp::Policy> clone() const override { return std::make_unique<Echo>(*this); }
    std::string describe() const override { return "echo"; }
  };
  gp::registerPolicyKind("echo_test", [](const robot::Robot&, const gp::LoadedPolicy& lp) {
    const gp::PolicySpec& s = lp.spec;
    if (s.params) s.params->allowKeys({"gain"});
    return std::unique_ptr<gp::Policy>(std::make_unique<Echo>(s.layout.size()));
  });
  EXPECT_TRUE(gp::hasPolicyKind("echo_test"));
  EXPECT_THROW(gp::registerPolicyKind("onnx", nullptr), gecco::Error);
  const auto f = writePolicyFile("echo", "kind: echo_test\ncommand: contact_plan\nlayout: " +
                                             layoutPath("gecco_actor_77") + "\nparams: {gain: 2}\n");
  auto lp = gp::loadPolicy(f, anymalConfig());
  EXPECT_EQ(lp.policy->describe(), "echo");
  EXPECT_EQ(lp.spec.command, gp::CommandKind::ContactPlan);
  const auto bad = writePolicyFile("echo_bad", "kind: echo_test\nlayout: " + layoutPath("gecco_actor_77") +
                                                   "\nparams: {gian: 2}\n");
  EXPECT_THROW(gp::loadPolicy(bad, anymalConfig()), gecco::ConfigError);
}

// ---------------------------------------------------------------------------------------------
// Action maps

TEST(ActionMap, ReordersByNameScalesOffsetsAndClipsTheRawAction) {
  const auto robot = anymalConfig();
  // A checkpoint listing joints leg by leg (URDF order).
  const std::vector<std::string> ckpt = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                         "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  const auto map = gp::mapByName(ckpt, robot.joint_order, "test");
  // LF_HFE is robot index 4, RH_KFE robot index 11.
  EXPECT_EQ(map[1], 4);
  EXPECT_EQ(map[11], 11);
  EXPECT_EQ(map[6], 1);
  VecX offset(12);
  for (int i = 0; i < 12; ++i) offset[i] = robot.default_joint_pos[map[i]];
  gp::ActionMap am(VecX::Constant(12, 0.5), offset, map, -1.0, 1.0);
  VecX a = VecX::Zero(12), q(12);
  a[1] = 0.2;   // LF_HFE
  a[6] = 3.0;   // LH_HAA, clipped to 1
  a[8] = -0.4;  // LH_KFE
  am.apply(a, q);
  EXPECT_DOUBLE_EQ(q[4], 0.4 + 0.1);
  EXPECT_DOUBLE_EQ(q[1], 0.0 + 0.5);
  EXPECT_DOUBLE_EQ(q[9], 0.8 - 0.2);
  EXPECT_DOUBLE_EQ(q[0], 0.0);
  EXPECT_DOUBLE_EQ(q[10], -0.8);
  EXPECT_THROW(gp::mapByName({"LF_HAA"}, robot.joint_order, "short"), gecco::Error);
  EXPECT_THROW(gp::mapByName(std::vector<std::string>(12, "LF_HAA"), robot.joint_order, "dup"),
               gecco::Error);
}

// ---------------------------------------------------------------------------------------------
// The command line

namespace {

int runCli(const std::string& args, std::string* out) {
  const std::string cmd = "GECCO_SHARED_DIR='" + std::string(GECCO_SHARED_DIR) + "' '" +
                          std::string(GECCO_BENCH_EXE) + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  out->clear();
  while (std::fgets(buf, sizeof buf, p)) *out += buf;
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST(PolicyCli, CheckComparesTheShippedPolicyWithItsReferenceIo) {
  GECCO_REQUIRE_SHARED();
  std::string out;
  const int rc = runCli("policy check '" + kFlatPolicy.string() + "'", &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("OK: 6 reference cases"), std::string::npos) << out;
}

// A check that compared nothing is no pass: a CI step running it must not go green.
TEST(PolicyCli, CheckWithNothingToCompareExitsNonZero) {
  std::string out;
  const int rc = runCli("policy check '" + std::string(GECCO_SOURCE_DIR) + "/policies/contact_ref.yaml'", &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("NOT CHECKED"), std::string::npos) << out;
}

// The observation `policy check` runs is the reset observation `policy contract` lists: with
// IsaacLab's rough layout every height-scan ray reads the base's spawn height over flat ground less
// the layout's 0.5 m offset, 0.6 - 0.5 = 0.1 (robot.yaml's 0.6 m; a robot standing at its nominal
// 0.549 m would read 0.049), and the gravity term is straight down.
TEST(PolicyCli, CheckRunsTheObservationAtResetOnFlatGround) {
  const auto f = writePolicyFile("check_rough", "kind: test_constant\nlayout: " + layoutPath("isaaclab_velocity_rough_235") + "\n");
  std::string out;
  EXPECT_EQ(runCli("policy check '" + f.string() + "'", &out), 1) << out;  // no reference: NOT CHECKED
  const auto at = out.find("observation (235):");
  ASSERT_NE(at, std::string::npos) << out;
  std::istringstream in(out.substr(at + std::string("observation (235):").size()));
  std::vector<double> v(235);
  for (double& x : v) ASSERT_TRUE(in >> x) << out;
  EXPECT_NEAR(v[6], 0.0, 1e-9);
  EXPECT_NEAR(v[7], 0.0, 1e-9);
  EXPECT_NEAR(v[8], -1.0, 1e-9);
  for (int k = 48; k < 235; ++k) EXPECT_NEAR(v[static_cast<std::size_t>(k)], 0.1, 1e-4) << "ray " << k - 48;
}

TEST(PolicyCli, InfoPrintsIndexRangesAndTheJointMapping) {
  GECCO_REQUIRE_SHARED();
  std::string out;
  const int rc = runCli("policy info '" + kFlatPolicy.string() + "'", &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("[ 36,  48) last_action"), std::string::npos) << out;
  EXPECT_NE(out.find("action  5 LH_HFE   -> robot joint  5 LH_HFE"), std::string::npos) << out;
  EXPECT_NE(out.find("checked sizes: 48 observation values -> 12 actions"), std::string::npos) << out;
}

TEST(PolicyCli, BadPolicyFileExitsWithOneClearMessage) {
  const auto f = writePolicyFile("cli_bad", "kind: onnx\ncheckpoint: nowhere.onnx\nlayout: " +
                                                layoutPath("isaaclab_velocity_flat_48") + "\n");
  std::string out;
  const int rc = runCli("policy check '" + f.string() + "'", &out);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("nowhere.onnx: checkpoint not found"), std::string::npos) << out;
}

TEST(PolicyCli, WalkReportsAcceptanceAndExitsNonZeroWhenNotAccepted) {
  GECCO_REQUIRE_SHARED();
  std::string out;
  EXPECT_EQ(runCli("policy walk '" + kFlatPolicy.string() + "' --seconds 10", &out), 0) << out;
  EXPECT_NE(out.find("ACCEPTED"), std::string::npos) << out;
  // IsaacLab's DC motor (Kp 40, Kd 5) lets this policy kneel (bullet_pitfalls.md): exit 1.
  EXPECT_EQ(runCli("policy walk '" + kFlatPolicy.string() + "' --actuator dc_motor --kp 40 --kd 5", &out), 1)
      << out;
  EXPECT_NE(out.find("NOT ACCEPTED"), std::string::npos) << out;
}

// The --mujoco-* flags measure documented alternatives to MuJoCo's defaults (docs/results.md): they
// must reach the world (its recorded parameter line says so) and be refused where they mean nothing.
TEST(PolicyCli, WalkTakesMujocoOptionsOnlyWithTheMujocoEngine) {
  GECCO_REQUIRE_SHARED();
  std::string out;
  EXPECT_EQ(runCli("policy walk '" + kFlatPolicy.string() + "' --seconds 0.1 --mujoco-cone elliptic", &out), 2) << out;
  EXPECT_NE(out.find("--mujoco-* options need --engine mujoco"), std::string::npos) << out;
  EXPECT_EQ(runCli("policy walk '" + kFlatPolicy.string() + "' --seconds 0.1 --engine mujoco --mujoco-cone round", &out),
            2) << out;
  EXPECT_NE(out.find("--mujoco-cone round: unknown"), std::string::npos) << out;
  runCli("policy walk '" + kFlatPolicy.string() + "' --seconds 0.1 --engine mujoco --mujoco-integrator implicit "
         "--mujoco-cone elliptic --mujoco-impratio 100 --mujoco-iterations 20 --mujoco-tolerance 1e-06 "
         "--mujoco-solref-timeconst 0.01 --mujoco-noslip 3", &out);
  for (const char* part : {"integrator=implicit", "cone=elliptic", "iterations=20 tolerance=1e-06",
                           "noslip_iterations=3", "impratio=100", "solref=0.01,1"})
    EXPECT_NE(out.find(part), std::string::npos) << part << "\n" << out;
  runCli("policy walk '" + kFlatPolicy.string() + "' --seconds 0.1 --engine mujoco", &out);
  for (const char* part : {"integrator=euler", "cone=pyramidal", "iterations=100", "impratio=1 ", "solref=0.02,1"})
    EXPECT_NE(out.find(part), std::string::npos) << part << "\n" << out;
}

TEST(PolicyCli, ContractPrintsRatesJointMapAndTheResetObservation) {
  GECCO_REQUIRE_SHARED();
  std::string out;
  ASSERT_EQ(runCli("policy contract '" + kFlatPolicy.string() + "'", &out), 0) << out;
  EXPECT_NE(out.find("physics dt 0.005 s x decimation 4 = policy step 0.02 s (50 Hz)"), std::string::npos) << out;
  EXPECT_NE(out.find("observation, 48 values"), std::string::npos) << out;
  EXPECT_NE(out.find("[  6,   9) projected_gravity"), std::string::npos) << out;
  EXPECT_NE(out.find("LH_HAA     ->   1 LH_HAA"), std::string::npos) << out;
  EXPECT_NE(out.find("checkpoint metadata: none"), std::string::npos) << out;
}

TEST(PolicyCli, WalkTakesAHeightScanLayoutAndMetadataThatDoesNotParseExitsNonZero) {
  GECCO_REQUIRE_SHARED();
  const auto f = writePolicyFile("cli_rough_walk", "kind: test_constant\nlayout: " +
                                                       layoutPath("isaaclab_velocity_rough_235") + "\n");
  std::string out;
  // Zero actions stand still: not accepted (exit 1), but walked, with the scan on the flat ground.
  EXPECT_EQ(runCli("policy walk '" + f.string() + "' --seconds 1", &out), 1) << out;
  EXPECT_EQ(out.find("height scanner"), std::string::npos) << out;
  EXPECT_NE(out.find("NOT ACCEPTED"), std::string::npos) << out;

  // A checkpoint whose metadata does not parse: one message naming the file and the key, exit 2.
  onnx::ModelProto model;
  {
    std::ifstream in(std::filesystem::path(GECCO_SHARED_DIR) / "checkpoints/mjw_anymal_c_flat/mjw_anymal.onnx",
                     std::ios::binary);
    ASSERT_TRUE(model.ParseFromIstream(&in));
  }
  auto* e = model.add_metadata_props();
  e->set_key("default_joint_pos");
  e->set_value("0.0,zero,0.0");
  const auto ckpt = outDir() / "cli_bad_metadata.onnx";
  {
    std::ofstream o(ckpt, std::ios::binary);
    model.SerializeToOstream(&o);
  }
  const auto g = writePolicyFile("cli_bad_metadata", "kind: onnx\ncheckpoint: " + ckpt.string() + "\nlayout: " +
                                                         layoutPath("isaaclab_velocity_flat_48") + "\n");
  for (const char* sub : {"contract", "walk", "info"}) {
    EXPECT_EQ(runCli(std::string("policy ") + sub + " '" + g.string() + "'", &out), 2) << out;
    EXPECT_NE(out.find("cli_bad_metadata.onnx: ONNX metadata 'default_joint_pos': entry 2 'zero' is not a number"),
              std::string::npos)
        << out;
  }
}

// Gains the checkpoint's metadata supplies are what the drive runs with, and `policy info` says
// where they came from (it once named the policy file while printing the metadata's kp and kd).
TEST(PolicyCli, InfoNamesTheCheckpointMetadataWhenItSuppliesTheDrivesGains) {
  GECCO_REQUIRE_SHARED();
  onnx::ModelProto model;
  {
    std::ifstream in(std::filesystem::path(GECCO_SHARED_DIR) / "checkpoints/mjw_anymal_c_flat/mjw_anymal.onnx",
                     std::ios::binary);
    ASSERT_TRUE(model.ParseFromIstream(&in));
  }
  for (const char* key : {"joint_stiffness", "joint_damping"}) {
    auto* e = model.add_metadata_props();
    e->set_key(key);
    std::string v;
    for (int j = 0; j < 12; ++j) v += std::string(j ? "," : "") + (key[6] == 's' ? "123.000" : "4.000");
    e->set_value(v);
  }
  const auto ckpt = outDir() / "cli_gain_metadata.onnx";
  {
    std::ofstream o(ckpt, std::ios::binary);
    ASSERT_TRUE(model.SerializeToOstream(&o));
  }
  const auto f = writePolicyFile("cli_gain_metadata", "kind: onnx\ncheckpoint: " + ckpt.string() +
                                                          "\nlayout: " + layoutPath("isaaclab_velocity_flat_48") +
                                                          "\nactuator: {type: implicit_pd}\n");
  std::string out;
  ASSERT_EQ(runCli("policy info '" + f.string() + "'", &out), 0) << out;
  EXPECT_NE(out.find("actuator (checkpoint metadata over the policy file over robot.yaml): implicit_pd kp 123 kd 4"),
            std::string::npos)
      << out;
}

TEST(OnnxPolicy, BatchedResultsAreBitIdenticalToOneRowAtATime) {
  GECCO_REQUIRE_SHARED();
  // Trial results must not depend on how the runner batches environments.
  gp::testing::useSharedDir();
  const auto mish = outDir() / "bitwise_mish77.onnx";
  gp::testing::writeOnnx(gp::testing::randomMlp({77, 512, 256, 128, 12}, true, 99), mish);
  const std::vector<std::pair<std::filesystem::path, int>> nets = {
      {std::filesystem::path(GECCO_SHARED_DIR) / "checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx", 48},
      {mish, 77}};
  for (const auto& [file, n] : nets) {
    auto p = gp::OnnxPolicy::load(file, n, 12);
    ASSERT_TRUE(p->batched()) << file;
    for (int B : {3, 64, 512}) {
      Rng rng(static_cast<std::uint64_t>(B));
      MatX obs(B, n), all, one;
      for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = rng.uniform(-1, 1);
      p->act(obs, all);
      int differ = 0;
      for (int r = 0; r < B; ++r) {
        p->act(obs.row(r), one);
        for (int j = 0; j < 12; ++j) differ += one(0, j) != all(r, j);
      }
      EXPECT_EQ(differ, 0) << file << " batch " << B;
    }
  }
}

// A checkpoint of more than 256 MiB (a wrong file, a dataset saved as .onnx) is refused from its
// size, before a byte is read: the test file is sparse, so it costs no disk and no time.
TEST(PolicyErrors, ACheckpointBeyondTheSizeLimitIsRefusedBeforeItIsRead) {
  const std::filesystem::path big = outDir() / "huge_checkpoint.onnx";
  { std::ofstream(big) << "not read"; }
  const std::uintmax_t bytes = (256u << 20) + 1;
  std::filesystem::resize_file(big, bytes);
  for (const auto& load : std::vector<std::function<void()>>{[&] { gp::inspectOnnx(big); },
                                                              [&] { gp::OnnxPolicy::load(big, 48, 12); }}) {
    const std::string msg = test::errorOf(load);
    EXPECT_NE(msg.find(big.string() + ": the checkpoint is 268435457 bytes, more than the 256 MiB an ONNX policy may have"),
              std::string::npos)
        << msg;
  }
  // At the limit itself the size is no reason: the bytes are read and refused for what they are.
  std::filesystem::resize_file(big, bytes - 1);
  const std::string at = test::errorOf([&] { gp::inspectOnnx(big); });
  EXPECT_EQ(at.find("MiB an ONNX policy may have"), std::string::npos) << at;
  std::filesystem::remove(big);
}

// A checkpoint or layout path the system refuses (a 300-byte component) is "not found" at its key;
// the status call threw filesystem_error without the policy file or key (found by fuzz_policy).
TEST(PolicyErrors, APathTooLongForTheSystemIsNotFoundAtItsKey) {
  const std::string huge(300, 'y');
  const auto f = writePolicyFile("long_checkpoint", "kind: onnx\ncheckpoint: " + huge + ".onnx\nlayout: " +
                                                        layoutPath("isaaclab_velocity_flat_48") + "\n");
  const std::string msg = test::errorOf([&] { gp::loadPolicySpec(f); });
  EXPECT_NE(msg.find(f.string() + ":2: key 'checkpoint'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(huge + ".onnx: checkpoint not found"), std::string::npos) << msg;
}

namespace {

/// 1-based line of the first line of `file` that starts with `prefix` (0 if none).
int lineStarting(const std::filesystem::path& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (l.rfind(prefix, 0) == 0) return n;
  return 0;
}

/// The message loadPolicy throws for `policy_file` on `robot_yaml` ("" if it loads).
std::string policyOnRobotError(const std::string& policy_file, const std::string& robot_yaml) {
  gp::testing::useSharedDir();
  const auto robot = gecco::robot::loadRobotConfig(sourceFile(robot_yaml));
  try {
    gp::loadPolicy(sourceFile(policy_file), robot);
  } catch (const gecco::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PolicyFile, AGo2PolicyOnAnymalNamesBothFilesAndTheFirstForeignJoint) {
  const std::string e = policyOnRobotError("policies/isaaclab_go2_flat.yaml", "robots/anymal_c/robot.yaml");
  const int policy_line = lineStarting(sourceFile("policies/isaaclab_go2_flat.yaml"), "joint_order:");
  const int robot_line = lineStarting(sourceFile("robots/anymal_c/robot.yaml"), "joint_order:");
  ASSERT_GT(policy_line, 0);
  ASSERT_GT(robot_line, 0);
  EXPECT_NE(e.find("isaaclab_go2_flat.yaml:" + std::to_string(policy_line)), std::string::npos) << e;
  EXPECT_NE(e.find("anymal_c/robot.yaml:" + std::to_string(robot_line)), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'FL_hip_joint'"), std::string::npos) << e;  // go2.yaml's first physx joint
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one message, one line: " << e;
}

TEST(PolicyFile, AnAnymalPolicyOnTheGo2NamesBothFilesAndTheFirstForeignJoint) {
  const std::string e = policyOnRobotError("policies/mjw_anymal_c_flat.yaml", "robots/go2/robot.yaml");
  const int policy_line = lineStarting(sourceFile("policies/mjw_anymal_c_flat.yaml"), "joint_order:");
  const int robot_line = lineStarting(sourceFile("robots/go2/robot.yaml"), "joint_order:");
  EXPECT_NE(e.find("mjw_anymal_c_flat.yaml:" + std::to_string(policy_line)), std::string::npos) << e;
  EXPECT_NE(e.find("go2/robot.yaml:" + std::to_string(robot_line)), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'LF_HAA'"), std::string::npos) << e;
}

TEST(PolicyFile, APerJointEffortLimitIsReadByJointNameOnTheRobotsOrder) {
  // The policy file lists the Go2's joints leg by leg (MuJoCo Warp's order); its limits are named,
  // so they land on robot.yaml's order whatever the file's: calves 45.43, the rest 23.7.
  const auto robot = gecco::robot::loadRobotConfig(sourceFile("robots/go2/robot.yaml"));
  const auto f = writePolicyFile(
      "go2_effort", "kind: test_constant\nlayout: " + layoutPath("isaaclab_velocity_flat_48") +
                        "\nparams: {value: 0.0}\njoint_order: [FL_hip_joint, FL_thigh_joint, FL_calf_joint, FR_hip_joint, "
                        "FR_thigh_joint, FR_calf_joint, RL_hip_joint, RL_thigh_joint, RL_calf_joint, RR_hip_joint, "
                        "RR_thigh_joint, RR_calf_joint]\nactuator:\n  type: implicit_pd\n  kp: 50\n  kd: 1\n"
                        "  effort_limit: {'*_hip_joint': 23.7, '*_thigh_joint': 23.7, '*_calf_joint': 45.43}\n");
  const auto lp = gp::loadPolicy(f, robot);
  ASSERT_EQ(lp.actuator.effort_limits.size(), 12);
  for (int i = 0; i < 12; ++i)
    EXPECT_EQ(lp.actuator.effort_limits[i], robot.joint_order[i].find("calf") != std::string::npos ? 45.43 : 23.7)
        << robot.joint_order[i];
  const auto bad = writePolicyFile("go2_effort_bad", "kind: test_constant\nlayout: " + layoutPath("isaaclab_velocity_flat_48") +
                                                         "\nparams: {value: 0.0}\nactuator:\n  effort_limit: {LF_KFE: 80}\n");
  const std::string e = test::errorOf([&] { gp::loadPolicy(bad, robot); });
  EXPECT_NE(e.find("go2_effort_bad.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("effort_limit.LF_KFE"), std::string::npos) << e;
}
