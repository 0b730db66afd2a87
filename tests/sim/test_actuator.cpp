// Actuator models against hand-derived numbers and the shared LSTM reference sequences.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "gecco/core/config.hpp"
#include "gecco/core/error.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/actuator.hpp"
#include "support/shared_data.hpp"

using namespace gecco;
using namespace gecco::sim;

namespace {
const std::filesystem::path kLstmDir = std::filesystem::path(GECCO_SHARED_DIR) / "actuators/anydrive_v3_lstm";
}

// sat 120, effort 80, vlim 7.5 (ANYdrive 3 in IsaacLab). Bounds by hand:
//   upper = clip(120 (1 - qd/7.5), 0, 80), lower = clip(120 (-1 - qd/7.5), -80, 0).
TEST(DcMotorClip, AtRestTheEffortLimitBindsBothWays) {
  EXPECT_DOUBLE_EQ(dcMotorClip(100.0, 0.0, 120, 80, 7.5), 80.0);
  EXPECT_DOUBLE_EQ(dcMotorClip(-100.0, 0.0, 120, 80, 7.5), -80.0);
  EXPECT_DOUBLE_EQ(dcMotorClip(30.0, 0.0, 120, 80, 7.5), 30.0);
}

TEST(DcMotorClip, ForwardSpeedLowersTheDrivingBoundAlongTheCurve) {
  // qd = 3: upper = 120 (1 - 0.4) = 72; lower = 120 (-1.4) = -168 -> -80.
  EXPECT_NEAR(dcMotorClip(100.0, 3.0, 120, 80, 7.5), 72.0, 1e-12);
  EXPECT_NEAR(dcMotorClip(-100.0, 3.0, 120, 80, 7.5), -80.0, 1e-12);
  // qd = -6: upper = 120 (1.8) = 216 -> 80; lower = 120 (-1 + 0.8) = -24.
  EXPECT_NEAR(dcMotorClip(100.0, -6.0, 120, 80, 7.5), 80.0, 1e-12);
  EXPECT_NEAR(dcMotorClip(-100.0, -6.0, 120, 80, 7.5), -24.0, 1e-12);
}

TEST(DcMotorClip, AboveTheVelocityLimitTheDrivingBoundIsZeroNotBraking) {
  // qd = 9 > 7.5: 120 (1 - 1.2) = -24 would be a braking bound; IsaacLab clips it to 0.
  EXPECT_DOUBLE_EQ(dcMotorClip(50.0, 9.0, 120, 80, 7.5), 0.0);
  // A commanded braking torque stays allowed: lower = 120 (-2.2) = -264 -> -80.
  EXPECT_DOUBLE_EQ(dcMotorClip(-50.0, 9.0, 120, 80, 7.5), -50.0);
  // Mirrored: qd = -9, a negative command gets 0.
  EXPECT_DOUBLE_EQ(dcMotorClip(-50.0, -9.0, 120, 80, 7.5), 0.0);
  EXPECT_DOUBLE_EQ(dcMotorClip(50.0, -9.0, 120, 80, 7.5), 50.0);
}

TEST(DcMotorActuator, AppliesPdThenTheTorqueSpeedCurve) {
  DcMotorActuator a(2, 40.0, 5.0, 120.0, 80.0, 7.5);
  VecX q_des(2), q(2), qd(2), tau(2);
  q_des << 1.0, 0.1;
  q << 0.0, 0.0;
  qd << 5.0, 0.0;
  a.compute(q_des, q, qd, tau);
  // Joint 0: PD 40 - 25 = 15; upper bound 120 (1 - 2/3) = 40 -> 15 passes.
  EXPECT_NEAR(tau[0], 15.0, 1e-12);
  // Joint 1: PD 4.
  EXPECT_NEAR(tau[1], 4.0, 1e-12);
  q_des[0] = 3.0;  // PD 120 - 25 = 95 -> upper bound 40.
  a.compute(q_des, q, qd, tau);
  EXPECT_NEAR(tau[0], 40.0, 1e-12);
}

