// Leg kinematics of ANYmal C built from the shipped robot (robots/anymal_c): forward kinematics
// against positions derived by hand from the URDF joint origins, the analytic inverse against the
// forward kinematics, the Jacobian and the gravity torques against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/core/rng.hpp"
#include "gecco/robot/leg_kinematics.hpp"
#include "gecco/robot/config.hpp"
#include "support/flat_world.hpp"

using namespace gecco;
using gecco::robot::QuadrupedKinematics;

namespace {

using test::anymal;

const QuadrupedKinematics& kin() {
  static const QuadrupedKinematics k(anymal());
  return k;
}

Vec3 defaultLeg(int leg) { return kin().legJoints(leg, kin().defaultJointPos()); }

// The knee branch, independently of the IK: the sign of the determinant of the sagittal (x, z)
// Jacobian of HFE and KFE, by central differences of the forward kinematics.
int kneeBranch(int leg, const Vec3& q) {
  const double h = 1e-6;
  Eigen::Matrix2d J;
  for (int j = 1; j <= 2; ++j) {
    Vec3 dq = Vec3::Zero();
    dq[j] = h;
    const Vec3 d = (kin().footPosition(leg, q + dq) - kin().footPosition(leg, q - dq)) / (2 * h);
    J(0, j - 1) = d.x();
    J(1, j - 1) = d.z();
  }
  return J.determinant() > 0 ? 1 : -1;
}

}  // namespace

TEST(LegKinematics, FootPositionsAtTheDefaultPoseMatchTheUrdfByHand) {
  // LF by hand from anymal.urdf: HFE axis at base (0.2999 + 0.0599, 0.104 + 0.08381, 0); after the
  // fixed rotations HFE and KFE turn about +y. Thigh (0, 0.1003, -0.285) rotated by HFE = 0.4;
  // shank-to-foot (0.08795, 0.01305, -0.33797) plus the sphere offset (0, 0, 0.0225) rotated by
  // HFE + KFE = -0.4. R_y(b) maps (x, z) to (cos b x + sin b z, -sin b x + cos b z).
  const double s4 = std::sin(0.4), c4 = std::cos(0.4);
  const double thigh_x = -0.285 * s4, thigh_z = -0.285 * c4;
  const double fx = 0.08795, fz = -0.33797 + 0.0225;
  const double shank_x = c4 * fx - s4 * fz;        // rotated by b = -0.4
  const double shank_z = s4 * fx + c4 * fz;
  const double x = 0.3598 + thigh_x + shank_x;
  const double y = 0.18781 + 0.1003 + 0.01305;
  const double z = thigh_z + shank_z;
  // The other legs are mirror images: hind legs mirror x (and their HFE/KFE signs), right legs y.
  for (int leg = 0; leg < kin().numLegs(); ++leg) {
    const Vec3 p = kin().footPosition(leg, defaultLeg(leg));
    const double sx = kin().isFront(leg) ? 1.0 : -1.0;
    const double sy = kin().isLeft(leg) ? 1.0 : -1.0;
    EXPECT_NEAR(p.x(), sx * x, 1e-9) << kin().footName(leg);
    EXPECT_NEAR(p.y(), sy * y, 1e-9) << kin().footName(leg);
    EXPECT_NEAR(p.z(), z, 1e-9) << kin().footName(leg);
  }
  EXPECT_NEAR(z, -0.518821, 1e-6);  // so the base stands 0.549 m up with the sphere on the ground
}

TEST(LegKinematics, LegsFollowRobotYamlFeetAndPolicyJointOrder) {
  ASSERT_EQ(kin().numLegs(), 4);
  const auto& order = anymal().config.joint_order;
  for (int leg = 0; leg < 4; ++leg) {
    const std::string prefix = kin().footName(leg).substr(0, 2);
    const auto& j = kin().jointIndices(leg);
    EXPECT_EQ(order[j[0]], prefix + "_HAA");
    EXPECT_EQ(order[j[1]], prefix + "_HFE");
    EXPECT_EQ(order[j[2]], prefix + "_KFE");
    EXPECT_EQ(kin().isFront(leg), prefix[1] == 'F');
    EXPECT_EQ(kin().isLeft(leg), prefix[0] == 'L');
  }
}

TEST(LegKinematics, InverseOfTheDefaultFootPositionIsTheDefaultPose) {
  for (int leg = 0; leg < 4; ++leg) {
    const auto ik = kin().inverse(leg, kin().footPosition(leg, defaultLeg(leg)));
    EXPECT_TRUE(ik.reachable);
    EXPECT_NEAR((ik.q - defaultLeg(leg)).norm(), 0.0, 1e-9) << kin().footName(leg);
    // The default pose bends front knees negative, hind knees positive.
    EXPECT_EQ(ik.q[2] < 0, kin().isFront(leg)) << kin().footName(leg);
  }
  // The front and the hind knees bend opposite ways.
  EXPECT_NE(kneeBranch(0, defaultLeg(0)), kneeBranch(1, defaultLeg(1)));
}

