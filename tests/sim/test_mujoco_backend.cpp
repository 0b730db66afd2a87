// The MuJoCo backend (src/sim/mujoco_backend.cpp) on its own: each quantity it reports against a
// closed form, the terrain description or an independent recursion, never against its own output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/terrain.hpp"
#include "sim/backend.hpp"
#include "support/flat_world.hpp"

using namespace gecco;
using namespace gecco::sim;
using namespace gecco::sim::detail;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<FootSpec> feetOf(const robot::Robot& r) {
  std::vector<FootSpec> feet;
  for (const auto& f : r.config.feet) {
    const auto& fr = r.model.frame(f.frame);
    feet.push_back(FootSpec{fr.body, fr.T_BF * f.offset_F, f.radius});
  }
  return feet;
}

std::unique_ptr<Backend> make(const robot::Robot& r, const WorldOptions& o) {
  WorldOptions m = o;
  m.engine = Engine::Mujoco;
  return makeMujocoBackend(r, m, feetOf(r));
}

Iso3 pose(const Vec3& p, const Quat& q = Quat::Identity()) {
  Iso3 T = Iso3::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = p;
  return T;
}

using test::anymal;

// A base and one arm on a revolute joint about y through the base origin: the arm's centre of
// mass `com_below` under the joint, its principal moment `i_com`. `base_sphere`: the base carries a
// sphere collision of that radius (0: no collision at all).
struct Rig {
  double mass = 1.0;
  double com_below = 0.25;
  double i_com = 0.001;
  double base_sphere = 0.0;
  double pivotInertia() const { return i_com + mass * com_below * com_below; }
};

robot::Robot rigRobot(const std::string& name, const Rig& rig) {
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "sim_mujoco_backend" / name;
  fs::create_directories(dir);
  const std::string collision =
      rig.base_sphere > 0
          ? fmt::format("<collision><origin xyz=\"0 0 0\"/><geometry><sphere radius=\"{}\"/></geometry></collision>",
                        rig.base_sphere)
          : std::string();
  std::ofstream(dir / "rig.urdf") << fmt::format(R"(<robot name="rig">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="10"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>{}</link>
  <joint name="J" type="continuous"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit effort="1000" velocity="1000"/></joint>
  <link name="arm"><inertial><origin xyz="0 0 {}"/><mass value="{}"/>
    <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
)",
                                                 collision, -rig.com_below, rig.mass, rig.i_com, rig.i_com, rig.i_com);
  std::ofstream(dir / "robot.yaml") << fmt::format(R"(name: rig
urdf: rig.urdf
base: base
joint_order: [J]
default_joint_pos: [0.0]
feet:
  - {{name: TIP, frame: arm, offset: [0.0, 0.0, {}], radius: 0.01}}
termination_bodies: []
spawn_height: 1.0
)",
                                                   -rig.com_below);
  return robot::loadRobot(dir / "robot.yaml");
}

WorldOptions rigOptions(double gravity) {
  WorldOptions o;
  o.engine = Engine::Mujoco;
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

std::vector<double> swing(const robot::Robot& r, double armature, double q0, double seconds) {
  const WorldOptions o = rigOptions(9.81);
  auto b = make(r, o);
  robot::JointDynamics jd;
  jd.armature = VecX::Constant(1, armature);
  jd.friction = VecX::Zero(1);
  jd.damping = VecX::Zero(1);
  b->setJointDynamics(jd, nullptr);
  b->reset(pose(Vec3(0, 0, 1)), VecX::Constant(1, q0), VecX::Zero(1), Vec3::Zero(), Vec3::Zero());
  VecX q(1), qd(1);
  const VecX zero = VecX::Zero(1);
  std::vector<double> out;
  const int steps = static_cast<int>(std::lround(seconds / o.dt));
  for (int k = 0; k < steps; ++k) {
    b->jointState(q, qd);
    b->step(zero, zero, q, qd);
    b->jointState(q, qd);
    out.push_back(q[0]);
  }
  return out;
}

}  // namespace