TEST(PdActuator, ClipsAtTheEffortLimit) {
  PdActuator a(3, 80.0, 2.0, 80.0);
  VecX q_des(3), q(3), qd(3), tau(3);
  q_des << 0.5, -2.0, 0.0;
  q.setZero();
  qd << 1.0, 0.0, 3.0;
  a.compute(q_des, q, qd, tau);
  EXPECT_NEAR(tau[0], 38.0, 1e-12);
  EXPECT_NEAR(tau[1], -80.0, 1e-12);
  EXPECT_NEAR(tau[2], -6.0, 1e-12);
}

TEST(LstmOnnx, ReadsTwoLayersOfHiddenEightAndTheBakedScales) {
  GECCO_REQUIRE_SHARED();
  const auto w = loadLstmOnnx(kLstmDir / "anydrive_v3_lstm.onnx");
  EXPECT_EQ(w.layers.size(), 2u);
  EXPECT_EQ(w.hidden, 8);
  EXPECT_EQ(w.input, 2);
  EXPECT_TRUE(w.has_in_scale);
  EXPECT_NEAR(w.in_scale[0], 2.0, 1e-7);   // README: inputs times (2.0, 0.25), output times 20
  EXPECT_NEAR(w.in_scale[1], 0.25, 1e-7);
  EXPECT_NEAR(w.out_scale, 20.0, 1e-6);
}

// The shared reference: 20 calls from zero state with constant inputs, torque per call, from torch.
TEST(LstmActuator, MatchesTheReferenceSequencesTo1e4) {
  GECCO_REQUIRE_SHARED();
  std::ifstream f(kLstmDir / "reference_io.json");
  ASSERT_TRUE(f) << "missing reference_io.json";
  const auto ref = nlohmann::json::parse(f);
  ASSERT_GE(ref["sequences"].size(), 3u);
  robot::ActuatorConfig cfg;
  cfg.type = "lstm";
  cfg.network = kLstmDir / "anydrive_v3_lstm.onnx";
  // All sequences at once, one per joint: the joints must not leak into each other.
  const int n = static_cast<int>(ref["sequences"].size());
  auto act = makeActuator(cfg, n);
  VecX q_des(n), q = VecX::Zero(n), qd(n), tau(n);
  for (int j = 0; j < n; ++j) {
    q_des[j] = ref["sequences"][j]["pos_error"].get<double>();
    qd[j] = ref["sequences"][j]["joint_vel"].get<double>();
  }
  for (int pass = 0; pass < 2; ++pass) {  // the second pass checks reset()
    const std::size_t steps = ref["sequences"][0]["torque_per_step"].size();
    ASSERT_EQ(steps, 20u);
    for (std::size_t k = 0; k < steps; ++k) {
      act->compute(q_des, q, qd, tau);
      for (int j = 0; j < n; ++j) {
        const double expected = ref["sequences"][j]["torque_per_step"][k].get<double>();
        ASSERT_LE(std::abs(expected), 80.0);  // inside the clip, so the raw net output is compared
        EXPECT_NEAR(tau[j], expected, 1e-4) << ref["sequences"][j]["name"] << " step " << k << " pass " << pass;
      }
    }
    act->reset();
  }
}

