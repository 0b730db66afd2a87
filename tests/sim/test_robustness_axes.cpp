// The physics axes of the robustness perturbations (issue 37): a push, a payload, ground friction
// and motor strength, on both engines, each against a value worked out here from the robot model,
// the rigid-body laws or the friction law, never against the code's own output.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <fmt/format.h>

#include "gecco/core/error.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/stand.hpp"
#include "gecco/sim/world.hpp"
#include "support/flat_world.hpp"
#include "support/sim_rig.hpp"

using namespace gecco;
using namespace gecco::sim;
namespace fs = std::filesystem;


namespace {

constexpr double kDeg = M_PI / 180.0;

using test::anymal;
using test::flatGround;
using test::standingOptions;

std::string engineLabel(const ::testing::TestParamInfo<Engine>& info) { return engineName(info.param); }

Quat rpy(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

Mat3 pointInertia(double m, const Vec3& d) { return m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); }

// Linear momentum and centre of mass of the robot `model` (as loaded, without a payload) plus a
// point mass `payload` at p_B on its base, in the state `s`: every body's velocity propagated here
// from the base's twist and the joint rates, so nothing of it comes from the engine but the state.
struct Momentum {
  Vec3 P = Vec3::Zero();
  Vec3 p_com = Vec3::Zero();
  double mass = 0.0;
};
Momentum momentum(const robot::Robot& r, const robot::RobotState& s, const WorldOptions::Payload& payload) {
  const auto& bodies = r.model.bodies;
  const VecX q = robot::policyToBodyOrder(r, s.q), qd = robot::policyToBodyOrder(r, s.qd);
  const auto T_B = robot::bodyPosesInBase(r.model, q);
  const Mat3 R_WB = s.q_WB.toRotationMatrix();
  std::vector<Vec3> p(bodies.size()), w(bodies.size()), v(bodies.size());  // origin, angular, origin velocity
  Momentum out;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Mat3 R = R_WB * T_B[b].linear();
    p[b] = s.p_WB + R_WB * T_B[b].translation();
    if (b == 0) {
      w[0] = s.w_WB_W;
      v[0] = s.v_WBcom_W + s.w_WB_W.cross(s.p_WB - s.p_WBcom);
    } else {
      const auto par = static_cast<std::size_t>(bodies[b].parent);
      const Vec3 axis_W = R * bodies[b].axis_J.normalized();  // a joint turns its body about its own axis
      const double rate = qd[static_cast<Eigen::Index>(b)];
      const bool prismatic = bodies[b].joint_type == robot::JointType::Prismatic;
      w[b] = w[par] + (prismatic ? Vec3::Zero() : Vec3(axis_W * rate));
      v[b] = v[par] + w[par].cross(p[b] - p[par]) + (prismatic ? Vec3(axis_W * rate) : Vec3::Zero());
    }
    const Vec3 c_W = R * bodies[b].inertial.p_BCom;
    const double m = bodies[b].inertial.mass;
    out.P += m * (v[b] + w[b].cross(c_W));
    out.p_com += m * (p[b] + c_W);
    out.mass += m;
  }
  const Vec3 r_W = R_WB * payload.p_B;
  out.P += payload.mass * (v[0] + w[0].cross(r_W));
  out.p_com += payload.mass * (p[0] + r_W);
  out.mass += payload.mass;
  out.p_com /= out.mass;
  return out;
}

// A one-body robot: a box of `mass` and full sizes `size`, centred on its frame, with a light
// wheel on a joint at its centre (a World needs one actuated joint; the wheel's centre of mass is
// on its axis, so it only spins, and nothing drives it).
struct Block {
  double mass = 2.0;
  Vec3 size = Vec3(0.2, 0.1, 0.05);
  double wheel_mass = 0.01, wheel_inertia = 1e-5;
  Mat3 inertia() const {
    const Vec3 s2 = size.cwiseProduct(size);
    return (mass / 12.0 * Vec3(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y())).asDiagonal();
  }
};