TEST(MujocoBackend, PendulumSmallAnglePeriodIsTwoPiRootIOverMgl) {
  const Rig rig;
  const robot::Robot r = rigRobot("pendulum", rig);
  const double expected = 2.0 * kPi * std::sqrt(rig.pivotInertia() / (rig.mass * 9.81 * rig.com_below));
  const double period = meanPeriod(swing(r, 0.0, 0.02, 12.0), rigOptions(9.81).dt);
  EXPECT_NEAR(period / expected, 1.0, 0.005) << "period " << period << " s, closed form " << expected << " s";
}

TEST(MujocoBackend, ArmatureLengthensThePeriodBySqrtOfTheInertiaRatio) {
  const Rig rig;
  const robot::Robot r = rigRobot("pendulum_armature", rig);
  const double a = 0.05;  // comparable to the arm's own 0.0635 kg m^2
  const double dt = rigOptions(9.81).dt;
  const double plain = meanPeriod(swing(r, 0.0, 0.02, 12.0), dt);
  const double heavy = meanPeriod(swing(r, a, 0.02, 12.0), dt);
  const double ratio = std::sqrt((rig.pivotInertia() + a) / rig.pivotInertia());
  EXPECT_NEAR(heavy / plain, ratio, 0.005 * ratio);
}

// I q'' = kp (q* - q) - kd q'. MuJoCo's implicit integrator solves (I + dt kd) qacc = kp (q* - q) -
// kd qd (kd integrated implicitly), its Euler integrator I qacc = kp (q* - q) - kd qd; then both
// qd += dt qacc, q += dt qd. That recursion, written here, is the reference; the continuous solution
// bounds how far the discretisation may stray.
void expectServoFollowsItsDiscreteLaw(MujocoOptions::Integrator integrator) {
  const Rig rig;
  const robot::Robot r = rigRobot(integrator == MujocoOptions::Integrator::Euler ? "drive_euler" : "drive", rig);
  WorldOptions o = rigOptions(0.0);
  o.mujoco.integrator = integrator;
  const double implicit_kd = integrator == MujocoOptions::Integrator::Implicit ? 1.0 : 0.0;
  const double I = rig.pivotInertia(), kp = 10.0, kd = 2.0, limit = 100.0;
  auto b = make(r, o);
  const ImplicitDrive drive{kp, kd, limit};
  b->setJointDynamics(robot::JointDynamics{}, &drive);
  b->reset(pose(Vec3(0, 0, 1)), VecX::Zero(1), VecX::Zero(1), Vec3::Zero(), Vec3::Zero());
  const VecX target = VecX::Constant(1, 1.0), zero = VecX::Zero(1);
  VecX q(1), qd(1), tau(1);
  double q_ref = 0.0, qd_ref = 0.0, worst = 0.0, worst_continuous = 0.0;
  const double wn = std::sqrt(kp / I), z = kd / (2.0 * std::sqrt(kp * I)), s = std::sqrt(z * z - 1.0);
  const double r1 = -wn * (z - s), r2 = -wn * (z + s);
  for (int k = 1; k <= 400; ++k) {
    b->jointState(q, qd);
    const double tau_ref = kp * (1.0 - q_ref) - kd * qd_ref;
    b->step(zero, target, q, qd);
    b->driveTorques(tau);
    EXPECT_NEAR(tau[0], tau_ref, 1e-9 * kp) << "step " << k;
    qd_ref += o.dt * tau_ref / (I + implicit_kd * o.dt * kd);
    q_ref += o.dt * qd_ref;
    b->jointState(q, qd);
    worst = std::max(worst, std::abs(q[0] - q_ref));
    const double t = k * o.dt;
    const double x = 1.0 + (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r1 - r2);
    worst_continuous = std::max(worst_continuous, std::abs(q[0] - x));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_continuous, 0.02);  // 2 % of the step
  EXPECT_NEAR(q[0], 1.0, 1e-3);       // settled at the target after 2 s
}

TEST(MujocoBackend, ImplicitDriveFollowsTheImplicitEulerLawOfTheServoUnderTheImplicitIntegrator) {
  expectServoFollowsItsDiscreteLaw(MujocoOptions::Integrator::Implicit);
}