namespace {

/// The ONNX LSTM semantics written out in double precision with std::exp and std::tanh, one joint
/// at a time: the float32 network must agree with it to float rounding.
struct DoubleLstm {
  LstmWeights w;
  std::vector<std::vector<double>> h, c;
  explicit DoubleLstm(LstmWeights weights) : w(std::move(weights)) {
    h.assign(w.layers.size(), std::vector<double>(w.hidden, 0.0));
    c = h;
  }
  double operator()(double pos_error, double vel) {
    const int H = w.hidden;
    std::vector<double> x = {pos_error * w.in_scale[0], vel * w.in_scale[1]};
    auto sigmoid = [](double a) { return 1.0 / (1.0 + std::exp(-a)); };
    for (std::size_t l = 0; l < w.layers.size(); ++l) {
      const auto& L = w.layers[l];
      std::vector<double> g(4 * H);
      for (int r = 0; r < 4 * H; ++r) {
        g[r] = L.b[r];
        for (std::size_t k = 0; k < x.size(); ++k) g[r] += L.W(r, static_cast<int>(k)) * x[k];
        for (int k = 0; k < H; ++k) g[r] += L.R(r, k) * h[l][k];
      }
      for (int k = 0; k < H; ++k) {  // ONNX gate blocks: i, o, f, c
        c[l][k] = sigmoid(g[2 * H + k]) * c[l][k] + sigmoid(g[k]) * std::tanh(g[3 * H + k]);
        h[l][k] = sigmoid(g[H + k]) * std::tanh(c[l][k]);
      }
      x = h[l];
    }
    double out = w.head_b;
    for (int k = 0; k < H; ++k) out += w.head_w[k] * h.back()[k];
    return out * w.out_scale;
  }
};

std::unique_ptr<Actuator> lstm(int joints) {
  robot::ActuatorConfig cfg;
  cfg.type = "lstm";
  cfg.network = kLstmDir / "anydrive_v3_lstm.onnx";
  return makeActuator(cfg, joints);
}

/// Joint errors and velocities of a 2 Hz gait at 200 Hz with a phase per joint, growing to 1.5 rad
/// and 24 rad/s over the sequence, so the gates sweep from small arguments into saturation.
void gaitInputs(int step, int joints, VecX& q_des, VecX& qd) {
  q_des.resize(joints);
  qd.resize(joints);
  const double grow = 0.1 + 0.9 * step / 400.0;
  for (int j = 0; j < joints; ++j) {
    const double ph = 2.0 * M_PI * 2.0 * step / 200.0 + 0.7 * j;
    q_des[j] = grow * 1.5 * std::sin(ph + 0.3 * j);
    qd[j] = grow * 24.0 * std::cos(ph);
  }
}

}  // namespace

// The float32 kernel (its own exp2 and shared divisions) against the double-precision LSTM over
// 400 steps of 12 joints. What float32 itself costs here: with correctly rounded exp2 the same
// kernel is 5.4e-6 N m rms, 9.3e-5 worst (at 1.3 rad, 14 rad/s, where the torque swings 30 N m per
// step); an exp2 biased by 3 ulp (2e-7) would be 2.2e-5 rms, 1.7e-4 worst.
TEST(LstmActuator, AgreesWithADoublePrecisionEvaluationToFloatRounding) {
  GECCO_REQUIRE_SHARED();
  const int n = 12;
  auto act = lstm(n);
  auto* net = dynamic_cast<LstmActuator*>(act.get());
  ASSERT_NE(net, nullptr);
  std::vector<DoubleLstm> ref(n, DoubleLstm(loadLstmOnnx(kLstmDir / "anydrive_v3_lstm.onnx")));
  VecX q_des, q = VecX::Zero(n), qd, tau(n);
  double worst = 0.0, sum_sq = 0.0, largest = 0.0;
  int count = 0;
  for (int step = 0; step < 400; ++step) {
    gaitInputs(step, n, q_des, qd);
    act->compute(q_des, q, qd, tau);
    for (int j = 0; j < n; ++j) {
      const double expected = ref[j](q_des[j], qd[j]);
      const double err = std::abs(net->rawTorque()[j] - expected);
      largest = std::max(largest, std::abs(expected));
      worst = std::max(worst, err);
      sum_sq += err * err;
      ++count;
    }
  }
  EXPECT_GT(largest, 80.0);  // the sequence drives the network past the effort limit
  EXPECT_LT(std::sqrt(sum_sq / count), 1e-5);
  EXPECT_LT(worst, 1.5e-4);
}

