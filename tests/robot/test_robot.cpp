#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/model.hpp"
#include "support/errors.hpp"
#include "support/shared_data.hpp"

using namespace gecco;
using namespace gecco::robot;
namespace fs = std::filesystem;

namespace {

const fs::path kShared = GECCO_SHARED_DIR;
const fs::path kOfficialUrdf = kShared / "robots/anymal_c_simple_description/urdf/anymal.urdf";
const fs::path kProjectRobot = fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml";
const fs::path kProjectUrdf = fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/anymal_c.urdf";

fs::path outDir(const std::string& sub) {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / "robot" / sub;
  fs::create_directories(d);
  return d;
}

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p);
  f << text;
  ASSERT_TRUE(f.good()) << p;
}

RobotModel loadOfficial() {
  UrdfOptions opt;
  opt.package_paths = {kShared / "robots"};
  return loadUrdf(kOfficialUrdf, opt);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Box inertia about its centre, its own axes.
Mat3 boxInertia(double m, double x, double y, double z) {
  return Vec3(m / 12.0 * (y * y + z * z), m / 12.0 * (x * x + z * z), m / 12.0 * (x * x + y * y)).asDiagonal();
}

}  // namespace

// --- the official ANYmal C description -------------------------------------------------------

TEST(UrdfLoader, OfficialAnymalHasPublishedMassAndTwelveJoints) {
  GECCO_REQUIRE_SHARED();
  const RobotModel m = loadOfficial();
  // Independent figure: the sum of every <mass value="..."> in the file, read as plain text.
  const std::string text = readTextFile(kOfficialUrdf);
  double sum = 0.0;
  const std::regex mass_re(R"(<mass\s+value\s*=\s*"([^"]+)\")");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), mass_re); it != std::sregex_iterator(); ++it)
    sum += std::stod((*it)[1].str());
  EXPECT_NEAR(sum, 52.135, 0.01);
  EXPECT_NEAR(m.totalMass(), sum, 1e-9);
  EXPECT_NEAR(m.totalMass(), 52.135, 0.01);
  EXPECT_EQ(m.bodies.size(), 13u);
  EXPECT_EQ(m.jointNames().size(), 12u);
  for (std::size_t b = 1; b < m.bodies.size(); ++b) EXPECT_EQ(m.bodies[b].joint_type, JointType::Revolute);
}

TEST(UrdfLoader, OfficialBaseMergesShellsSensorsAndHaaDrives) {
  GECCO_REQUIRE_SHARED();
  const RobotModel m = loadOfficial();
  const Body& base = m.bodies.at(0);
  EXPECT_EQ(base.name, "base");
  EXPECT_EQ(base.joint_type, JointType::Floating);
  EXPECT_NEAR(base.inertial.mass, 26.37, 0.01);
  // By hand from the URDF: base_inertia 6.222, top 0.534, bottom 1.15, remote 0.3262, handle 0.314,
  // 2 faces 0.73, 4 depth cameras 0.16043, 2 wide-angle 0.287, battery 5.53425, hatch cover 0.065,
  // hatch 0.142, imu 0.01, lidar cage 0.545, lidar 0.695, 4 HAA drives 2.04.
  const double by_hand = 6.222 + 0.534 + 1.15 + 0.3262 + 0.314 + 2 * 0.73 + 4 * 0.16043 + 2 * 0.287 + 5.53425 +
                         0.065 + 0.142 + 0.01 + 0.545 + 0.695 + 4 * 2.04;
  EXPECT_NEAR(base.inertial.mass, by_hand, 1e-9);
  for (const char* l : {"battery", "lidar", "LF_HAA", "RH_HAA", "face_front", "imu_link"}) {
    EXPECT_NE(std::find(base.merged_links.begin(), base.merged_links.end(), l), base.merged_links.end()) << l;
    EXPECT_EQ(m.frame(l).body, 0) << l;
  }
  // Each leg body: HIP 0.001 + hip shell 0.74 + HFE drive 2.04; THIGH 0.001 + 1.03 + KFE drive 2.04;
  // SHANK 0.001 + shank shell 0.33742 + FOOT 0.25.
  for (const char* leg : {"LF", "RF", "LH", "RH"}) {
    const std::string L(leg);
    EXPECT_NEAR(m.bodies.at(m.bodyIndex(L + "_HIP")).inertial.mass, 2.781, 1e-9);
    EXPECT_NEAR(m.bodies.at(m.bodyIndex(L + "_THIGH")).inertial.mass, 3.071, 1e-9);
    EXPECT_NEAR(m.bodies.at(m.bodyIndex(L + "_SHANK")).inertial.mass, 0.58842, 1e-9);
    EXPECT_EQ(m.frame(L + "_FOOT").body, m.bodyIndex(L + "_SHANK"));
  }
}

