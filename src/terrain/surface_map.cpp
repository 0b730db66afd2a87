// SurfaceMap: exact ray/box and ray/triangle queries over a uniform xy grid, and an edge list
// computed once from the top faces of the geometry.
#include "gecco/terrain/surface_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gecco::terrain {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Touching faces are treated as joined within this distance (generators place them exactly, but
// jitter and rounding leave sub-millimetre slivers that are no real gap for a foot).
constexpr double kJoinEps = 1e-3;

struct BoxP {
  Vec3 c, h;
  Mat3 R;       // R_WB
  Mat3 Rt;      // R_BW
  bool tilted = false;
  double cy = 1.0, sy = 0.0;  // cos/sin yaw, for the untilted fast path
  double top = 0.0;           // untilted top height
  Vec3 P0, n;                 // top face centre and outward normal
  // Top face footprint in xy as a rectangle: centre, unit axes, half sizes.
  Vec2 fc, fu, fv;
  double hu = 0.0, hv = 0.0;
  Vec2 lo, hi;  // xy AABB of the whole box
  double zlo = 0.0, zhi = 0.0;
  SurfaceKind kind = SurfaceKind::Ground;

  double topAt(double x, double y) const {
    if (!tilted) return top;
    return P0.z() - (n.x() * (x - P0.x()) + n.y() * (y - P0.y())) / n.z();
  }
};

struct TriP {
  Vec3 v0, v1, v2, n;
  SurfaceKind kind;
  int surface_id;
};

// Interval of t in [lo, hi] where alpha + beta * t >= 0.
inline void clipLinear(double alpha, double beta, double& lo, double& hi) {
  if (std::abs(beta) < 1e-15) {
    if (alpha < 0.0) hi = lo - 1.0;  // empty
    return;
  }
  const double t = -alpha / beta;
  if (beta > 0.0) lo = std::max(lo, t);
  else hi = std::min(hi, t);
}

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double L2 = ab.squaredNorm();
  double t = L2 > 0.0 ? (p - a).dot(ab) / L2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Height of a heightfield at (x, y) with its triangulation, or nullopt outside its footprint.
std::optional<double> hfHeight(const HeightField& f, double x, double y, Vec3* normal = nullptr) {
  const double fx = (x - f.origin.x()) / f.spacing;
  const double fy = (y - f.origin.y()) / f.spacing;
  constexpr double e = 1e-9;
  if (fx < -e || fy < -e || fx > f.nx - 1 + e || fy > f.ny - 1 + e) return std::nullopt;
  const int ix = std::clamp(static_cast<int>(std::floor(fx)), 0, f.nx - 2);
  const int iy = std::clamp(static_cast<int>(std::floor(fy)), 0, f.ny - 2);
  const double u = std::clamp(fx - ix, 0.0, 1.0), v = std::clamp(fy - iy, 0.0, 1.0);
  const double h00 = f.height(ix, iy), h10 = f.height(ix + 1, iy);
  const double h01 = f.height(ix, iy + 1), h11 = f.height(ix + 1, iy + 1);
  double h, dzx, dzy;
  if (u >= v) {  // triangle (00, 10, 11)
    dzx = h10 - h00;
    dzy = h11 - h10;
  } else {  // triangle (00, 11, 01)
    dzx = h11 - h01;
    dzy = h01 - h00;
  }
  h = h00 + u * dzx + v * dzy;
  if (normal) *normal = Vec3(-dzx * f.spacing, -dzy * f.spacing, f.spacing * f.spacing).normalized();
  return h;
}

}  // namespace

struct SurfaceMap::Index {
  std::vector<BoxP> boxes;
  std::vector<HeightField> fields;
  std::vector<TriP> tris;
  int n_boxes = 0, n_fields = 0;

  Vec2 g0 = Vec2::Zero();
  double cell = 0.25;
  int gx = 1, gy = 1;
  std::vector<std::vector<int>> box_cells, tri_cells, edge_cells;
  std::vector<EdgeSegment> edges;
  Vec4 bxy = Vec4::Zero();
  Vec2 bz = Vec2::Zero();

