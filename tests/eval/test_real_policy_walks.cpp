// THE REAL POLICY WALKS: NVIDIA's IsaacLab ANYmal C flat policy (../shared/checkpoints), loaded
// through policies/isaaclab_anymal_c_flat.yaml with its default actuator, on flat ground in
// sim::World, command (1, 0, 0) for 10 s at 50 Hz. Acceptance (Newton's replay test): no moving body
// below 0.1 m, more than 9 m along its heading, forward speed within 0.9 - 1.1 m/s. Also from a spawn
// yaw of 90 degrees, where a world-frame velocity bug would show. The robot-relative form of the rule
// (eval::FlatWalkAcceptance) asks ANYmal C's base to stay above half its 0.549 m as well, and the
// Unitree Go2 (nominal 0.319 m) for shapes above 0.1 x 0.319 / 0.549 = 0.0581 m, the base above 0.1595 m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gecco/eval/flat_walk.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"
#include "../policy/policy_test_support.hpp"
#include "support/shared_data.hpp"

namespace gp = gecco::policy;
namespace ge = gecco::eval;
using namespace gecco;

namespace {

struct Acceptance {
  double distance, speed, lowest, lowest_shape, drift, lowest_base;
};

/// Recomputes the acceptance numbers from the rollout's samples (not from its own summary).
Acceptance measure(const ge::FlatWalkResult& r, double yaw0) {
  const auto& a = r.samples.front();
  const auto& b = r.samples.back();
  const Vec2 h(std::cos(yaw0), std::sin(yaw0));
  // Second half of the run: the start-up transient excluded.
  const ge::WalkSample* mid = &a;
  for (const auto& s : r.samples)
    if (s.t <= b.t / 2 + 1e-9) mid = &s;
  Acceptance m;
  m.distance = (b.p_WB - a.p_WB).head<2>().dot(h);
  m.speed = (b.p_WB - mid->p_WB).head<2>().dot(h) / (b.t - mid->t);
  const Vec2 d = (b.p_WB - a.p_WB).head<2>();
  m.drift = std::abs(h.x() * d.y() - h.y() * d.x());
  m.lowest = 1e9;
  m.lowest_shape = 1e9;
  m.lowest_base = 1e9;
  for (const auto& s : r.samples) {
    m.lowest = std::min(m.lowest, s.min_origin_z);
    m.lowest_shape = std::min(m.lowest_shape, s.min_shape_z_no_feet);
    m.lowest_base = std::min(m.lowest_base, s.p_WB.z());
  }
  return m;
}

Acceptance walkAndAccept(double yaw_deg, const char* policy_file = "policies/isaaclab_anymal_c_flat.yaml",
                         sim::Engine engine = sim::Engine::Bullet) {
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/anymal_c/robot.yaml"));
  gp::LoadedPolicy lp = gp::loadPolicy(gp::testing::sourceFile(policy_file), robot.config);
  ge::FlatWalkOptions o;
  o.seconds = 10.0;
  o.command = Vec3(1.0, 0.0, 0.0);
  o.spawn_yaw = yaw_deg * M_PI / 180.0;
  o.decimation = 4;
  o.world.engine = engine;
  EXPECT_DOUBLE_EQ(o.world.dt, 0.005);
  const ge::FlatWalkResult r = ge::runFlatWalk(robot, lp, o);
  EXPECT_FALSE(r.invalid_action);
  // 500 policy steps + the final state, 20 ms apart: the policy ran at 50 Hz with a 4-step hold.
  EXPECT_EQ(r.samples.size(), 501u);
  EXPECT_NEAR(r.samples[1].t - r.samples[0].t, 0.02, 1e-9);
  EXPECT_NEAR(r.samples.back().t, 10.0, 1e-6);
  const Acceptance m = measure(r, o.spawn_yaw);
  ::testing::Test::RecordProperty("distance_m", std::to_string(m.distance));
  ::testing::Test::RecordProperty("speed_mps", std::to_string(m.speed));
  std::printf("%s, yaw %.0f deg, %s: %.2f m along the heading, %.3f m/s over the last 5 s, drift %.2f m, "
              "yaw change %.3f rad, lowest body origin %.3f m, lowest non-foot shape %.3f m\n",
              sim::engineName(engine), yaw_deg, r.actuator.c_str(), m.distance, m.speed, m.drift, r.yaw_change, m.lowest,
              m.lowest_shape);
  EXPECT_GT(m.lowest, 0.1) << "a body origin came below 0.1 m";
  EXPECT_GT(m.lowest_shape, 0.1) << "a collision shape of the base, a hip or a thigh came below 0.1 m";
  EXPECT_GT(m.lowest_base, 0.549 / 2) << "the base came below half its nominal height";
  EXPECT_GT(m.distance, 9.0);
  EXPECT_GE(m.speed, 0.9);
  EXPECT_LE(m.speed, 1.1);
  return m;
}

}  // namespace

