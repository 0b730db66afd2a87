// Joint dynamics the URDF does not carry (armature, Coulomb friction, viscous damping), the implicit PD
// drive and the actuation delay, each on a one-joint rig whose answer is known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "gecco/core/config.hpp"
#include "gecco/core/error.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"
#include "support/sim_rig.hpp"

using namespace gecco;
using namespace gecco::sim;
namespace fs = std::filesystem;


namespace {

using test::Rig;

fs::path writeRig(const std::string& name, const Rig& rig, const std::string& extra_yaml) {
  return test::writeRig("sim_joint_dynamics", name, rig, extra_yaml);
}

WorldOptions rigOptions(Engine engine, double gravity) {
  WorldOptions o;
  o.engine = engine;
  o.fixed_base = true;
  o.gravity = gravity;
  return o;
}

std::string engineLabel(const ::testing::TestParamInfo<Engine>& info) { return engineName(info.param); }

// Mean period from the upward zero crossings of q (linearly interpolated between steps).
double meanPeriod(const std::vector<double>& q, double dt) {
  std::vector<double> up;
  for (std::size_t k = 1; k < q.size(); ++k)
    if (q[k - 1] < 0 && q[k] >= 0) up.push_back(dt * (static_cast<double>(k - 1) + q[k - 1] / (q[k - 1] - q[k])));
  if (up.size() < 3) return std::nan("");
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

std::vector<double> swing(Engine engine, const fs::path& robot_yaml, double q0, double seconds) {
  World w(robot::loadRobot(robot_yaml), rigOptions(engine, 9.81));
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

std::vector<double> stepTargetRun(const fs::path& robot_yaml, const WorldOptions& o, double target, double seconds) {
  World w(robot::loadRobot(robot_yaml), o);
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

// One step of a drive's discrete law on a joint of inertia M (armature included) towards the target
// q*, its force bounded by +-limit: (q, qd) -> (q', qd').
struct DiscreteDrive {
  std::string name;
  WorldOptions options;
  std::function<void(double M, double kp, double kd, double limit, double dt, double q_star, double& q, double& v)> step;
};

// Each engine's implicit drive as a recursion written from its documentation, not from its code:
//  - Bullet (JointRows in src/sim/bullet_backend.cpp): the velocity update qd' = alpha qd + beta (q* - q)
//    whose two modes are the continuous law's, mu = exp(r dt) for the roots r of M r^2 + kd r + kp:
//    alpha = mu1 mu2, beta = (1 + alpha - mu1 - mu2) / dt, the impulse M (qd' - qd) within
//    +-dt limit; then q' = q + dt qd' (btMultiBody's semi-implicit Euler).
//  - MuJoCo's position servo, force f = kp (q* - q) - kd qd within its forcerange +-limit: under its
//    default Euler integrator both terms explicit, M qacc = f; under `implicit` the kd term's
//    derivative enters the velocity update, (M + dt kd) qacc = f. Both then qd' = qd + dt qacc,
//    q' = q + dt qd'.
std::vector<DiscreteDrive> discreteDrives(Engine engine) {
  std::vector<DiscreteDrive> out;
  if (engine == Engine::Bullet) {
    out.push_back({"bullet two-mode", rigOptions(engine, 0.0),
                   [](double M, double kp, double kd, double limit, double dt, double q_star, double& q, double& v) {
                     const std::complex<double> disc(kd * kd - 4.0 * M * kp, 0.0);
                     const std::complex<double> r1 = (-kd + std::sqrt(disc)) / (2.0 * M);
                     const std::complex<double> r2 = (-kd - std::sqrt(disc)) / (2.0 * M);
                     const std::complex<double> mu1 = std::exp(r1 * dt), mu2 = std::exp(r2 * dt);
                     const double alpha = (mu1 * mu2).real(), beta = (1.0 + alpha - (mu1 + mu2).real()) / dt;
                     const double impulse = std::clamp(M * (alpha * v + beta * (q_star - q) - v), -dt * limit, dt * limit);
                     v += impulse / M;
                     q += dt * v;
                   }});
  } else {
    WorldOptions euler = rigOptions(engine, 0.0), implicit = euler;
    euler.mujoco.integrator = MujocoOptions::Integrator::Euler;
    implicit.mujoco.integrator = MujocoOptions::Integrator::Implicit;
    out.push_back({"mujoco servo, euler (explicit kp, kd)", euler,
                   [](double M, double kp, double kd, double limit, double dt, double q_star, double& q, double& v) {
                     v += dt * std::clamp(kp * (q_star - q) - kd * v, -limit, limit) / M;
                     q += dt * v;
                   }});
    out.push_back({"mujoco servo, implicit (kd implicit)", implicit,
                   [](double M, double kp, double kd, double limit, double dt, double q_star, double& q, double& v) {
                     v += dt * std::clamp(kp * (q_star - q) - kd * v, -limit, limit) / (M + dt * kd);
                     q += dt * v;
                   }});
  }
  return out;
}

// The law's response to the step target q* from rest, sampled as stepTargetRun samples (q / q*).
std::vector<double> discreteResponse(const DiscreteDrive& d, double M, double kp, double kd, double limit, double q_star,
                                     std::size_t n) {
  std::vector<double> x{0.0};
  double q = 0.0, v = 0.0;
  while (x.size() < n) {
    d.step(M, kp, kd, limit, d.options.dt, q_star, q, v);
    x.push_back(std::isfinite(q) ? q / q_star : 1e9);
  }
  return x;
}

double lateError(const std::vector<double>& x) {
  double e = 0.0;
  for (std::size_t k = x.size() / 2; k < x.size(); ++k) e = std::max(e, std::abs(x[k] - 1.0));
  return e;
}

// The drive on inertia I + a follows its engine's discrete law: where that law settles, the 2 % and
// 5 % settling times within 5 % (and the distance of each from the continuous law's is printed);
// where it does not settle, the simulated joint does not either, and follows the law step for step.
void expectFollowsTheDiscreteLaw(Engine engine, const fs::path& yaml, double I, double a, double kp, double kd,
                                 double limit) {
  const double q_star = 0.5;
  for (const DiscreteDrive& d : discreteDrives(engine)) {
    SCOPED_TRACE(d.name);
    const double dt = d.options.dt;
    const auto sim = stepTargetRun(yaml, d.options, q_star, 1.0);
    const auto law = discreteResponse(d, I + a, kp, kd, limit, q_star, sim.size());
    std::vector<double> exact;
    for (std::size_t k = 0; k < sim.size(); ++k) exact.push_back(stepResponse(I + a, kp, kd, dt * static_cast<double>(k)));
    double worst = 0.0;
    for (std::size_t k = 0; k < sim.size(); ++k) worst = std::max(worst, std::abs(sim[k] - law[k]));
    if (lateError(law) > 1e-3) {
      EXPECT_GT(lateError(sim), 0.05) << "the law does not settle (kd dt / M = " << kd * dt / (I + a) << "); the joint did";
      for (std::size_t k = 0; k < 40; ++k)
        EXPECT_NEAR(sim[k], law[k], 1e-6 * std::max(1.0, std::abs(law[k]))) << "step " << k;
      std::printf("[ %s ] I %.4f + a %.3f, kp %g kd %g: the discrete law does not settle (kd dt / M = %.2f; late error "
                  "%.2f of the step), nor does the joint (%.2f)\n",
                  d.name.c_str(), I, a, kp, kd, kd * dt / (I + a), lateError(law), lateError(sim));
      continue;
    }
    for (double band : {0.02, 0.05}) {
      const double t_sim = settlingTime(sim, dt, band), t_law = settlingTime(law, dt, band),
                   t_exact = settlingTime(exact, dt, band);
      EXPECT_NEAR(t_sim / t_law, 1.0, 0.05) << band * 100 << " % settling " << t_sim << " s, the discrete law's " << t_law;
      std::printf("[ %s ] I %.4f + a %.3f, kp %g kd %g: %g %% settling %.4f s, its discrete law %.4f s (%+.2f %%), "
                  "continuous %.4f s (%+.1f %% from continuous); largest |q - law| %.2g of the step\n",
                  d.name.c_str(), I, a, kp, kd, band * 100, t_sim, t_law, 100.0 * (t_sim / t_law - 1.0), t_exact,
                  100.0 * (t_sim / t_exact - 1.0), worst);
      ::testing::Test::RecordProperty(d.name + " settling " + std::to_string(band) + " vs continuous",
                                      std::to_string(t_sim / t_exact));
    }
    EXPECT_NEAR(sim.back(), 1.0, 1e-6);
  }
}

}  // namespace

class JointDynamicsOn : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(Engines, JointDynamicsOn, ::testing::Values(Engine::Bullet, Engine::Mujoco), engineLabel);

// ---- armature -------------------------------------------------------------------------------------
// A small-angle pendulum swings with T = 2 pi sqrt(I / (m g l)); armature a adds to I alone, so the
// period grows by sqrt((I + a) / I) (here 1.395). Both within 0.2 % on either engine (measured 0.012 %
// and 0.002 %).
TEST_P(JointDynamicsOn, APendulumsPeriodGrowsBySqrtOfTheInertiaRatio) {
  const Rig rig;
  const double a = 0.06;
  const double dt = WorldOptions{}.dt;
  const double T0 = 2.0 * M_PI * std::sqrt(rig.pivotInertia() / (rig.mass * 9.81 * rig.com_below));
  const double bare =
      meanPeriod(swing(GetParam(), writeRig("bare", rig, "actuator: {type: pd, kp: 0, kd: 0}"), 0.05, 12.0), dt);
  const double heavy = meanPeriod(
      swing(GetParam(),
            writeRig("armature", rig, "actuator: {type: pd, kp: 0, kd: 0}\njoint_dynamics: {armature: 0.06}"), 0.05,
            12.0),
      dt);
  const double ratio = std::sqrt((rig.pivotInertia() + a) / rig.pivotInertia());
  EXPECT_NEAR(bare / T0, 1.0, 2e-3) << "bare period " << bare << " s, analytic " << T0 << " s";
  EXPECT_NEAR(heavy / bare / ratio, 1.0, 2e-3) << "with armature " << heavy << " s";
  std::printf("[ %s ] period / closed form %.5f, armature ratio / closed form %.5f\n", engineName(GetParam()), bare / T0,
              heavy / bare / ratio);
}

// ---- implicit PD ----------------------------------------------------------------------------------
// kp 300 / kd 10 at dt 5 ms on the shank's inertia about the knee (I = 0.016 kg m^2, foot merged in):
// kd dt / I = 3.1, beyond an explicit law's stability limit of 2. Measured (2 % / 5 % settling against
// the continuous law's 0.126 s / 0.097 s): Bullet's drive -1.1 % / -1.6 % (exact for both modes; the
// sampled step response still differs a little); MuJoCo's servo under `implicit` (kd implicit, kp
// explicit) -8.6 % / -8.4 %; under MuJoCo's default Euler both gains are explicit and the servo does
// not settle: it swings between its +-1000 N m forcerange, as its discrete law says, step for step.
// The explicit PD torque law at the same gains does not settle on either engine.
TEST_P(JointDynamicsOn, TheImplicitDriveFollowsItsEnginesDiscreteLawOnAnymalsShank) {
  const double I = shankInertiaAboutKnee();
  ASSERT_GT(I, 0.005);
  ASSERT_LT(I, 0.05);
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = I;
  const fs::path yaml = writeRig("implicit", rig, "actuator: {type: implicit_pd, kp: 300, kd: 10, effort_limit: 1000}");
  expectFollowsTheDiscreteLaw(GetParam(), yaml, I, 0.0, 300, 10, 1000);

  const auto expl = stepTargetRun(writeRig("explicit", rig, "actuator: {type: pd, kp: 300, kd: 10, effort_limit: 1000}"),
                                  rigOptions(GetParam(), 0.0), 0.5, 1.0);
  EXPECT_GT(lateError(expl), 1.0) << "the explicit law at the same gains should ring or diverge";
}

// Bullet's drive is the continuous law's two modes sampled: its settling times stay within 5 % of the
// continuous response's (the law MuJoCo's servo does not claim).
TEST(ImplicitPd, BulletsDriveSettlesWithinFivePercentOfTheContinuousLaw) {
  const double I = shankInertiaAboutKnee(), dt = WorldOptions{}.dt;
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = I;
  const auto x = stepTargetRun(writeRig("implicit", rig, "actuator: {type: implicit_pd, kp: 300, kd: 10, effort_limit: 1000}"),
                               rigOptions(Engine::Bullet, 0.0), 0.5, 1.0);
  std::vector<double> exact;
  for (std::size_t k = 0; k < x.size(); ++k) exact.push_back(stepResponse(I, 300, 10, dt * static_cast<double>(k)));
  double overshoot = 0.0;
  for (double v : x) overshoot = std::max(overshoot, v - 1.0);
  EXPECT_NEAR(settlingTime(x, dt, 0.02) / settlingTime(exact, dt, 0.02), 1.0, 0.05);
  EXPECT_NEAR(settlingTime(x, dt, 0.05) / settlingTime(exact, dt, 0.05), 1.0, 0.05);
  EXPECT_LT(overshoot, 0.05) << "overdamped (zeta 2.4): no overshoot";
}

// The drive moves the joint's whole inertia, armature included: with a = 0.06 the response is that of
// I + a (zeta 1.06) under each engine's law, and MuJoCo's Euler servo is stable here (kd dt / M 0.65).
// Measured against the continuous 0.101 s / 0.081 s: Bullet -2.1 % / -2.5 % (0.3-0.4 % from its own
// law: its armature and drive rows share 10 Gauss-Seidel iterations, |q - law| <= 0.6 % of the
// step), MuJoCo Euler +9.5 % / +5.7 %, MuJoCo implicit -15.5 % / -11.0 % (both exactly their laws).
TEST_P(JointDynamicsOn, WithArmatureTheDriveFollowsItsDiscreteLawOfTheSummedInertia) {
  const double I = shankInertiaAboutKnee();
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = I;
  const fs::path yaml =
      writeRig("implicit_armature", rig,
               "actuator: {type: implicit_pd, kp: 300, kd: 10, effort_limit: 1000}\njoint_dynamics: {armature: 0.06}");
  expectFollowsTheDiscreteLaw(GetParam(), yaml, I, 0.06, 300, 10, 1000);
}

// The drive's torque is bounded by its effort limit: from rest, 1 rad away at kp 300 it would ask
// for 300 N m; with a 20 N m limit the arm accelerates at 20 / I at first (each engine's default
// integrator; under MuJoCo's `implicit` the kd term would also enter the first step).
TEST_P(JointDynamicsOn, TheEffortLimitBoundsTheTorqueItApplies) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.05;
  World w(robot::loadRobot(writeRig("limit", rig, "actuator: {type: implicit_pd, kp: 300, kd: 10, effort_limit: 20}")),
          rigOptions(GetParam(), 0.0));
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  w.setJointTargets(VecX::Constant(1, 1.0));
  w.step();
  const auto s = w.state();
  EXPECT_NEAR(s.tau[0], 20.0, 1e-9);
  EXPECT_NEAR(s.qd[0], 20.0 / 0.05 * w.options().dt, 1e-9);
}

// ---- Coulomb friction -----------------------------------------------------------------------------
// kp 1 towards a target far away is an almost constant torque kp (q* - q). Above the friction the arm
// obeys I q'' = kp (q* - q) - f: q(t) = (q* - f / kp)(1 - cos w t), on either engine.
TEST_P(JointDynamicsOn, FrictionSlidesAsTheAnalyticLawAboveIt) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.0635;
  const fs::path yaml =
      writeRig("friction", rig, "actuator: {type: pd, kp: 1, kd: 0, effort_limit: 100}\njoint_dynamics: {friction: 1.0}");
  World w(robot::loadRobot(yaml), rigOptions(GetParam(), 0.0));
  const double dt = w.options().dt;
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  const double q_star = 2.0, f = 1.0, kp = 1.0;
  w.setJointTargets(VecX::Constant(1, q_star));  // 2 N m > 1 N m
  const int steps = 60;
  for (int k = 0; k < steps; ++k) w.step();
  const double t = dt * steps, omega = std::sqrt(kp / rig.i_com);
  const double expected = (q_star - f / kp) * (1.0 - std::cos(omega * t));
  EXPECT_NEAR(w.state().q[0] / expected, 1.0, 0.02) << "after " << t << " s";
}

// Below the friction Bullet's row (qd' = 0, impulse within +-dt f) holds the joint exactly still.
TEST(JointFriction, OnBulletATorqueBelowTheFrictionHoldsTheJointStill) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.0635;
  const fs::path yaml =
      writeRig("friction", rig, "actuator: {type: pd, kp: 1, kd: 0, effort_limit: 100}\njoint_dynamics: {friction: 1.0}");
  World w(robot::loadRobot(yaml), rigOptions(Engine::Bullet, 0.0));
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  w.setJointTargets(VecX::Constant(1, 0.8));  // 0.8 N m < 1 N m
  for (int k = 0; k < 200; ++k) w.step();
  EXPECT_LT(std::abs(w.state().q[0]), 1e-9) << "the joint moved under a torque below its friction";
}

