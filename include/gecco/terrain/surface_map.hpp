#pragma once
// SurfaceMap: geometric queries answered from a terrain's own description (no physics engine):
// where a foot can stand, how far an edge is, what a downward ray hits. Planners, height scanners
// and terminations use it; a test checks it against Bullet's ray test.
//
// Exactness: boxes (yawed and tilted) are intersected exactly; heightfields use the triangulation
// documented in geometry.hpp (the one Bullet uses with flipQuadEdges = true), so heights are
// triangle-exact, not bilinear. A uniform xy grid indexes every primitive and every edge.
//
// Edges: an edge is a piece of the boundary of a top face across which the terrain's top surface
// drops or rises by more than `step_tolerance` (0.02 m). Boundaries shared by two touching faces at
// the same height (platform -> beam, platform -> slope) are not edges. Heightfield boundaries count
// as edges where they do not meet a box top at their height; the inside of a heightfield has none.
//
// The map copies what it needs from the Geometry: it stays valid when the Geometry goes away, and
// copies of a SurfaceMap share one immutable index (cheap to copy, safe to read from many threads).
#include <memory>
#include <optional>
#include <vector>

#include "gecco/terrain/geometry.hpp"

namespace gecco::terrain {

struct SurfaceHit {
  Vec3 p_W = Vec3::Zero();              ///< the hit point on the surface, world
  Vec3 normal_W = Vec3::UnitZ();        ///< outward surface normal at the hit
  SurfaceKind kind = SurfaceKind::Ground;
  int surface_id = -1;                  ///< index of the primitive (boxes first, then fields, meshes)
};

/// A straight piece of edge in the xy plane (world), with the top-surface height along it.
struct EdgeSegment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
  double za = 0.0;  ///< height of the face the edge bounds, at a
  double zb = 0.0;  ///< ... at b
  int surface_id = -1;
};

/// Tuning of nearestFoothold beyond radius and margin.
struct FootholdQuery {
  double radius = 0.3;           ///< search radius (horizontal), m
  double edge_margin = 0.05;     ///< minimum distance from every edge, m
  double height_weight = 0.5;    ///< cost = horizontal distance + height_weight * |dz|
  double max_slope = 0.6;        ///< steepest non-horizontal surface accepted under p itself, rad
};

class SurfaceMap {
 public:
  static constexpr double kStepTolerance = 0.02;  ///< height change that makes an edge, m

  SurfaceMap() = default;
  explicit SurfaceMap(const Geometry& geometry);

  /// The first surface a vertical ray from (x, y, z_from) downward hits. A ray that starts inside a
  /// solid box does not hit that box (it would leave through its bottom).
  std::optional<SurfaceHit> raycastDown(double x, double y, double z_from) const;
  /// Height of the highest surface at (x, y), if any.
  std::optional<double> heightAt(double x, double y) const;
  /// The surface supporting a point lying on it (within `tolerance` above or below a top surface).
  std::optional<SurfaceHit> supportAt(const Vec3& p_W, double tolerance = 0.02) const;
  /// Horizontal distance from (x, y) to the nearest edge (see above); 0 when nothing supports
  /// (x, y). Where no edge exists at all (an empty map), +infinity.
  double edgeDistance(double x, double y) const;
  /// The point on a horizontal surface nearest to p_W (horizontally, within `radius`) that keeps
  /// at least `edge_margin` from every edge, preferring surfaces near p_W's height (see
  /// FootholdQuery: cost = horizontal distance + 0.5 |dz|). Pit floors are never footholds. When p_W
  /// itself lies over a walkable non-horizontal surface (slope, rough ground) with the margin kept,
  /// its projection onto that surface is a candidate too (cost = height term only).
  std::optional<Vec3> nearestFoothold(const Vec3& p_W, double radius, double edge_margin) const;
  std::optional<Vec3> nearestFoothold(const Vec3& p_W, const FootholdQuery& query) const;

  /// Every edge, for previews and tests.
  const std::vector<EdgeSegment>& edges() const;
  /// xy bounds of all geometry: (min x, min y, max x, max y); zero when empty.
  Vec4 boundsXY() const;
  /// Lowest and highest z of all geometry.
  Vec2 boundsZ() const;
  bool empty() const { return !index_; }

 private:
  struct Index;
  std::shared_ptr<const Index> index_;
};

}  // namespace gecco::terrain