TEST(RealPolicyWalks, FlatGroundOneMeterPerSecondForTenSeconds) {
  GECCO_REQUIRE_SHARED(); walkAndAccept(0.0); }

TEST(RealPolicyWalks, FlatGroundFromSpawnYawNinetyDegrees) {
  GECCO_REQUIRE_SHARED(); walkAndAccept(90.0); }

// The policy NVIDIA's Newton team trained in MuJoCo Warp (../shared/checkpoints/mjw_anymal_c_flat),
// through policies/mjw_anymal_c_flat.yaml with what its README states: the PD drive 300 / 10 solved
// in the physics step, joint armature 0.06 kg m^2, the leg-by-leg joint order. No gain is tuned.
// Newton's acceptance, and its lateral drift at most 0.5 m.
TEST(RealPolicyWalks, TheMujocoWarpPolicyWalksWithItsImplicitDriveAndArmature) {
  GECCO_REQUIRE_SHARED();
  EXPECT_LE(walkAndAccept(0.0, "policies/mjw_anymal_c_flat.yaml").drift, 0.5);
}

TEST(RealPolicyWalks, TheMujocoWarpPolicyWalksFromSpawnYawNinetyDegrees) {
  GECCO_REQUIRE_SHARED();
  EXPECT_LE(walkAndAccept(90.0, "policies/mjw_anymal_c_flat.yaml").drift, 0.5);
}

// The same checkpoint on the robot the harness simulated before joint dynamics existed (explicit PD
// torques at 300 / 10, no armature): it must fail, or the passing tests above would show nothing.
TEST(RealPolicyWalks, TheMujocoWarpPolicyFailsAsExplicitPdWithoutArmature) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/anymal_c/robot.yaml"));
  gp::LoadedPolicy lp = gp::loadPolicy(gp::testing::sourceFile("policies/mjw_anymal_c_flat.yaml"), robot.config);
  ASSERT_EQ(lp.actuator.type, "implicit_pd");
  ASSERT_DOUBLE_EQ(lp.joint_dynamics.armature[0], 0.06);
  lp.actuator.type = "pd";
  lp.joint_dynamics.armature.setZero();
  const Acceptance m = measure(ge::runFlatWalk(robot, lp, {}), 0.0);
  std::printf("explicit PD 300/10 without armature: %.2f m, %.3f m/s, drift %.2f m\n", m.distance, m.speed, m.drift);
  EXPECT_TRUE(m.distance <= 9.0 || m.speed < 0.9 || m.drift > 0.5) << m.distance << " m at " << m.speed << " m/s";
}

// --- the same two checkpoints on MuJoCo, with MuJoCo's own defaults -----------------------------------
// Euler, pyramidal cone, impratio 1, Newton solver, 100 iterations (sim::MujocoOptions): nothing tuned,
// the policy files unchanged. Newton's acceptance and a lateral drift of at most 0.5 m, from spawn yaw
// 0 and 90 degrees. docs/results.md ("Both learned ANYmal C checkpoints on MuJoCo") has the figures,
// Bullet's beside them, and the documented alternatives measured.

