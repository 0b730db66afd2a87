// Observation layouts and terms against values computed here by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/policy/observation.hpp"
#include "policy_test_support.hpp"

namespace gp = gecco::policy;
using namespace gecco;
using gp::testing::anymalConfig;
using gp::testing::sourceFile;

namespace {

gp::ObservationLayout shipped(const std::string& name) {
  return gp::loadObservationLayout(sourceFile("policies/layouts/" + name + ".yaml"));
}

robot::RobotState sampleState() {
  robot::RobotState s;
  s.p_WB = Vec3(1.0, -2.0, 0.58);
  s.q_WB = quatFromRpy(0.05, -0.1, 0.7);
  s.v_WBcom_B = Vec3(0.9, 0.1, -0.02);
  s.w_WB_B = Vec3(0.01, -0.3, 0.25);
  s.gravity_B = projectedGravity(s.q_WB);
  s.q.resize(12);
  s.qd.resize(12);
  for (int i = 0; i < 12; ++i) {
    s.q[i] = 0.03 * (i + 1);
    s.qd[i] = -0.5 + 0.1 * i;
  }
  for (int f = 0; f < 4; ++f) {
    robot::FootState fs;
    fs.p_B = Vec3(f < 2 ? 0.4 : -0.4, (f % 2) ? -0.2 : 0.2, -0.5 - 0.01 * f);
    fs.contact = (f != 2);
    s.feet.push_back(fs);
  }
  return s;
}

}  // namespace

TEST(ObservationLayout, ShippedLayoutsHaveTheirDocumentedSizesAndOrder) {
  const auto flat = shipped("isaaclab_velocity_flat_48");
  const auto rough = shipped("isaaclab_velocity_rough_235");
  const auto gecco77 = shipped("gecco_actor_77");
  EXPECT_EQ(flat.size(), 48);
  EXPECT_EQ(rough.size(), 235);
  EXPECT_EQ(gecco77.size(), 77);
  // IsaacLab slices (conventions sheet 3.2): joint_pos 12:24, actions 36:48, height_scan 48:235.
  EXPECT_EQ(flat.terms[4].name, "joint_pos_rel");
  EXPECT_EQ(flat.offsetOf(4), 12);
  EXPECT_EQ(flat.offsetOf(6), 36);
  EXPECT_EQ(rough.terms[7].name, "height_scan");
  EXPECT_EQ(rough.offsetOf(7), 48);
  // The paper's order: ..., contact satisfied (4) at 37:41, joint positions at 41:53.
  const std::vector<std::string> paper = {"base_lin_vel", "base_ang_vel", "projected_gravity",
                                          "foot_contact", "foot_pos_base", "contact_command_error_base",
                                          "contact_satisfied", "joint_pos_rel", "joint_vel", "last_action"};
  ASSERT_EQ(gecco77.terms.size(), paper.size());
  for (std::size_t i = 0; i < paper.size(); ++i) EXPECT_EQ(gecco77.terms[i].name, paper[i]);
  EXPECT_EQ(gecco77.offsetOf(7), 41);
}

TEST(ObservationTerms, FlatLayoutRowMatchesTheStateInCheckpointJointOrder) {
  auto robot = anymalConfig();
  // The checkpoint lists joints leg by leg; the robot uses IsaacLab order.
  const std::vector<int> ckpt_to_robot = {0, 4, 8, 2, 6, 10, 1, 5, 9, 3, 7, 11};
  gp::ObservationBuilder b(shipped("isaaclab_velocity_flat_48"), robot, ckpt_to_robot);
  const auto s = sampleState();
  plan::VelocityCommand cmd{0.8, -0.1, 0.3};
  VecX last(12);
  for (int i = 0; i < 12; ++i) last[i] = 0.01 * i;
  gp::ObservationContext ctx;
  ctx.state = &s;
  ctx.velocity_command = &cmd;
  ctx.last_action = &last;
  MatX obs = MatX::Constant(2, 48, 99.0);
  b.build(ctx, obs, 1);
  EXPECT_EQ(obs(0, 0), 99.0);  // other rows untouched
  const double default_q[12] = {0, 0, 0, 0, 0.4, -0.4, 0.4, -0.4, -0.8, 0.8, -0.8, 0.8};
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(obs(1, k), s.v_WBcom_B[k]);
    EXPECT_DOUBLE_EQ(obs(1, 3 + k), s.w_WB_B[k]);
  }
  // Projected gravity, computed independently from the rotation matrix: R^T (0, 0, -1) = -row 2.
  const Mat3 R = s.q_WB.toRotationMatrix();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(obs(1, 6 + k), -R(2, k), 1e-12);
  EXPECT_DOUBLE_EQ(obs(1, 9), 0.8);
  EXPECT_DOUBLE_EQ(obs(1, 10), -0.1);
  EXPECT_DOUBLE_EQ(obs(1, 11), 0.3);
  for (int i = 0; i < 12; ++i) {
    const int r = ckpt_to_robot[i];
    EXPECT_DOUBLE_EQ(obs(1, 12 + i), 0.03 * (r + 1) - default_q[r]) << i;
    EXPECT_DOUBLE_EQ(obs(1, 24 + i), -0.5 + 0.1 * r) << i;
    EXPECT_DOUBLE_EQ(obs(1, 36 + i), 0.01 * i) << i;
  }
  // No last action yet (reset): zeros.
  ctx.last_action = nullptr;
  b.build(ctx, obs, 0);
  for (int i = 36; i < 48; ++i) EXPECT_EQ(obs(0, i), 0.0);
}