// Joints are padded to groups of 4 and run in blocks of 16: a joint's torque must not depend on how
// many joints share the actuator, bit for bit.
TEST(LstmActuator, AJointsTorqueDoesNotDependOnTheJointCount) {
  GECCO_REQUIRE_SHARED();
  const int big = 21;  // two blocks, the second one partial and padded
  auto all = lstm(big);
  std::vector<std::unique_ptr<Actuator>> single;
  for (int j = 0; j < big; ++j) single.push_back(lstm(1));
  VecX q_des, qd, tau(big), one_tau(1);
  for (int step = 0; step < 50; ++step) {
    gaitInputs(step, big, q_des, qd);
    all->compute(q_des, VecX::Zero(big), qd, tau);
    for (int j = 0; j < big; ++j) {
      single[j]->compute(q_des.segment(j, 1), VecX::Zero(1), qd.segment(j, 1), one_tau);
      ASSERT_EQ(tau[j], one_tau[0]) << "joint " << j << " step " << step;
    }
  }
}

// The AVX-512 and AVX2 kernels (where the CPU has them) and the SSE2 one every x86-64 CPU runs give
// the same bits.
TEST(LstmActuator, TheKernelsOfEveryVectorWidthAgreeBitForBit) {
  GECCO_REQUIRE_SHARED();
  const auto w = loadLstmOnnx(kLstmDir / "anydrive_v3_lstm.onnx");
  for (const auto kernel : {LstmActuator::Kernel::Fastest, LstmActuator::Kernel::Avx2}) {
    for (int n : {12, 21, 40}) {
      LstmActuator wide(n, w, 120.0, 80.0, 7.5, "", kernel);
      LstmActuator sse2(n, w, 120.0, 80.0, 7.5, "", LstmActuator::Kernel::Sse2);
      EXPECT_STREQ(sse2.kernelName(), "sse2");
      if (n == 12) std::printf("kernel on this CPU: %s\n", wide.kernelName());
      VecX q_des, qd, q = VecX::Zero(n), a(n), b(n);
      for (int step = 0; step < 400; ++step) {
        gaitInputs(step, n, q_des, qd);
        wide.compute(q_des, q, qd, a);
        sse2.compute(q_des, q, qd, b);
        for (int j = 0; j < n; ++j)
          ASSERT_EQ(wide.rawTorque()[j], sse2.rawTorque()[j]) << wide.kernelName() << " joint " << j << " step " << step;
      }
    }
  }
}

// Clones share the network's weights but not its state: two clones fed different inputs each give
// what a fresh actuator given the same inputs gives.
TEST(LstmActuator, ClonesKeepTheirOwnStateWhileSharingWeights) {
  GECCO_REQUIRE_SHARED();
  auto proto = lstm(12);
  auto a = proto->clone(), b = proto->clone();
  auto fresh_a = lstm(12), fresh_b = lstm(12);
  VecX q_des, qd, q = VecX::Zero(12), ta(12), tb(12), fa(12), fb(12);
  for (int step = 0; step < 100; ++step) {
    gaitInputs(step, 12, q_des, qd);
    a->compute(q_des, q, qd, ta);
    fresh_a->compute(q_des, q, qd, fa);
    gaitInputs(step + 37, 12, q_des, qd);
    b->compute(q_des, q, qd, tb);
    fresh_b->compute(q_des, q, qd, fb);
    for (int j = 0; j < 12; ++j) {
      ASSERT_EQ(ta[j], fa[j]) << "step " << step;
      ASSERT_EQ(tb[j], fb[j]) << "step " << step;
    }
  }
  EXPECT_NE(ta, tb);
}

TEST(LstmActuator, ANonFiniteInputGivesThatJointNaNUntilReset) {
  GECCO_REQUIRE_SHARED();
  auto act = lstm(3);
  VecX q_des = VecX::Constant(3, 0.2), q = VecX::Zero(3), qd = VecX::Constant(3, 1.0), tau(3);
  qd[1] = std::numeric_limits<double>::quiet_NaN();
  act->compute(q_des, q, qd, tau);
  qd[1] = 1.0;
  act->compute(q_des, q, qd, tau);  // a NaN state stays NaN, as it would in the network
  EXPECT_TRUE(std::isnan(tau[1]));
  EXPECT_TRUE(std::isfinite(tau[0]) && std::isfinite(tau[2]));
  act->reset();
  act->compute(q_des, q, qd, tau);
  EXPECT_TRUE(std::isfinite(tau[1]));
  EXPECT_EQ(tau[1], tau[0]);  // same inputs, same state after the reset
}