// The IsaacLab (PhysX-trained) policy on its LSTM actuator: 9.71 m at 0.991 m/s, 0.36 m of drift.
TEST(RealPolicyWalks, TheIsaacLabPolicyWalksOnMujocoWithItsDefaults) {
  GECCO_REQUIRE_SHARED();
  EXPECT_LE(walkAndAccept(0.0, "policies/isaaclab_anymal_c_flat.yaml", sim::Engine::Mujoco).drift, 0.5);
}

TEST(RealPolicyWalks, TheIsaacLabPolicyWalksOnMujocoFromSpawnYawNinetyDegrees) {
  GECCO_REQUIRE_SHARED();
  EXPECT_LE(walkAndAccept(90.0, "policies/isaaclab_anymal_c_flat.yaml", sim::Engine::Mujoco).drift, 0.5);
}

// The MuJoCo Warp policy on MuJoCo's own servo (the implicit drive 300 / 10, armature 0.06) passes,
// but with the thinnest margins of the four: 9.002 m (limit 9.0) at 0.909 m/s (limit 0.9), 0.43 m of
// drift. Its speed is 0.91 - 0.93 m/s under every documented MuJoCo setting measured (implicit
// integrator, the elliptic cone with impratio 100, both, Newton's replay solver settings) and 0.98
// m/s on Bullet: a finding about this checkpoint on MuJoCo 2.2.2, not a setting to change. A change
// to the MuJoCo backend that moves it by a few millimetres flips this test; that is its purpose.
TEST(RealPolicyWalks, TheMujocoWarpPolicyWalksOnMujocoWithItsDefaults) {
  GECCO_REQUIRE_SHARED();
  EXPECT_LE(walkAndAccept(0.0, "policies/mjw_anymal_c_flat.yaml", sim::Engine::Mujoco).drift, 0.5);
}

TEST(RealPolicyWalks, TheMujocoWarpPolicyWalksOnMujocoFromSpawnYawNinetyDegrees) {
  GECCO_REQUIRE_SHARED();
  EXPECT_LE(walkAndAccept(90.0, "policies/mjw_anymal_c_flat.yaml", sim::Engine::Mujoco).drift, 0.5);
}

namespace {

// A 10 s walk at (1, 0, 0) from yaw 0 with the given world, no acceptance asked.
Acceptance walkOn(const char* policy_file, const sim::WorldOptions& world) {
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/anymal_c/robot.yaml"));
  gp::LoadedPolicy lp = gp::loadPolicy(gp::testing::sourceFile(policy_file), robot.config);
  ge::FlatWalkOptions o;
  o.world = world;
  const ge::FlatWalkResult r = ge::runFlatWalk(robot, lp, o);
  EXPECT_FALSE(r.invalid_action);
  return measure(r, 0.0);
}

}  // namespace

// Why the MuJoCo Warp checkpoint passes on MuJoCo by millimetres: MuJoCo's soft contact (solref time
// constant 0.02 s, four physics steps) lets loaded feet creep, and the walk is slower than on Bullet;
// a contact twice as stiff (0.01 s, MuJoCo's 2 dt minimum; no trainer documents it) gives part of the
// speed back. Neither world is shipped as a setting; this pins the finding docs/results.md reports.
TEST(RealPolicyWalks, TheMujocoWarpPolicyIsSlowerOnMujocosSoftContactThanOnBullet) {
  GECCO_REQUIRE_SHARED();
  sim::WorldOptions bullet, mujoco, stiff;
  mujoco.engine = sim::Engine::Mujoco;
  stiff.engine = sim::Engine::Mujoco;
  stiff.mujoco.solref[0] = 0.01;
  const Acceptance b = walkOn("policies/mjw_anymal_c_flat.yaml", bullet);
  const Acceptance m = walkOn("policies/mjw_anymal_c_flat.yaml", mujoco);
  const Acceptance s = walkOn("policies/mjw_anymal_c_flat.yaml", stiff);
  std::printf("MuJoCo Warp policy: bullet %.3f m/s, mujoco %.3f m/s, mujoco with solref 0.01 %.3f m/s\n", b.speed,
              m.speed, s.speed);
  EXPECT_LT(m.speed, b.speed - 0.05);
  EXPECT_GT(s.speed, m.speed + 0.02);
  EXPECT_LT(s.speed, b.speed);
}