  int cellX(double x) const { return std::clamp(static_cast<int>(std::floor((x - g0.x()) / cell)), 0, gx - 1); }
  int cellY(double y) const { return std::clamp(static_cast<int>(std::floor((y - g0.y()) / cell)), 0, gy - 1); }
  bool inGrid(double x, double y) const {
    return x >= bxy[0] - 1e-9 && y >= bxy[1] - 1e-9 && x <= bxy[2] + 1e-9 && y <= bxy[3] + 1e-9;
  }
  template <class F>
  void forCells(const Vec2& lo, const Vec2& hi, F&& f) const {
    const int x0 = cellX(lo.x()), x1 = cellX(hi.x()), y0 = cellY(lo.y()), y1 = cellY(hi.y());
    for (int j = y0; j <= y1; ++j)
      for (int i = x0; i <= x1; ++i) f(j * gx + i);
  }

  void build(const Geometry& g);
  void buildEdges();
  void addEdgePieces(const Vec3& a, const Vec3& b, int self_box, int self_field, int surface_id);
  std::optional<SurfaceHit> raycast(double x, double y, double z) const;
  double edgeDistance(double x, double y) const;
};

void SurfaceMap::Index::build(const Geometry& g) {
  Vec2 lo(kInf, kInf), hi(-kInf, -kInf);
  double zlo = kInf, zhi = -kInf;
  auto grow = [&](const Vec2& a, const Vec2& b, double z0, double z1) {
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
    zlo = std::min(zlo, z0);
    zhi = std::max(zhi, z1);
  };

  boxes.reserve(g.boxes.size());
  for (const Box& b : g.boxes) {
    BoxP p;
    p.c = b.center;
    p.h = b.half_extents.cwiseAbs();
    p.R = b.orientation().toRotationMatrix();
    p.Rt = p.R.transpose();
    p.tilted = b.pitch != 0.0;
    p.cy = std::cos(b.yaw);
    p.sy = std::sin(b.yaw);
    p.kind = b.kind;
    p.n = p.R.col(2);
    p.P0 = p.c + p.h.z() * p.n;
    p.top = p.P0.z();
    const Vec3 ex = p.R.col(0), ey = p.R.col(1);
    p.fc = p.P0.head<2>();
    const Vec2 ux = ex.head<2>(), vy = ey.head<2>();
    p.fu = ux.norm() > 1e-12 ? Vec2(ux.normalized()) : Vec2(1, 0);
    p.fv = vy.norm() > 1e-12 ? Vec2(vy.normalized()) : Vec2(0, 1);
    p.hu = p.h.x() * ux.norm();
    p.hv = p.h.y() * vy.norm();
    const Vec3 ext = p.R.cwiseAbs() * p.h;  // half extents of the world AABB
    p.lo = (p.c - ext).head<2>();
    p.hi = (p.c + ext).head<2>();
    p.zlo = p.c.z() - ext.z();
    p.zhi = p.c.z() + ext.z();
    grow(p.lo, p.hi, p.zlo, p.zhi);
    boxes.push_back(p);
  }
  n_boxes = static_cast<int>(boxes.size());
  fields = g.heightfields;
  n_fields = static_cast<int>(fields.size());
  for (const HeightField& f : fields) {
    if (f.nx < 2 || f.ny < 2 || f.heights.size() != static_cast<std::size_t>(f.nx) * f.ny) continue;
    grow(f.origin, f.origin + Vec2((f.nx - 1) * f.spacing, (f.ny - 1) * f.spacing), f.minHeight(), f.maxHeight());
  }
  for (std::size_t m = 0; m < g.meshes.size(); ++m) {
    const TriMesh& mesh = g.meshes[m];
    for (const auto& t : mesh.triangles) {
      TriP tp{mesh.vertices.at(t[0]), mesh.vertices.at(t[1]), mesh.vertices.at(t[2]), Vec3::UnitZ(), mesh.kind,
              n_boxes + n_fields + static_cast<int>(m)};
      tp.n = (tp.v1 - tp.v0).cross(tp.v2 - tp.v0);
      if (tp.n.norm() < 1e-15) continue;
      tp.n.normalize();
      if (tp.n.z() < 0) tp.n = -tp.n;
      tris.push_back(tp);
      for (const Vec3* v : {&tp.v0, &tp.v1, &tp.v2}) grow(v->head<2>(), v->head<2>(), v->z(), v->z());
    }
  }
  if (!(lo.x() <= hi.x())) {
    lo = hi = Vec2::Zero();
    zlo = zhi = 0.0;
  }
  bxy = Vec4(lo.x(), lo.y(), hi.x(), hi.y());
  bz = Vec2(zlo, zhi);

  // A grid of at most ~250k cells; 0.25 m cells keep a stone or two per cell on the suite.
  const Vec2 ext = hi - lo;
  cell = 0.25;
  while ((ext.x() / cell + 1) * (ext.y() / cell + 1) > 250000.0) cell *= 2.0;
  g0 = lo;
  gx = std::max(1, static_cast<int>(std::ceil(ext.x() / cell)) + 1);
  gy = std::max(1, static_cast<int>(std::ceil(ext.y() / cell)) + 1);
  box_cells.assign(static_cast<std::size_t>(gx) * gy, {});
  tri_cells.assign(static_cast<std::size_t>(gx) * gy, {});
  edge_cells.assign(static_cast<std::size_t>(gx) * gy, {});
  for (int i = 0; i < n_boxes; ++i) forCells(boxes[i].lo, boxes[i].hi, [&](int c) { box_cells[c].push_back(i); });
  for (int i = 0; i < static_cast<int>(tris.size()); ++i) {
    const TriP& t = tris[i];
    const Vec2 tlo = t.v0.head<2>().cwiseMin(t.v1.head<2>()).cwiseMin(t.v2.head<2>());
    const Vec2 thi = t.v0.head<2>().cwiseMax(t.v1.head<2>()).cwiseMax(t.v2.head<2>());
    forCells(tlo, thi, [&](int c) { tri_cells[c].push_back(i); });
  }
  buildEdges();
}

