// The reference controllers' sizes follow the robot's legs (issue 36): the leg length from the
// kinematics against the URDFs' numbers, the design robot's scale of exactly 1 (so ANYmal's
// controllers are the design's to the bit), the Go2's defaults scaled by its leg ratio, a size a
// policy file gives kept as given, and every size row of the tables marked as one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "episode.hpp"
#include "gecco/policy/reference/reference_policy.hpp"
#include "gecco/robot/leg_kinematics.hpp"

using namespace gecco;
using namespace gecco::policy::reference;
using namespace refctl_test;

namespace {

const robot::Robot& go2() {
  static const robot::Robot r = robot::loadRobot(GECCO_SOURCE_DIR "/robots/go2/robot.yaml");
  return r;
}

// Both tables' rows of one unit, e.g. every row in metres.
template <class P>
void expectSizesMarked(const std::vector<Param<P>>& table) {
  for (const Param<P>& t : table) {
    const std::string unit = t.unit;
    const int want = unit == "m" || unit == "m per step" ? 1 : unit == "m^2/rad^2" ? 2 : 0;
    EXPECT_EQ(t.length, want) << t.key << " (" << unit << ")";
  }
}

}  // namespace

TEST(ReferenceSizes, TheLegLengthIsThighPlusShankInTheSagittalPlaneFromTheUrdf) {
  // Numbers read off the URDFs by hand (docs/go2.md): ANYmal C's KFE 0.285 m below its HFE and the
  // foot sphere 0.08795 m forward and 0.33797 - 0.0225 m below the KFE; the Go2's calf joint 0.213 m
  // below the thigh joint, the sphere 0.213 m below and 0.002 m behind it.
  const robot::QuadrupedKinematics a(anymal()), g(go2());
  const double anymal_leg = 0.285 + std::hypot(0.08795, 0.33797 - 0.0225);
  const double go2_leg = 0.213 + std::hypot(0.002, 0.213);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(a.legLength(i), anymal_leg, 1e-9) << a.footName(i);
    EXPECT_NEAR(g.legLength(i), go2_leg, 1e-9) << g.footName(i);
  }
  EXPECT_NEAR(a.meanLegLength(), anymal_leg, 1e-9);
  EXPECT_NEAR(g.meanLegLength(), go2_leg, 1e-9);
}

TEST(ReferenceSizes, TheDesignRobotsScaleIsExactlyOneAndTheGo2sItsLegRatio) {
  // Exactly: any other double would move every ANYmal trial of the reference controllers.
  EXPECT_EQ(legScale(robot::QuadrupedKinematics(anymal())), 1.0);
  EXPECT_DOUBLE_EQ(legScale(robot::QuadrupedKinematics(go2())), 0.4260 / 0.6125);
  // The suites' leg length ratio (bench/go2_paper.yaml's k), to its four digits.
  EXPECT_NEAR(legScale(robot::QuadrupedKinematics(go2())), 0.6955, 5e-5);
}

TEST(ReferenceSizes, EveryRowInMetresIsMarkedASizeAndNoOtherIs) {
  expectSizesMarked(contactRefParamTable());
  expectSizesMarked(velocityRefParamTable());
}

TEST(ReferenceSizes, AnymalsControllersGetTheDesignValuesToTheBit) {
  for (const char* file : {"contact_ref.yaml", "contact_ref_stairs.yaml"}) {
    const auto lp = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/" + std::string(file), anymal(), runOptions());
    const ContactRefParams got = contactRefParams(anymal(), lp), design;
    for (const auto& t : contactRefParamTable()) {
      // The shipped files set these; everything else is the struct's design value.
      if (lp.spec.params && lp.spec.params->has(t.key)) continue;
      EXPECT_EQ(std::memcmp(&(got.*t.field), &(design.*t.field), sizeof(double)), 0) << file << ": " << t.key;
    }
  }
  const auto lp = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/velocity_ref.yaml", anymal(), runOptions());
  const VelocityRefParams got = velocityRefParams(anymal(), lp), design;
  for (const auto& t : velocityRefParamTable()) {
    if (lp.spec.params && lp.spec.params->has(t.key)) continue;
    EXPECT_EQ(std::memcmp(&(got.*t.field), &(design.*t.field), sizeof(double)), 0) << t.key;
  }
}

TEST(ReferenceSizes, TheGo2sSizesAreTheDesignsTimesItsLegRatioAndItsTimesAndGainsTheDesigns) {
  const double k = 0.4260 / 0.6125;
  const auto c = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/contact_ref_go2.yaml", go2(), runOptions());
  const ContactRefParams p = contactRefParams(go2(), c), d;
  EXPECT_DOUBLE_EQ(p.clearance, 0.08 * k);
  EXPECT_DOUBLE_EQ(p.max_reach, 0.32 * k);
  EXPECT_DOUBLE_EQ(p.stairs_leg_max, 0.58 * k);
  EXPECT_DOUBLE_EQ(p.stairs_max_shift, 0.15 * k);
  EXPECT_DOUBLE_EQ(p.stairs_pitch_weight, 0.5 * k * k);
  EXPECT_DOUBLE_EQ(p.drive_max_translation, 0.05 * k);
  EXPECT_DOUBLE_EQ(p.swing_time, d.swing_time);
  EXPECT_DOUBLE_EQ(p.max_speed, d.max_speed);
  EXPECT_DOUBLE_EQ(p.shift_gain, d.shift_gain);
  EXPECT_DOUBLE_EQ(p.max_pitch, d.max_pitch);
  // The body height is robot.yaml's (0.319 m less the 0.022 m feet), not a scaled 0.52 m.
  EXPECT_DOUBLE_EQ(p.base_height, 0.319 - 0.022);
  const auto v = policy::loadPolicy(GECCO_SOURCE_DIR "/policies/velocity_ref_go2.yaml", go2(), runOptions());
  const VelocityRefParams q = velocityRefParams(go2(), v);
  EXPECT_DOUBLE_EQ(q.max_step, 0.25 * k);
  EXPECT_DOUBLE_EQ(q.clearance, 0.08 * k);
  EXPECT_DOUBLE_EQ(q.swing_time, 0.25);  // the file's
  EXPECT_DOUBLE_EQ(q.velocity_integral, VelocityRefParams{}.velocity_integral);
}

TEST(ReferenceSizes, ASizeThePolicyFileGivesIsThisRobotsAndIsNotScaled) {
  const std::string dir = GECCO_TEST_OUTPUT_DIR "/refctl/sizes";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/contact_ref_go2_clearance.yaml";
  std::ofstream(file) << "kind: contact_ref\nlayout: " GECCO_SOURCE_DIR "/policies/layouts/gecco_actor_77.yaml\n"
                      << "command: contact_plan\naction: {scale: 0.5, offset: default_pose}\n"
                      << "joint_order: [FL_hip_joint, FR_hip_joint, RL_hip_joint, RR_hip_joint,\n"
                      << "  FL_thigh_joint, FR_thigh_joint, RL_thigh_joint, RR_thigh_joint,\n"
                      << "  FL_calf_joint, FR_calf_joint, RL_calf_joint, RR_calf_joint]\n"
                      << "params:\n  clearance: 0.07\n";
  const auto lp = policy::loadPolicy(file, go2(), runOptions());
  const ContactRefParams p = contactRefParams(go2(), lp);
  EXPECT_DOUBLE_EQ(p.clearance, 0.07);
  EXPECT_DOUBLE_EQ(p.max_reach, 0.32 * 0.4260 / 0.6125);
}