// The Bullet test above on MuJoCo: without the armature the policy was trained on, explicit PD 300 /
// 10 walks 5.62 m at 0.47 m/s with 4.4 m of drift: the armature, not the engine, is what the
// checkpoint needs. (With armature, explicit PD and MuJoCo's servo are the same walk under Euler,
// which integrates both explicitly: 9.002 m.)
TEST(RealPolicyWalks, TheMujocoWarpPolicyFailsOnMujocoAsExplicitPdWithoutArmature) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/anymal_c/robot.yaml"));
  gp::LoadedPolicy lp = gp::loadPolicy(gp::testing::sourceFile("policies/mjw_anymal_c_flat.yaml"), robot.config);
  lp.actuator.type = "pd";
  lp.joint_dynamics.armature.setZero();
  ge::FlatWalkOptions o;
  o.world.engine = sim::Engine::Mujoco;
  const Acceptance m = measure(ge::runFlatWalk(robot, lp, o), 0.0);
  std::printf("mujoco, explicit PD 300/10 without armature: %.2f m, %.3f m/s, drift %.2f m\n", m.distance, m.speed,
              m.drift);
  EXPECT_LT(m.distance, 9.0);
  EXPECT_LT(m.speed, 0.9);
}

TEST(RealPolicyWalks, TheAcceptanceCatchesAJointOrderBug) {
  GECCO_REQUIRE_SHARED();
  // The same policy told its joints come in URDF (leg-by-leg) order: it must fail the acceptance,
  // or the acceptance would not be evidence of anything.
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/anymal_c/robot.yaml"));
  gp::PolicySpec spec =
      gp::loadPolicySpec(gp::testing::sourceFile("policies/isaaclab_anymal_c_flat.yaml"));
  spec.joint_order = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                      "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  gp::LoadedPolicy lp = gp::loadPolicy(spec, robot.config);
  const ge::FlatWalkResult r = ge::runFlatWalk(robot, lp, {});
  const Acceptance m = measure(r, 0.0);
  EXPECT_TRUE(m.lowest <= 0.1 || m.lowest_shape <= 0.1 || m.distance <= 9.0 || m.speed < 0.9 || m.speed > 1.1)
      << m.distance << " m at " << m.speed << " m/s";
  EXPECT_LT(m.distance, 2.0);
}

// --- the robot-relative acceptance ------------------------------------------------------------------

TEST(RealPolicyWalks, TheAcceptanceScalesNewtonsRuleByNominalBaseHeight) {
  const robot::RobotConfig anymal = robot::loadRobotConfig(gp::testing::sourceFile("robots/anymal_c/robot.yaml"));
  const robot::RobotConfig go2 = robot::loadRobotConfig(gp::testing::sourceFile("robots/go2/robot.yaml"));
  const ge::FlatWalkOptions o;  // (1, 0, 0) for 10 s
  const ge::FlatWalkAcceptance a = ge::FlatWalkAcceptance::forRobot(anymal, o);
  EXPECT_DOUBLE_EQ(a.min_shape_height, 0.1);  // Newton's own figure for ANYmal C
  EXPECT_NEAR(a.min_base_height, 0.2745, 1e-12);
  EXPECT_NEAR(a.min_distance, 9.0, 1e-12);
  const ge::FlatWalkAcceptance g = ge::FlatWalkAcceptance::forRobot(go2, o);
  EXPECT_NEAR(g.min_shape_height, 0.0581056, 1e-6);  // 0.1 * 0.319 / 0.549
  EXPECT_NEAR(g.min_base_height, 0.1595, 1e-12);
}

TEST(RealPolicyWalks, TheVerdictNamesEachRuleAWalkBreaks) {
  ge::FlatWalkAcceptance a;
  a.min_shape_height = 0.058;
  a.min_base_height = 0.16;
  ge::FlatWalkResult r;
  r.min_shape_z_no_feet = 0.052;
  r.min_base_z = 0.114;
  r.distance_along_heading = 9.2;
  r.forward_speed_last_half = 0.93;
  const ge::FlatWalkVerdict v = ge::judge(r, a);
  EXPECT_FALSE(v.accepted);
  ASSERT_EQ(v.failures.size(), 2u);
  EXPECT_NE(v.failures[0].find("0.052 m"), std::string::npos) << v.failures[0];
  EXPECT_NE(v.failures[1].find("base came down to 0.114 m"), std::string::npos) << v.failures[1];
  r.min_shape_z_no_feet = 0.06;
  r.min_base_z = 0.2;
  EXPECT_TRUE(ge::judge(r, a).accepted);
}