// Adds the parts of the boundary segment a-b (of box `self_box` or field `self_field`) that are
// real edges: not continued by another face at the same height, not hidden under a higher one.
void SurfaceMap::Index::addEdgePieces(const Vec3& a, const Vec3& b, int self_box, int self_field, int surface_id) {
  const Vec2 a2 = a.head<2>(), b2 = b.head<2>(), d2 = b2 - a2;
  const double len = d2.norm();
  if (len < 1e-9) return;
  std::vector<std::pair<double, double>> covers;
  const double tol = SurfaceMap::kStepTolerance;

  const Vec2 slo = a2.cwiseMin(b2) - Vec2::Constant(kJoinEps), shi = a2.cwiseMax(b2) + Vec2::Constant(kJoinEps);
  std::vector<int> cand;
  forCells(slo, shi, [&](int c) {
    for (int i : box_cells[c]) cand.push_back(i);
  });
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  for (int i : cand) {
    if (i == self_box) continue;
    const BoxP& B = boxes[i];
    double lo = 0.0, hi = 1.0;
    // Inside B's top footprint, expanded by kJoinEps.
    const double ua = (a2 - B.fc).dot(B.fu), ub = (b2 - B.fc).dot(B.fu);
    const double va = (a2 - B.fc).dot(B.fv), vb = (b2 - B.fc).dot(B.fv);
    const double Hu = B.hu + kJoinEps, Hv = B.hv + kJoinEps;
    clipLinear(Hu - ua, -(ub - ua), lo, hi);
    clipLinear(Hu + ua, (ub - ua), lo, hi);
    clipLinear(Hv - va, -(vb - va), lo, hi);
    clipLinear(Hv + va, (vb - va), lo, hi);
    if (lo > hi) continue;
    // ... where B's top is not lower than this face by more than a step (linear along the segment).
    const double ga = B.topAt(a.x(), a.y()) - a.z() + tol, gb = B.topAt(b.x(), b.y()) - b.z() + tol;
    clipLinear(ga, gb - ga, lo, hi);
    if (lo <= hi) covers.emplace_back(lo, hi);
  }
  for (int k = 0; k < n_fields; ++k) {
    if (k == self_field) continue;
    const HeightField& f = fields[k];
    if (f.nx < 2 || f.ny < 2) continue;
    double lo = 0.0, hi = 1.0;
    const double fx0 = f.origin.x() - kJoinEps, fx1 = f.origin.x() + (f.nx - 1) * f.spacing + kJoinEps;
    const double fy0 = f.origin.y() - kJoinEps, fy1 = f.origin.y() + (f.ny - 1) * f.spacing + kJoinEps;
    clipLinear(a2.x() - fx0, d2.x(), lo, hi);
    clipLinear(fx1 - a2.x(), -d2.x(), lo, hi);
    clipLinear(a2.y() - fy0, d2.y(), lo, hi);
    clipLinear(fy1 - a2.y(), -d2.y(), lo, hi);
    if (lo > hi) continue;
    // The field's height is piecewise linear along the segment: sample at a quarter of its spacing.
    const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) * len / (0.25 * f.spacing))));
    const double dt = (hi - lo) / n;
    for (int s = 0; s <= n; ++s) {
      const double t = lo + s * dt;
      const Vec2 q = a2 + t * d2;
      const double qx = std::clamp(q.x(), fx0 + kJoinEps, fx1 - kJoinEps);
      const double qy = std::clamp(q.y(), fy0 + kJoinEps, fy1 - kJoinEps);
      const auto h = hfHeight(f, qx, qy);
      const double z = a.z() + t * (b.z() - a.z());
      if (h && *h >= z - tol) covers.emplace_back(std::max(lo, t - 0.5 * dt), std::min(hi, t + 0.5 * dt));
    }
  }
  std::sort(covers.begin(), covers.end());
  double t = 0.0;
  auto emit = [&](double t0, double t1) {
    if ((t1 - t0) * len < 1e-6) return;
    EdgeSegment e;
    e.a = a2 + t0 * d2;
    e.b = a2 + t1 * d2;
    e.za = a.z() + t0 * (b.z() - a.z());
    e.zb = a.z() + t1 * (b.z() - a.z());
    e.surface_id = surface_id;
    edges.push_back(e);
  };
  for (const auto& [c0, c1] : covers) {
    if (c0 > t) emit(t, std::min(c0, 1.0));
    t = std::max(t, c1);
    if (t >= 1.0) break;
  }
  if (t < 1.0) emit(t, 1.0);
}

