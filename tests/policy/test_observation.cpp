// Observation layouts and terms against values computed here by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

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

namespace {

struct Moments {
  double mean = 0.0, std = 0.0;
};

// Sample mean and standard deviation (ddof 1) of what `draw` returns n times.
template <typename F>
Moments momentsOf(int n, F draw) {
  double sum = 0.0, sq = 0.0;
  std::vector<double> v(static_cast<std::size_t>(n));
  for (auto& x : v) sum += (x = draw());
  const double mean = sum / n;
  for (double x : v) sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sq / (n - 1))};
}

}  // namespace

// Through the builder (noise added to the raw value, then offset, clip and scale): 10^5 values of
// a 3-value term, compared with the distributions' own moments. Tolerances: 5 standard errors of
// the mean, 1.5 % of the standard deviation (its standard error is 0.2-0.3 % at n = 10^5).
TEST(ObservationNoise, UniformAndGaussianNoiseHaveTheStatedMeanAndStdOver1e5Draws) {
  const auto layout_file = gp::testing::outDir() / "noisy.yaml";
  gp::testing::writeText(layout_file,
                         "terms:\n"
                         "  - {name: base_lin_vel, size: 3, scale: 2.0}\n"
                         "  - {name: base_ang_vel, size: 3, scale: 0.25}\n");
  const auto s = sampleState();
  gp::ObservationContext ctx;
  ctx.state = &s;
  const int builds = 33334;  // x 3 values = 100,002 draws per term
  // Uniform on [-0.1, 0.3]: mean 0.1, std 0.4 / sqrt(12); Gaussian (0.5, 1.5).
  gp::ObservationBuilder b(gp::loadObservationLayout(layout_file), anymalConfig());
  b.setNoise({{gp::NoiseSpec::Kind::Uniform, -0.1, 0.3}, {gp::NoiseSpec::Kind::Gaussian, 0.5, 1.5}},
             {Rng(11), Rng(12)});
  ASSERT_TRUE(b.hasNoise());
  std::vector<double> uni, gau;
  MatX obs(1, 6);
  for (int i = 0; i < builds; ++i) {
    b.build(ctx, obs, 0);
    for (int k = 0; k < 3; ++k) {
      uni.push_back(obs(0, k) / 2.0 - s.v_WBcom_B[k]);
      gau.push_back(obs(0, 3 + k) / 0.25 - s.w_WB_B[k]);
    }
  }
  std::size_t iu = 0, ig = 0;
  const Moments mu = momentsOf(static_cast<int>(uni.size()), [&] { return uni[iu++]; });
  const Moments mg = momentsOf(static_cast<int>(gau.size()), [&] { return gau[ig++]; });
  const double su = 0.4 / std::sqrt(12.0);
  EXPECT_NEAR(mu.mean, 0.1, 5.0 * su / std::sqrt(double(uni.size())));
  EXPECT_NEAR(mu.std, su, 0.015 * su);
  EXPECT_NEAR(mg.mean, 0.5, 5.0 * 1.5 / std::sqrt(double(gau.size())));
  EXPECT_NEAR(mg.std, 1.5, 0.015 * 1.5);
  // Uniform noise stays inside its bounds.
  EXPECT_GE(*std::min_element(uni.begin(), uni.end()), -0.1 - 1e-12);
  EXPECT_LE(*std::max_element(uni.begin(), uni.end()), 0.3 + 1e-12);
  std::printf("uniform [-0.1, 0.3]: mean %.5f std %.5f (stated 0.1, %.5f); gaussian (0.5, 1.5): mean %.4f std %.4f\n",
              mu.mean, mu.std, su, mg.mean, mg.std);
}

TEST(ObservationNoise, NoiseIsAddedBeforeTheClipAndTheScale) {
  // IsaacLab's order (compute -> noise -> clip -> scale): a raw value inside the clip pushed out of it
  // by the noise is clipped, and the result is scaled.
  const auto layout_file = gp::testing::outDir() / "noisy_clip.yaml";
  gp::testing::writeText(layout_file, "terms:\n  - {name: base_ang_vel, size: 3, scale: 0.25, clip: [-0.35, 0.35]}\n");
  const auto s = sampleState();  // w_B = (0.01, -0.3, 0.25)
  gp::ObservationContext ctx;
  ctx.state = &s;
  gp::ObservationBuilder b(gp::loadObservationLayout(layout_file), anymalConfig());
  b.setNoise({{gp::NoiseSpec::Kind::Uniform, 0.2, 0.2}}, {Rng(1)});  // a constant +0.2
  MatX obs(1, 3);
  b.build(ctx, obs, 0);
  EXPECT_DOUBLE_EQ(obs(0, 0), 0.25 * (0.01 + 0.2));
  EXPECT_DOUBLE_EQ(obs(0, 1), 0.25 * (-0.3 + 0.2));
  EXPECT_DOUBLE_EQ(obs(0, 2), 0.25 * 0.35);  // 0.45 clipped
}

TEST(ObservationNoise, ABuilderWithoutNoiseOrWithNoneNoiseGivesTheRowsItAlwaysGave) {
  const auto s = sampleState();
  plan::VelocityCommand cmd{0.8, -0.1, 0.3};
  gp::ObservationContext ctx;
  ctx.state = &s;
  ctx.velocity_command = &cmd;
  gp::ObservationBuilder plain(shipped("isaaclab_velocity_flat_48"), anymalConfig());
  gp::ObservationBuilder none = plain;
  const std::size_t n = plain.layout().terms.size();
  none.setNoise(std::vector<gp::NoiseSpec>(n), std::vector<Rng>(n, Rng(3)));
  MatX a(1, 48), b(1, 48);
  plain.build(ctx, a, 0);
  none.build(ctx, b, 0);
  EXPECT_FALSE(plain.hasNoise());
  for (int i = 0; i < 48; ++i) EXPECT_EQ(a(0, i), b(0, i)) << i;
  EXPECT_THROW(none.setNoise(std::vector<gp::NoiseSpec>(n - 1), std::vector<Rng>(n - 1, Rng(3))), Error);
}