// --- Unitree Go2: both checkpoints through their unchanged policy files ------------------------------
// Neither meets the robot-relative acceptance yet in this simulator; these tests pin how each falls
// short (docs/checkpoints.md, "Unitree Go2", has the figures and what was ruled out), so that a change
// to the simulation that moves either shows, and the day one is accepted its test is rewritten to
// require it.

namespace {

struct Go2Walk {
  Acceptance m;
  ge::FlatWalkResult r;
  ge::FlatWalkVerdict v;
};

Go2Walk walkGo2(const char* policy_file, double yaw_deg) {
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/go2/robot.yaml"));
  gp::LoadedPolicy lp = gp::loadPolicy(gp::testing::sourceFile(policy_file), robot.config);
  ge::FlatWalkOptions o;
  o.spawn_yaw = yaw_deg * M_PI / 180.0;
  Go2Walk w;
  w.r = ge::runFlatWalk(robot, lp, o);
  EXPECT_FALSE(w.r.invalid_action);
  EXPECT_EQ(w.r.samples.size(), 501u);
  w.m = measure(w.r, o.spawn_yaw);
  w.v = ge::judge(w.r, ge::FlatWalkAcceptance::forRobot(robot.config, o));
  std::printf("%s yaw %.0f deg, %s: %.2f m, %.3f m/s, drift %.2f m, yaw change %.3f rad, lowest non-foot "
              "shape %.3f m, lowest base %.3f m: %s\n", policy_file, yaw_deg, w.r.actuator.c_str(), w.m.distance,
              w.m.speed, w.m.drift, w.r.yaw_change, w.m.lowest_shape, w.m.lowest_base,
              w.v.accepted ? "ACCEPTED" : "not accepted");
  return w;
}

// IsaacLab's stock Go2 drive (DC motor 25 / 0.5, 23.5 N m): it covers the distance at nearly the
// speed, but crouched, its base below half the nominal 0.319 m and a thigh box below 0.0581 m.
void expectIsaacLabGo2Crouches(const Go2Walk& w) {
  EXPECT_FALSE(w.v.accepted);
  EXPECT_GT(w.m.distance, 9.0);
  EXPECT_GT(w.m.speed, 0.9);
  EXPECT_LT(w.m.lowest_base, 0.1595);
  EXPECT_LT(w.m.lowest_shape, 0.0581);
  EXPECT_GT(w.m.lowest_base, 0.057);  // the base box (half height 0.057 m) never lies on the ground
}

// go2.yaml's MuJoCo Warp drive (implicit PD 50 / 1, armature 0.1) at the URDF's 23.7 N m: it stays
// tall but turns right and falls short of the distance and speed.
void expectMujocoWarpGo2TurnsAway(const Go2Walk& w) {
  EXPECT_FALSE(w.v.accepted);
  EXPECT_LT(w.m.distance, 9.0);
  EXPECT_LT(w.m.speed, 0.9);
  EXPECT_GT(w.m.drift, 0.5);
  EXPECT_LT(w.r.yaw_change, -0.5);
  EXPECT_GT(w.m.lowest_base, 0.1595);
  EXPECT_GT(w.m.lowest_shape, 0.0581);
}

}  // namespace

TEST(RealPolicyWalks, TheIsaacLabGo2PolicyWalksCrouchedBelowTheAcceptance) {
  GECCO_REQUIRE_SHARED();
  expectIsaacLabGo2Crouches(walkGo2("policies/isaaclab_go2_flat.yaml", 0.0));
}

TEST(RealPolicyWalks, TheIsaacLabGo2PolicyWalksCrouchedFromSpawnYawNinetyDegrees) {
  GECCO_REQUIRE_SHARED();
  expectIsaacLabGo2Crouches(walkGo2("policies/isaaclab_go2_flat.yaml", 90.0));
}