TEST(ObservationTerms, ScaleClipAndOffsetApplyAsScaleTimesClippedRawMinusOffset) {
  const auto layout_file = gp::testing::outDir() / "scaled.yaml";
  gp::testing::writeText(layout_file,
                         "terms:\n"
                         "  - {name: base_ang_vel, size: 3, scale: 0.25, offset: [0, 0, 0.1], clip: [-0.2, 0.2]}\n"
                         "  - {name: joint_vel, size: 12, scale: 0.05}\n");
  gp::ObservationBuilder b(gp::loadObservationLayout(layout_file), anymalConfig());
  const auto s = sampleState();
  gp::ObservationContext ctx;
  ctx.state = &s;
  MatX obs(1, 15);
  b.build(ctx, obs, 0);
  EXPECT_DOUBLE_EQ(obs(0, 0), 0.25 * 0.01);
  EXPECT_DOUBLE_EQ(obs(0, 1), 0.25 * -0.2);        // -0.3 clipped
  EXPECT_DOUBLE_EQ(obs(0, 2), 0.25 * (0.25 - 0.1));
  EXPECT_DOUBLE_EQ(obs(0, 3 + 11), 0.05 * (-0.5 + 1.1));
}

TEST(ObservationTerms, MissingInputsAreErrorsNotCrashes) {
  gp::ObservationBuilder b(shipped("gecco_actor_77"), anymalConfig());
  const auto s = sampleState();
  gp::ObservationContext ctx;
  ctx.state = &s;
  MatX obs(1, 77);
  EXPECT_THROW(b.build(ctx, obs, 0), gecco::Error);  // no tracker
  gp::ObservationBuilder v(shipped("isaaclab_velocity_flat_48"), anymalConfig());
  MatX o48(1, 48);
  EXPECT_THROW(v.build(ctx, o48, 0), gecco::Error);  // no velocity command
  ctx.state = nullptr;
  plan::VelocityCommand cmd;
  ctx.velocity_command = &cmd;
  EXPECT_THROW(v.build(ctx, o48, 0), gecco::Error);  // no state
}

namespace {

/// Ground at z = 0 with a 0.2 m step for y > 2.05, and nothing (a hole) within 0.25 m of (1, 3).
class StepScanner final : public gp::HeightScanner {
 public:
  std::optional<double> hitZ(double x, double y, double z_from) const override {
    if (std::hypot(x - 1.0, y - 3.0) < 0.25) return std::nullopt;
    return y > 2.05 ? 0.2 : 0.0;
  }
};

}  // namespace

TEST(ObservationTerms, HeightScanIsYawAlignedXFastestAndClipped) {
  gp::ObservationBuilder b(shipped("isaaclab_velocity_rough_235"), anymalConfig());
  robot::RobotState s = sampleState();
  plan::VelocityCommand cmd;
  gp::FlatGroundScanner flat(0.0);
  gp::ObservationContext ctx;
  ctx.state = &s;
  ctx.velocity_command = &cmd;
  ctx.height_scanner = &flat;
  MatX obs(1, 235);
  // Flat ground, base at 0.6: every ray reads 0.6 - 0 - 0.5 = 0.1 (conventions sheet 3.6).
  s.p_WB = Vec3(0.0, 0.0, 0.6);
  s.q_WB = quatFromRpy(0.2, 0.1, 0.4);  // roll and pitch do not tilt the rays
  b.build(ctx, obs, 0);
  for (int k = 0; k < 187; ++k) EXPECT_NEAR(obs(0, 48 + k), 0.1, 1e-12) << k;

  // Heading 90 degrees (base x = world +y), base at (1, 1.9, 0.5). Ray (ix, iy) sits at base-frame
  // offset (-0.8 + 0.1 ix, -0.5 + 0.1 iy), i.e. world (1 + 0.5 - 0.1 iy, 1.9 - 0.8 + 0.1 ix).
  StepScanner step;
  ctx.height_scanner = &step;
  s.p_WB = Vec3(1.0, 1.9, 0.5);
  s.q_WB = quatFromYaw(M_PI / 2);
  b.build(ctx, obs, 0);
  for (int iy = 0; iy < 11; ++iy) {
    for (int ix = 0; ix < 17; ++ix) {
      const double x = 1.0 + 0.5 - 0.1 * iy, y = 1.9 - 0.8 + 0.1 * ix;
      double want;
      if (std::hypot(x - 1.0, y - 3.0) < 0.25) want = -1.0;  // miss -> -inf -> clipped
      else want = std::clamp(0.5 - (y > 2.05 ? 0.2 : 0.0) - 0.5, -1.0, 1.0);
      EXPECT_NEAR(obs(0, 48 + iy * 17 + ix), want, 1e-9) << ix << "," << iy;
    }
  }
  // The step (world y > 2.05) lies ahead of the base: at ix >= 10 in every row.
  EXPECT_NEAR(obs(0, 48 + 3 * 17 + 10), -0.2, 1e-9);
  EXPECT_NEAR(obs(0, 48 + 3 * 17 + 9), 0.0, 1e-9);
  // Base 0.9 m further ahead puts the hole (no surface) under the grid centre.
  s.p_WB = Vec3(1.0, 2.8, 0.5);
  b.build(ctx, obs, 0);
  // (ix = 8, iy = 5) is the grid centre = the base position (1, 2.8): 0.2 m from the hole centre.
  EXPECT_EQ(obs(0, 48 + 5 * 17 + 8), -1.0);
  // ix = 0 (x offset -0.8 -> world y 2.0), iy = 0 (y offset -0.5 -> world x 1.5): flat ground.
  EXPECT_NEAR(obs(0, 48 + 0), 0.0, 1e-12);
}