// MuJoCo's frictionloss is a soft constraint: below the limit its force is -(a - aref) / R with
// aref = -b qd, b = 2 / (dmax timeconst), R = (1 - d) / d / M (solimp d0 = 0.9 and dmax = 0.95,
// solref timeconst 0.02: MuJoCo's defaults, which the MJCF keeps), so under a steady torque tau the
// joint creeps at the fixed point qd = (1 - d) / d tau / (M b), 13 mrad/s here, instead of holding.
// This pins that creep against the recursion of that law: it "holds" at ~1 % of the speed the
// torque would give in 1 s without friction (12.6 rad/s), and not to Bullet's 1e-9.
TEST(JointFriction, OnMujocoATorqueBelowTheFrictionCreepsAtTheSoftConstraintsRate) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.0635;
  const fs::path yaml =
      writeRig("friction", rig, "actuator: {type: pd, kp: 1, kd: 0, effort_limit: 100}\njoint_dynamics: {friction: 1.0}");
  World w(robot::loadRobot(yaml), rigOptions(Engine::Mujoco, 0.0));
  const double dt = w.options().dt, M = rig.i_com, d = 0.9, b = 2.0 / (0.95 * 0.02), R = (1.0 - d) / d / M;
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1));
  w.setJointTargets(VecX::Constant(1, 0.8));
  double q = 0.0, v = 0.0;
  for (int k = 0; k < 200; ++k) {
    w.step();
    const double a0 = 1.0 * (0.8 - q) / M, aref = -b * v;
    const double a = (R * a0 + (1.0 / M) * aref) / (R + 1.0 / M);  // unsaturated: |force| < 1 N m
    v += dt * a;
    q += dt * v;
  }
  const double creep = (1.0 - d) / d * 0.8 / (M * b);
  EXPECT_NEAR(w.state().q[0] / q, 1.0, 0.02) << "after 1 s: " << w.state().q[0] << " rad, the soft law's " << q;
  EXPECT_NEAR(w.state().qd[0] / creep, 1.0, 0.02) << "creep " << w.state().qd[0] << " rad/s, fixed point " << creep;
}

