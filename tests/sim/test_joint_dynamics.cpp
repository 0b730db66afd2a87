// Joint dynamics the URDF does not carry (armature, Coulomb friction), the implicit PD drive and the
// actuation delay, each on a one-joint rig whose answer is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "gecco/core/config.hpp"
#include "gecco/core/error.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"

using namespace gecco;
using namespace gecco::sim;
namespace fs = std::filesystem;

namespace {

// A base welded to the world and one arm on a revolute joint about y through the base origin: the
// arm's centre of mass `com_below` under the joint, its principal moment `i_com` about the axis.
struct Rig {
  double mass = 1.0;
  double com_below = 0.25;
  double i_com = 0.001;
  double pivotInertia() const { return i_com + mass * com_below * com_below; }
};

fs::path writeRig(const std::string& name, const Rig& rig, const std::string& extra_yaml) {
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "sim_joint_dynamics" / name;
  fs::create_directories(dir);
  std::ofstream(dir / "rig.urdf") << fmt::format(R"(<robot name="rig">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="10"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="J" type="continuous"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit effort="1000" velocity="1000"/></joint>
  <link name="arm"><inertial><origin xyz="0 0 {}"/><mass value="{}"/>
    <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
)",
                                                 -rig.com_below, rig.mass, rig.i_com, rig.i_com, rig.i_com);
  std::ofstream(dir / "robot.yaml") << fmt::format(R"(name: rig
urdf: rig.urdf
base: base
joint_order: [J]
default_joint_pos: [0.0]
feet:
  - {{name: TIP, frame: arm, offset: [0.0, 0.0, {}], radius: 0.01}}
termination_bodies: []
spawn_height: 1.0
{}
)",
                                                   -rig.com_below, extra_yaml);
  return dir / "robot.yaml";
}

WorldOptions rigOptions(double gravity) {
  WorldOptions o;
  o.fixed_base = true;
  o.gravity = gravity;
  return o;
}