void SurfaceMap::Index::buildEdges() {
  for (int i = 0; i < n_boxes; ++i) {
    const BoxP& B = boxes[i];
    Vec3 c[4];
    const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
    for (int k = 0; k < 4; ++k) c[k] = B.c + B.R * Vec3(sx[k] * B.h.x(), sy[k] * B.h.y(), B.h.z());
    for (int k = 0; k < 4; ++k) addEdgePieces(c[k], c[(k + 1) % 4], i, -1, i);
  }
  for (int k = 0; k < n_fields; ++k) {
    const HeightField& f = fields[k];
    if (f.nx < 2 || f.ny < 2) continue;
    auto P = [&](int ix, int iy) {
      return Vec3(f.origin.x() + ix * f.spacing, f.origin.y() + iy * f.spacing, f.height(ix, iy));
    };
    const int id = n_boxes + k;
    for (int ix = 0; ix + 1 < f.nx; ++ix) {
      addEdgePieces(P(ix, 0), P(ix + 1, 0), -1, k, id);
      addEdgePieces(P(ix, f.ny - 1), P(ix + 1, f.ny - 1), -1, k, id);
    }
    for (int iy = 0; iy + 1 < f.ny; ++iy) {
      addEdgePieces(P(0, iy), P(0, iy + 1), -1, k, id);
      addEdgePieces(P(f.nx - 1, iy), P(f.nx - 1, iy + 1), -1, k, id);
    }
  }
  for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
    const EdgeSegment& e = edges[i];
    forCells(e.a.cwiseMin(e.b), e.a.cwiseMax(e.b), [&](int c) { edge_cells[c].push_back(i); });
  }
}