TEST(UrdfLoader, BodiesAreTopologicalBaseFirst) {
  GECCO_REQUIRE_SHARED();
  const RobotModel m = loadOfficial();
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    EXPECT_GE(m.bodies[b].parent, 0);
    EXPECT_LT(m.bodies[b].parent, static_cast<int>(b));
  }
  // File order of the moving joints is kept (leg by leg), not urdfdom's alphabetical one.
  const std::vector<std::string> expected = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                             "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  EXPECT_EQ(m.jointNames(), expected);
}

TEST(UrdfLoader, JointOriginsAtZeroMatchPublishedPositions) {
  GECCO_REQUIRE_SHARED();
  // The conventions sheet's joint-origin positions at q = 0 (base frame), independent of the loader.
  const RobotModel m = loadOfficial();
  const auto T = bodyPosesInBase(m, VecX::Zero(static_cast<Eigen::Index>(m.bodies.size())));
  for (const char* leg : {"LF", "RF", "LH", "RH"}) {
    const std::string L(leg);
    const double sx = L[0] == 'L' ? 1.0 : -1.0;  // y sign
    const double fx = L[1] == 'F' ? 1.0 : -1.0;  // x sign
    auto at = [&](const std::string& joint) { return T[m.bodyOfJoint(joint)].translation(); };
    EXPECT_TRUE(at(L + "_HAA").isApprox(Vec3(fx * 0.2999, sx * 0.104, 0.0), 1e-6)) << L << at(L + "_HAA").transpose();
    EXPECT_TRUE(at(L + "_HFE").isApprox(Vec3(fx * 0.3598, sx * 0.18781, 0.0), 1e-6)) << L;
    EXPECT_TRUE(at(L + "_KFE").isApprox(Vec3(fx * 0.3598, sx * 0.28811, -0.285), 1e-6)) << L;
    const Frame& foot = m.frame(L + "_FOOT");
    const Vec3 p_foot = (T[foot.body] * foot.T_BF).translation();
    EXPECT_TRUE(p_foot.isApprox(Vec3(fx * 0.44775, sx * 0.30116, -0.62297), 1e-5)) << L << p_foot.transpose();
    // HFE and KFE axes point along base y once the fixed rotations are applied.
    const Vec3 a = T[m.bodyOfJoint(L + "_HFE")].linear() * m.bodies[m.bodyOfJoint(L + "_HFE")].axis_J;
    EXPECT_NEAR(std::abs(a.y()), 1.0, 1e-9) << L;
  }
}

TEST(UrdfLoader, FootContactSphereIsInTheFootFrame) {
  GECCO_REQUIRE_SHARED();
  const RobotModel m = loadOfficial();
  const Frame& foot = m.frame("LF_FOOT");
  const Body& shank = m.bodies.at(foot.body);
  int spheres = 0;
  for (const Shape& s : shank.collisions) {
    if (s.type != ShapeType::Sphere) continue;
    ++spheres;
    EXPECT_EQ(s.source_link, "LF_FOOT");
    EXPECT_NEAR(s.size.x(), 0.03, 1e-12);
    const Iso3 T_FS = foot.T_BF.inverse() * s.T_BS;
    EXPECT_TRUE(T_FS.translation().isApprox(Vec3(0, 0, 0.0225), 1e-9)) << T_FS.translation().transpose();
  }
  EXPECT_EQ(spheres, 1);
}