TEST(RealPolicyWalks, TheMujocoWarpGo2PolicyTurnsAwayAtTheHipAndThighTorqueLimit) {
  GECCO_REQUIRE_SHARED();
  expectMujocoWarpGo2TurnsAway(walkGo2("policies/mjw_go2_flat.yaml", 0.0));
}

TEST(RealPolicyWalks, TheMujocoWarpGo2PolicyTurnsAwayFromSpawnYawNinetyDegrees) {
  GECCO_REQUIRE_SHARED();
  expectMujocoWarpGo2TurnsAway(walkGo2("policies/mjw_go2_flat.yaml", 90.0));
}

// --- Why the Go2 checkpoints turn: the checkpoint, not the simulated robot ----------------------------

namespace {

/// Signed displacement to the left of the spawn heading (drift is its magnitude).
double lateralOffset(const ge::FlatWalkResult& r, double yaw0) {
  const Vec2 h(std::cos(yaw0), std::sin(yaw0));
  const Vec2 d = (r.samples.back().p_WB - r.samples.front().p_WB).head<2>();
  return h.x() * d.y() - h.y() * d.x();
}

/// policies/mjw_go2_flat.yaml seen in a mirror (the x-z plane of the base): the checkpoint's left legs
/// are the robot's right ones, and every observed and commanded value that changes sign in a mirror
/// (lateral velocity, roll and yaw rates, gravity's y, the lateral and yaw commands, the hip angles,
/// rates and actions) is negated on the way in and out. All of it is data in the policy file and its
/// layout; a simulation that is left-right symmetric walks it as the mirror image of the original.
std::filesystem::path mirroredMujocoWarpGo2PolicyFile() {
  const auto dir = gp::testing::outDir();
  const std::string hips = "[-1, 1, 1, -1, 1, 1, -1, 1, 1, -1, 1, 1]";  // leg by leg: hip, thigh, calf
  gp::testing::writeText(dir / "mjw_go2_mirror_layout.yaml",
                         "name: mjw_go2_mirror\nterms:\n"
                         "  - {name: base_lin_vel, size: 3, scale: [1, -1, 1]}\n"
                         "  - {name: base_ang_vel, size: 3, scale: [-1, 1, -1]}\n"
                         "  - {name: projected_gravity, size: 3, scale: [1, -1, 1]}\n"
                         "  - {name: velocity_commands, size: 3, scale: [1, -1, -1]}\n"
                         "  - {name: joint_pos_rel, size: 12, scale: " + hips + "}\n"
                         "  - {name: joint_vel, size: 12, scale: " + hips + "}\n"
                         "  - {name: last_action, size: 12}\n");
  const auto file = dir / "mjw_go2_mirror.yaml";
  gp::testing::writeText(
      file, "name: mjw_go2_mirror\nkind: onnx\ncheckpoint: " + std::string(GECCO_SHARED_DIR) +
                "/checkpoints/mjw_go2_flat/mjw_go2.onnx\nlayout: " + (dir / "mjw_go2_mirror_layout.yaml").string() +
                "\ncommand: velocity\n"
                "action: {scale: [-0.25, 0.25, 0.25, -0.25, 0.25, 0.25, -0.25, 0.25, 0.25, -0.25, 0.25, 0.25], "
                "offset: default_pose}\n"
                "joint_order: [FR_hip_joint, FR_thigh_joint, FR_calf_joint, FL_hip_joint, FL_thigh_joint, "
                "FL_calf_joint, RR_hip_joint, RR_thigh_joint, RR_calf_joint, RL_hip_joint, RL_thigh_joint, "
                "RL_calf_joint]\n"
                "actuator: {type: implicit_pd, kp: 50.0, kd: 1.0, effort_limit: 23.7}\n"
                "joint_dynamics: {armature: 0.1}\n");
  return file;
}

}  // namespace