// Mean period from the upward zero crossings of q (linearly interpolated between steps).
double meanPeriod(const std::vector<double>& q, double dt) {
  std::vector<double> up;
  for (std::size_t k = 1; k < q.size(); ++k)
    if (q[k - 1] < 0 && q[k] >= 0) up.push_back(dt * (static_cast<double>(k - 1) + q[k - 1] / (q[k - 1] - q[k])));
  if (up.size() < 3) return std::nan("");
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

std::vector<double> swing(const fs::path& robot_yaml, double q0, double seconds) {
  World w(robot::loadRobot(robot_yaml), rigOptions(9.81));
  VecX q(1);
  q << q0;
  w.reset(Vec3(0, 0, 1), Quat::Identity(), q);
  std::vector<double> out;
  const int steps = static_cast<int>(std::lround(seconds / w.options().dt));
  for (int k = 0; k < steps; ++k) {
    w.step();
    out.push_back(w.state().q[0]);
  }
  return out;
}

// Continuous step response of I q'' + kd q' + kp q = kp (from rest at 0 to 1), overdamped.
double stepResponse(double I, double kp, double kd, double t) {
  const double wn = std::sqrt(kp / I), z = kd / (2.0 * std::sqrt(kp * I));
  const double s = std::sqrt(z * z - 1.0);
  const double r1 = -wn * (z - s), r2 = -wn * (z + s);
  return 1.0 + (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r1 - r2);
}

// The last time |x(t) - 1| leaves `band`, interpolated linearly between samples t_k = k dt.
double settlingTime(const std::vector<double>& x, double dt, double band) {
  for (std::size_t k = x.size() - 1; k > 0; --k) {
    const double e0 = std::abs(x[k - 1] - 1.0), e1 = std::abs(x[k] - 1.0);
    if (e0 > band) return dt * (static_cast<double>(k - 1) + (e0 - band) / (e0 - e1));
  }
  return 0.0;
}

// ANYmal C's shank (the foot merged in) about its knee axis, from the URDF's inertial alone.
double shankInertiaAboutKnee() {
  const robot::Robot r = robot::loadRobot(fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml");
  const robot::Body& b = r.model.bodies.at(static_cast<std::size_t>(r.model.bodyOfJoint("LF_KFE")));
  const Vec3 n = b.axis_J.normalized();
  const Vec3 c = b.inertial.p_BCom;  // the joint's origin is the body origin at q = 0
  const Mat3 I_O = b.inertial.I_Com_B + b.inertial.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  return n.dot(I_O * n);
}

std::vector<double> stepTargetRun(const fs::path& robot_yaml, double target, double seconds) {
  World w(robot::loadRobot(robot_yaml), rigOptions(0.0));
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  VecX q_des(1);
  q_des << target;
  w.setJointTargets(q_des);
  std::vector<double> x{0.0};
  const int steps = static_cast<int>(std::lround(seconds / w.options().dt));
  for (int k = 0; k < steps; ++k) {
    w.step();
    const double q = w.state().q[0];
    x.push_back(std::isfinite(q) ? q / target : 1e9);
  }
  return x;
}

}  // namespace

// ---- armature -------------------------------------------------------------------------------------
// A small-angle pendulum swings with T = 2 pi sqrt(I / (m g l)); armature a adds to I alone, so the
// period grows by sqrt((I + a) / I) (here 1.395).
TEST(JointArmature, APendulumsPeriodGrowsBySqrtOfTheInertiaRatio) {
  const Rig rig;
  const double a = 0.06;
  const double dt = WorldOptions{}.dt;
  const double T0 = 2.0 * M_PI * std::sqrt(rig.pivotInertia() / (rig.mass * 9.81 * rig.com_below));
  const double bare = meanPeriod(swing(writeRig("bare", rig, "actuator: {type: pd, kp: 0, kd: 0}"), 0.05, 12.0), dt);
  const double heavy = meanPeriod(
      swing(writeRig("armature", rig, "actuator: {type: pd, kp: 0, kd: 0}\njoint_dynamics: {armature: 0.06}"), 0.05,
            12.0),
      dt);
  EXPECT_NEAR(bare / T0, 1.0, 2e-3) << "bare period " << bare << " s, analytic " << T0 << " s";
  EXPECT_NEAR(heavy / bare, std::sqrt((rig.pivotInertia() + a) / rig.pivotInertia()), 2e-3)
      << "with armature " << heavy << " s";
}

// ---- implicit PD ----------------------------------------------------------------------------------
// kp 300 / kd 10 at dt 5 ms on the shank's inertia about the knee (I ~ 0.014 kg m^2): kd dt / I ~ 3.5,
// beyond the explicit law's stability limit of 2. The implicit drive follows the continuous
// second-order response; the explicit law at the same gains never settles.
TEST(ImplicitPd, FollowsTheContinuousStepResponseOnAnymalsShankWhereTheExplicitLawDiverges) {
  const double I = shankInertiaAboutKnee();
  ASSERT_GT(I, 0.005);
  ASSERT_LT(I, 0.05);
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = I;
  const double kp = 300, kd = 10, dt = WorldOptions{}.dt;
  const auto implicit =
      stepTargetRun(writeRig("implicit", rig, "actuator: {type: implicit_pd, kp: 300, kd: 10, effort_limit: 1000}"),
                    0.5, 1.0);
  std::vector<double> exact;
  for (std::size_t k = 0; k < implicit.size(); ++k) exact.push_back(stepResponse(I, kp, kd, dt * static_cast<double>(k)));
  double overshoot = 0.0, exact_overshoot = 0.0;
  for (double x : implicit) overshoot = std::max(overshoot, x - 1.0);
  for (double x : exact) exact_overshoot = std::max(exact_overshoot, x - 1.0);
  const double t_exact = settlingTime(exact, dt, 0.02), t_implicit = settlingTime(implicit, dt, 0.02);
  EXPECT_NEAR(t_implicit / t_exact, 1.0, 0.05) << "2 % settling " << t_implicit << " s, continuous " << t_exact << " s";
  EXPECT_NEAR(settlingTime(implicit, dt, 0.05) / settlingTime(exact, dt, 0.05), 1.0, 0.05);
  EXPECT_NEAR(overshoot, exact_overshoot, 0.05 * 1.0) << "overdamped (zeta 2.4): no overshoot";
  EXPECT_NEAR(implicit.back(), 1.0, 1e-6);

  const auto expl =
      stepTargetRun(writeRig("explicit", rig, "actuator: {type: pd, kp: 300, kd: 10, effort_limit: 1000}"), 0.5, 1.0);
  double late_error = 0.0;
  for (std::size_t k = expl.size() / 2; k < expl.size(); ++k) late_error = std::max(late_error, std::abs(expl[k] - 1.0));
  EXPECT_GT(late_error, 1.0) << "the explicit law at the same gains should ring or diverge";
}

// The drive moves the joint's whole inertia, armature included: with a = 0.06 the response is the
// continuous one of I + a (zeta 1.06), still within 5 %.
TEST(ImplicitPd, WithArmatureFollowsTheResponseOfTheSummedInertia) {
  const double I = shankInertiaAboutKnee(), a = 0.06;
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = I;
  const double dt = WorldOptions{}.dt;
  const auto x = stepTargetRun(
      writeRig("implicit_armature", rig,
               "actuator: {type: implicit_pd, kp: 300, kd: 10, effort_limit: 1000}\njoint_dynamics: {armature: 0.06}"),
      0.5, 1.0);
  std::vector<double> exact;
  for (std::size_t k = 0; k < x.size(); ++k) exact.push_back(stepResponse(I + a, 300, 10, dt * static_cast<double>(k)));
  EXPECT_NEAR(settlingTime(x, dt, 0.02) / settlingTime(exact, dt, 0.02), 1.0, 0.05);
}

// The drive's torque is bounded by its effort limit: from rest, 1 rad away at kp 300 it would ask
// for 300 N m; with a 20 N m limit the arm accelerates at 20 / I at first.
TEST(ImplicitPd, TheEffortLimitBoundsTheTorqueItApplies) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.05;
  World w(robot::loadRobot(writeRig("limit", rig, "actuator: {type: implicit_pd, kp: 300, kd: 10, effort_limit: 20}")),
          rigOptions(0.0));
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  w.setJointTargets(VecX::Constant(1, 1.0));
  w.step();
  const auto s = w.state();
  EXPECT_NEAR(s.tau[0], 20.0, 1e-9);
  EXPECT_NEAR(s.qd[0], 20.0 / 0.05 * w.options().dt, 1e-9);
}

