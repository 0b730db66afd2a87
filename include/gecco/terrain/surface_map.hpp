#pragma once
// SurfaceMap: geometric queries answered from a terrain's own description (no physics engine):
// where a foot can stand, how far an edge is, what a downward ray hits. Planners, height scanners
// and terminations use it; a test checks it against Bullet's ray test.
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

class SurfaceMap {
 public:
  SurfaceMap() = default;
  explicit SurfaceMap(const Geometry& geometry);

  /// The first surface a vertical ray from (x, y, z_from) downward hits.
  std::optional<SurfaceHit> raycastDown(double x, double y, double z_from) const;
  /// Height of the highest surface at (x, y), if any.
  std::optional<double> heightAt(double x, double y) const;
  /// The surface supporting a point lying on it (within `tolerance` above or below a top surface).
  std::optional<SurfaceHit> supportAt(const Vec3& p_W, double tolerance = 0.02) const;
  /// Horizontal distance from (x, y) to the nearest edge of the horizontal top surface under it
  /// (where the top drops or rises by more than a step); 0 when nothing supports (x, y).
  double edgeDistance(double x, double y) const;
  /// The point on a horizontal surface nearest to p_W (horizontally, within `radius`) that keeps
  /// at least `edge_margin` from every edge, preferring surfaces near p_W's height.
  std::optional<Vec3> nearestFoothold(const Vec3& p_W, double radius, double edge_margin) const;

 private:
  struct Index;
  const Geometry* geometry_ = nullptr;  // implementation detail; the terrain module may change it
};

}  // namespace gecco::terrain