std::optional<SurfaceHit> SurfaceMap::Index::raycast(double x, double y, double z) const {
  std::optional<SurfaceHit> best;
  double best_z = -kInf;
  auto take = [&](double hz, const Vec3& n, SurfaceKind kind, int id) {
    if (hz > best_z) {
      best_z = hz;
      best = SurfaceHit{Vec3(x, y, hz), n, kind, id};
    }
  };
  if (inGrid(x, y)) {
    const int c = cellY(y) * gx + cellX(x);
    for (int i : box_cells[c]) {
      const BoxP& B = boxes[i];
      if (B.zhi <= best_z) continue;
      if (!B.tilted) {
        const double dx = x - B.c.x(), dy = y - B.c.y();
        const double lx = B.cy * dx + B.sy * dy, ly = -B.sy * dx + B.cy * dy;
        if (std::abs(lx) <= B.h.x() && std::abs(ly) <= B.h.y() && B.top <= z) take(B.top, Vec3::UnitZ(), B.kind, i);
        continue;
      }
      // Slab test in the box frame for the ray (x, y, z) + t (0, 0, -1).
      const Vec3 o = B.Rt * (Vec3(x, y, z) - B.c);
      const Vec3 d = -B.Rt.col(2);
      double tmin = -kInf, tmax = kInf;
      int axis = -1;
      double sign = 1.0;
      bool miss = false;
      for (int k = 0; k < 3 && !miss; ++k) {
        if (std::abs(d[k]) < 1e-15) {
          if (std::abs(o[k]) > B.h[k]) miss = true;
          continue;
        }
        double t0 = (-B.h[k] - o[k]) / d[k], t1 = (B.h[k] - o[k]) / d[k];
        double s = -1.0;  // entering through the -h face when d > 0
        if (t0 > t1) {
          std::swap(t0, t1);
          s = 1.0;
        }
        if (t0 > tmin) {
          tmin = t0;
          axis = k;
          sign = s;
        }
        tmax = std::min(tmax, t1);
      }
      if (miss || axis < 0 || tmin > tmax || tmin < 0.0) continue;
      take(z - tmin, B.R.col(axis) * sign, B.kind, i);
    }
    for (int i : tri_cells[c]) {
      const TriP& t = tris[i];
      const Vec2 p(x, y), a = t.v0.head<2>(), b = t.v1.head<2>(), cc = t.v2.head<2>();
      const double den = (b - a).x() * (cc - a).y() - (b - a).y() * (cc - a).x();
      if (std::abs(den) < 1e-15) continue;
      const double u = ((p - a).x() * (cc - a).y() - (p - a).y() * (cc - a).x()) / den;
      const double v = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / den;
      if (u < -1e-12 || v < -1e-12 || u + v > 1 + 1e-12) continue;
      const double hz = t.v0.z() + u * (t.v1.z() - t.v0.z()) + v * (t.v2.z() - t.v0.z());
      if (hz <= z) take(hz, t.n, t.kind, t.surface_id);
    }
  }
  for (int k = 0; k < n_fields; ++k) {
    Vec3 n = Vec3::UnitZ();
    const auto h = hfHeight(fields[k], x, y, &n);
    if (h && *h <= z) take(*h, n, fields[k].kind, n_boxes + k);
  }
  return best;
}

double SurfaceMap::Index::edgeDistance(double x, double y) const {
  if (edges.empty()) return kInf;
  const Vec2 p(x, y);
  const int ci = cellX(x), cj = cellY(y);
  double best = kInf;
  const int rmax = std::max(gx, gy);
  for (int r = 0; r <= rmax; ++r) {
    for (int j = cj - r; j <= cj + r; ++j) {
      if (j < 0 || j >= gy) continue;
      const bool edge_row = (j == cj - r || j == cj + r);
      for (int i = ci - r; i <= ci + r; i += (edge_row ? 1 : 2 * r)) {
        if (i >= 0 && i < gx) {
          for (int e : edge_cells[j * gx + i]) best = std::min(best, segmentDistance(p, edges[e].a, edges[e].b));
        }
        if (r == 0) break;
      }
    }
    if (best <= r * cell) break;
  }
  if (!std::isfinite(best)) {  // the point lies outside the grid's reach: scan everything
    for (const auto& e : edges) best = std::min(best, segmentDistance(p, e.a, e.b));
  }
  return best;
}

// ---------------------------------------------------------------------------------------------

SurfaceMap::SurfaceMap(const Geometry& geometry) {
  auto idx = std::make_shared<Index>();
  idx->build(geometry);
  index_ = std::move(idx);
}

