#include "gecco/policy/reference/common.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace gecco::policy::reference {

Mat3 horizontalFromBase(const Vec3& g_B) {
  const Vec3 up = -g_B.normalized();
  return Quat::FromTwoVectors(up, Vec3::UnitZ()).toRotationMatrix();
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double swingApex(double dz_liftoff, double clearance) {
  return std::max(dz_liftoff, 0.0) + clearance;
}

Vec3 swingOffset(const SwingProfile& p, double s) {
  s = std::clamp(s, 0.0, 1.0);
  // Rise over the first 35 %, travel between 15 % and 85 %, descend over the last 35 %: the foot
  // is near its apex before it moves far, and it comes down nearly vertically onto the target.
  const double b = smoothstep((s - 0.15) / 0.7);
  const double z0 = p.d0.z();
  double z;
  if (s < 0.5)
    z = z0 + (p.apex - z0) * smoothstep(s / 0.35);
  else
    z = p.apex * (1.0 - smoothstep((s - 0.65) / 0.35));
  Vec3 off = (1.0 - b) * p.d0;
  off.z() = z;
  return off;
}

Vec2 balancePoint(const std::vector<Vec2>& support, const Vec2& from, double margin) {
  const int n = static_cast<int>(support.size());
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& v : support) centroid += v;
  if (n == 0) return from;
  centroid /= n;
  if (n < 3) return centroid;
  // Signed distances to the edges of the (convex, either orientation) support polygon, positive inside.
  double area2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2& a = support[i];
    const Vec2& b = support[(i + 1) % n];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  const double orient = area2 >= 0 ? 1.0 : -1.0;
  auto edgeDistance = [&](int i, const Vec2& p) {
    const Vec2& a = support[i];
    const Vec2& b = support[(i + 1) % n];
    const Vec2 e = b - a;
    const double len = e.norm();
    if (len < 1e-9) return 1e9;
    return orient * (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / len;
  };
  double inner = 1e9;
  for (int i = 0; i < n; ++i) inner = std::min(inner, edgeDistance(i, centroid));
  const double m = std::min(margin, 0.8 * inner);
  // Distances are linear along from -> centroid: the first point with every distance >= m.
  double lambda = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d0 = edgeDistance(i, from), d1 = edgeDistance(i, centroid);
    if (d0 >= m) continue;
    if (d1 - d0 <= 1e-12) {
      lambda = 1.0;
      continue;
    }
    lambda = std::max(lambda, (m - d0) / (d1 - d0));
  }
  lambda = std::clamp(lambda, 0.0, 1.0);
  return from + lambda * (centroid - from);
}

std::vector<double> distributeWeight(const std::vector<Vec3>& p, const Vec3& com, double weight) {
  const int n = static_cast<int>(p.size());
  std::vector<double> f(n, 0.0);
  if (n == 0) return f;
  if (n == 1) {
    f[0] = weight;
    return f;
  }
  // Least-norm f with A f = b: total force, and zero moment about the COM around x and y.
  Eigen::MatrixXd A(3, n);
  for (int i = 0; i < n; ++i) {
    A(0, i) = 1.0;
    A(1, i) = p[i].x() - com.x();
    A(2, i) = p[i].y() - com.y();
  }
  const Eigen::Vector3d b(weight, 0.0, 0.0);
  const Eigen::MatrixXd AAt = A * A.transpose() + 1e-9 * Eigen::Matrix3d::Identity();
  const Eigen::VectorXd sol = A.transpose() * AAt.ldlt().solve(b);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    f[i] = std::max(sol[i], 0.0);
    sum += f[i];
  }
  if (sum <= 1e-9) {
    std::fill(f.begin(), f.end(), weight / n);
  } else {
    for (double& v : f) v *= weight / sum;
  }
  return f;
}

}  // namespace gecco::policy::reference
