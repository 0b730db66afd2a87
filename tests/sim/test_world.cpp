// sim::World: frames, joint mapping, contacts, terrain, standing and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "gecco/core/error.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/stand.hpp"
#include "gecco/sim/world.hpp"
#include "support/flat_world.hpp"
#include "support/sim_rig.hpp"
#include "support/shared_data.hpp"
#include "support/threads.hpp"

using namespace gecco;
using namespace gecco::sim;
namespace fs = std::filesystem;


namespace {

const fs::path kLstm = fs::path(GECCO_SHARED_DIR) / "actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx";
const fs::path kSharedUrdf = fs::path(GECCO_SHARED_DIR) / "robots/anymal_c_simple_description/urdf/anymal.urdf";
constexpr double kDeg = M_PI / 180.0;

using test::anymal;
using test::flatGround;
using test::standingOptions;

int policyIndex(const robot::Robot& r, const std::string& joint) {
  for (std::size_t i = 0; i < r.config.joint_order.size(); ++i)
    if (r.config.joint_order[i] == joint) return static_cast<int>(i);
  return -1;
}
int footIndex(const robot::Robot& r, const std::string& foot) {
  for (std::size_t i = 0; i < r.config.feet.size(); ++i)
    if (r.config.feet[i].name == foot) return static_cast<int>(i);
  return -1;
}

robot::Robot withActuator(robot::Robot r, const std::string& type, double kp, double kd) {
  r.config.actuator.type = type;
  r.config.actuator.kp = kp;
  r.config.actuator.kd = kd;
  r.config.actuator.network = kLstm;
  return r;
}

void expectStandsStill(const StandReport& rep) {
  EXPECT_LE(rep.height_band, 0.02) << "base height leaves +-2 cm of its steady value " << rep.steady_height;
  EXPECT_LE(rep.max_tilt, 2.0 * kDeg) << "base tilts " << rep.max_tilt / kDeg << " deg";
  EXPECT_LE(rep.max_other_force, 1e-6) << "something other than the feet touches the ground";
  EXPECT_GT(rep.steady_height, 0.40);
  // Friction anchors: without them Bullet's feet creep outward ~4 mm/s at 10 iterations. MuJoCo's
  // feet under elliptic cones with impratio 100 move 0.6-0.7 mm over the still window.
  EXPECT_LT(rep.foot_slide, 1e-3) << "feet slide";
}

}  // namespace