TEST(MujocoBackend, ImplicitDriveFollowsTheExplicitLawOfTheServoUnderEuler) {
  expectServoFollowsItsDiscreteLaw(MujocoOptions::Integrator::Euler);
}

TEST(MujocoBackend, ImplicitDriveTorqueIsClampedToTheEffortLimit) {
  const robot::Robot r = rigRobot("drive_limit", Rig{});
  auto b = make(r, rigOptions(0.0));
  const ImplicitDrive drive{1000.0, 0.0, 3.0};
  b->setJointDynamics(robot::JointDynamics{}, &drive);
  b->reset(pose(Vec3(0, 0, 1)), VecX::Zero(1), VecX::Zero(1), Vec3::Zero(), Vec3::Zero());
  VecX q(1), qd(1), tau(1);
  b->jointState(q, qd);
  b->step(VecX::Zero(1), VecX::Constant(1, 1.0), q, qd);
  b->driveTorques(tau);
  EXPECT_DOUBLE_EQ(tau[0], 3.0);
  // Alone on the arm (no gravity), 3 N m for one step: qd = dt 3 / I.
  b->jointState(q, qd);
  EXPECT_NEAR(qd[0], 0.005 * 3.0 / Rig{}.pivotInertia(), 1e-12);
}

TEST(MujocoBackend, ExplicitTorqueActsForOneStepOnly) {
  const Rig rig;
  const robot::Robot r = rigRobot("explicit", rig);
  const WorldOptions o = rigOptions(0.0);
  auto b = make(r, o);
  b->reset(pose(Vec3(0, 0, 1)), VecX::Zero(1), VecX::Zero(1), Vec3::Zero(), Vec3::Zero());
  VecX q(1), qd(1);
  b->jointState(q, qd);
  b->step(VecX::Constant(1, 2.0), VecX::Zero(1), q, qd);
  b->jointState(q, qd);
  const double qd1 = 2.0 * o.dt / rig.pivotInertia();
  EXPECT_NEAR(qd[0], qd1, 1e-12);
  b->step(VecX::Zero(1), VecX::Zero(1), q, qd);
  b->jointState(q, qd);
  EXPECT_NEAR(qd[0], qd1, 1e-12);  // no torque the second step: the velocity stays
}

namespace {

struct Stand {
  double force_sum = 0.0;       // mean summed terrain normal force over the last steps
  int non_foot_contacts = 0;
  int contacts = 0;
  double base_speed = 0.0;      // largest |v_WBcom| over the last steps
  double base_omega = 0.0;
  double base_z = 0.0;
};

// Elliptic cones with impratio 100 (MuJoCo Menagerie's quadruped setting): under MuJoCo's default
// pyramidal cone and impratio 1 the soft friction creeps, and the standing feet splay by ~8 cm in
// 4 s while the base sinks.
WorldOptions standOptions(MujocoOptions::Integrator integrator) {
  WorldOptions o;
  o.mujoco.integrator = integrator;
  o.mujoco.cone = MujocoOptions::Cone::Elliptic;
  o.mujoco.impratio = 100.0;
  return o;
}

// `implicit_drive`: the drive as MuJoCo's servo (kp 400, kd 10); else the same PD as explicit torques.
Stand standOnFlatBox(const WorldOptions& o, bool implicit_drive, int settle_steps, int measure_steps) {
  const robot::Robot& r = anymal();
  auto b = make(r, o);
  terrain::Geometry g;
  terrain::Box floor;
  floor.center = Vec3(0, 0, -0.5);
  floor.half_extents = Vec3(5, 5, 0.5);
  g.boxes.push_back(floor);
  b->addTerrain(g);
  const double kp = 400.0, kd = 10.0;
  const ImplicitDrive drive{kp, kd, 80.0};
  b->setJointDynamics(robot::JointDynamics{}, implicit_drive ? &drive : nullptr);
  const VecX q0 = r.config.default_joint_pos;
  b->reset(pose(Vec3(0, 0, r.config.nominal_base_height + 0.01)), q0, VecX::Zero(12), Vec3::Zero(), Vec3::Zero());
  const auto feet = feetOf(r);
  VecX q(12), qd(12);
  const VecX zero = VecX::Zero(12);
  RawState raw;
  robot::RobotState st;
  std::vector<TerrainContact> contacts;
  Stand out;
  for (int k = 0; k < settle_steps + measure_steps; ++k) {
    b->jointState(q, qd);
    b->step(implicit_drive ? zero : VecX(kp * (q0 - q) - kd * qd), q0, q, qd);
    if (k < settle_steps) continue;
    b->terrainContacts(contacts);
    b->readRaw(raw, st);
    double sum = 0.0;
    for (const auto& c : contacts) {
      sum += c.normal_force;
      ++out.contacts;
      bool on_foot = false;
      for (std::size_t f = 0; f < feet.size(); ++f) {
        if (c.body != feet[f].body) continue;
        const auto& shape = r.model.bodies[c.body].collisions.at(c.shape);
        on_foot = on_foot || (shape.type == robot::ShapeType::Sphere &&
                              (c.p_W - st.feet[f].p_W).norm() <= feet[f].radius + o.foot_contact_tolerance);
      }
      if (!on_foot) ++out.non_foot_contacts;
    }
    out.force_sum += sum / measure_steps;
    out.base_speed = std::max(out.base_speed, raw.v_WBcom_W.norm());
    out.base_omega = std::max(out.base_omega, raw.w_WB_W.norm());
    out.base_z = raw.T_WB.translation().z();
  }
  return out;
}

}  // namespace

