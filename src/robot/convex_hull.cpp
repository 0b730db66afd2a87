#include "convex_hull.hpp"

#include <algorithm>
#include <array>
#include <map>

namespace gecco::robot::detail {
namespace {

struct Face {
  std::array<int, 3> v;  // counter-clockwise seen from outside
  Vec3 n;                // outward unit normal
  double d;              // n . x = d on the plane
  bool alive = true;
};

}  // namespace

std::vector<Vec3> convexHullVertices(const std::vector<Vec3>& pts) {
  const int n = static_cast<int>(pts.size());
  if (n < 4) return pts;
  Vec3 lo = pts[0], hi = pts[0];
  for (const Vec3& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm();
  if (diag <= 0.0) return {pts[0]};
  const double eps = 1e-9 * diag;

  // Initial tetrahedron from extreme points: farthest pair, farthest from their line, from their plane.
  int i0 = 0;
  for (int i = 1; i < n; ++i)
    if (pts[i].x() < pts[i0].x()) i0 = i;
  int i1 = i0;
  for (int i = 0; i < n; ++i)
    if ((pts[i] - pts[i0]).squaredNorm() > (pts[i1] - pts[i0]).squaredNorm()) i1 = i;
  const Vec3 u = (pts[i1] - pts[i0]).normalized();
  int i2 = i0;
  double best = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dist = (pts[i] - pts[i0]).cross(u).norm();
    if (dist > best) best = dist, i2 = i;
  }
  if (best <= eps) return pts;  // collinear
  const Vec3 pn = (pts[i1] - pts[i0]).cross(pts[i2] - pts[i0]).normalized();
  int i3 = i0;
  best = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dist = std::abs(pn.dot(pts[i] - pts[i0]));
    if (dist > best) best = dist, i3 = i;
  }
  if (best <= eps) return pts;  // flat

  std::vector<Face> faces;
  std::map<std::pair<int, int>, int> edge_face;  // directed edge (a, b) -> the face that has it
  const Vec3 inside = (pts[i0] + pts[i1] + pts[i2] + pts[i3]) / 4.0;
  auto addFace = [&](int a, int b, int c) {
    Face f;
    Vec3 nrm = (pts[b] - pts[a]).cross(pts[c] - pts[a]);
    if (nrm.dot(pts[a] - inside) < 0.0) {
      std::swap(b, c);
      nrm = -nrm;
    }
    f.v = {a, b, c};
    f.n = nrm.normalized();
    f.d = f.n.dot(pts[a]);
    const int id = static_cast<int>(faces.size());
    faces.push_back(f);
    edge_face[{a, b}] = id;
    edge_face[{b, c}] = id;
    edge_face[{c, a}] = id;
  };
  addFace(i0, i1, i2);
  addFace(i0, i1, i3);
  addFace(i0, i2, i3);
  addFace(i1, i2, i3);

  std::vector<char> used(static_cast<std::size_t>(n), 0);
  for (int i : {i0, i1, i2, i3}) used[static_cast<std::size_t>(i)] = 1;
  std::vector<int> visible;
  for (int p = 0; p < n; ++p) {
    if (used[static_cast<std::size_t>(p)]) continue;
    visible.clear();
    for (int f = 0; f < static_cast<int>(faces.size()); ++f)
      if (faces[f].alive && faces[f].n.dot(pts[p]) - faces[f].d > eps) visible.push_back(f);
    if (visible.empty()) continue;  // inside
    // Horizon: edges of visible faces whose twin belongs to a face that stays.
    std::vector<std::pair<int, int>> horizon;
    for (int f : visible) faces[f].alive = false;
    for (int f : visible) {
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f].v[k], b = faces[f].v[(k + 1) % 3];
        const auto twin = edge_face.find({b, a});
        if (twin != edge_face.end() && faces[twin->second].alive) horizon.emplace_back(a, b);
      }
    }
    for (int f : visible)
      for (int k = 0; k < 3; ++k) edge_face.erase({faces[f].v[k], faces[f].v[(k + 1) % 3]});
    // The new faces keep the horizon's orientation, so no flip test against `inside` is needed, but
    // addFace's test is harmless: `inside` stays strictly inside the growing hull.
    for (const auto& [a, b] : horizon) addFace(a, b, p);
    used[static_cast<std::size_t>(p)] = 1;
  }

  std::vector<char> on_hull(static_cast<std::size_t>(n), 0);
  for (const Face& f : faces)
    if (f.alive)
      for (int v : f.v) on_hull[static_cast<std::size_t>(v)] = 1;
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i)
    if (on_hull[static_cast<std::size_t>(i)]) out.push_back(pts[i]);
  return out;
}

}  // namespace gecco::robot::detail