TEST(LegKinematics, ForwardOfInverseIsIdentityOverTheWorkspace) {
  Rng rng(12345);
  int reachable = 0;
  for (int leg = 0; leg < 4; ++leg) {
    const Vec3 p0 = kin().footPosition(leg, defaultLeg(leg));
    for (int k = 0; k < 2000; ++k) {
      // A box around the default foothold: +-0.25 m forward, +-0.2 m sideways, +-0.15 m up/down.
      const Vec3 p = p0 + Vec3(rng.uniform(-0.25, 0.25), rng.uniform(-0.2, 0.2), rng.uniform(-0.15, 0.15));
      const auto ik = kin().inverse(leg, p);
      if (!ik.reachable) continue;
      ++reachable;
      EXPECT_NEAR((kin().footPosition(leg, ik.q) - p).norm(), 0.0, 1e-9)
          << kin().footName(leg) << " at " << p.transpose();
      EXPECT_EQ(kneeBranch(leg, ik.q), kneeBranch(leg, defaultLeg(leg))) << kin().footName(leg);
    }
  }
  EXPECT_GT(reachable, 4000);  // most of the box is inside the legs' reach
}

TEST(LegKinematics, InverseRecoversJointsOnTheDefaultBranch) {
  Rng rng(777);
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < 500; ++k) {
      const Vec3 q = defaultLeg(leg) +
                     Vec3(rng.uniform(-0.5, 0.4), rng.uniform(-0.6, 0.6), rng.uniform(-0.5, 0.5));
      const auto ik = kin().inverse(leg, kin().footPosition(leg, q));
      EXPECT_TRUE(ik.reachable);
      EXPECT_NEAR((ik.q - q).norm(), 0.0, 1e-8) << kin().footName(leg) << " q " << q.transpose();
    }
  }
}

TEST(LegKinematics, UnreachablePointsAreFlaggedAndClamped) {
  const Vec3 far = kin().footPosition(0, defaultLeg(0)) + Vec3(0, 0, -1.0);
  const auto ik = kin().inverse(0, far);
  EXPECT_FALSE(ik.reachable);
  EXPECT_TRUE(ik.q.allFinite());
  // Clamped to the stretched leg pointing at the target: the foot is as low as it can be.
  EXPECT_LT(kin().footPosition(0, ik.q).z(), -0.6);
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  Rng rng(99);
  for (int leg = 0; leg < 4; ++leg) {
    const Vec3 q = defaultLeg(leg) + Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
    const Mat3 J = kin().footJacobian(leg, q);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Vec3 dq = Vec3::Zero();
      dq[j] = h;
      const Vec3 fd = (kin().footPosition(leg, q + dq) - kin().footPosition(leg, q - dq)) / (2 * h);
      EXPECT_NEAR((J.col(j) - fd).norm(), 0.0, 1e-8) << kin().footName(leg) << " joint " << j;
    }
  }
}

TEST(LegKinematics, GravityTorqueIsTheGradientOfThePotentialEnergy) {
  // With the base fixed, gravity's torque on a leg joint is M g . d(COM)/dq of the whole robot.
  const double g = 9.81;
  const Vec3 g_B = Vec3(0.2, -0.1, -1.0).normalized();
  const double M = kin().totalMass();
  for (int leg = 0; leg < 4; ++leg) {
    VecX q = kin().defaultJointPos();
    const Vec3 ql = defaultLeg(leg) + Vec3(0.1, -0.2, 0.3);
    kin().setLegJoints(leg, ql, &q);
    const Vec3 tau = kin().legGravityTorque(leg, ql, g_B, g);
    for (int j = 0; j < 3; ++j) {
      const int idx = kin().jointIndices(leg)[j];
      VecX qp = q, qm = q;
      const double h = 1e-6;
      qp[idx] += h;
      qm[idx] -= h;
      const double fd = M * g * g_B.dot(kin().centerOfMass(qp) - kin().centerOfMass(qm)) / (2 * h);
      EXPECT_NEAR(tau[j], fd, 1e-6) << kin().footName(leg) << " joint " << j;
    }
  }
}

TEST(LegKinematics, TotalMassIsTheUrdfSum) {
  EXPECT_NEAR(kin().totalMass(), 52.135, 0.01);  // conventions sheet 1.3: sum of all <inertial>
  EXPECT_NEAR(kin().totalMass(), anymal().model.totalMass(), 1e-9);
}

TEST(LegKinematics, ForwardKinematicsAgreesWithTheRobotModulesBodyPoses) {
  Rng rng(4242);
  for (int k = 0; k < 50; ++k) {
    VecX q = kin().defaultJointPos();
    for (int j = 0; j < q.size(); ++j) q[j] += rng.uniform(-0.4, 0.4);
    for (int leg = 0; leg < 4; ++leg) {
      const Vec3 mine = kin().footPosition(leg, kin().legJoints(leg, q));
      const Vec3 theirs = robot::footPositionInBase(anymal(), leg, q);
      EXPECT_NEAR((mine - theirs).norm(), 0.0, 1e-12) << kin().footName(leg);
    }
  }
}