// clone() is what every trial's World gets: the parameters, and the state of a fresh actuator
// whatever the prototype went through.
TEST(Actuator, ACloneComputesLikeAFreshActuatorNotLikeItsSteppedPrototype) {
  GECCO_REQUIRE_SHARED();
  robot::ActuatorConfig cfg;
  cfg.network = kLstmDir / "anydrive_v3_lstm.onnx";
  cfg.kp = 80.0;
  cfg.kd = 2.0;
  VecX q_des, qd, q = VecX::Zero(12), tau(12), tau_clone(12), tau_fresh(12);
  for (const char* type : {"pd", "dc_motor", "lstm"}) {
    cfg.type = type;
    auto prototype = makeActuator(cfg, 12);
    for (int step = 0; step < 30; ++step) {
      gaitInputs(step, 12, q_des, qd);
      prototype->compute(q_des, q, qd, tau);
    }
    auto clone = prototype->clone();
    auto fresh = makeActuator(cfg, 12);
    EXPECT_EQ(clone->describe(), fresh->describe()) << type;
    gaitInputs(30, 12, q_des, qd);
    prototype->compute(q_des, q, qd, tau);
    clone->compute(q_des, q, qd, tau_clone);
    fresh->compute(q_des, q, qd, tau_fresh);
    EXPECT_EQ(tau_clone, tau_fresh) << type;
    if (cfg.type == "lstm") {
      EXPECT_NE(tau, tau_fresh);  // the network's state does matter
    }
  }
}

TEST(LstmActuator, ClipsTheNetworkOutputWithTheDcCurve) {
  GECCO_REQUIRE_SHARED();
  robot::ActuatorConfig cfg;
  cfg.type = "lstm";
  cfg.network = kLstmDir / "anydrive_v3_lstm.onnx";
  auto act = makeActuator(cfg, 1);
  auto* lstm = dynamic_cast<LstmActuator*>(act.get());
  ASSERT_NE(lstm, nullptr);
  VecX q_des(1), q = VecX::Zero(1), qd(1), tau(1);
  q_des << 2.0;  // a large error: the net asks for far more than the curve allows at qd = 6
  qd << 6.0;
  for (int k = 0; k < 10; ++k) act->compute(q_des, q, qd, tau);
  const double upper = 120.0 * (1.0 - 6.0 / 7.5);  // 24
  EXPECT_GT(lstm->rawTorque()[0], upper);
  EXPECT_NEAR(tau[0], upper, 1e-12);
}

TEST(MakeActuator, RejectsUnknownTypesAndMissingNetworks) {
  robot::ActuatorConfig cfg;
  cfg.type = "hydraulic";
  EXPECT_THROW(makeActuator(cfg, 12), Error);
  cfg.type = "lstm";
  cfg.network = "/nonexistent/net.onnx";
  try {
    makeActuator(cfg, 12);
    FAIL() << "no error for a missing network";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/net.onnx"), std::string::npos) << e.what();
  }
}

// An effort limit of 0 is a drive that can push nothing: every model with a limit refuses it.
TEST(MakeActuator, EveryModelRefusesAZeroEffortLimitNamingIt) {
  for (const char* type : {"pd", "dc_motor", "implicit_pd"}) {
    robot::ActuatorConfig cfg;
    cfg.type = type;
    cfg.effort_limit = 0.0;
    try {
      makeActuator(cfg, 12);
      ADD_FAILURE() << type << " accepted effort_limit 0";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(std::string(type) + " actuator"), std::string::npos) << msg;
      EXPECT_NE(msg.find("effort_limit"), std::string::npos) << msg;
    }
  }
}

TEST(MakeActuator, RejectsAConfigWhoseScalesContradictTheNetwork) {
  GECCO_REQUIRE_SHARED();
  robot::ActuatorConfig cfg;
  cfg.type = "lstm";
  cfg.network = kLstmDir / "anydrive_v3_lstm.onnx";
  cfg.output_scale = 10.0;
  try {
    makeActuator(cfg, 12);
    FAIL() << "a config whose output_scale contradicts the network was accepted";
  } catch (const Error& e) {
    // The scale check's own message: a missing or unreadable network would throw another Error.
    const std::string msg = e.what();
    EXPECT_NE(msg.find("anydrive_v3_lstm.onnx: the network's scales"), std::string::npos) << msg;
    EXPECT_NE(msg.find("differ from the actuator config"), std::string::npos) << msg;
    EXPECT_NE(msg.find("output_scale 10"), std::string::npos) << msg;
  }
}

