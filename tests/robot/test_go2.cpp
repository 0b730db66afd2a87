// gecco-bench's Unitree Go2 (robots/go2) against the URDF Unitree publishes (../shared), body by
// body, and against figures computed by hand from the published numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "gecco/robot/config.hpp"
#include "gecco/robot/model.hpp"
#include "support/shared_data.hpp"

using namespace gecco;
using namespace gecco::robot;
namespace fs = std::filesystem;

namespace {

const fs::path kPublishedUrdf =
    fs::path(GECCO_SHARED_DIR) / "robots/unitree_go2_description/urdf/go2_description_no_visuals.urdf";
const fs::path kGo2Robot = fs::path(GECCO_SOURCE_DIR) / "robots/go2/robot.yaml";
const fs::path kGo2Urdf = fs::path(GECCO_SOURCE_DIR) / "robots/go2/go2.urdf";

}  // namespace

TEST(ProjectGo2, SameMovingBodiesAsThePublishedDescription) {
  GECCO_REQUIRE_SHARED();
  const RobotModel ref = loadUrdf(kPublishedUrdf);
  const RobotModel own = loadUrdf(kGo2Urdf);
  EXPECT_TRUE(own.warnings.empty());
  ASSERT_EQ(own.bodies.size(), 13u);
  ASSERT_EQ(own.bodies.size(), ref.bodies.size());
  EXPECT_NEAR(own.totalMass(), ref.totalMass(), 1e-6);
  for (const Body& r : ref.bodies) {
    const int i = own.bodyIndex(r.name);
    ASSERT_GE(i, 0) << r.name;
    const Body& o = own.bodies[i];
    SCOPED_TRACE(r.name);
    EXPECT_EQ(o.joint_name, r.joint_name);
    EXPECT_EQ(o.parent < 0 ? "" : own.bodies[o.parent].name, r.parent < 0 ? "" : ref.bodies[r.parent].name);
    EXPECT_NEAR(o.inertial.mass, r.inertial.mass, 1e-6);
    EXPECT_LT((o.inertial.p_BCom - r.inertial.p_BCom).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((o.inertial.I_Com_B - r.inertial.I_Com_B).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((o.T_PJ.matrix() - r.T_PJ.matrix()).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((o.axis_J - r.axis_J).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(o.joint_type, r.joint_type);
    EXPECT_NEAR(o.lower, r.lower, 1e-9);
    EXPECT_NEAR(o.upper, r.upper, 1e-9);
    EXPECT_DOUBLE_EQ(o.effort_limit, r.effort_limit);
    EXPECT_DOUBLE_EQ(o.velocity_limit, r.velocity_limit);
    ASSERT_EQ(o.collisions.size(), r.collisions.size());
    for (std::size_t k = 0; k < r.collisions.size(); ++k) {
      EXPECT_EQ(o.collisions[k].type, r.collisions[k].type);
      EXPECT_LT((o.collisions[k].size - r.collisions[k].size).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((o.collisions[k].T_BS.matrix() - r.collisions[k].T_BS.matrix()).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
  for (const char* f : {"FL_foot", "FR_foot", "RL_foot", "RR_foot"}) {
    EXPECT_EQ(own.bodies[own.frame(f).body].name, ref.bodies[ref.frame(f).body].name);
    EXPECT_LT((own.frame(f).T_BF.matrix() - ref.frame(f).T_BF.matrix()).cwiseAbs().maxCoeff(), 1e-6) << f;
  }
}

// The merge checked by hand on one leg, from the published link values: the thigh takes its calf
// rotor (0.089 kg at (0, -0.03235, 0), diagonal inertia), the calf takes its 0.04 kg foot.
TEST(ProjectGo2, MergedThighAndCalfMatchAHandComputation) {
  const RobotModel own = loadUrdf(kGo2Urdf);
  const Body& thigh = own.bodies[own.bodyIndex("FL_thigh")];
  const double mt = 1.152, mr = 0.089;
  const Vec3 ct(-0.00374, -0.0223, -0.0327), cr(0.0, -0.03235, 0.0);
  const Vec3 com = (mt * ct + mr * cr) / (mt + mr);
  EXPECT_NEAR(thigh.inertial.mass, 1.241, 1e-12);
  EXPECT_LT((thigh.inertial.p_BCom - com).cwiseAbs().maxCoeff(), 1e-9);
  // Ixx about the merged centre: each part's own Ixx plus m (dy^2 + dz^2).
  const Vec3 dt = ct - com, dr = cr - com;
  const double ixx = 0.00584 + mt * (dt.y() * dt.y() + dt.z() * dt.z()) + 0.000059647 + mr * (dr.y() * dr.y() + dr.z() * dr.z());
  EXPECT_NEAR(thigh.inertial.I_Com_B(0, 0), ixx, 1e-9);
  // Ixy: the published ixy (8.72e-5) moved by -m dx dy per part; the rotor has none of its own.
  const double ixy = 8.72e-5 - mt * dt.x() * dt.y() - mr * dr.x() * dr.y();
  EXPECT_NEAR(thigh.inertial.I_Com_B(0, 1), ixy, 1e-9);

  const Body& calf = own.bodies[own.bodyIndex("FL_calf")];
  const double mc = 0.154, mf = 0.04;
  const Vec3 cc(0.00548, -0.000975, -0.115), cf(0.0, 0.0, -0.213);
  EXPECT_NEAR(calf.inertial.mass, 0.194, 1e-12);
  EXPECT_LT((calf.inertial.p_BCom - (mc * cc + mf * cf) / (mc + mf)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ProjectGo2, RobotYamlHasTheIsaacLabOrderPoseAndPublishedLimits) {
  const Robot r = loadRobot(kGo2Robot);
  // Unitree's README figure: the published inertials sum to 16.087 kg.
  EXPECT_NEAR(r.model.totalMass(), 16.087, 1e-6);
  const std::vector<std::string> order = {
      "FL_hip_joint",   "FR_hip_joint",   "RL_hip_joint",   "RR_hip_joint",
      "FL_thigh_joint", "FR_thigh_joint", "RL_thigh_joint", "RR_thigh_joint",
      "FL_calf_joint",  "FR_calf_joint",  "RL_calf_joint",  "RR_calf_joint"};
  EXPECT_EQ(r.config.joint_order, order);
  VecX q0(12);
  q0 << 0.1, -0.1, 0.1, -0.1, 0.8, 0.8, 1.0, 1.0, -1.5, -1.5, -1.5, -1.5;  // UNITREE_GO2_CFG
  EXPECT_TRUE(r.config.default_joint_pos.isApprox(q0, 1e-12));
  // The published limits (go2_description.urdf), per joint kind; the rear thighs reach further back.
  for (std::size_t i = 0; i < 12; ++i) {
    const Body& b = r.model.bodies[r.policy_to_body[i]];
    SCOPED_TRACE(b.joint_name);
    EXPECT_EQ(b.joint_name, order[i]);
    if (i < 4) {
      EXPECT_DOUBLE_EQ(b.lower, -1.0472);
      EXPECT_DOUBLE_EQ(b.upper, 1.0472);
    } else if (i < 6) {
      EXPECT_DOUBLE_EQ(b.lower, -1.5708);
      EXPECT_DOUBLE_EQ(b.upper, 3.4907);
    } else if (i < 8) {
      EXPECT_DOUBLE_EQ(b.lower, -0.5236);
      EXPECT_DOUBLE_EQ(b.upper, 4.5379);
    } else {
      EXPECT_DOUBLE_EQ(b.lower, -2.7227);
      EXPECT_DOUBLE_EQ(b.upper, -0.83776);
    }
    EXPECT_DOUBLE_EQ(b.effort_limit, i < 8 ? 23.7 : 45.43);
    EXPECT_DOUBLE_EQ(b.velocity_limit, i < 8 ? 30.1 : 15.7);
  }
  ASSERT_EQ(r.config.feet.size(), 4u);
  EXPECT_NEAR(r.config.feet[0].radius, 0.022, 1e-12);
  EXPECT_NEAR(r.config.feet[0].offset_F.x(), -0.002, 1e-12);
  EXPECT_EQ(r.config.termination_bodies, std::vector<std::string>{"base"});
  // IsaacLab's stock Go2 drive (DCMotorCfg).
  EXPECT_EQ(r.config.actuator.type, "dc_motor");
  EXPECT_DOUBLE_EQ(r.config.actuator.kp, 25.0);
  EXPECT_DOUBLE_EQ(r.config.actuator.kd, 0.5);
  EXPECT_DOUBLE_EQ(r.config.actuator.effort_limit, 23.5);
  EXPECT_DOUBLE_EQ(r.config.actuator.saturation_effort, 23.5);
  EXPECT_DOUBLE_EQ(r.config.actuator.velocity_limit, 30.0);
}

// The default pose is not level: the front feet reach 9.6 mm lower than the rear ones. The nominal
// height is their mean depth, written to the mm; a hand computation of the front-left leg (hip roll
// 0.1, thigh 0.8, calf -1.5, links 0.213 m, hip offset 0.0955 m) gives a sphere bottom 0.3235 m down.
TEST(ProjectGo2, NominalBaseHeightIsTheMeanFootDepthInTheDefaultPose) {
  const Robot r = loadRobot(kGo2Robot);
  double mean = 0.0;
  for (std::size_t i = 0; i < r.config.feet.size(); ++i)
    mean += -(footPositionInBase(r, i, r.config.default_joint_pos).z() - r.config.feet[i].radius) / 4.0;
  EXPECT_NEAR(r.config.nominal_base_height, mean, 1e-3);
  const double t = 0.8, c = -1.5, L = 0.213, h = 0.1;
  const double z_leg = -L * std::cos(t) - L * std::cos(t + c) + 0.002 * std::sin(t + c);
  const double z_fl = 0.0955 * std::sin(h) + z_leg * std::cos(h);
  EXPECT_NEAR(footPositionInBase(r, 0, r.config.default_joint_pos).z(), z_fl, 1e-9);
  EXPECT_NEAR(-(z_fl - 0.022), 0.3235, 1e-4);
}

// `robot info` as a user reads it: Unitree's 16.087 kg and the limits as the URDF writes them.
TEST(ProjectGo2, RobotInfoReportsThePublishedMassAndLimits) {
  const fs::path out = fs::path(GECCO_TEST_OUTPUT_DIR) / "robot" / "go2_info.txt";
  fs::create_directories(out.parent_path());
  const std::string cmd = std::string("\"") + GECCO_BENCH_EXE + "\" robot info \"" + kGo2Robot.string() + "\" > \"" +
                          out.string() + "\" 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("total mass ([0-9.]+) kg"))) << text;
  EXPECT_NEAR(std::stod(m[1]), 16.087, 0.01);
  const auto joint = [&](const std::string& name) {
    std::smatch j;
    EXPECT_TRUE(std::regex_search(text, j, std::regex(name + " +revolute .*")));
    return j.str();
  };
  EXPECT_NE(joint("FL_hip_joint").find("limits [-1.0472, +1.0472]  effort 23.7  velocity 30.1"), std::string::npos) << text;
  EXPECT_NE(joint("FR_thigh_joint").find("limits [-1.5708, +3.4907]  effort 23.7"), std::string::npos) << text;
  EXPECT_NE(joint("RR_thigh_joint").find("limits [-0.5236, +4.5379]  effort 23.7"), std::string::npos) << text;
  EXPECT_NE(joint("RL_calf_joint").find("limits [-2.7227, -0.83776]  effort 45.43  velocity 15.7"), std::string::npos) << text;
}