fs::path writeBlock(const std::string& name, const Block& blk) {
  // Per process, as test::writeRig: the engines' instances of a test run at once under ctest.
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "sim_robustness_axes" / ("p" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  const Mat3 I = blk.inertia();
  std::ofstream(dir / "block.urdf") << fmt::format(R"(<robot name="block">
  <link name="block"><inertial><origin xyz="0 0 0"/><mass value="{}"/>
    <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><box size="{} {} {}"/></geometry></collision></link>
  <joint name="W" type="continuous"><parent link="block"/><child link="wheel"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit effort="1" velocity="1000"/></joint>
  <link name="wheel"><inertial><origin xyz="0 0 0"/><mass value="{}"/>
    <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
)",
                                                   blk.mass, I(0, 0), I(1, 1), I(2, 2), blk.size.x(), blk.size.y(),
                                                   blk.size.z(), blk.wheel_mass, blk.wheel_inertia, blk.wheel_inertia,
                                                   blk.wheel_inertia);
  std::ofstream(dir / "robot.yaml") << fmt::format(R"(name: block
urdf: block.urdf
base: block
joint_order: [W]
default_joint_pos: [0.0]
feet:
  - {{name: CORNER, frame: block, offset: [0.0, 0.0, {}], radius: 0.01}}
termination_bodies: []
spawn_height: 0.5
actuator: {{type: pd, kp: 0, kd: 0}}
)",
                                                   -0.5 * blk.size.z());
  return dir / "robot.yaml";
}

using test::Rig;

fs::path writeRig(const std::string& name, const Rig& rig, const std::string& actuator_yaml) {
  return test::writeRig("sim_robustness_axes", name, rig, actuator_yaml);
}

class Axes : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(Engines, Axes, ::testing::Values(Engine::Bullet, Engine::Mujoco), engineLabel);

}  // namespace

// ---- defaults and bad values ------------------------------------------------------------------------
// Committed results carry describe()'s line: at the defaults it must not change, so the new fields
// appear only when set.
TEST(AxesOptions, DescribeAtTheDefaultsIsTheLineWithoutTheNewFields) {
  for (Engine e : {Engine::Bullet, Engine::Mujoco}) {
    WorldOptions untouched;
    untouched.engine = e;
    WorldOptions set_to_defaults = untouched;
    set_to_defaults.payload.mass = 0.0;
    set_to_defaults.payload.p_B = Vec3(0.1, 0.2, 0.3);  // no mass: no payload, whatever its place
    set_to_defaults.motor_strength = 1.0;
    const std::string line = untouched.describe();
    EXPECT_EQ(set_to_defaults.describe(), line);
    EXPECT_EQ(line.find("payload"), std::string::npos) << line;
    EXPECT_EQ(line.find("motor_strength"), std::string::npos) << line;

    WorldOptions changed = untouched;
    changed.payload.mass = 5.0;
    changed.payload.p_B = Vec3(0.1, 0, 0.05);
    changed.motor_strength = 0.8;
    const std::string changed_line = changed.describe();
    EXPECT_EQ(changed_line.rfind(line, 0), 0u) << "the new fields go at the end of the line";
    EXPECT_NE(changed_line.find("payload=5 kg at p_B=0.1,0,0.05"), std::string::npos) << changed_line;
    EXPECT_NE(changed_line.find("motor_strength=0.8"), std::string::npos) << changed_line;
  }
}