TEST(ObservationTerms, GeccoContactTermsComeFromTheStateAndTheTracker) {
  gp::ObservationBuilder b(shipped("gecco_actor_77"), anymalConfig());
  const auto s = sampleState();
  plan::TrackerOutput tr;
  for (int f = 0; f < 4; ++f) {
    tr.error_B.push_back(Vec3(0.1 * f, -0.05, 0.02 * f));
    tr.satisfied.push_back(f % 2 == 0);
    tr.in_contact.push_back(true);
  }
  gp::ObservationContext ctx;
  ctx.state = &s;
  ctx.tracker = &tr;
  MatX obs(1, 77);
  b.build(ctx, obs, 0);
  // foot_contact at 9:13: the state's contacts (foot 2 is in the air).
  EXPECT_EQ(obs(0, 9), 1.0);
  EXPECT_EQ(obs(0, 11), 0.0);
  EXPECT_EQ(obs(0, 12), 1.0);
  // foot_pos_base at 13:25, xyz per foot.
  EXPECT_DOUBLE_EQ(obs(0, 13 + 3 * 3 + 2), -0.53);
  EXPECT_DOUBLE_EQ(obs(0, 13 + 3 * 1 + 1), -0.2);
  // error at 25:37, satisfied at 37:41.
  EXPECT_DOUBLE_EQ(obs(0, 25 + 3 * 2 + 0), 0.2);
  EXPECT_DOUBLE_EQ(obs(0, 25 + 3 * 3 + 2), 0.06);
  EXPECT_EQ(obs(0, 37), 1.0);
  EXPECT_EQ(obs(0, 38), 0.0);
}

#include "gecco/terrain/surface_map.hpp"

TEST(ObservationTerms, HeightScanThroughTheTerrainSurfaceMapSeesABoxStep) {
  // Ground box (top z = 0) and a 0.15 m high step box starting 0.35 m ahead of the base (x >= 0.35).
  terrain::Geometry g;
  terrain::Box ground;
  ground.center = Vec3(0, 0, -0.5);
  ground.half_extents = Vec3(10, 10, 0.5);
  terrain::Box step;
  step.center = Vec3(0.35 + 1.0, 0, 0.075);
  step.half_extents = Vec3(1.0, 2.0, 0.075);
  step.kind = terrain::SurfaceKind::Stair;
  g.boxes = {ground, step};
  const terrain::SurfaceMap map(g);
  gp::SurfaceMapScanner scanner(map);
  gp::ObservationBuilder b(shipped("isaaclab_velocity_rough_235"), anymalConfig());
  robot::RobotState s = sampleState();
  s.p_WB = Vec3(0, 0, 0.55);
  s.q_WB = Quat::Identity();
  plan::VelocityCommand cmd;
  gp::ObservationContext ctx;
  ctx.state = &s;
  ctx.velocity_command = &cmd;
  ctx.height_scanner = &scanner;
  MatX obs(1, 235);
  b.build(ctx, obs, 0);
  for (int iy = 0; iy < 11; ++iy) {
    for (int ix = 0; ix < 17; ++ix) {
      const double x = -0.8 + 0.1 * ix;
      const double hit = x > 0.35 ? 0.15 : 0.0;  // no ray lands on the edge (x = 0.35 is between rays)
      EXPECT_NEAR(obs(0, 48 + iy * 17 + ix), 0.55 - hit - 0.5, 1e-9) << ix << "," << iy;
    }
  }
}