// ---- Coulomb friction -----------------------------------------------------------------------------
// kp 1 towards a target far away is an almost constant torque kp (q* - q). Below the friction it holds
// the joint still; above it the arm obeys I q'' = kp (q* - q) - f: q(t) = (q* - f / kp)(1 - cos w t).
TEST(JointFriction, HoldsUnderATorqueBelowItsFrictionAndSlidesAsTheAnalyticLawAbove) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.0635;
  const fs::path yaml =
      writeRig("friction", rig, "actuator: {type: pd, kp: 1, kd: 0, effort_limit: 100}\njoint_dynamics: {friction: 1.0}");
  World w(robot::loadRobot(yaml), rigOptions(0.0));
  const double dt = w.options().dt;

  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  w.setJointTargets(VecX::Constant(1, 0.8));  // 0.8 N m < 1 N m
  for (int k = 0; k < 200; ++k) w.step();
  EXPECT_LT(std::abs(w.state().q[0]), 1e-9) << "the joint moved under a torque below its friction";

  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  const double q_star = 2.0, f = 1.0, kp = 1.0;
  w.setJointTargets(VecX::Constant(1, q_star));  // 2 N m > 1 N m
  const int steps = 60;
  for (int k = 0; k < steps; ++k) w.step();
  const double t = dt * steps, omega = std::sqrt(kp / rig.i_com);
  const double expected = (q_star - f / kp) * (1.0 - std::cos(omega * t));
  EXPECT_NEAR(w.state().q[0] / expected, 1.0, 0.02) << "after " << t << " s";
}