// ---- viscous damping ------------------------------------------------------------------------------
// An arm spinning freely (its centre of mass on the axis, no gravity, an actuator without gains)
// with damping b slows as I q'' = -b q': q'(t) = q'0 exp(-b t / I), q(t) = (I q'0 / b)(1 - exp(-b t / I)).
// Both engines integrate the damping implicitly, q'_{k+1} = q'_k I / (I + dt b), whose rate
// ln(1 + dt b / I) / dt is the continuous b / I less 0.5 % at dt b / I = 0.01: after 1 s (two time
// constants) within 1.5 % of the closed form, and within 1e-6 of that recursion.
TEST_P(JointDynamicsOn, ViscousDampingSlowsASpinningJointAsTheClosedFormDecay) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.05;
  const double b = 0.1, qd0 = 2.0, I = rig.pivotInertia();
  const fs::path yaml =
      writeRig("damping", rig, "actuator: {type: pd, kp: 0, kd: 0}\njoint_dynamics: {damping: 0.1}");
  World w(robot::loadRobot(yaml), rigOptions(GetParam(), 0.0));
  const double dt = w.options().dt;
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1), VecX::Constant(1, qd0));
  const int steps = 200;
  for (int k = 0; k < steps; ++k) w.step();
  const double t = dt * steps, decay = std::exp(-b * t / I);
  const auto s = w.state();
  EXPECT_NEAR(s.qd[0] / (qd0 * decay), 1.0, 0.015) << "q' " << s.qd[0] << " rad/s after " << t << " s";
  EXPECT_NEAR(s.q[0] / (I * qd0 / b * (1.0 - decay)), 1.0, 0.015) << "q " << s.q[0] << " rad";
  EXPECT_NEAR(s.qd[0], qd0 * std::pow(I / (I + dt * b), steps), 1e-6 * qd0);
  std::printf("[ %s ] damped q' / closed form %.5f, q / closed form %.5f\n", engineName(GetParam()),
              s.qd[0] / (qd0 * decay), s.q[0] / (I * qd0 / b * (1.0 - decay)));
}