std::optional<SurfaceHit> SurfaceMap::raycastDown(double x, double y, double z_from) const {
  if (!index_ || std::isnan(x) || std::isnan(y) || std::isnan(z_from)) return std::nullopt;
  return index_->raycast(x, y, std::min(z_from, index_->bz.y() + 1.0));
}

std::optional<double> SurfaceMap::heightAt(double x, double y) const {
  if (!index_) return std::nullopt;
  const auto h = index_->raycast(x, y, index_->bz.y() + 1.0);
  if (!h) return std::nullopt;
  return h->p_W.z();
}

std::optional<SurfaceHit> SurfaceMap::supportAt(const Vec3& p_W, double tolerance) const {
  const auto h = raycastDown(p_W.x(), p_W.y(), p_W.z() + tolerance);
  if (!h || h->p_W.z() < p_W.z() - tolerance) return std::nullopt;
  return h;
}

double SurfaceMap::edgeDistance(double x, double y) const {
  if (!index_) return kInf;
  if (!heightAt(x, y)) return 0.0;
  return index_->edgeDistance(x, y);
}

std::optional<Vec3> SurfaceMap::nearestFoothold(const Vec3& p_W, double radius, double edge_margin) const {
  FootholdQuery q;
  q.radius = radius;
  q.edge_margin = edge_margin;
  return nearestFoothold(p_W, q);
}

std::optional<Vec3> SurfaceMap::nearestFoothold(const Vec3& p, const FootholdQuery& q) const {
  if (!index_) return std::nullopt;
  const Index& I = *index_;
  const double z_top = I.bz.y() + 1.0;
  std::optional<Vec3> best;
  double best_cost = kInf;
  constexpr double kAccept = 1e-9;

  // p itself, projected onto whatever is under it.
  if (const auto h = I.raycast(p.x(), p.y(), z_top)) {
    if (h->kind != SurfaceKind::Pit && h->normal_W.z() >= std::cos(q.max_slope) - 1e-12 &&
        I.edgeDistance(p.x(), p.y()) >= q.edge_margin - kAccept) {
      best = h->p_W;
      best_cost = q.height_weight * std::abs(h->p_W.z() - p.z());
    }
  }
  // The nearest point of each horizontal box top, shrunk by the margin.
  std::vector<int> cand;
  I.forCells(p.head<2>() - Vec2::Constant(q.radius), p.head<2>() + Vec2::Constant(q.radius), [&](int c) {
    for (int i : I.box_cells[c]) cand.push_back(i);
  });
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  for (int i : cand) {
    const BoxP& B = I.boxes[i];
    if (B.tilted || B.kind == SurfaceKind::Pit) continue;
    const double hx = B.h.x() - q.edge_margin, hy = B.h.y() - q.edge_margin;
    if (hx < 0.0 || hy < 0.0) continue;
    const double dx = p.x() - B.c.x(), dy = p.y() - B.c.y();
    const double lx = std::clamp(B.cy * dx + B.sy * dy, -hx, hx);
    const double ly = std::clamp(-B.sy * dx + B.cy * dy, -hy, hy);
    const Vec2 w(B.c.x() + B.cy * lx - B.sy * ly, B.c.y() + B.sy * lx + B.cy * ly);
    const double d = (w - p.head<2>()).norm();
    if (d > q.radius + 1e-12) continue;
    const double cost = d + q.height_weight * std::abs(B.top - p.z());
    if (cost >= best_cost) continue;
    const auto h = I.raycast(w.x(), w.y(), z_top);
    if (!h || std::abs(h->p_W.z() - B.top) > 1e-9) continue;  // covered by something higher
    if (I.edgeDistance(w.x(), w.y()) < q.edge_margin - kAccept) continue;
    best = Vec3(w.x(), w.y(), B.top);
    best_cost = cost;
  }
  return best;
}

const std::vector<EdgeSegment>& SurfaceMap::edges() const {
  static const std::vector<EdgeSegment> none;
  return index_ ? index_->edges : none;
}

Vec4 SurfaceMap::boundsXY() const { return index_ ? index_->bxy : Vec4::Zero(); }
Vec2 SurfaceMap::boundsZ() const { return index_ ? index_->bz : Vec2::Zero(); }

}  // namespace gecco::terrain