// ---- per-joint effort limits -------------------------------------------------------------------
namespace {

const std::filesystem::path kGo2Yaml = std::filesystem::path(GECCO_SOURCE_DIR) / "robots/go2/robot.yaml";

/// An `actuator:` block as a policy file gives it, over the Go2's robot.yaml actuator.
robot::ActuatorConfig go2Actuator(const robot::Robot& go2, const std::string& block) {
  const ConfigNode n = ConfigNode::loadString(block, "policy.yaml");
  return robot::parseActuatorConfig(n, go2.config.actuator, go2.config.joint_order);
}

// The Go2's URDF limits by joint kind, in the quoting YAML needs for a key starting with '*'.
const char* kUrdfLimits = "effort_limit: {'*_hip_joint': 23.7, '*_thigh_joint': 23.7, '*_calf_joint': 45.43}";

}  // namespace

TEST(PerJointEffortLimit, TheGo2sCalvesSaturateAt45_43AndItsHipsAndThighsAt23_7) {
  const robot::Robot go2 = robot::loadRobot(kGo2Yaml);
  const auto& order = go2.config.joint_order;
  const int nj = static_cast<int>(order.size());
  // The published numbers themselves, so that the check below compares against the URDF.
  auto urdfLimit = [&](int i) { return go2.model.bodies[go2.model.bodyOfJoint(order[i])].effort_limit; };
  for (int i = 0; i < nj; ++i) EXPECT_EQ(urdfLimit(i), order[i].find("calf") != std::string::npos ? 45.43 : 23.7) << order[i];
  for (const std::string type : {"pd", "dc_motor"}) {
    SCOPED_TRACE(type);
    // kp 50 at 2 rad asks 100 N m of every joint; the DC motor's saturation above every limit and
    // qd = 0 leave its curve at the limit itself.
    const auto cfg = go2Actuator(go2, "type: " + type + "\nkp: 50\nkd: 1\nsaturation_effort: 50\n" + kUrdfLimits + "\n");
    EXPECT_EQ(cfg.effort_limit, 45.43);  // the largest
    auto act = makeActuator(cfg, nj);
    const VecX q = go2.config.default_joint_pos, qd = VecX::Zero(nj);
    VecX tau(nj);
    for (const double sign : {1.0, -1.0}) {
      act->compute(q + VecX::Constant(nj, sign * 2.0), q, qd, tau);
      for (int i = 0; i < nj; ++i) EXPECT_EQ(tau[i], sign * urdfLimit(i)) << order[i];
    }
    // Below its limit a joint is not clipped: 0.3 rad x 50 = 15 N m.
    act->compute(q + VecX::Constant(nj, 0.3), q, qd, tau);
    for (int i = 0; i < nj; ++i) EXPECT_NEAR(tau[i], 15.0, 1e-12) << order[i];
  }
  // The implicit drive carries them per joint for the engine (test_joint_dynamics steps them).
  const auto imp = makeActuator(go2Actuator(go2, std::string("type: implicit_pd\nkp: 50\nkd: 1\n") + kUrdfLimits), nj);
  ASSERT_NE(imp->implicitDrive(), nullptr);
  for (int i = 0; i < nj; ++i) EXPECT_EQ(imp->implicitDrive()->limit(i), urdfLimit(i)) << order[i];
}