// ---- frames ---------------------------------------------------------------------------------------
// Spawned at yaw 90 deg and roll 0.3 with a known world velocity: the base-frame quantities by hand.
// R = Rz(90) Rx(0.3); world x is base -y at yaw 90, and gravity in the base frame is
// Rx(0.3)^T (0, 0, -1) = (0, -sin 0.3, -cos 0.3).
TEST(WorldFrames, BaseVelocitiesAndGravityAreInTheUrdfBaseFrameAtYaw90) {
  WorldOptions opt;
  opt.gravity = 0.0;
  World w(anymal(), opt);
  const Quat q_WB = quatFromRpy(0.3, 0.0, M_PI / 2);
  const Vec3 v_W(1.0, 0.0, 0.0), w_W(0.0, 0.0, 0.5);
  w.reset(Vec3(1, 2, 1.5), q_WB, anymal().config.default_joint_pos, VecX(), v_W, w_W);
  const auto s = w.state();
  EXPECT_NEAR((s.p_WB - Vec3(1, 2, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.q_WB.angularDistance(q_WB), 0.0, 1e-12);
  // Base x is world y, base y is world -x; the roll turns base y/z about base x.
  // v_B = Rx(0.3)^T Rz(90)^T (1, 0, 0) = Rx(0.3)^T (0, -1, 0) = (0, -cos 0.3, sin 0.3).
  EXPECT_NEAR((s.v_WBcom_B - Vec3(0, -std::cos(0.3), std::sin(0.3))).norm(), 0.0, 1e-12);
  // w_B = Rx(0.3)^T (0, 0, 0.5) = 0.5 (0, sin 0.3, cos 0.3).
  EXPECT_NEAR((s.w_WB_B - 0.5 * Vec3(0, std::sin(0.3), std::cos(0.3))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.gravity_B - Vec3(0, -std::sin(0.3), -std::cos(0.3))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.v_WBcom_W - v_W).norm(), 0.0, 1e-12);
  // The COM is where the model says, relative to the base-link origin.
  const Vec3 p_BCom = anymal().model.bodies[0].inertial.p_BCom;
  EXPECT_NEAR((s.p_WBcom - (s.p_WB + q_WB * p_BCom)).norm(), 0.0, 1e-12);
  // After a while in zero gravity the COM has moved by v t and the base has turned by w t about z.
  for (int k = 0; k < 100; ++k) w.step();
  const auto s2 = w.state();
  EXPECT_NEAR((s2.p_WBcom - (s.p_WBcom + v_W * 0.5)).norm(), 0.0, 1e-3);
  EXPECT_NEAR(yawOf(s2.q_WB), wrapAngle(M_PI / 2 + 0.25), 0.02);
}

// The feet sit where the URDF facts put them (conventions sheet 1.3: FOOT origins at q = 0 are
// (+-0.44775, +-0.30116, -0.62297) in the base frame, x sign front/hind, y sign left/right), and the
// contact sphere is 0.0225 m from that origin.
TEST(WorldFrames, FeetAtZeroJointAnglesMatchThePublishedFootOrigins) {
  WorldOptions opt;
  opt.gravity = 0.0;
  World w(anymal(), opt);
  w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(12));
  const auto s = w.state();
  const struct { const char* name; double sx, sy; } feet[] = {{"LF_FOOT", 1, 1}, {"LH_FOOT", -1, 1},
                                                              {"RF_FOOT", 1, -1}, {"RH_FOOT", -1, -1}};
  for (const auto& f : feet) {
    const int i = footIndex(anymal(), f.name);
    ASSERT_GE(i, 0) << f.name;
    const Vec3 origin(f.sx * 0.44775, f.sy * 0.30116, -0.62297);
    EXPECT_NEAR((s.feet[i].p_B - origin).norm(), 0.0225, 2e-3) << f.name << " at " << s.feet[i].p_B.transpose();
    EXPECT_NEAR((s.feet[i].p_W - (s.p_WB + s.q_WB * s.feet[i].p_B)).norm(), 0.0, 1e-12);
  }
}

// Bending LF_KFE by theta turns the LF foot about the knee axis through the KFE origin
// (0.3598, 0.28811, -0.285) (sheet 1.3). LF_KFE's axis is +x of its joint frame, which the fixed
// yaw of pi/2 turns onto base +y: F(theta) - K = Ry(theta) (F(0) - K).
TEST(WorldFrames, KneeJointTurnsTheFootAboutThePublishedKneeAxis) {
  WorldOptions opt;
  opt.gravity = 0.0;
  World w(anymal(), opt);
  const int lf = footIndex(anymal(), "LF_FOOT");
  const int kfe = policyIndex(anymal(), "LF_KFE");
  ASSERT_GE(lf, 0);
  ASSERT_GE(kfe, 0);
  VecX q = VecX::Zero(12);
  w.reset(Vec3(0, 0, 1), Quat::Identity(), q);
  const Vec3 F0 = w.state().feet[lf].p_B;
  const Vec3 K(0.3598, 0.28811, -0.285);
  for (double theta : {-0.8, 0.5}) {
    q[kfe] = theta;
    w.reset(Vec3(0, 0, 1), Quat::Identity(), q);
    const Vec3 F = w.state().feet[lf].p_B;
    const Vec3 expected = K + Eigen::AngleAxisd(theta, Vec3::UnitY()) * (F0 - K);
    EXPECT_NEAR((F - expected).norm(), 0.0, 1e-4) << "theta " << theta << ": " << F.transpose() << " vs "
                                                   << expected.transpose();
  }
}

// ---- joint order -----------------------------------------------------------------------------------
// Policy order is IsaacLab's (LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, ...), not the URDF's. Driving
// one policy-order target must move that joint's leg, and no other.
TEST(WorldJointOrder, APolicyOrderTargetMovesTheJointOfThatName) {
  const auto& r = anymal();
  ASSERT_EQ(r.config.joint_order[1], "LH_HAA");
  ASSERT_EQ(r.config.joint_order[9], "LH_KFE");
  WorldOptions opt;
  opt.gravity = 0.0;
  World w(r, opt);
  const struct { int policy_index; const char* foot; } cases[] = {{1, "LH_FOOT"}, {9, "LH_FOOT"}, {6, "RF_FOOT"}};
  for (const auto& c : cases) {
    const VecX q0 = r.config.default_joint_pos;
    w.reset(Vec3(0, 0, 1), Quat::Identity(), q0);
    const auto before = w.state();
    VecX target = q0;
    target[c.policy_index] += 0.3;
    w.setJointTargets(target);
    for (int k = 0; k < 200; ++k) w.step();
    const auto after = w.state();
    // The named joint went to its target...
    const int b = r.model.bodyOfJoint(r.config.joint_order[c.policy_index]);
    EXPECT_EQ(r.model.bodies[b].joint_name, r.config.joint_order[c.policy_index]);
    EXPECT_NEAR(after.q[c.policy_index] - before.q[c.policy_index], 0.3, 0.03);
    // ...and only its leg's foot moved relative to the base.
    for (std::size_t f = 0; f < r.config.feet.size(); ++f) {
      const double moved = (after.feet[f].p_B - before.feet[f].p_B).norm();
      if (r.config.feet[f].name == c.foot) EXPECT_GT(moved, 0.05) << c.foot;
      else EXPECT_LT(moved, 0.005) << r.config.feet[f].name << " moved for policy joint " << c.policy_index;
    }
  }
}

// ---- contacts ---------------------------------------------------------------------------------------
TEST(WorldContacts, StandingFeetCarryTheWeightAndNothingElseTouches) {
  World w(anymal());
  w.addTerrain(flatGround());
  StandOptions so;
  so.seconds = 3.0;
  runStand(w, so);
  const auto s = w.state();
  double feet = 0.0;
  for (const auto& f : s.feet) {
    EXPECT_TRUE(f.contact);
    EXPECT_GT(f.normal_force, 50.0);
    EXPECT_NEAR(f.p_W.z(), 0.03, 0.01);  // sphere centre one radius above the ground
    EXPECT_LT(f.v_W.norm(), 0.01);
    EXPECT_EQ(f.leg_force, 0.0);
    feet += f.normal_force;
  }
  EXPECT_NEAR(feet, anymal().model.totalMass() * 9.81, 0.01 * anymal().model.totalMass() * 9.81);
  EXPECT_FALSE(s.terminating_contact);
  EXPECT_EQ(s.body_contact_force[0], 0.0);
  EXPECT_GT(s.body_min_z[0], 0.3);
}

// Kneeling: thighs plumb, shanks folded up against them, so the knees are the lowest points and the
// feet hang in the air. The weight then goes through the legs' own links, which the feet's forces
// must not count and the legs' must: together they carry the robot.
TEST(WorldContacts, AKneelingRobotsWeightIsOnItsLegsAndNotOnItsFeet) {
  World w(anymal());
  w.addTerrain(flatGround());
  VecX q = VecX::Zero(12);
  for (const char* j : {"LF_KFE", "RF_KFE"}) q[policyIndex(anymal(), j)] = -2.6;
  for (const char* j : {"LH_KFE", "RH_KFE"}) q[policyIndex(anymal(), j)] = 2.6;
  w.reset(Vec3(0, 0, 0.42), Quat::Identity(), q);
  w.setJointTargets(q);
  for (int k = 0; k < 1500; ++k) w.step();  // 3 s: dropped onto the knees and settled
  const auto s = w.state();
  double legs = 0.0;
  for (const auto& f : s.feet) {
    EXPECT_FALSE(f.contact);
    EXPECT_EQ(f.normal_force, 0.0);
    EXPECT_GT(f.p_W.z(), 0.1);
    EXPECT_GT(f.leg_force, 50.0);
    legs += f.leg_force;
  }
  const double weight = anymal().model.totalMass() * 9.81;
  EXPECT_NEAR(legs, weight, 0.02 * weight);
  EXPECT_EQ(s.body_contact_force[0], 0.0);
}

// IsaacLab's contact sensor reports ANYmal's FOOT body, which carries the shank tube above the
// sphere: with foot_contact: link a tube leaning on a bar is the foot touching, not its leg. The
// physics is the same either way; only what is read as the foot's force moves.
TEST(WorldContacts, WithLinkContactTheShankTubeOnABarIsTheFootsForceAndNotTheLegs) {
  const robot::Robot& r = anymal();
  StandOptions so;
  so.seconds = 2.0;
  so.settle_seconds = 1.0;
  // Where LF's tube stands once the robot has settled on flat ground.
  World free(r);
  free.addTerrain(flatGround());
  runStand(free, so);
  const auto st = free.state();
  const int shank = r.model.frame("LF_FOOT").body;
  const robot::Shape* cyl = nullptr;
  for (const auto& c : r.model.bodies[shank].collisions)
    if (c.source_link == "LF_FOOT" && c.type == robot::ShapeType::Cylinder) cyl = &c;
  ASSERT_NE(cyl, nullptr);
  const auto poses = robot::bodyPosesInBase(r.model, robot::policyToBodyOrder(r, st.q));
  Iso3 T_WB = Iso3::Identity();
  T_WB.linear() = st.q_WB.toRotationMatrix();
  T_WB.translation() = st.p_WB;
  const Iso3 T_WS = T_WB * poses[shank] * cyl->T_BS;  // the tube's centre, its axis along z
  const Vec3 axis = T_WS.linear() * Vec3::UnitZ() * (T_WS.linear()(2, 2) < 0 ? -1.0 : 1.0);
  const Vec3 tube = T_WS.translation() + axis * (0.12 - 0.5 * cyl->size[1]);  // 0.12 m up from its lower end
  // A 1 cm thick bar across the front of the tube at that height, 3 mm into it (a level cut of the
  // tilted tube is r / cos(tilt) wide along x); the leg's PD joints keep leaning on it.
  terrain::Geometry g = flatGround();
  terrain::Box bar;
  bar.half_extents = Vec3(0.05, 0.03, 0.005);
  bar.center = Vec3(tube.x() + 0.0175 / axis.z() - 0.003 + bar.half_extents.x(), tube.y(), tube.z());
  g.boxes.push_back(bar);

  robot::Robot linked = r;
  linked.config.foot_contact = robot::FootContact::Link;
  World sphere(r), link(linked);
  // Both start in the settled pose (dropped from the spawn height, the tube would strike the bar).
  for (World* w : {&sphere, &link}) {
    w->addTerrain(g);
    w->reset(st.p_WB, st.q_WB, st.q);
    w->setJointTargets(r.config.default_joint_pos);
    for (int k = 0; k < 200; ++k) w->step();
  }
  const auto s = sphere.state(), l = link.state();
  ASSERT_EQ(r.config.feet[0].name, "LF_FOOT");
  EXPECT_TRUE(s.feet[0].contact);
  EXPECT_GT(s.feet[0].leg_force, 5.0);  // the sphere counts only the ground under it
  EXPECT_NEAR(l.feet[0].leg_force, 0.0, 1e-9);
  EXPECT_NEAR(l.feet[0].normal_force, s.feet[0].normal_force + s.feet[0].leg_force, 1e-6 * s.feet[0].normal_force);
  for (std::size_t f = 1; f < s.feet.size(); ++f) {
    EXPECT_EQ(l.feet[f].normal_force, s.feet[f].normal_force) << r.config.feet[f].name;
    EXPECT_EQ(l.feet[f].leg_force, 0.0) << r.config.feet[f].name;
    EXPECT_GT(l.feet[f].normal_force, 50.0) << r.config.feet[f].name;
  }
  EXPECT_EQ(s.body_contact_force[0], 0.0);
}

TEST(WorldContacts, ABaseOnTheGroundIsATerminatingContact) {
  World w(anymal());
  w.addTerrain(flatGround());
  // Upside down, base 0.25 m above the ground: the base lands on its back.
  w.reset(Vec3(0, 0, 0.25), quatFromRpy(M_PI, 0, 0), anymal().config.default_joint_pos);
  bool terminated = false;
  for (int k = 0; k < 200 && !terminated; ++k) {
    w.step();
    terminated = w.state().terminating_contact;
  }
  EXPECT_TRUE(terminated);
  EXPECT_GT(w.state().body_contact_force[0], 1.0);
}

// IsaacLab's base-contact termination looks at every physics step of a policy step (the sensor's
// history), not only the last one: a base that strikes the ground and bounces off between two
// readings still ends the trial.
TEST(WorldContacts, ABaseContactBetweenTwoReadingsIsStillReported) {
  WorldOptions o;
  o.restitution = 1.0;
  auto drop = [&](World& w) {
    w.addTerrain(flatGround());
    // Upside down, the base's back 1 cm above the ground and falling at 2 m/s: it strikes the
    // ground in the first step and bounces.
    w.reset(Vec3(0, 0, 0.10), quatFromRpy(M_PI, 0, 0), anymal().config.default_joint_pos, VecX(),
            Vec3(0, 0, -2.0));
  };
  // Read after every step: when is the base on the ground?
  World probe(anymal(), o);
  drop(probe);
  std::vector<bool> touching;
  for (int k = 0; k < 8; ++k) {
    probe.step();
    touching.push_back(probe.state().body_contact_force[0] > 1.0);
  }
  ASSERT_TRUE(touching[0]);
  int first_free = 1;
  while (first_free < 8 && touching[first_free]) ++first_free;
  ASSERT_LT(first_free, 8) << "the base did not bounce off";
  // Read only after it has left the ground again: the contact is still a termination, and only once.
  World w(anymal(), o);
  drop(w);
  for (int k = 0; k <= first_free; ++k) w.step();
  const robot::RobotState s = w.state();
  EXPECT_EQ(s.body_contact_force[0], 0.0);
  EXPECT_TRUE(s.terminating_contact);
  w.step();
  EXPECT_FALSE(w.state().terminating_contact);
}

TEST(WorldContacts, FeetInTheAirHaveNoContact) {
  World w(anymal());
  w.addTerrain(flatGround());
  w.reset(Vec3(0, 0, 1.0), Quat::Identity(), anymal().config.default_joint_pos);
  w.step();
  for (const auto& f : w.state().feet) {
    EXPECT_FALSE(f.contact);
    EXPECT_EQ(f.normal_force, 0.0);
  }
}

// ---- terrain and ray tests ------------------------------------------------------------------------
TEST(WorldTerrain, RaysHitBoxesTurnedByYaw) {
  World w(anymal());
  terrain::Geometry g;
  terrain::Box b;
  b.center = Vec3(5, 0, 0.1);
  b.half_extents = Vec3(1.0, 0.1, 0.1);  // a 2 m x 0.2 m beam, top at 0.2
  b.yaw = M_PI / 2;                       // now along y
  g.boxes.push_back(b);
  w.addTerrain(g);
  EXPECT_NEAR(w.rayTestDown(5.0, 0.9, 2, -2).value_or(-99), 0.2, 1e-9);  // inside only when turned
  EXPECT_FALSE(w.rayTestDown(5.9, 0.0, 2, -2).has_value());               // inside only when not turned
  EXPECT_FALSE(w.rayTestDown(0.0, 0.0, 2, -2).has_value());               // under the robot: not the robot
}

TEST(WorldTerrain, HeightfieldSamplesLandWhereTheGridSays) {
  World w(anymal());
  terrain::Geometry g;
  terrain::HeightField hf;
  hf.origin = Vec2(2.0, -1.0);
  hf.spacing = 0.1;
  hf.nx = 21;
  hf.ny = 11;
  hf.heights.resize(hf.nx * hf.ny);
  // A plane (exact on any triangulation): z = 0.3 + 0.2 ix h - 0.1 iy h.
  for (int iy = 0; iy < hf.ny; ++iy)
    for (int ix = 0; ix < hf.nx; ++ix) hf.heights[iy * hf.nx + ix] = 0.3 + 0.2 * ix * 0.1 - 0.1 * iy * 0.1;
  g.heightfields.push_back(hf);
  w.addTerrain(g);
  for (auto [x, y] : {std::pair{2.0, -1.0}, {3.0, -0.5}, {2.01, -0.02}, {2.37, -0.82}, {3.95, -0.05}}) {
    const double expected = 0.3 + 0.2 * (x - 2.0) - 0.1 * (y + 1.0);
    EXPECT_NEAR(w.rayTestDown(x, y, 5, -5).value_or(-99), expected, 1e-6) << x << ", " << y;
  }
  EXPECT_FALSE(w.rayTestDown(1.95, -0.5, 5, -5).has_value());
  EXPECT_FALSE(w.rayTestDown(3.0, 0.05, 5, -5).has_value());
}

// A single raised corner shows the triangulation: with cells split along (ix, iy)-(ix+1, iy+1), the
// point (0.6, 0.3) of a cell whose (1, 1) corner is 1 m up lies in triangle (0,0)-(1,0)-(1,1), height
// 0.3; the other diagonal would give 0.
TEST(WorldTerrain, HeightfieldCellsAreSplitAlongTheRisingDiagonal) {
  World w(anymal());
  terrain::Geometry g;
  terrain::HeightField hf;
  hf.origin = Vec2(10.0, 10.0);
  hf.spacing = 1.0;
  hf.nx = 2;
  hf.ny = 2;
  hf.heights = {0.0, 0.0, 0.0, 1.0};
  g.heightfields.push_back(hf);
  w.addTerrain(g);
  EXPECT_NEAR(w.rayTestDown(10.6, 10.3, 5, -5).value_or(-99), 0.3, 1e-9);
  EXPECT_NEAR(w.rayTestDown(10.3, 10.6, 5, -5).value_or(-99), 0.3, 1e-9);
}

TEST(WorldTerrain, TriangleMeshesAreHitAndTerrainSurvivesResetButNotClear) {
  World w(anymal());
  terrain::Geometry g;
  terrain::TriMesh m;
  m.vertices = {Vec3(-1, -1, 0.3), Vec3(1, -1, 0.3), Vec3(1, 1, 0.5), Vec3(-1, 1, 0.5)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  g.meshes.push_back(m);
  w.addTerrain(g);
  EXPECT_NEAR(w.rayTestDown(0.5, 0.0, 2, -2).value_or(-99), 0.4, 1e-9);
  w.reset(Vec3(0, 0, 2), Quat::Identity(), anymal().config.default_joint_pos);
  EXPECT_NEAR(w.rayTestDown(0.5, 0.5, 2, -2).value_or(-99), 0.45, 1e-9);
}

TEST(WorldTerrain, TheRobotStandsOnAHeightfield) {
  World w(anymal());
  terrain::Geometry g;
  terrain::HeightField hf;
  hf.origin = Vec2(-2, -2);
  hf.spacing = 0.1;
  hf.nx = hf.ny = 41;
  hf.heights.assign(hf.nx * hf.ny, 0.0);
  g.heightfields.push_back(hf);
  w.addTerrain(g);
  StandOptions so;
  so.seconds = 4.0;
  so.settle_seconds = 2.0;
  const auto rep = runStand(w, so);
  expectStandsStill(rep);
}

// ---- standing ------------------------------------------------------------------------------------
// Dropped from spawn height (0.6 m) in the default pose; still window [5, 10] s. The same criteria on
// both engines: base height within +-2 cm of its steady value, level within 2 degrees, nothing but
// the feet touching the ground.
namespace {
void expectStandsStillOn(Engine engine, const StandReport& rep) {
  expectStandsStill(rep);
  std::printf("[ %s ] steady height %.4f m, band %.4f m, tilt %.3f deg, foot slide %.4f m, other force %.3g N\n",
              engineName(engine), rep.steady_height, rep.height_band, rep.max_tilt / kDeg, rep.foot_slide,
              rep.max_other_force);
}
}  // namespace

class StandingOn : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(Engines, StandingOn, ::testing::Values(Engine::Bullet, Engine::Mujoco),
                         [](const ::testing::TestParamInfo<Engine>& i) { return std::string(engineName(i.param)); });

TEST_P(StandingOn, PdActuatorStandsStill) {
  World w(withActuator(anymal(), "pd", 80.0, 2.0), standingOptions(GetParam()));
  w.addTerrain(flatGround());
  const auto rep = runStand(w);
  expectStandsStillOn(GetParam(), rep);
  RecordProperty("steady_height", std::to_string(rep.steady_height));
}

TEST_P(StandingOn, LstmActuatorStandsStill) {
  GECCO_REQUIRE_SHARED();
  World w(withActuator(anymal(), "lstm", 0, 0), standingOptions(GetParam()));
  w.addTerrain(flatGround());
  const auto rep = runStand(w);
  expectStandsStillOn(GetParam(), rep);
  RecordProperty("steady_height", std::to_string(rep.steady_height));
}

// The DC-motor model itself stands: at the PD's gains its torque-speed clip never binds while standing.
TEST_P(StandingOn, DcMotorAtPdGainsStandsStill) {
  World w(withActuator(anymal(), "dc_motor", 80.0, 2.0), standingOptions(GetParam()));
  w.addTerrain(flatGround());
  expectStandsStillOn(GetParam(), runStand(w));
}

// MuJoCo's own defaults (pyramidal cone, impratio 1): the PD robot lands and stands on its feet, then
// its feet creep apart under their tangential load and the base sinks until its legs touch the
// ground. Pinned as measured (MuJoCo 2.2.2: feet 10 cm apart, base at 0.31 m instead of 0.51 m), so
// that a change of the defaults or of the contact model shows here; the fix is the setting above.
TEST(MujocoStanding, UnderMujocosDefaultConeTheFeetCreepApartAndTheBaseSinks) {
  WorldOptions o;
  o.engine = Engine::Mujoco;
  ASSERT_EQ(o.mujoco.cone, MujocoOptions::Cone::Pyramidal);
  World w(withActuator(anymal(), "pd", 80.0, 2.0), o);
  w.addTerrain(flatGround());
  const auto rep = runStand(w);
  EXPECT_GT(rep.foot_slide, 0.05) << "the feet stay put under MuJoCo's defaults now: stand on them (standingOptions)";
  EXPECT_LT(rep.steady_height, 0.40);
  EXPECT_GT(rep.max_other_force, 10.0) << "the legs reach the ground";
  std::printf("[ mujoco defaults ] steady height %.4f m, foot slide %.4f m, other force %.3g N\n", rep.steady_height,
              rep.foot_slide, rep.max_other_force);
}

// At IsaacLab's DC-motor gains (Kp 40, Kd 5) the robot holds itself up on its feet, still, but sags
// ~7 cm and pitches ~8.7 deg (measured, Bullet 3.24, 10 iterations): Kp 40 is too soft for ANYmal's
// 52 kg, which is why a policy walking on it kneels. This pins the measured behaviour, not a fudge.
TEST(WorldStanding, DcMotorAtIsaacLabGainsHoldsButSagsAndPitches) {
  World w(withActuator(anymal(), "dc_motor", 40.0, 5.0));
  w.addTerrain(flatGround());
  const auto rep = runStand(w);
  EXPECT_LE(rep.height_band, 0.02);
  EXPECT_LE(rep.max_other_force, 1e-6);
  EXPECT_GT(rep.max_tilt, 2.0 * kDeg) << "if this stands level now, update the standing claim in the README";
  EXPECT_LT(rep.steady_height, 0.48);
  RecordProperty("steady_height", std::to_string(rep.steady_height));
  RecordProperty("tilt_deg", std::to_string(rep.max_tilt / kDeg));
}

// The official URDF (fixed links merged by the loader) stands like the project's own description.
TEST(WorldStanding, TheOfficialUrdfStandsLikeTheProjectsDescription) {
  GECCO_REQUIRE_SHARED();
  robot::Robot official = anymal();
  robot::UrdfOptions uo;
  uo.package_paths = {fs::path(GECCO_SHARED_DIR) / "robots"};
  uo.load_meshes = false;
  official.model = robot::loadUrdf(kSharedUrdf, uo);
  robot::validateAgainstModel(official.config, official.model);
  World a(anymal()), b(official);
  a.addTerrain(flatGround());
  b.addTerrain(flatGround());
  StandOptions so;
  so.seconds = 4.0;
  so.settle_seconds = 2.0;
  const auto ra = runStand(a, so), rb = runStand(b, so);
  expectStandsStill(rb);
  EXPECT_NEAR(ra.steady_height, rb.steady_height, 2e-3);
}

// Bullet's C++ default friction (one row per contact along a fixed tangent) lets the legs splay: the
// robot sinks to ~0.34 m. The default World must not be using it.
TEST(WorldStanding, OneDirectionalFrictionLetsTheLegsSplaySoItIsNotTheDefault) {
  EXPECT_NE(WorldOptions().bullet.friction_model, BulletOptions::Friction::OneDirection);
  WorldOptions opt;
  opt.bullet.friction_model = BulletOptions::Friction::OneDirection;
  World w(anymal(), opt);
  w.addTerrain(flatGround());
  StandOptions so;
  so.seconds = 3.0;
  so.settle_seconds = 2.0;
  EXPECT_LT(runStand(w, so).steady_height, 0.45);
}

// ---- determinism ---------------------------------------------------------------------------------
namespace {
std::vector<double> trial(World& w) {
  const auto& r = w.robot();
  w.reset(Vec3(0.1, -0.2, 0.62), quatFromRpy(0.05, -0.03, 0.7), r.config.default_joint_pos, VecX(),
          Vec3(0.3, 0.1, 0), Vec3(0, 0, 0.2));
  std::vector<double> out;
  robot::RobotState s;
  for (int k = 0; k < 600; ++k) {
    if (k % 4 == 0) {
      VecX t = r.config.default_joint_pos;
      for (int j = 0; j < t.size(); ++j) t[j] += 0.2 * std::sin(0.05 * k + j);
      w.setJointTargets(t);
    }
    w.step();
  }
  w.readState(s);
  out.insert(out.end(), s.p_WB.data(), s.p_WB.data() + 3);
  out.insert(out.end(), s.q_WB.coeffs().data(), s.q_WB.coeffs().data() + 4);
  out.insert(out.end(), s.v_WBcom_W.data(), s.v_WBcom_W.data() + 3);
  out.insert(out.end(), s.q.data(), s.q.data() + s.q.size());
  out.insert(out.end(), s.qd.data(), s.qd.data() + s.qd.size());
  for (const auto& f : s.feet) out.push_back(f.normal_force);
  return out;
}
}  // namespace

TEST(WorldDeterminism, TrialsAfterResetEqualAFreshWorldsTrialBitForBit) {
  GECCO_REQUIRE_SHARED();
  const auto r = withActuator(anymal(), "lstm", 0, 0);
  terrain::Geometry g = flatGround();
  terrain::Box step;
  step.center = Vec3(0.35, 0.0, 0.01);
  step.half_extents = Vec3(0.1, 0.5, 0.01);
  g.boxes.push_back(step);  // something for a foot to land on unevenly
  World fresh(r);
  fresh.addTerrain(g);
  const auto ref = trial(fresh);
  World reused(r);
  reused.addTerrain(g);
  trial(reused);
  const auto second = trial(reused);
  const auto third = trial(reused);
  ASSERT_EQ(ref.size(), second.size());
  EXPECT_EQ(0, std::memcmp(ref.data(), second.data(), ref.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(ref.data(), third.data(), ref.size() * sizeof(double)));
  // And the trial is not trivially static.
  EXPECT_GT(std::abs(ref[0] - 0.1), 1e-3);
}

// One World per thread: worlds share no state, so trials run concurrently equal the sequential one.
TEST(WorldDeterminism, WorldsOnSeparateThreadsEqualTheSequentialTrial) {
  GECCO_REQUIRE_SHARED();
  const auto r = withActuator(anymal(), "lstm", 0, 0);
  World seq(r);
  seq.addTerrain(flatGround());
  const auto ref = trial(seq);
  std::vector<std::vector<double>> results(2);
  gecco::testing::ThreadGroup threads;
  for (int t = 0; t < 2; ++t)
    threads.run([&, t] {
      World w(r);
      w.addTerrain(flatGround());
      results[t] = trial(w);
    });
  threads.join();
  for (const auto& res : results) {
    ASSERT_EQ(res.size(), ref.size());
    EXPECT_EQ(0, std::memcmp(res.data(), ref.data(), ref.size() * sizeof(double)));
  }
}

// A World hands its Bullet collision configuration (manifold and algorithm pools, used) to the next
// World built on its thread. On a new thread the first World has fresh pools, the second the first's.
TEST(WorldDeterminism, AWorldAfterAnotherOnTheSameThreadEqualsTheFirstBitForBit) {
  GECCO_REQUIRE_SHARED();
  const auto r = withActuator(anymal(), "lstm", 0, 0);
  terrain::Geometry g = flatGround();
  terrain::Box step;
  step.center = Vec3(0.35, 0.0, 0.01);
  step.half_extents = Vec3(0.1, 0.5, 0.01);
  g.boxes.push_back(step);
  std::vector<double> first, second;
  gecco::testing::ThreadGroup thread;
  thread.run([&] {
    {
      World a(r);
      a.addTerrain(g);
      first = trial(a);
    }
    World b(r);
    b.addTerrain(g);
    second = trial(b);
  });
  thread.join();
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(0, std::memcmp(first.data(), second.data(), first.size() * sizeof(double)));
}

// A World given an actuator (a clone of a suite's prototype) uses it and runs the trial of a World
// that built the same actuator from robot.yaml itself.
TEST(WorldDeterminism, AGivenActuatorIsUsedAndEqualsTheOneRobotYamlNames) {
  GECCO_REQUIRE_SHARED();
  const auto r = withActuator(anymal(), "lstm", 0, 0);
  const auto prototype = makeActuator(r.config.actuator, static_cast<int>(r.config.joint_order.size()));
  World own(r);
  own.addTerrain(flatGround());
  World given(r, {}, prototype->clone());
  given.addTerrain(flatGround());
  EXPECT_EQ(given.actuator().describe(), own.actuator().describe());
  const auto a = trial(own), b = trial(given);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
  World pd(r, {}, std::make_unique<PdActuator>(12, 80, 2, 80));
  EXPECT_EQ(pd.actuator().describe(), PdActuator(12, 80, 2, 80).describe());
  EXPECT_THROW(World(r, {}, std::make_unique<PdActuator>(4, 80, 2, 80)), Error);  // wrong joint count
}

// ---- bad input ------------------------------------------------------------------------------------
TEST(WorldInput, WrongSizedVectorsAreErrors) {
  World w(anymal());
  EXPECT_THROW(w.reset(Vec3(0, 0, 1), Quat::Identity(), VecX::Zero(11)), Error);
  EXPECT_THROW(w.setJointTargets(VecX::Zero(3)), Error);
  EXPECT_THROW(w.setActuator(std::make_unique<PdActuator>(4, 80, 2, 80)), Error);
  terrain::Geometry g;
  terrain::HeightField hf;
  hf.nx = 3;
  hf.ny = 3;
  hf.heights = {1, 2, 3};
  g.heightfields.push_back(hf);
  EXPECT_THROW(w.addTerrain(g), Error);
}

TEST(WorldInput, AJointMissingFromTheModelIsAnErrorNamingIt) {
  robot::Robot r = anymal();
  r.config.joint_order[3] = "XX_HAA";
  try {
    World w(r);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("XX_HAA"), std::string::npos) << e.what();
  }
}


// The body rocks fore and aft over four planted feet (every HFE swung +-0.05 rad at 1 Hz while the
// knees hold: the base moves +-4 cm, the shanks turn over the feet, every foot carries 90-160 N,
// far inside its friction cone). Returns the largest horizontal slip of any foot sphere from where
// it stood and its largest sink below one radius.
struct RockResult {
  double slip = 0.0, sink = 0.0;
};
RockResult rockOverPlantedFeet(const WorldOptions& opt) {
  World w(withActuator(anymal(), "pd", 150.0, 4.0), opt);
  w.addTerrain(flatGround());
  StandOptions so;
  so.seconds = 2.0;
  so.settle_seconds = 1.0;
  runStand(w, so);
  const VecX q0 = anymal().config.default_joint_pos;
  robot::RobotState s;
  w.readState(s);
  std::vector<Vec3> start;
  for (const auto& f : s.feet) start.push_back(f.p_W);
  RockResult r;
  const double dt = w.options().dt;
  for (int k = 1; k <= static_cast<int>(3.0 / dt); ++k) {
    VecX q = q0;
    for (const char* j : {"LF_HFE", "RF_HFE", "LH_HFE", "RH_HFE"})
      q[policyIndex(anymal(), j)] += 0.05 * std::sin(2 * M_PI * k * dt);
    w.setJointTargets(q);
    w.step();
    w.readState(s);
    for (std::size_t f = 0; f < s.feet.size(); ++f) {
      r.slip = std::max(r.slip, (s.feet[f].p_W - start[f]).head<2>().norm());
      r.sink = std::max(r.sink, anymal().config.feet[f].radius - s.feet[f].p_W.z());
    }
  }
  return r;
}

// Bullet's rigid contact (ERP correction, friction anchors) lets a loaded foot whose shank turns over
// it drop 8-9 mm into the ground and jump back 1-1.5 cm every ~0.1 s (2.7 cm of slip in this test);
// the default compliant contact keeps it within a few millimetres.
TEST(WorldContacts, PlantedFeetStayPutWhileTheBodyRocksOverThem) {
  const RockResult r = rockOverPlantedFeet(WorldOptions{});
  EXPECT_LT(r.slip, 0.01);
  EXPECT_LT(r.sink, 0.003);
  RecordProperty("slip_mm", std::to_string(1000 * r.slip));
  RecordProperty("sink_mm", std::to_string(1000 * r.sink));
}