// The MuJoCo Warp Go2 checkpoint turns right by a radian in 10 s on both engines. Mirrored, it turns
// left by as much and drifts as far the other way: the simulated Go2 (description, joint map, drive,
// observation, contact) is left-right symmetric to within a few hundredths of a radian, so the turn
// is the checkpoint's own (its actions at the symmetric reset state are far from mirror images).
TEST(RealPolicyWalks, TheMujocoWarpGo2PolicyMirroredTurnsTheOtherWayAsFar) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/go2/robot.yaml"));
  for (const sim::Engine engine : {sim::Engine::Bullet, sim::Engine::Mujoco}) {
    ge::FlatWalkOptions o;
    o.world.engine = engine;
    gp::LoadedPolicy plain = gp::loadPolicy(gp::testing::sourceFile("policies/mjw_go2_flat.yaml"), robot.config);
    gp::LoadedPolicy mirror = gp::loadPolicy(mirroredMujocoWarpGo2PolicyFile(), robot.config);
    const ge::FlatWalkResult a = ge::runFlatWalk(robot, plain, o);
    const ge::FlatWalkResult b = ge::runFlatWalk(robot, mirror, o);
    ASSERT_FALSE(a.invalid_action || b.invalid_action);
    std::printf("%s: yaw change %+.3f / mirrored %+.3f rad, lateral %+.2f / %+.2f m, distance %.2f / %.2f m\n",
                sim::engineName(engine), a.yaw_change, b.yaw_change, lateralOffset(a, 0.0), lateralOffset(b, 0.0),
                a.distance_along_heading, b.distance_along_heading);
    EXPECT_LT(a.yaw_change, -0.5) << sim::engineName(engine);
    EXPECT_NEAR(b.yaw_change, -a.yaw_change, 0.06) << sim::engineName(engine);
    EXPECT_LT(lateralOffset(a, 0.0), -2.0) << sim::engineName(engine);
    EXPECT_NEAR(lateralOffset(b, 0.0), -lateralOffset(a, 0.0), 0.3) << sim::engineName(engine);
    EXPECT_NEAR(b.distance_along_heading, a.distance_along_heading, 0.2) << sim::engineName(engine);
  }
}

// IsaacLab's velocity task never asks for a yaw rate of its own: every environment gets a heading
// command, wz = clip(0.5 x heading error, +-1). Under it the MuJoCo Warp Go2 checkpoint holds a
// steady heading error instead of turning away (an open-loop yaw-rate bias the training never had to
// remove), and still drifts sideways along that error, so the acceptance (fixed command) stays failed.
TEST(RealPolicyWalks, TheMujocoWarpGo2PolicyHoldsAHeadingErrorUnderIsaacLabsHeadingCommand) {
  GECCO_REQUIRE_SHARED();
  gp::testing::useSharedDir();
  const robot::Robot robot = robot::loadRobot(gp::testing::sourceFile("robots/go2/robot.yaml"));
  gp::LoadedPolicy lp = gp::loadPolicy(gp::testing::sourceFile("policies/mjw_go2_flat.yaml"), robot.config);
  ge::FlatWalkOptions o;
  o.heading_stiffness = 0.5;
  const ge::FlatWalkResult r = ge::runFlatWalk(robot, lp, o);
  ASSERT_EQ(r.samples.size(), 501u);
  double most = 0.0;
  for (std::size_t k = 0; k + 1 < r.samples.size(); ++k) {
    const auto& s = r.samples[k];
    ASSERT_NEAR(s.wz_command, std::clamp(0.5 * wrapAngle(0.0 - s.yaw), -1.0, 1.0), 1e-12) << "step " << k;
    most = std::max(most, s.wz_command);
  }
  std::printf("heading command: yaw change %+.3f rad, drift %.2f m, %.2f m, largest wz command %.3f rad/s\n",
              r.yaw_change, r.lateral_drift, r.distance_along_heading, most);
  EXPECT_GT(most, 0.1);                   // it was steered left, against its right turn
  EXPECT_GT(r.yaw_change, -0.5);          // without the heading command: -1.36 rad
  EXPECT_LT(r.yaw_change, -0.1);          // a standing heading error, not zero
  EXPECT_GT(r.lateral_drift, 0.5);
}