void expectStandsStill(const Stand& s) {
  const double weight = anymal().model.totalMass() * 9.81;
  EXPECT_NEAR(s.force_sum / weight, 1.0, 0.01) << "normal force " << s.force_sum << " N, m g " << weight << " N";
  EXPECT_GE(s.contacts, 4 * 200);  // every foot, every step
  EXPECT_EQ(s.non_foot_contacts, 0);
  EXPECT_LT(s.base_speed, 1e-3);
  EXPECT_LT(s.base_omega, 1e-3);
  // The stiff PD holds the default pose: the base near its kinematic standing height.
  EXPECT_NEAR(s.base_z, anymal().config.nominal_base_height, 0.02);
}

TEST(MujocoBackend, AnymalStandingOnABoxUnderExplicitPdCarriesItsWeightOnItsFeetAlone) {
  expectStandsStill(standOnFlatBox(standOptions(MujocoOptions::Integrator::Implicit), false, 600, 200));
}

TEST(MujocoBackend, AnymalStandingOnABoxOnTheServoDriveUnderEulerCarriesItsWeightOnItsFeetAlone) {
  // Not under 2.2.2's implicit integrator: there the servo's kd, integrated implicitly, and the
  // contact forces, solved with the plain mass matrix, disagree, and the standing robot rocks
  // (0.3 rad/s, feet lifting; the same drive in the air, or the same PD as explicit torques, settles).
  expectStandsStill(standOnFlatBox(standOptions(MujocoOptions::Integrator::Euler), true, 600, 200));
}

TEST(MujocoBackend, ResetReportsTheGivenStateInUrdfFrames) {
  // Base pose, COM velocity and angular velocity go in through MuJoCo's free-joint convention
  // (origin velocity, body-axes angular velocity) and must come back as given.
  const robot::Robot& r = anymal();
  auto b = make(r, WorldOptions{});
  const Quat q_WB = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())).normalized();
  const Vec3 p_WB(0.4, -0.2, 2.0), v(0.5, -0.3, 0.2), w(0.7, 0.1, -0.4);
  VecX q0 = r.config.default_joint_pos, qd0(12);
  for (int i = 0; i < 12; ++i) qd0[i] = 0.1 * (i + 1);
  b->reset(pose(p_WB, q_WB), q0, qd0, v, w);
  RawState raw;
  robot::RobotState st;
  b->readRaw(raw, st);
  EXPECT_LT((raw.T_WB.translation() - p_WB).norm(), 1e-12);
  EXPECT_LT((raw.T_WB.linear() - q_WB.toRotationMatrix()).norm(), 1e-12);
  EXPECT_LT((raw.p_WBcom - (p_WB + q_WB * r.model.bodies[0].inertial.p_BCom)).norm(), 1e-12);
  EXPECT_LT((raw.v_WBcom_W - v).norm(), 1e-12);
  EXPECT_LT((raw.w_WB_W - w).norm(), 1e-12);
  EXPECT_LT((st.q - q0).norm(), 1e-12);
  EXPECT_LT((st.qd - qd0).norm(), 1e-12);
  // Feet from the project's own kinematics (robot::footPositionInBase).
  for (std::size_t f = 0; f < r.config.feet.size(); ++f)
    EXPECT_LT((st.feet[f].p_W - (p_WB + q_WB * robot::footPositionInBase(r, f, q0))).norm(), 1e-9) << f;
}