TEST(UrdfLoader, ColladaZUpMeshesKeepTheirAxes) {
  GECCO_REQUIRE_SHARED();
  // foot.dae is the foot with its adapter tube, about 0.3 m long along the FOOT frame's z axis. If
  // the importer applied the COLLADA Z_UP -> Y-up rotation, the long axis would come out along y.
  const RobotModel m = loadOfficial();
  const Frame& foot = m.frame("LF_FOOT");
  const Body& shank = m.bodies.at(foot.body);
  bool found = false;
  for (const Shape& s : shank.visuals) {
    if (s.source_link != "LF_FOOT" || s.type != ShapeType::ConvexHull) continue;
    found = true;
    EXPECT_EQ(s.mesh_file.filename(), "foot.dae");
    Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
    for (const Vec3& p : s.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Vec3 ext = hi - lo;
    EXPECT_GT(ext.z(), 0.25) << ext.transpose();
    EXPECT_LT(ext.x(), 0.1) << ext.transpose();
    EXPECT_LT(ext.y(), 0.1) << ext.transpose();
    EXPECT_GT(hi.z(), 0.25);  // the tube goes up the shank, from the foot frame
  }
  EXPECT_TRUE(found);
}

// --- the project's own ANYmal C ------------------------------------------------------------------

TEST(ProjectAnymal, SameMovingBodiesAsTheOfficialDescription) {
  GECCO_REQUIRE_SHARED();
  const RobotModel ref = loadOfficial();
  const RobotModel own = loadUrdf(kProjectUrdf);
  EXPECT_TRUE(own.warnings.empty());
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
    // Same collision primitives at the same places (official collisions are all primitives).
    ASSERT_EQ(o.collisions.size(), r.collisions.size());
    for (std::size_t k = 0; k < r.collisions.size(); ++k) {
      EXPECT_EQ(o.collisions[k].type, r.collisions[k].type);
      EXPECT_LT((o.collisions[k].size - r.collisions[k].size).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((o.collisions[k].T_BS.matrix() - r.collisions[k].T_BS.matrix()).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
  for (const char* f : {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"}) {
    EXPECT_EQ(own.bodies[own.frame(f).body].name, ref.bodies[ref.frame(f).body].name);
    EXPECT_LT((own.frame(f).T_BF.matrix() - ref.frame(f).T_BF.matrix()).cwiseAbs().maxCoeff(), 1e-6) << f;
  }
}

TEST(ProjectAnymal, RobotYamlHasIsaacLabOrderAndDefaultPose) {
  const Robot r = loadRobot(kProjectRobot);
  const std::vector<std::string> order = {"LF_HAA", "LH_HAA", "RF_HAA", "RH_HAA", "LF_HFE", "LH_HFE",
                                          "RF_HFE", "RH_HFE", "LF_KFE", "LH_KFE", "RF_KFE", "RH_KFE"};
  EXPECT_EQ(r.config.joint_order, order);
  VecX q0(12);
  q0 << 0, 0, 0, 0, 0.4, -0.4, 0.4, -0.4, -0.8, 0.8, -0.8, 0.8;  // the conventions sheet, policy order
  EXPECT_TRUE(r.config.default_joint_pos.isApprox(q0, 1e-12));
  ASSERT_EQ(r.policy_to_body.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(r.model.bodies[r.policy_to_body[i]].joint_name, order[i]);
  ASSERT_EQ(r.config.feet.size(), 4u);
  EXPECT_EQ(r.config.feet[1].name, "LH_FOOT");
  EXPECT_NEAR(r.config.feet[0].offset_F.z(), 0.0225, 1e-12);
  EXPECT_NEAR(r.config.feet[0].radius, 0.03, 1e-12);
  EXPECT_EQ(r.config.termination_bodies, std::vector<std::string>{"base"});
  EXPECT_EQ(r.config.actuator.type, "pd");
  EXPECT_NEAR(r.model.totalMass(), 52.135, 0.01);
}

TEST(ProjectAnymal, NominalBaseHeightPutsFeetOnTheGroundInTheDefaultPose) {
  const Robot r = loadRobot(kProjectRobot);
  for (std::size_t i = 0; i < r.config.feet.size(); ++i) {
    const Vec3 p = footPositionInBase(r, i, r.config.default_joint_pos);
    // Sphere bottom at z = 0 when the base stands at nominal_base_height (to the mm written in the yaml).
    EXPECT_NEAR(r.config.nominal_base_height + p.z() - r.config.feet[i].radius, 0.0, 1e-3) << r.config.feet[i].name;
  }
}

// --- merging by hand -------------------------------------------------------------------------------

TEST(UrdfLoader, FixedJointMergeFollowsParallelAxisTheorem) {
  // Link a: 2 kg box 0.2 x 0.1 x 0.1 at its origin. Link b on a fixed joint at (0.3, 0, 0), yawed
  // 90 deg: 1 kg box 0.1 x 0.2 x 0.05 (its own axes), so 0.2 x 0.1 x 0.05 in a's axes.
  const fs::path dir = outDir("merge");
  const double ma = 2.0, mb = 1.0;
  const Mat3 Ia = boxInertia(ma, 0.2, 0.1, 0.1), Ib_own = boxInertia(mb, 0.1, 0.2, 0.05);
  std::ostringstream u;
  u << R"(<robot name="two_boxes">
  <link name="a">
    <inertial><origin xyz="0 0 0"/><mass value="2"/>
      <inertia ixx=")" << Ia(0, 0) << R"(" ixy="0" ixz="0" iyy=")" << Ia(1, 1) << R"(" iyz="0" izz=")" << Ia(2, 2) << R"("/></inertial>
    <collision><geometry><box size="0.2 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="a_to_b" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <link name="b">
    <inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx=")" << Ib_own(0, 0) << R"(" ixy="0" ixz="0" iyy=")" << Ib_own(1, 1) << R"(" iyz="0" izz=")" << Ib_own(2, 2) << R"("/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.1 0.2 0.05"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 0 2"/><limit lower="-1" upper="1" effort="10" velocity="3"/></joint>
  <link name="c"><inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
</robot>
)";
  writeFile(dir / "two_boxes.urdf", u.str());
  const RobotModel m = loadUrdf(dir / "two_boxes.urdf");
  ASSERT_EQ(m.bodies.size(), 2u);
  const Body& a = m.bodies[0];
  EXPECT_EQ(a.merged_links, std::vector<std::string>{"b"});
  EXPECT_NEAR(a.inertial.mass, 3.0, 1e-12);
  // COM: (2 * 0 + 1 * 0.3) / 3 on x.
  EXPECT_TRUE(a.inertial.p_BCom.isApprox(Vec3(0.1, 0, 0), 1e-12)) << a.inertial.p_BCom.transpose();
  // About the COM: a's box displaced by -0.1 on x, b's box (dims 0.2 0.1 0.05 in a's axes) by +0.2.
  const Mat3 Ib_a = boxInertia(mb, 0.2, 0.1, 0.05);
  Mat3 expected = Ia + Ib_a;
  expected(1, 1) += ma * 0.1 * 0.1 + mb * 0.2 * 0.2;
  expected(2, 2) += ma * 0.1 * 0.1 + mb * 0.2 * 0.2;
  EXPECT_LT((a.inertial.I_Com_B - expected).cwiseAbs().maxCoeff(), 1e-12) << a.inertial.I_Com_B;
  // b's collision box re-expressed in a's frame: at (0.3, 0, 0), yawed 90 deg.
  ASSERT_EQ(a.collisions.size(), 2u);
  EXPECT_EQ(a.collisions[1].source_link, "b");
  EXPECT_TRUE(a.collisions[1].T_BS.translation().isApprox(Vec3(0.3, 0, 0), 1e-12));
  EXPECT_TRUE((a.collisions[1].T_BS.linear() * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  EXPECT_TRUE(m.frame("b").T_BF.translation().isApprox(Vec3(0.3, 0, 0), 1e-12));
  // The hinge under the merged link: its frame in a's frame, axis normalised.
  const Body& c = m.bodies[1];
  EXPECT_EQ(c.parent, 0);
  EXPECT_EQ(c.joint_name, "hinge");
  EXPECT_TRUE(c.T_PJ.translation().isApprox(Vec3(0.3, 0.1, 0), 1e-12)) << c.T_PJ.translation().transpose();
  EXPECT_TRUE(c.axis_J.isApprox(Vec3::UnitZ(), 1e-12));
  EXPECT_DOUBLE_EQ(c.lower, -1.0);
  EXPECT_DOUBLE_EQ(c.effort_limit, 10.0);
}

TEST(UrdfLoader, MergedUrdfRoundTripsThroughToUrdf) {
  GECCO_REQUIRE_SHARED();
  const RobotModel ref = loadOfficial();
  const fs::path out = outDir("roundtrip") / "merged.urdf";
  writeFile(out, toUrdf(ref, {"LF_FOOT"}));
  const RobotModel back = loadUrdf(out);
  ASSERT_EQ(back.bodies.size(), ref.bodies.size());
  for (std::size_t b = 0; b < ref.bodies.size(); ++b) {
    EXPECT_EQ(back.bodies[b].name, ref.bodies[b].name);
    EXPECT_NEAR(back.bodies[b].inertial.mass, ref.bodies[b].inertial.mass, 1e-8);
    EXPECT_LT((back.bodies[b].inertial.I_Com_B - ref.bodies[b].inertial.I_Com_B).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((back.bodies[b].T_PJ.matrix() - ref.bodies[b].T_PJ.matrix()).cwiseAbs().maxCoeff(), 1e-8);
  }
  EXPECT_LT((back.frame("LF_FOOT").T_BF.matrix() - ref.frame("LF_FOOT").T_BF.matrix()).cwiseAbs().maxCoeff(), 1e-8);
}

// --- mesh URIs -------------------------------------------------------------------------------------

namespace {

const char* kTetObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";

std::string meshUrdf(const std::string& uri) {
  return R"(<robot name="meshy"><link name="base">
  <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  <collision><origin xyz="0 0 0.5"/><geometry><mesh filename=")" + uri + R"(" scale="2 1 0.5"/></geometry></collision>
</link></robot>
)";
}

}  // namespace

TEST(UrdfLoader, PackageUriResolvesThroughSearchPath) {
  const fs::path dir = outDir("package");
  writeFile(dir / "pkgroot/mypkg/meshes/tet.obj", kTetObj);
  writeFile(dir / "elsewhere/meshy.urdf", meshUrdf("package://mypkg/meshes/tet.obj"));
  UrdfOptions opt;
  opt.package_paths = {dir / "pkgroot"};
  const RobotModel m = loadUrdf(dir / "elsewhere/meshy.urdf", opt);
  ASSERT_EQ(m.bodies[0].collisions.size(), 1u);
  const Shape& s = m.bodies[0].collisions[0];
  EXPECT_EQ(s.type, ShapeType::ConvexHull);
  EXPECT_TRUE(fs::equivalent(s.mesh_file, dir / "pkgroot/mypkg/meshes/tet.obj"));
  ASSERT_EQ(s.points.size(), 4u);
  // Scale (2, 1, 0.5) applied to the vertices, the pose kept apart.
  Vec3 hi = Vec3::Zero();
  for (const Vec3& p : s.points) hi = hi.cwiseMax(p);
  EXPECT_TRUE(hi.isApprox(Vec3(2, 1, 0.5), 1e-12)) << hi.transpose();
  EXPECT_TRUE(s.T_BS.translation().isApprox(Vec3(0, 0, 0.5), 1e-12));

  // The package folder itself on the path works too.
  opt.package_paths = {dir / "pkgroot/mypkg"};
  EXPECT_EQ(loadUrdf(dir / "elsewhere/meshy.urdf", opt).bodies[0].collisions.size(), 1u);
}

TEST(UrdfLoader, RelativeMeshUriResolvesAgainstTheUrdfDirectory) {
  const fs::path dir = outDir("relative");
  writeFile(dir / "meshes/tet.obj", kTetObj);
  writeFile(dir / "meshy.urdf", meshUrdf("meshes/tet.obj"));
  const RobotModel m = loadUrdf(dir / "meshy.urdf");
  ASSERT_EQ(m.bodies[0].collisions.size(), 1u);
  EXPECT_EQ(m.bodies[0].collisions[0].points.size(), 4u);
}

// --- bad input -------------------------------------------------------------------------------------

TEST(BadInput, UrdfThatDoesNotParseNamesTheFile) {
  const fs::path p = outDir("bad") / "broken.urdf";
  writeFile(p, "<robot name=\"x\"><link name=\"base\"><inertial></link>\n");
  const std::string e = test::errorOf([&] { loadUrdf(p); });
  EXPECT_TRUE(contains(e, p.string())) << e;
  EXPECT_TRUE(contains(e, "does not parse")) << e;
}

TEST(BadInput, MissingUrdfFileNamesIt) {
  const std::string e = test::errorOf([] { loadUrdf("/nonexistent/robot.urdf"); });
  EXPECT_TRUE(contains(e, "/nonexistent/robot.urdf")) << e;
}

TEST(BadInput, MissingMeshNamesTheUrdfAndTheUri) {
  const fs::path p = outDir("bad") / "missing_mesh.urdf";
  writeFile(p, meshUrdf("package://nopkg/meshes/gone.stl"));
  const std::string e = test::errorOf([&] { loadUrdf(p); });
  EXPECT_TRUE(contains(e, p.string())) << e;
  EXPECT_TRUE(contains(e, "package://nopkg/meshes/gone.stl")) << e;
  EXPECT_TRUE(contains(e, "not found")) << e;
}

namespace {

/// The project's robot.yaml with one line replaced, written to the test output folder with an
/// absolute urdf path.
fs::path patchedRobotYaml(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = readTextFile(kProjectRobot);
  text = std::regex_replace(text, std::regex("urdf: anymal_c.urdf"), "urdf: " + kProjectUrdf.string());
  for (const auto& [from, to] : edits) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
  }
  const fs::path p = outDir("yaml") / name;
  writeFile(p, text);
  return p;
}
fs::path patchedRobotYaml(const std::string& name, const std::string& from, const std::string& to) {
  return patchedRobotYaml(name, {{from, to}});
}

int lineOf(const fs::path& p, const std::string& needle) {
  std::ifstream f(p);
  std::string l;
  for (int n = 1; std::getline(f, l); ++n)
    if (contains(l, needle)) return n;
  return -1;
}

}  // namespace

TEST(BadInput, JointTheUrdfLacksNamesRobotYamlLineAndKey) {
  const fs::path p = patchedRobotYaml(
      "unknown_joint.yaml", {{"RF_HFE, RH_HFE", "RF_HFE, RH_HIP_X"}, {"  RH_HFE: -0.4", "  RH_HIP_X: -0.4"}});
  try {
    loadRobot(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.key(), "joint_order[7]");
    EXPECT_EQ(e.line(), lineOf(p, "RH_HIP_X"));
    EXPECT_TRUE(contains(e.what(), "RH_HIP_X")) << e.what();
  }
}

TEST(BadInput, UnknownKeyInRobotYamlIsNamed) {
  const fs::path p = patchedRobotYaml("unknown_key.yaml", "  kd: 2.0", "  kd: 2.0\n  kdd: 3.0");
  try {
    loadRobotConfig(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.key(), "actuator.kdd");
    EXPECT_EQ(e.line(), lineOf(p, "kdd"));
  }
}

TEST(BadInput, WrongTypeInRobotYamlIsNamed) {
  const fs::path p = patchedRobotYaml("wrong_type.yaml", "  kp: 80.0", "  kp: stiff");
  try {
    loadRobotConfig(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.key(), "actuator.kp");
    EXPECT_TRUE(contains(e.what(), "stiff")) << e.what();
  }
  const fs::path q = patchedRobotYaml("wrong_type_list.yaml", "termination_bodies: [base]", "termination_bodies: base");
  try {
    loadRobotConfig(q);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "termination_bodies");
  }
}

TEST(BadInput, FootFrameAndDefaultOutsideLimitsAreNamed) {
  const fs::path p = patchedRobotYaml("bad_foot.yaml", "frame: RH_FOOT", "frame: RH_TOE");
  try {
    loadRobot(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "feet[3].frame");
    EXPECT_EQ(e.line(), lineOf(p, "RH_TOE"));
  }
  const fs::path q = patchedRobotYaml("bad_default.yaml", "  LF_HAA: 0.0", "  LF_HAA: 1.0");
  try {
    loadRobot(q);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "default_joint_pos.LF_HAA");
    EXPECT_EQ(e.line(), lineOf(q, "LF_HAA: 1.0"));
    EXPECT_TRUE(contains(e.what(), "limits")) << e.what();
  }
}

TEST(RobotYaml, FootContactIsTheSphereUnlessTheFileAsksForTheFootsLink) {
  EXPECT_EQ(loadRobotConfig(kProjectRobot).foot_contact, FootContact::Sphere);
  const fs::path p = patchedRobotYaml("link_contact.yaml", "foot_contact_threshold: 1.0",
                                      "foot_contact_threshold: 1.0\nfoot_contact: link");
  EXPECT_EQ(loadRobot(p).config.foot_contact, FootContact::Link);
  const fs::path q = patchedRobotYaml("bad_contact.yaml", "foot_contact_threshold: 1.0",
                                      "foot_contact_threshold: 1.0\nfoot_contact: toes");
  try {
    loadRobotConfig(q);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "foot_contact");
    EXPECT_EQ(e.line(), lineOf(q, "toes"));
    EXPECT_TRUE(contains(e.what(), "sphere")) << e.what();
  }
}

TEST(BadInput, LinkContactOnAFootLinkWithoutCollisionShapesIsNamed) {
  // The project's URDF with RH_FOOT's collisions taken out: its sphere is still a robot.yaml
  // sphere, but a link contact has nothing to touch with.
  std::string urdf = readTextFile(kProjectUrdf);
  const auto head = urdf.find("<link name=\"RH_FOOT\">");
  ASSERT_NE(head, std::string::npos);
  const auto end = urdf.find("</link>", head);
  std::string foot = urdf.substr(head, end - head);
  foot = std::regex_replace(foot, std::regex("<collision>[\\s\\S]*?</collision>"), "");
  urdf.replace(head, end - head, foot);
  const fs::path dir = outDir("yaml");
  writeFile(dir / "no_foot_collision.urdf", urdf);
  const auto yaml = [&](const std::string& name, const std::string& mode) {
    const fs::path y = patchedRobotYaml(name, "foot_contact_threshold: 1.0",
                                        "foot_contact_threshold: 1.0\nfoot_contact: " + mode);
    std::string text = readTextFile(y);
    text = std::regex_replace(text, std::regex("urdf: .*"), "urdf: " + (dir / "no_foot_collision.urdf").string());
    writeFile(y, text);
    return y;
  };
  EXPECT_NO_THROW(loadRobot(yaml("no_foot_collision_sphere.yaml", "sphere")));
  const fs::path p = yaml("no_foot_collision_link.yaml", "link");
  try {
    loadRobot(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.key(), "feet[3].frame");
    EXPECT_EQ(e.line(), lineOf(p, "frame: RH_FOOT"));
    EXPECT_TRUE(contains(e.what(), "no collision shape")) << e.what();
  }
}

TEST(Cli, RobotInfoOnBadFileExitsNonZeroNamingIt) {
  const fs::path dir = outDir("cli");
  const fs::path bad = dir / "broken.urdf";
  writeFile(bad, "<robot name=\"x\"><link name=\"base\">\n");
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string("\"") + GECCO_BENCH_EXE + "\" robot info \"" + bad.string() + "\" > /dev/null 2> \"" +
                          err.string() + "\"";
  const int status = std::system(cmd.c_str());
  ASSERT_NE(status, -1);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string text = readTextFile(err);
  EXPECT_TRUE(contains(text, bad.string())) << text;
  EXPECT_TRUE(contains(text, "does not parse")) << text;
}

TEST(Cli, RobotInfoPrintsMassJointsInPolicyOrderAndFeet) {
  const fs::path out = outDir("cli") / "info.txt";
  const std::string cmd = std::string("\"") + GECCO_BENCH_EXE + "\" robot info \"" + kProjectRobot.string() + "\" > \"" +
                          out.string() + "\" 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << readTextFile(out);
  const std::string text = readTextFile(out);
  EXPECT_TRUE(contains(text, "total mass 52.13")) << text;
  EXPECT_LT(text.find("[ 0]  LF_HAA"), text.find("[ 1]  LH_HAA")) << text;
  EXPECT_TRUE(contains(text, "RH_FOOT")) << text;
}

// --- convex hulls, joint types, warnings -----------------------------------------------------------

TEST(UrdfLoader, CollisionMeshBecomesItsConvexHullVertices) {
  // A unit cube's 8 corners plus points that are not hull vertices: face centres, edge midpoints
  // and interior points. Only the corners may remain, scaled.
  std::ostringstream obj;
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  for (const Vec3& c : corners) obj << "v " << c.x() << " " << c.y() << " " << c.z() << "\n";
  const std::vector<Vec3> extra = {{0.5, 0.5, 0}, {0.5, 0.5, 1}, {0, 0.5, 0.5}, {1, 0.5, 0.5}, {0.5, 0, 0.5},
                                   {0.5, 1, 0.5}, {0.5, 0, 0},   {0.2, 0.3, 0.4}, {0.9, 0.1, 0.5}, {0.5, 0.5, 0.5}};
  for (const Vec3& c : extra) obj << "v " << c.x() << " " << c.y() << " " << c.z() << "\n";
  const int faces[12][3] = {{1, 2, 4}, {1, 4, 3}, {5, 8, 6}, {5, 7, 8}, {1, 6, 2}, {1, 5, 6},
                            {3, 4, 8}, {3, 8, 7}, {1, 3, 7}, {1, 7, 5}, {2, 6, 8}, {2, 8, 4}};
  for (const auto& f : faces) obj << "f " << f[0] << " " << f[1] << " " << f[2] << "\n";
  obj << "f 9 10 11\nf 12 13 14\nf 15 16 17\nf 18 9 10\n";  // the extra points, in some faces
  const fs::path dir = outDir("hull");
  writeFile(dir / "cube.obj", obj.str());
  writeFile(dir / "cube.urdf", meshUrdf("cube.obj"));
  const RobotModel m = loadUrdf(dir / "cube.urdf");
  const Shape& s = m.bodies[0].collisions.at(0);
  ASSERT_EQ(s.points.size(), 8u);
  for (const Vec3& c : corners) {
    const Vec3 scaled(2 * c.x(), c.y(), 0.5 * c.z());
    bool found = false;
    for (const Vec3& p : s.points) found = found || p.isApprox(scaled, 1e-12) || (p - scaled).norm() < 1e-12;
    EXPECT_TRUE(found) << scaled.transpose();
  }
}

TEST(UrdfLoader, ContinuousAndPrismaticJointsAndWorldRoot) {
  const fs::path p = outDir("types") / "types.urdf";
  writeFile(p, R"(<robot name="types">
  <link name="world"/>
  <joint name="world_to_base" type="fixed"><parent link="world"/><child link="base"/></joint>
  <link name="base"><inertial><mass value="3"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <self_filter><geometry><box size="1 1 1"/></geometry></self_filter></link>
  <joint name="wheel" type="continuous"><parent link="base"/><child link="w"/><axis xyz="0 1 0"/></joint>
  <link name="w"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="slider" type="prismatic"><parent link="base"/><child link="s"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="1"/><dynamics damping="0.5"/></joint>
  <link name="s"/>
  <gazebo reference="base"><mu1>0.8</mu1></gazebo>
</robot>
)");
  const RobotModel m = loadUrdf(p);
  ASSERT_EQ(m.bodies.size(), 3u);
  EXPECT_EQ(m.bodies[0].name, "base");
  const Body& w = m.bodies[m.bodyOfJoint("wheel")];
  EXPECT_EQ(w.joint_type, JointType::Continuous);
  EXPECT_TRUE(std::isinf(w.lower) && w.lower < 0);
  EXPECT_TRUE(std::isinf(w.upper) && w.upper > 0);
  const Body& s = m.bodies[m.bodyOfJoint("slider")];
  EXPECT_EQ(s.joint_type, JointType::Prismatic);
  EXPECT_DOUBLE_EQ(s.upper, 0.2);
  VecX q = VecX::Zero(3);
  q[m.bodyOfJoint("slider")] = 0.15;
  EXPECT_TRUE(bodyPosesInBase(m, q)[m.bodyOfJoint("slider")].translation().isApprox(Vec3(0, 0, 0.15), 1e-12));
  auto warned = [&](const std::string& part) {
    for (const auto& wn : m.warnings)
      if (contains(wn, part)) return true;
    return false;
  };
  EXPECT_TRUE(warned("'world'")) << "dropped world root";
  EXPECT_TRUE(warned("<self_filter>"));
  EXPECT_TRUE(warned("<gazebo>"));
  EXPECT_FALSE(warned("<mu1>"));  // inside <gazebo>: covered by that warning
  EXPECT_TRUE(warned("body 's' has no mass"));
  EXPECT_TRUE(warned("'slider': <dynamics>"));
  EXPECT_TRUE(warned("'wheel': no effort limit"));
}

TEST(UrdfLoader, OfficialAnymalWarnsAboutItsSelfFilterOnly) {
  GECCO_REQUIRE_SHARED();
  const RobotModel m = loadOfficial();
  ASSERT_EQ(m.warnings.size(), 1u) << (m.warnings.empty() ? "" : m.warnings[0]);
  EXPECT_TRUE(contains(m.warnings[0], "<self_filter>")) << m.warnings[0];
}

// A URDF over 16 MiB or a mesh over 64 MiB is refused from its size before it is parsed (the
// files here are sparse: no disk, no time). At the limit the size is no reason.
TEST(BadInput, AUrdfOrAMeshBeyondTheSizeLimitIsRefusedBeforeItIsRead) {
  const fs::path dir = outDir("size_limits");
  const fs::path urdf = dir / "huge.urdf";
  writeFile(urdf, "<robot name=\"x\">");
  fs::resize_file(urdf, (16u << 20) + 1);
  std::string e = test::errorOf([&] { loadUrdf(urdf); });
  EXPECT_TRUE(contains(e, urdf.string() + ": the URDF is 16777217 bytes, more than the 16 MiB a robot description may have"))
      << e;
  fs::resize_file(urdf, 16u << 20);
  e = test::errorOf([&] { loadUrdf(urdf); });
  EXPECT_FALSE(contains(e, "MiB a robot description may have")) << e;
  fs::remove(urdf);

  const fs::path mesh = dir / "meshes/huge.obj";
  writeFile(mesh, kTetObj);
  fs::resize_file(mesh, (64u << 20) + 1);
  writeFile(dir / "meshy.urdf", meshUrdf("meshes/huge.obj"));
  e = test::errorOf([&] { loadUrdf(dir / "meshy.urdf"); });
  EXPECT_TRUE(contains(e, "mesh '" + mesh.string() + "' is 67108865 bytes, more than the 64 MiB a mesh file may have")) << e;
  EXPECT_TRUE(contains(e, (dir / "meshy.urdf").string())) << e;
  fs::remove(mesh);
}