// ---- actuation delay ------------------------------------------------------------------------------
// An explicit P law (kp 100) on a resting joint: the torque is 0 until the new target reaches the
// actuator, then kp * 0.1 = 10 N m. With a delay of N physics steps that is exactly the (N+1)-th step.
TEST(ActuationDelay, ATargetActsExactlyNPhysicsStepsLate) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.05;
  const fs::path yaml = writeRig("delay", rig, "actuator: {type: pd, kp: 100, kd: 0, effort_limit: 100}");
  for (int delay : {0, 1, 3, 7}) {
    World w(robot::loadRobot(yaml), rigOptions(0.0));
    w.setActuationDelay(delay);
    w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
    for (int k = 0; k < 5; ++k) w.step();  // targets at the reset pose: no torque
    w.setJointTargets(VecX::Constant(1, 0.1));
    int first = -1;
    for (int k = 1; k <= 20 && first < 0; ++k) {
      w.step();
      if (w.state().tau[0] > 1e-12) {
        first = k;
        EXPECT_NEAR(w.state().tau[0], 10.0, 1e-9);
      }
    }
    EXPECT_EQ(first, delay + 1) << "delay " << delay;
  }
}

// ---- bad input ------------------------------------------------------------------------------------
TEST(BadInput, NegativeArmatureOrFrictionNamesTheFileAndKey) {
  const Rig rig;
  for (const char* bad : {"joint_dynamics: {armature: -0.1}", "joint_dynamics: {friction: {J: -1}}",
                          "joint_dynamics: {damping: [-2]}"}) {
    const fs::path yaml = writeRig("bad", rig, bad);
    try {
      robot::loadRobotConfig(yaml);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("robot.yaml"), std::string::npos) << msg;
      EXPECT_NE(msg.find("joint_dynamics."), std::string::npos) << msg;
      EXPECT_NE(msg.find(">= 0"), std::string::npos) << msg;
    }
  }
}

TEST(BadInput, AnUnknownActuatorTypeOrJointPatternIsNamed) {
  const Rig rig;
  try {
    robot::loadRobotConfig(writeRig("bad_type", rig, "actuator: {type: implicit_pid}"));
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("actuator.type"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("implicit_pd"), std::string::npos) << e.what();
  }
  try {
    robot::loadRobotConfig(writeRig("bad_joint", rig, "joint_dynamics: {armature: {\"*_KFE\": 0.1}}"));
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("names no joint"), std::string::npos) << e.what();
  }
}

TEST(JointDynamicsConfig, ANumberAListAndAMapWithPatternsGiveOneValuePerJoint) {
  const std::vector<std::string> order{"LF_HAA", "LF_KFE", "RH_KFE"};
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "sim_joint_dynamics";
  fs::create_directories(dir);
  std::ofstream(dir / "jd.yaml") << "armature: 0.06\nfriction: [0.1, 0.2, 0.3]\ndamping: {\"*_KFE\": 2.0, RH_KFE: 5.0}\n";
  const auto jd = robot::parseJointDynamics(ConfigNode::loadFile(dir / "jd.yaml"), order);
  EXPECT_EQ(jd.armature, (VecX(3) << 0.06, 0.06, 0.06).finished());
  EXPECT_EQ(jd.friction, (VecX(3) << 0.1, 0.2, 0.3).finished());
  EXPECT_EQ(jd.damping, (VecX(3) << 0.0, 2.0, 5.0).finished()) << "an exact name wins over a pattern";
  EXPECT_TRUE(jd.any());
  const robot::JointDynamics none{VecX::Zero(3), VecX::Zero(3), VecX::Zero(3)};
  EXPECT_FALSE(none.any());
}