TEST(MujocoBackend, FootVelocityIsTheDerivativeOfItsPosition) {
  // Independent of MuJoCo's velocity bookkeeping: a central difference of foot positions over a
  // free flight (no terrain, no gravity, no torques).
  const robot::Robot& r = anymal();
  WorldOptions o;
  o.gravity = 0.0;
  o.self_collision = false;
  auto b = make(r, o);
  VecX qd0(12);
  for (int i = 0; i < 12; ++i) qd0[i] = 0.3 * std::sin(i + 1.0);
  b->reset(pose(Vec3(0, 0, 1)), r.config.default_joint_pos, qd0, Vec3(0.2, 0.1, 0), Vec3(0.1, -0.2, 0.3));
  RawState raw;
  std::vector<robot::RobotState> st(3);
  VecX q(12), qd(12);
  const VecX zero = VecX::Zero(12);
  for (int k = 0; k < 3; ++k) {
    if (k > 0) {
      b->jointState(q, qd);
      b->step(zero, q, q, qd);
    }
    b->readRaw(raw, st[k]);
  }
  for (std::size_t f = 0; f < st[1].feet.size(); ++f) {
    const Vec3 fd = (st[2].feet[f].p_W - st[0].feet[f].p_W) / (2 * o.dt);
    EXPECT_LT((st[1].feet[f].v_W - fd).norm(), 2e-3 * std::max(1.0, fd.norm())) << f;
  }
}

TEST(MujocoBackend, RaysAgreeWithTheSurfaceMapOnEverySuiteTerrain) {
  for (const auto& name : terrain::terrainNames()) {
    const terrain::Terrain t = terrain::generate(terrain::loadTerrainSpec(name), TrialKey{5, name, 1, 17});
    auto b = make(anymal(), WorldOptions{});
    b->addTerrain(t.geometry);
    b->reset(pose(Vec3(-30.0, 0.0, 0.6)), anymal().config.default_joint_pos, VecX::Zero(12), Vec3::Zero(),
             Vec3::Zero());
    const Vec4 bounds = t.surface.boundsXY();
    const Vec2 z = t.surface.boundsZ();
    const double z_from = z.y() + 1.0, z_to = z.x() - 1.0;
    Rng rng(hashString(name) + 1);
    int hits = 0, disagree = 0;
    for (int i = 0; i < 3000; ++i) {
      const double x = rng.uniform(bounds[0] - 0.3, bounds[2] + 0.3), y = rng.uniform(bounds[1] - 0.3, bounds[3] + 0.3);
      const auto ours = t.surface.raycastDown(x, y, z_from);
      const auto mj = b->rayTestDown(x, y, z_from, z_to);
      if (ours.has_value() != mj.has_value()) {
        if (++disagree <= 5)
          ADD_FAILURE() << name << ": at (" << x << ", " << y << ") SurfaceMap " << (ours ? "hits" : "misses")
                        << ", MuJoCo " << (mj ? "hits" : "misses");
        continue;
      }
      if (!ours) continue;
      ++hits;
      if (std::abs(ours->p_W.z() - *mj) > 1e-3 && ++disagree <= 5)
        ADD_FAILURE() << name << ": at (" << x << ", " << y << ") SurfaceMap z " << ours->p_W.z() << ", MuJoCo z "
                      << *mj;
    }
    EXPECT_EQ(disagree, 0) << name;
    EXPECT_GT(hits, 1500) << name;
  }
}

