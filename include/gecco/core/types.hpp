#pragma once
// Eigen aliases and frame helpers shared by every module.
//
// Conventions (see README "Conventions"): SI units, radians; world frame W is z-up and a course
// runs along +x; the base frame B is x forward, y left, z up. Quaternions are Eigen::Quaterniond
// and are always *constructed and serialised* in (w, x, y, z) order: Eigen's storage order
// (x, y, z, w) never leaks into a file or a public array.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gecco {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Quat = Eigen::Quaterniond;
using Iso3 = Eigen::Isometry3d;

/// Quaternion from (w, x, y, z).
inline Quat quatWxyz(double w, double x, double y, double z) { return Quat(w, x, y, z); }
/// (w, x, y, z) coefficients of a quaternion.
inline Vec4 toWxyz(const Quat& q) { return Vec4(q.w(), q.x(), q.y(), q.z()); }
/// Rotation about world z by `yaw` radians.
inline Quat quatFromYaw(double yaw) { return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())); }
/// Rotation from roll-pitch-yaw (URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll)).
inline Quat quatFromRpy(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}
/// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll) (the inverse of quatFromRpy); at pitch +-90
/// degrees, where roll and yaw are one rotation, everything goes into yaw.
inline Vec3 rpyOf(const Mat3& R) {
  const double sp = std::max(-1.0, std::min(1.0, -R(2, 0)));
  const double pitch = std::asin(sp);
  if (std::abs(sp) > 1.0 - 1e-12) return Vec3(0.0, pitch, std::atan2(-R(0, 1), R(1, 1)));
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}
inline Vec3 rpyOf(const Quat& q) { return rpyOf(q.toRotationMatrix()); }
/// Heading of the body x axis projected on the world xy plane.
inline double yawOf(const Quat& q_WB) {
  const Vec3 x_W = q_WB * Vec3::UnitX();
  return std::atan2(x_W.y(), x_W.x());
}
/// Unit gravity direction expressed in the base frame; (0, 0, -1) when upright.
inline Vec3 projectedGravity(const Quat& q_WB) { return q_WB.conjugate() * Vec3(0.0, 0.0, -1.0); }
/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace gecco