TEST(PerJointEffortLimit, ExactNamesBeatPatternsAndOneNumberStaysTheScalarForm) {
  const robot::Robot go2 = robot::loadRobot(kGo2Yaml);
  const auto& order = go2.config.joint_order;
  // type pd: robot.yaml's DC motor saturates at 23.5 N m, below these limits.
  const auto cfg = go2Actuator(go2, "type: pd\neffort_limit: {'*_calf_joint': 45.43, FL_calf_joint: 40.0}");
  ASSERT_EQ(cfg.effort_limits.size(), 12);
  for (int i = 0; i < 12; ++i) {
    const double want = order[i] == "FL_calf_joint" ? 40.0 : order[i].find("calf") != std::string::npos ? 45.43 : 23.5;
    EXPECT_EQ(cfg.effort_limits[i], want) << order[i];  // unnamed joints keep robot.yaml's 23.5
  }
  // A number over per-joint limits is every joint's again.
  const ConfigNode n = ConfigNode::loadString("effort_limit: 30", "policy.yaml");
  const auto flat = robot::parseActuatorConfig(n, cfg, order);
  EXPECT_EQ(flat.effort_limits.size(), 0);
  EXPECT_EQ(flat.effort_limit, 30.0);
  // A map giving every joint one value is that value, not a vector (the same actuator and lines).
  const auto alike = go2Actuator(go2, "type: pd\neffort_limit: {'*': 23.7}");
  EXPECT_EQ(alike.effort_limits.size(), 0);
  EXPECT_EQ(alike.effort_limit, 23.7);
  // ANYmal's one number: the actuator and its line exactly as before per-joint limits.
  const robot::Robot anymal = robot::loadRobot(std::filesystem::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml");
  EXPECT_EQ(anymal.config.actuator.effort_limits.size(), 0);
  EXPECT_EQ(makeActuator(anymal.config.actuator, 12)->describe(), "pd kp=80 kd=2 effort_limit=80");
  EXPECT_EQ(anymal.config.actuator.describeEffort(anymal.config.joint_order), "80");
  EXPECT_EQ(cfg.describeEffort(order).rfind("FL_hip_joint:23.5,FR_hip_joint:23.5,", 0), 0u) << cfg.describeEffort(order);
}

TEST(PerJointEffortLimit, BadLimitsNameTheFileLineAndKey) {
  const robot::Robot go2 = robot::loadRobot(kGo2Yaml);
  auto errorOf = [&](const std::string& block) -> ConfigError {
    try {
      go2Actuator(go2, block);
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "no ConfigError for " << block;
    return ConfigError("", 0, "", "");
  };
  const ConfigError unknown = errorOf("kp: 20\neffort_limit: {'*_knee_joint': 45.43}");
  EXPECT_EQ(unknown.file(), "policy.yaml");
  EXPECT_EQ(unknown.line(), 2);
  EXPECT_EQ(unknown.key(), "effort_limit.*_knee_joint");
  EXPECT_EQ(errorOf("effort_limit: {'*_calf_joint': 0}").key(), "effort_limit.*_calf_joint");
  EXPECT_EQ(errorOf("effort_limit: [23.7, 45.43]").key(), "effort_limit");  // a list: in whose joint order?
  EXPECT_EQ(errorOf("effort_limit: -1").key(), "effort_limit");
  // Without a joint order (no robot to name joints by) only a number is read.
  try {
    robot::parseActuatorConfig(ConfigNode::loadString(kUrdfLimits, "robot.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "effort_limit");
  }
  // Per-joint limits for another joint count never reach an actuator.
  robot::ActuatorConfig wrong = go2.config.actuator;
  wrong.effort_limits = VecX::Constant(3, 10.0);
  EXPECT_THROW(makeActuator(wrong, 12), Error);
}

// Committed results headers carry these lines and resume and merge compare them byte for byte:
// the text describe() makes of each model's fields (sim::ActuatorInfo) is pinned here.
TEST(Actuator, DescribeWritesEachModelsFieldsAsCommittedResultsCarryThem) {
  EXPECT_EQ(PdActuator(12, 150, 4, 80).describe(), "pd kp=150 kd=4 effort_limit=80");
  EXPECT_EQ(DcMotorActuator(12, 25, 0.5, 23.5, 23.5, 30).describe(),
            "dc_motor kp=25 kd=0.5 saturation_effort=23.5 effort_limit=23.5 velocity_limit=30");
  EXPECT_EQ(ImplicitPdActuator(12, 300, 10, 80).describe(),
            "implicit_pd kp=300 kd=10 effort_limit=80 (solved in the physics step)");
  LstmWeights w;
  w.hidden = 1;
  w.input = 2;
  w.layers.push_back({MatX::Zero(4, 2), MatX::Zero(4, 1), VecX::Zero(4)});
  w.layers.push_back({MatX::Zero(4, 1), MatX::Zero(4, 1), VecX::Zero(4)});
  w.head_w = VecX::Zero(1);
  w.in_scale = Vec2(2.0, 0.25);
  w.out_scale = 20.0;
  const LstmActuator lstm(12, w, 120, 80, 7.5, "/somewhere/actuators/anydrive_v3_lstm.onnx");
  EXPECT_EQ(lstm.describe(),
            "lstm network=/somewhere/actuators/anydrive_v3_lstm.onnx layers=2 hidden=1 in_scale=(2, 0.25) out_scale=20 "
            "saturation_effort=120 effort_limit=80 velocity_limit=7.5");
  // A results header names the network by its file name, wherever the checkout is.
  EXPECT_EQ(describeActuator(lstm.info(), NetworkPath::FileName),
            "lstm network=anydrive_v3_lstm.onnx layers=2 hidden=1 in_scale=(2, 0.25) out_scale=20 "
            "saturation_effort=120 effort_limit=80 velocity_limit=7.5");
  const ActuatorInfo pd = PdActuator(12, 150, 4, 80).info();
  EXPECT_EQ(pd.kind, ActuatorKind::Pd);
  EXPECT_STREQ(actuatorKindName(pd.kind), "pd");
  EXPECT_DOUBLE_EQ(pd.kp, 150.0);
  EXPECT_EQ(describeActuator(pd, NetworkPath::FileName), "pd kp=150 kd=4 effort_limit=80");
}

// Per-joint limits are fields of ActuatorInfo too, and a line that differs per joint lists them in
// policy order; alike ones stay the scalar form above, so ANYmal's lines do not move.
TEST(Actuator, DescribeWritesPerJointEffortLimitsInPolicyOrder) {
  VecX e(4);
  e << 23.7, 23.7, 45.43, 23.7;
  const ActuatorInfo pd = PdActuator(4, 20, 0.5, e).info();
  EXPECT_DOUBLE_EQ(pd.effort_limit, 45.43);  // the largest
  ASSERT_EQ(pd.effort_limits.size(), 4);
  EXPECT_EQ(pd.effort_limits, e);
  EXPECT_EQ(describeActuator(pd), "pd kp=20 kd=0.5 effort_limit=[23.7 23.7 45.43 23.7]");
  EXPECT_EQ(DcMotorActuator(4, 20, 0.5, 50, e, 30).describe(),
            "dc_motor kp=20 kd=0.5 saturation_effort=50 effort_limit=[23.7 23.7 45.43 23.7] velocity_limit=30");
  EXPECT_EQ(ImplicitPdActuator(4, 20, 0.5, e).describe(),
            "implicit_pd kp=20 kd=0.5 effort_limit=[23.7 23.7 45.43 23.7] (solved in the physics step)");
  const ActuatorInfo alike = PdActuator(4, 20, 0.5, VecX::Constant(4, 23.7)).info();
  EXPECT_EQ(alike.effort_limits.size(), 0);
  EXPECT_EQ(describeActuator(alike), "pd kp=20 kd=0.5 effort_limit=23.7");
  EXPECT_EQ(ImplicitPdActuator(4, 20, 0.5, VecX::Constant(4, 80.0)).describe(),
            "implicit_pd kp=20 kd=0.5 effort_limit=80 (solved in the physics step)");
  // A zero among per-joint limits is refused as the scalar 0 is: a joint the drive never pushes.
  VecX zero = e;
  zero[2] = 0.0;
  EXPECT_THROW(ImplicitPdActuator(4, 20, 0.5, zero), Error);
  EXPECT_THROW(PdActuator(4, 20, 0.5, zero), Error);
}