TEST(AxesOptions, BadPayloadMassOrMotorStrengthIsAnErrorNamingTheField) {
  auto message = [](const WorldOptions& o) {
    try {
      World w(anymal(), o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const double nan = std::nan(""), inf = INFINITY;
  for (double m : {-1.0, nan, inf}) {
    WorldOptions o;
    o.payload.mass = m;
    EXPECT_NE(message(o).find("payload.mass"), std::string::npos) << m << ": " << message(o);
  }
  for (double k : {0.0, -0.5, nan, inf}) {
    WorldOptions o;
    o.motor_strength = k;
    EXPECT_NE(message(o).find("motor_strength"), std::string::npos) << k << ": " << message(o);
  }
  WorldOptions fixed;
  fixed.fixed_base = true;
  World w(anymal(), fixed);
  EXPECT_THROW(w.applyBaseVelocityChange(Vec3(1, 0, 0)), Error);
}

// ---- push ---------------------------------------------------------------------------------------------
// A tumbling robot with moving joints and a payload, in zero gravity: the push adds M dv to the
// whole robot's momentum (M: the model's bodies plus the payload, summed here) at the instant it is
// applied, leaves the base's angular velocity and the joint rates alone, and the momentum it gave
// is still there after the next step (nothing external acts).
TEST_P(Axes, APushChangesTheRobotsMomentumByItsTotalMassTimesDv) {
  WorldOptions o;
  o.engine = GetParam();
  o.gravity = 0.0;
  o.payload.mass = 3.0;
  o.payload.p_B = Vec3(0.15, -0.05, 0.08);
  const robot::Robot& r = anymal();
  World w(r, o);
  const int n = w.numJoints();
  VecX qd(n);
  for (int i = 0; i < n; ++i) qd[i] = 0.8 * std::sin(1.0 + i);
  w.reset(Vec3(0, 0, 2), rpy(0.3, -0.2, 0.9), r.config.default_joint_pos, qd, Vec3(0.3, -0.1, 0.2),
          Vec3(0.4, -0.3, 0.6));
  for (int k = 0; k < 7; ++k) w.step();

  const robot::RobotState s0 = w.state();
  const Momentum m0 = momentum(r, s0, o.payload);
  EXPECT_DOUBLE_EQ(m0.mass, r.model.totalMass() + 3.0);
  const Vec3 dv(0.5, -0.3, 0.1);
  w.applyBaseVelocityChange(dv);
  const robot::RobotState s1 = w.state();
  const Momentum m1 = momentum(r, s1, o.payload);

  const Vec3 expected = m0.mass * dv;
  const double err = (m1.P - m0.P - expected).norm();
  std::printf("[ %s ] M = %.6f kg, |M dv| = %.6f kg m/s, momentum change error %.3g, COM velocity change %.9f %.9f %.9f\n",
              engineName(GetParam()), m0.mass, expected.norm(), err, (m1.P - m0.P).x() / m0.mass,
              (m1.P - m0.P).y() / m0.mass, (m1.P - m0.P).z() / m0.mass);
  EXPECT_LT(err, 1e-9 * expected.norm());
  EXPECT_LT(((m1.P - m0.P) / m0.mass - dv).norm(), 1e-10) << "the whole robot's COM velocity changes by dv";
  EXPECT_LT((s1.w_WB_W - s0.w_WB_W).norm(), 1e-12) << "the base's angular velocity is unchanged";
  EXPECT_LT((s1.qd - s0.qd).cwiseAbs().maxCoeff(), 1e-12) << "joint rates are unchanged";
  EXPECT_LT((s1.v_WBcom_W - s0.v_WBcom_W - dv).norm(), 1e-12) << "the base COM gains dv";

  // Momentum conservation over a step: the push is in the engine's state, not only in the readout.
  w.step();
  const Momentum m2 = momentum(r, w.state(), o.payload);
  const double kept = (m2.P - m0.P - expected).norm();
  std::printf("[ %s ] after one more step: momentum differs from P0 + M dv by %.3g kg m/s\n", engineName(GetParam()),
              kept);
  EXPECT_LT(kept, 1e-3 * expected.norm());
}

// ---- payload ------------------------------------------------------------------------------------------
// The combined base by another route than the World's: everything moved to the base origin, summed,
// then moved back to the combined COM. Whole-robot mass and COM from the bodies plus the point mass.
TEST_P(Axes, APayloadAddsItsMassAtItsPlaceAndTheBaseInertiaByTheParallelAxisTheorem) {
  const robot::Robot& r = anymal();
  WorldOptions o;
  o.engine = GetParam();
  o.payload.mass = 5.0;
  o.payload.p_B = Vec3(0.2, 0.05, 0.12);
  World w(r, o);

  const robot::Inertial& b0 = r.model.bodies[0].inertial;
  const double M = b0.mass + 5.0;
  const Vec3 c = (b0.mass * b0.p_BCom + 5.0 * o.payload.p_B) / M;
  const Mat3 I_origin = b0.I_Com_B + pointInertia(b0.mass, b0.p_BCom) + pointInertia(5.0, o.payload.p_B);
  const Mat3 I_c = I_origin - pointInertia(M, c);
  const robot::Inertial& merged = w.robot().model.bodies[0].inertial;
  EXPECT_DOUBLE_EQ(merged.mass, M);
  EXPECT_LT((merged.p_BCom - c).norm(), 1e-14);
  EXPECT_LT((merged.I_Com_B - I_c).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(w.robot().model.totalMass(), r.model.totalMass() + 5.0, 1e-12);
  for (std::size_t b = 1; b < r.model.bodies.size(); ++b)
    EXPECT_EQ(w.robot().model.bodies[b].inertial.mass, r.model.bodies[b].inertial.mass);

  // What the engine simulates: the base COM it reports, and the whole robot's COM from its state.
  const Vec3 p_WB(0.3, -0.2, 1.0);
  const Quat q_WB = rpy(0.1, 0.2, -0.4);
  w.reset(p_WB, q_WB, r.config.default_joint_pos);
  const robot::RobotState s = w.state();
  EXPECT_LT((s.p_WBcom - (p_WB + q_WB * c)).norm(), 1e-9) << "the engine's base COM is the combined one";
  const Momentum hand = momentum(r, s, o.payload);
  robot::Robot merged_robot = w.robot();
  const Momentum from_merged = momentum(merged_robot, s, WorldOptions::Payload{});
  std::printf("[ %s ] total mass %.6f kg, whole-robot COM %.6f %.6f %.6f (merged model: %.3g m away)\n",
              engineName(GetParam()), hand.mass, hand.p_com.x(), hand.p_com.y(), hand.p_com.z(),
              (from_merged.p_com - hand.p_com).norm());
  EXPECT_LT((from_merged.p_com - hand.p_com).norm(), 1e-12);
}

// The engine's base inertia is the combined one: a free block (zero gravity) tumbling with a payload
// far off its centre keeps its angular momentum R I R^T w about the COM constant when I is the
// parallel-axis inertia computed here; with the block's own inertia it would not be.
TEST_P(Axes, AFreeTumblingBlockWithAPayloadKeepsTheAngularMomentumOfTheCombinedInertia) {
  const Block blk;
  WorldOptions o;
  o.engine = GetParam();
  o.gravity = 0.0;
  o.payload.mass = 1.0;
  o.payload.p_B = Vec3(0.08, 0.03, 0.02);
  World w(robot::loadRobot(writeBlock("tumble", blk)), o);
  // The wheel sits at the block's centre: the rigid part is block + wheel + point mass.
  const double m_rigid0 = blk.mass + blk.wheel_mass;
  const Vec3 c = o.payload.mass * o.payload.p_B / (m_rigid0 + o.payload.mass);
  const Mat3 I_wheel = Vec3::Constant(blk.wheel_inertia).asDiagonal();
  const Mat3 I_c = blk.inertia() + I_wheel + pointInertia(m_rigid0, -c) + pointInertia(o.payload.mass, o.payload.p_B - c);
  const Mat3 I_plain = blk.inertia() + I_wheel;
  const Vec3 w0(0.6, -0.4, 0.5);
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(1), VecX::Zero(1), Vec3::Zero(), w0);
  auto L = [&](const Mat3& I) {
    const robot::RobotState s = w.state();
    const Mat3 R = s.q_WB.toRotationMatrix();
    return Vec3(R * I * R.transpose() * s.w_WB_W);
  };
  const Vec3 L0 = L(I_c), L0_plain = L(I_plain);
  double drift = 0.0, drift_plain = 0.0;
  for (int k = 0; k < 400; ++k) {
    w.step();
    drift = std::max(drift, (L(I_c) - L0).norm() / L0.norm());
    drift_plain = std::max(drift_plain, (L(I_plain) - L0_plain).norm() / L0_plain.norm());
  }
  std::printf("[ %s ] over 2 s: angular momentum drift %.3g with the combined inertia, %.3g with the block's own\n",
              engineName(GetParam()), drift, drift_plain);
  EXPECT_LT(drift, 0.01);
  EXPECT_GT(drift_plain, 0.1);
}

// Standing with 5 kg on its back: the feet carry the extra weight, the base sags a little and the
// robot stays up and level.
TEST_P(Axes, StandingWithAFiveKilogramPayloadTheBaseSagsButStaysUp) {
  const robot::Robot& r = anymal();
  const double g = 9.81;
  WorldOptions plain_o = standingOptions(GetParam());
  World plain(r, plain_o);
  plain.addTerrain(flatGround());
  const StandReport rep0 = runStand(plain);
  WorldOptions o = plain_o;
  o.payload.mass = 5.0;
  o.payload.p_B = Vec3(0.0, 0.0, 0.1);
  World loaded(r, o);
  loaded.addTerrain(flatGround());
  const StandReport rep = runStand(loaded);
  const double weight = (r.model.totalMass() + 5.0) * g;
  std::printf("[ %s ] steady height %.4f m without, %.4f m with 5 kg (sag %.2f mm); tilt %.3f deg; feet carry %.1f N "
              "of %.1f N\n",
              engineName(GetParam()), rep0.steady_height, rep.steady_height,
              1e3 * (rep0.steady_height - rep.steady_height), rep.max_tilt / kDeg, rep.final_foot_force, weight);
  EXPECT_GT(rep0.steady_height - rep.steady_height, 1e-4) << "the base sags under the payload";
  EXPECT_GT(rep.steady_height, 0.40) << "and stays up";
  EXPECT_LT(rep.max_tilt, 2.0 * kDeg);
  EXPECT_LT(rep.max_other_force, 1e-6) << "nothing but the feet touches the ground";
  EXPECT_NEAR(rep.final_foot_force, weight, 0.02 * weight);
}

// ---- ground friction ------------------------------------------------------------------------------
// A block on a plane tilted by theta, mu = robot x ground coefficient: it holds while
// tan(theta) < mu (here tan(theta) = 0.9 mu) and slides at g (sin - mu cos) when tan(theta) > mu
// (tan(theta) = 1.1 mu and 1.5 mu), the ground's coefficient changed at a fixed angle.
namespace {
struct Slide {
  double moved = 0.0;          // m, along the slope over the measured second
  double acceleration = 0.0;   // m/s^2: x(t) = x0 + v0 t + a t^2 / 2 fitted to that second by least squares
};
Slide slideOn(const WorldOptions& options, double theta) {
  const Block blk;
  World w(robot::loadRobot(writeBlock("slope", blk)), options);
  terrain::Geometry g;
  terrain::Box plane;
  plane.half_extents = Vec3(10, 2, 0.5);
  plane.pitch = theta;  // the +x end lower: downhill along R (1, 0, 0)
  g.boxes.push_back(plane);
  w.addTerrain(g);
  const Quat q(Eigen::AngleAxisd(theta, Vec3::UnitY()));
  const Vec3 down = q * Vec3::UnitX();
  w.reset(q * Vec3(0, 0, 0.5 + 0.5 * blk.size.z() + 1e-4), q, VecX::Zero(1));
  const int settle = 40, steps = 200;  // 0.2 s to land, then 1 s measured
  for (int k = 0; k < settle; ++k) w.step();
  MatX A(steps + 1, 3);
  VecX x(steps + 1);
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) w.step();
    const double t = k * options.dt;
    A.row(k) << 1.0, t, 0.5 * t * t;
    x[k] = w.state().p_WB.dot(down);
  }
  Slide s;
  s.moved = x[steps] - x[0];
  s.acceleration = A.colPivHouseholderQr().solve(x)[2];
  return s;
}
}  // namespace

TEST_P(Axes, ABlockOnATiltedPlaneHoldsBelowTheFrictionAngleAndSlidesAboveIt) {
  const double theta = 20.0 * kDeg, g = 9.81;
  for (double ratio : {0.5, 0.95, 1.05, 1.5}) {  // tan(theta) / mu
    WorldOptions o = standingOptions(GetParam());
    const double mu = std::tan(theta) / ratio;
    o.friction_ground = mu / o.friction_robot_static;
    const Slide s = slideOn(o, theta);
    const double expected = g * (std::sin(theta) - mu * std::cos(theta));
    std::printf("[ %s ] theta 20 deg, mu %.4f (tan/mu %.2f): moved %.3g m in 1 s, acceleration %.4f m/s^2 (law %.4f)\n",
                engineName(GetParam()), mu, ratio, s.moved, s.acceleration, ratio < 1 ? 0.0 : expected);
    if (ratio < 1) {
      EXPECT_LT(std::abs(s.moved), 1e-3) << "holds at tan(theta) = " << ratio << " mu";
    } else {
      EXPECT_NEAR(s.acceleration, expected, 0.03 * expected) << "slides at tan(theta) = " << ratio << " mu";
    }
  }
}

// MuJoCo's own defaults (pyramidal cone, impratio 1): the block still slides at the law's
// acceleration above the friction angle, but below it creeps a few millimetres a second instead of
// holding (soft friction rows; the standing options above hold it to 0.01 mm). Pinned as measured on
// 2.2.2 (1.4 mm at tan(theta) = 0.5 mu, 2.7 mm at 0.95 mu), so a suite on MuJoCo's defaults knows
// that its low-friction levels also measure this creep.
TEST(MujocoFriction, UnderMujocosDefaultConeABlockBelowTheFrictionAngleCreepsMillimetres) {
  const double theta = 20.0 * kDeg;
  for (double ratio : {0.5, 0.95}) {
    WorldOptions o;
    o.engine = Engine::Mujoco;
    o.friction_ground = std::tan(theta) / ratio / o.friction_robot_static;
    const Slide s = slideOn(o, theta);
    std::printf("[ mujoco defaults ] tan/mu %.2f: moved %.3g m in 1 s\n", ratio, s.moved);
    EXPECT_GT(s.moved, 1e-3) << "tan/mu " << ratio;
    EXPECT_LT(s.moved, 1e-2) << "tan/mu " << ratio;
  }
}

// ---- motor strength -----------------------------------------------------------------------------
// The same state, nominal and k: an explicit model's applied torque is exactly k times its own
// (the PD's checked against its law by hand, including a joint at its effort limit; the DC motor's
// with its torque-speed bound binding: the factor comes after the model's limits).
TEST_P(Axes, MotorStrengthScalesAnExplicitActuatorsTorqueExactly) {
  for (const std::string type : {"pd", "dc_motor"}) {
    robot::Robot r = anymal();
    r.config.actuator.type = type;
    r.config.actuator.kp = 80.0;
    r.config.actuator.kd = 2.0;
    const double limit = r.config.actuator.effort_limit;
    auto torqueAfterOneStep = [&](double k, VecX& q_out, VecX& qd_out) {
      WorldOptions o;
      o.engine = GetParam();
      o.fixed_base = true;
      o.motor_strength = k;
      World w(r, o);
      const int n = w.numJoints();
      VecX q = r.config.default_joint_pos, qd(n);
      for (int i = 0; i < n; ++i) {
        q[i] += 0.2 * std::cos(0.7 * i);
        qd[i] = 3.0 * std::sin(1.3 * i);
      }
      q[0] += 1.0;  // 80 N m/rad over 1.2 rad: beyond the effort limit, clipped
      qd[0] = -5.0;  // and the DC curve's bound at -5 rad/s, 120 (-1 + 5 / 7.5) = -40 N m, binds
      w.reset(Vec3(0, 0, 1), Quat::Identity(), q, qd);
      w.setJointTargets(r.config.default_joint_pos);
      q_out = q;
      qd_out = qd;
      w.step();
      return VecX(w.state().tau);
    };
    VecX q, qd;
    const VecX nominal = torqueAfterOneStep(1.0, q, qd);
    for (double k : {0.6, 1.3}) {
      const VecX scaled = torqueAfterOneStep(k, q, qd);
      for (int i = 0; i < nominal.size(); ++i) EXPECT_EQ(scaled[i], k * nominal[i]) << type << " joint " << i << " k " << k;
    }
    if (type == "pd") {
      for (int i = 0; i < nominal.size(); ++i) {
        const double law = std::clamp(80.0 * (r.config.default_joint_pos[i] - q[i]) - 2.0 * qd[i], -limit, limit);
        EXPECT_NEAR(nominal[i], law, 1e-12 * limit) << "joint " << i;
      }
      EXPECT_EQ(std::abs(nominal[0]), limit) << "joint 0 is clipped, and its torque still scales by k";
    } else {
      const double sat = r.config.actuator.saturation_effort, vlim = r.config.actuator.velocity_limit;
      EXPECT_NEAR(nominal[0], sat * (-1.0 - qd[0] / vlim), 1e-12 * sat) << "the DC curve binds on joint 0";
    }
    std::printf("[ %s ] %s: joint 0 %.4f N m nominal (limit %.1f), joint 5 %.6f N m; x0.6 and x1.3 exactly\n",
                engineName(GetParam()), type.c_str(), nominal[0], limit, nominal[5]);
  }
}

// The implicit drive's kp, kd and effort limit are k times: saturated, the engine's torque is k
// times the limit; unsaturated, each engine's drive law with k kp, k kd gives the torque it reports.
// MuJoCo's (Euler) is the PD of the start state, so exactly k times the nominal; Bullet's reproduces
// the continuous law's modes over the step, which are not linear in the gains: at k = 0.5 it gives
// 0.60 of the nominal here, not 0.5 (its law at any state is still k times: kp, kd and the limit are).
namespace {
// docs/joint_dynamics.md's law for Bullet's drive, alone on a joint of inertia I: the step's
// velocity qd' = alpha qd0 + beta e0, alpha = mu1 mu2, beta = (1 + alpha - mu1 - mu2) / dt, mu =
// exp(r dt) for the roots r of I r^2 + kd r + kp; the torque it reports is I (qd' - qd0) / dt.
double bulletDriveTorque(double I, double kp, double kd, double e0, double qd0, double dt) {
  using C = std::complex<double>;
  const C sq = std::sqrt(C(kd * kd - 4.0 * I * kp, 0.0));
  const C mu1 = std::exp((-kd + sq) / (2.0 * I) * dt), mu2 = std::exp((-kd - sq) / (2.0 * I) * dt);
  const double alpha = (mu1 * mu2).real(), beta = (1.0 + alpha - (mu1 + mu2).real()) / dt;
  return I * (alpha * qd0 + beta * e0 - qd0) / dt;
}
}  // namespace

TEST_P(Axes, MotorStrengthScalesTheImplicitDrivesGainsAndLimit) {
  const Rig rig;
  const double kp = 300, kd = 10, limit = 50, I = rig.pivotInertia();
  const fs::path yaml = writeRig("implicit_strength", rig,
                                 fmt::format("actuator: {{type: implicit_pd, kp: {}, kd: {}, effort_limit: {}}}", kp, kd, limit));
  auto driveTorque = [&](double k, double e0, double qd0) {
    WorldOptions o;
    o.engine = GetParam();
    o.fixed_base = true;
    o.gravity = 0.0;
    o.motor_strength = k;
    World w(robot::loadRobot(yaml), o);
    VecX q(1), qd(1), target(1);
    q << 0.0;
    qd << qd0;
    target << e0;
    w.reset(Vec3(0, 0, 1), Quat::Identity(), q, qd);
    w.setJointTargets(target);
    w.step();
    return w.state().tau[0];
  };
  for (double k : {0.5, 1.5}) {
    // Saturated: 300 N m/rad over 2 rad is far beyond the limit.
    EXPECT_NEAR(driveTorque(k, 2.0, 0.0), k * limit, 1e-9 * limit) << "k " << k;
    const double e0 = 0.05, qd0 = 0.4;
    const double nominal = driveTorque(1.0, e0, qd0), scaled = driveTorque(k, e0, qd0);
    const double law = GetParam() == Engine::Mujoco ? k * (kp * e0 - kd * qd0)
                                                    : bulletDriveTorque(I, k * kp, k * kd, e0, qd0, 0.005);
    std::printf("[ %s ] k %.1f: drive torque %.6f N m, nominal %.6f (ratio %.6f), the engine's law with k kp, k kd: %.6f\n",
                engineName(GetParam()), k, scaled, nominal, scaled / nominal, law);
    EXPECT_NEAR(scaled, law, 1e-6 * std::abs(law)) << "k " << k;
    if (GetParam() == Engine::Mujoco) {
      EXPECT_NEAR(scaled, k * nominal, 1e-12 * std::abs(nominal));
    }
  }
}