// ---- actuation delay ------------------------------------------------------------------------------
// An explicit P law (kp 100) on a resting joint: the torque is 0 until the new target reaches the
// actuator, then kp * 0.1 = 10 N m. With a delay of N physics steps that is exactly the (N+1)-th step.
TEST_P(JointDynamicsOn, ATargetActsExactlyNPhysicsStepsLate) {
  Rig rig;
  rig.com_below = 0.0;
  rig.i_com = 0.05;
  const fs::path yaml = writeRig("delay", rig, "actuator: {type: pd, kp: 100, kd: 0, effort_limit: 100}");
  for (int delay : {0, 1, 3, 7}) {
    World w(robot::loadRobot(yaml), rigOptions(GetParam(), 0.0));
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
        // The torque moved the joint in that same step: qd = dt tau / I.
        EXPECT_NEAR(w.state().qd[0], w.options().dt * 10.0 / 0.05, 1e-9);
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

// The implicit drive's per-joint limits in each engine (Bullet's drive rows, MuJoCo's forcerange):
// the Go2 on a fixed base, every target 1 rad away at kp 50 (50 N m asked of each joint), one step
// from rest. The URDF's limits bind: 45.43 N m at the calves, 23.7 N m at the hips and thighs.
TEST_P(JointDynamicsOn, PerJointEffortLimitsBoundTheGo2sCalvesAndHipsApart) {
  robot::Robot go2 = robot::loadRobot(fs::path(GECCO_SOURCE_DIR) / "robots/go2/robot.yaml");
  const auto& order = go2.config.joint_order;
  const int nj = static_cast<int>(order.size());
  go2.config.actuator = robot::parseActuatorConfig(
      ConfigNode::loadString("type: implicit_pd\nkp: 50\nkd: 1\n"
                             "effort_limit: {'*_hip_joint': 23.7, '*_thigh_joint': 23.7, '*_calf_joint': 45.43}",
                             "policy.yaml"),
      go2.config.actuator, order);
  // The MuJoCo Warp checkpoint's 0.1 kg m^2 of armature (about 2.2 rad/s after the step at the calf's
  // limit): without it a calf (0.19 kg) passes 4.57 rad/s within the step, where kd qd takes the 50 N m
  // asked below 45.43, and Bullet's drive, exact over the step, leaves the limit part of the step.
  go2.config.joint_dynamics.armature = VecX::Constant(nj, 0.1);
  World w(go2, rigOptions(GetParam(), 0.0));
  const VecX q0 = go2.config.default_joint_pos;
  for (const double sign : {1.0, -1.0}) {
    SCOPED_TRACE(sign);
    w.reset(Vec3(0, 0, 1), Quat::Identity(), q0);
    w.setJointTargets(q0 + VecX::Constant(nj, sign));
    w.step();
    const auto s = w.state();
    for (int i = 0; i < nj; ++i) {
      const double urdf = go2.model.bodies[go2.model.bodyOfJoint(order[i])].effort_limit;
      EXPECT_EQ(urdf, order[i].find("calf") != std::string::npos ? 45.43 : 23.7) << order[i];
      EXPECT_NEAR(s.tau[i], sign * urdf, 1e-9) << order[i];
    }
  }
}