TEST(MujocoBackend, RaysSeeTerrainAddedAfterTheLastResetAndStayInTheSegment) {
  auto b = make(anymal(), WorldOptions{});
  b->reset(pose(Vec3(0, 0, 0.6)), anymal().config.default_joint_pos, VecX::Zero(12), Vec3::Zero(), Vec3::Zero());
  EXPECT_FALSE(b->rayTestDown(3.0, 0.0, 2.0, -2.0).has_value());
  terrain::Geometry g;
  terrain::Box step;
  step.center = Vec3(3.0, 0.0, 0.1);
  step.half_extents = Vec3(0.5, 0.5, 0.1);
  g.boxes.push_back(step);
  b->addTerrain(g);
  const auto hit = b->rayTestDown(3.0, 0.0, 2.0, -2.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(*hit, 0.2, 1e-12);
  EXPECT_FALSE(b->rayTestDown(3.0, 0.0, 2.0, 0.25).has_value());  // the top is below the segment
  EXPECT_FALSE(b->rayTestDown(0.0, 0.0, 2.0, -2.0).has_value());  // the robot is never hit
  // A tilted box (a slope): Rz(yaw) Ry(pitch), top face through the centre's top point.
  terrain::Geometry s;
  terrain::Box slope;
  slope.center = Vec3(-3.0, 0.0, 0.0);
  slope.half_extents = Vec3(1.0, 1.0, 0.05);
  slope.pitch = -0.2;  // the +x end up
  s.boxes.push_back(slope);
  b->addTerrain(s);
  b->reset(pose(Vec3(0, 0, 0.6)), anymal().config.default_joint_pos, VecX::Zero(12), Vec3::Zero(), Vec3::Zero());
  for (double dx : {-0.5, 0.0, 0.4}) {
    const auto h = b->rayTestDown(-3.0 + dx, 0.3, 2.0, -2.0);
    ASSERT_TRUE(h.has_value());
    EXPECT_NEAR(*h, 0.05 / std::cos(0.2) + dx * std::tan(0.2), 1e-12) << dx;
  }
}

namespace {

// One cell, spacing 1, sample (1, 0) raised by 1: along the diagonal (0,0)-(1,1) the cell is the
// plane h = fx - fy where fx >= fy and flat (h = 0) elsewhere; along the other diagonal it would be
// h = fx where fx + fy <= 1.
terrain::HeightField oneCell() {
  terrain::HeightField hf;
  hf.origin = Vec2(10.0, 20.0);
  hf.spacing = 1.0;
  hf.nx = 2;
  hf.ny = 2;
  hf.heights = {0.0, 1.0, 0.0, 0.0};  // x fastest: (0,0) (1,0) (0,1) (1,1)
  return hf;
}

}  // namespace

TEST(MujocoBackend, HeightfieldRaysSplitEachCellAlongTheDiagonalFromIxIyToIx1Iy1) {
  // MuJoCo's ray test splits a cell along (ix, iy)-(ix+1, iy+1): the triangulation
  // terrain/geometry.hpp states (IsaacLab's, Bullet's with flipQuadEdges).
  auto b = make(anymal(), WorldOptions{});
  terrain::Geometry g;
  g.heightfields.push_back(oneCell());
  b->addTerrain(g);
  b->reset(pose(Vec3(0, 0, 0.6)), anymal().config.default_joint_pos, VecX::Zero(12), Vec3::Zero(), Vec3::Zero());
  for (const Vec2& f : {Vec2(0.75, 0.25), Vec2(0.6, 0.2), Vec2(0.25, 0.75), Vec2(0.3, 0.6), Vec2(0.9, 0.5)}) {
    const double expected = f.x() >= f.y() ? f.x() - f.y() : 0.0;
    const auto h = b->rayTestDown(10.0 + f.x(), 20.0 + f.y(), 3.0, -3.0);
    ASSERT_TRUE(h.has_value()) << f.transpose();
    EXPECT_NEAR(*h, expected, 1e-6) << "at cell fraction " << f.transpose();
  }
}

TEST(MujocoBackend, HeightfieldContactsSplitEachCellAlongTheSameDiagonal) {
  // The collision side, which need not follow the ray code: a sphere pressed into the raised
  // triangle touches the plane h = fx - fy, whose normal is (-1, 1, 1)/sqrt(3); the other
  // diagonal's plane h = fx would push along (-1, 0, 1)/sqrt(2).
  Rig rig;
  rig.base_sphere = 0.05;
  const robot::Robot r = rigRobot("ball", rig);
  WorldOptions o;
  o.gravity = 0.0;
  auto b = make(r, o);
  terrain::Geometry g;
  g.heightfields.push_back(oneCell());
  b->addTerrain(g);
  const Vec3 n = Vec3(-1, 1, 1).normalized();
  const Vec3 on_plane(10.7, 20.2, 0.5);  // h = 0.7 - 0.2
  const Vec3 centre = on_plane + (rig.base_sphere - 0.002) * n;  // 2 mm deep
  b->reset(pose(centre), VecX::Zero(1), VecX::Zero(1), Vec3::Zero(), Vec3::Zero());
  std::vector<TerrainContact> contacts;
  b->terrainContacts(contacts);
  ASSERT_FALSE(contacts.empty());
  for (const auto& c : contacts) {
    EXPECT_EQ(c.body, 0);
    EXPECT_EQ(c.shape, 0);
    // The robot's side of the contact is the sphere's deepest point, against the normal.
    const Vec3 dir = (centre - c.p_W).normalized();
    EXPECT_GT(dir.dot(n), std::cos(2.0 * kPi / 180.0)) << "contact direction " << dir.transpose();
  }
}

TEST(MujocoBackend, TwoBackendsGivenTheSameInputsGiveTheSameBits) {
  const robot::Robot& r = anymal();
  const terrain::Terrain t = terrain::generate(terrain::loadTerrainSpec("rough"), TrialKey{3, "rough", 0, 2});
  auto run = [&](Backend& b, std::vector<double>& trace) {
    b.reset(pose(Vec3(0, 0, 0.7)), r.config.default_joint_pos, VecX::Zero(12), Vec3(0.3, 0, 0), Vec3::Zero());
    VecX q(12), qd(12), tau(12);
    RawState raw;
    robot::RobotState st;
    std::vector<TerrainContact> contacts;
    for (int k = 0; k < 300; ++k) {
      b.jointState(q, qd);
      VecX target = r.config.default_joint_pos;
      for (int i = 0; i < 12; ++i) target[i] += 0.2 * std::sin(0.05 * k + i);
      tau = 80.0 * (target - q) - 2.0 * qd;  // an explicit PD
      b.step(tau, target, q, qd);
      b.readRaw(raw, st);
      b.terrainContacts(contacts);
      for (int i = 0; i < 3; ++i) trace.push_back(raw.T_WB.translation()[i]);
      for (int i = 0; i < 3; ++i) trace.push_back(raw.v_WBcom_W[i]);
      for (int i = 0; i < 12; ++i) trace.push_back(st.qd[i]);
      for (const auto& f : st.feet) trace.push_back(f.v_W.z());
      for (const auto& c : contacts) trace.push_back(c.normal_force);
    }
  };
  WorldOptions o;
  auto a = make(r, o), b = make(r, o);
  a->addTerrain(t.geometry);
  b->addTerrain(t.geometry);
  std::vector<double> ta, tb, tb_again;
  run(*a, ta);
  run(*b, tb);
  run(*b, tb_again);  // the same backend after reset(): a fresh trial
  ASSERT_EQ(ta.size(), tb.size());
  ASSERT_EQ(ta.size(), tb_again.size());
  EXPECT_EQ(std::memcmp(ta.data(), tb.data(), ta.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(ta.data(), tb_again.data(), ta.size() * sizeof(double)), 0);
  // The trace is not trivially constant: the robot moved and touched the ground.
  EXPECT_GT(ta.size(), 300u * 22u);
}

// A read must not be part of the physics: a World is read at every policy step, more often with an
// observation delay line or by a diagnostic, and each must see the same trial. Two backends
// given the same inputs, one read after every step and one after every fourth, must stay bit-identical.
// (2.2.2's mj_step, fed the same qpos/qvel/ctrl, is not independent of mj_kinematics/mj_comPos/
// mj_comVel having been run in its mjData on the new state: before reads were computed in a second
// mjData, this test's trajectories parted by 1e-17 within the first four steps.)
TEST(MujocoBackend, ReadingTheStateBetweenStepsLeavesTheTrajectoryUnchanged) {
  const robot::Robot& r = anymal();
  const terrain::Terrain t = terrain::generate(terrain::loadTerrainSpec("rough"), TrialKey{3, "rough", 0, 2});
  auto run = [&](Backend& b, int read_every, std::vector<double>& trace) {
    b.reset(pose(Vec3(0, 0, 0.7)), r.config.default_joint_pos, VecX::Zero(12), Vec3(0.3, 0, 0), Vec3::Zero());
    VecX q(12), qd(12), tau(12);
    RawState raw;
    robot::RobotState st;
    std::vector<TerrainContact> contacts;
    for (int k = 1; k <= 400; ++k) {
      b.jointState(q, qd);
      VecX target = r.config.default_joint_pos;
      for (int i = 0; i < 12; ++i) target[i] += 0.2 * std::sin(0.05 * k + i);
      tau = 80.0 * (target - q) - 2.0 * qd;
      b.step(tau, target, q, qd);
      if (k % read_every == 0) {
        b.readRaw(raw, st);
        b.terrainContacts(contacts);
      }
      if (k % 4 == 0) {
        b.jointState(q, qd);
        for (int i = 0; i < 12; ++i) trace.push_back(q[i]);
        for (int i = 0; i < 12; ++i) trace.push_back(qd[i]);
        for (int i = 0; i < 3; ++i) trace.push_back(raw.T_WB.translation()[i]);
        for (int i = 0; i < 3; ++i) trace.push_back(raw.v_WBcom_W[i]);
      }
    }
  };
  WorldOptions o;
  auto a = make(r, o), b = make(r, o);
  a->addTerrain(t.geometry);
  b->addTerrain(t.geometry);
  std::vector<double> ta, tb;
  run(*a, 1, ta);
  run(*b, 4, tb);
  ASSERT_EQ(ta.size(), tb.size());
  std::size_t first = ta.size();
  for (std::size_t i = 0; i < ta.size() && first == ta.size(); ++i)
    if (std::memcmp(&ta[i], &tb[i], sizeof(double)) != 0) first = i;
  EXPECT_EQ(first, ta.size()) << "the trajectories part at value " << first << " (step " << 4 * (first / 30 + 1)
                              << "): " << ta[first] - tb[first];
}

TEST(MujocoBackend, ATriangleMeshTerrainIsRefusedWithAClearError) {
  auto b = make(anymal(), WorldOptions{});
  terrain::Geometry g;
  terrain::TriMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  g.meshes.push_back(m);
  try {
    b->addTerrain(g);
    FAIL() << "a triangle mesh was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot simulate a triangle mesh"), std::string::npos) << e.what();
  }
}

TEST(MujocoBackend, DescribeNamesTheVersionAndTheCombinedFriction) {
  WorldOptions o;
  o.friction_robot_static = 0.8;
  o.friction_ground = 0.5;
  const std::string d = mujocoDescribe(o);
  EXPECT_EQ(mujocoVersion(), "2.2.2");  // Debian's libmujoco-dev, the one scripts/setup installs
  EXPECT_NE(d.find("mujoco 2.2.2;"), std::string::npos) << d;
  EXPECT_NE(d.find("combined 0.4"), std::string::npos) << d;
  EXPECT_NE(d.find("integrator=euler"), std::string::npos) << d;  // MuJoCo's own default
  EXPECT_EQ(d.find('\n'), std::string::npos);
}
