#pragma once
// Static terrain geometry as plain data: what a generator produces and what each engine's backend
// in sim turns into its collision objects (Bullet and MuJoCo). No engine types here.
//
// A course runs along +x from a flat start platform; the course line is y = 0 unless stated.
//
// How an engine must build each primitive so that SurfaceMap (which answers from this description)
// and the engine agree (tests/terrain checks 10,000 downward rays per terrain against Bullet):
//  * Box: a solid box of `half_extents` centred at `center`, rotated by orientation() =
//    Rz(yaw) * Ry(pitch) (pitch tilts a box about its own y axis; only slopes use it). In Bullet a
//    btBoxShape(half_extents) at (center, orientation()); btBoxShape's margin lies inside the half
//    extents, so its surface is the exact box.
//  * HeightField: samples on a regular grid, each cell (ix, iy)-(ix+1, iy+1) split into two triangles
//    along the diagonal from sample (ix, iy) to sample (ix+1, iy+1): triangles
//    {(ix,iy), (ix+1,iy), (ix+1,iy+1)} (where fx >= fy) and {(ix,iy), (ix+1,iy+1), (ix,iy+1)}.
//    That is IsaacLab's triangulation (height_field_to_mesh) and Bullet's with flipQuadEdges = true.
//    In Bullet: btHeightfieldTerrainShape(nx, ny, heights.data() /* double, x fastest */,
//    minHeight(), maxHeight(), /*upAxis=*/2, /*flipQuadEdges=*/true), no diamond or zigzag
//    subdivision (Bullet's ray path and its contact path disagree on the diamond parity),
//    setLocalScaling(spacing, spacing, 1), body origin at bulletOrigin() (Bullet centres the shape
//    on its AABB). The surface is two-sided and has no volume.
//  * TriMesh: the triangles as given (btBvhTriangleMeshShape); none of the shipped terrains use one.
//    MuJoCo collides a mesh as its convex hull, so its backend refuses one.
// MuJoCo builds boxes as box geoms at (center, orientation()) and heightfields as an hfield whose
// cells it splits along the same diagonal (tests/sim/test_mujoco_backend.cpp).
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"

namespace gecco::terrain {

/// What a surface is, for SurfaceMap answers, previews and metrics.
enum class SurfaceKind : std::uint8_t { Ground, Platform, Stair, Stone, Beam, Slope, Rough, Pit, Wall };

/// "ground", "platform", ... (lower case, as in files and previews).
inline const char* surfaceKindName(SurfaceKind k) {
  static const char* const names[] = {"ground", "platform", "stair", "stone", "beam",
                                      "slope",  "rough",    "pit",   "wall"};
  const auto i = static_cast<std::size_t>(k);
  return i < sizeof(names) / sizeof(names[0]) ? names[i] : "unknown";
}

/// An oriented box. Stairs, stones, beams, platforms, pit floors, and (tilted) slopes.
struct Box {
  Vec3 center = Vec3::Zero();
  Vec3 half_extents = Vec3::Constant(0.5);
  double yaw = 0.0;
  SurfaceKind kind = SurfaceKind::Ground;
  /// Tilt about the box's own y axis after yaw (positive pitch lowers the +x end: Ry convention).
  double pitch = 0.0;

  /// R_WB = Rz(yaw) * Ry(pitch).
  Quat orientation() const {
    return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()));
  }
  /// Height of the top face for a box that is not tilted.
  double top() const { return center.z() + half_extents.z(); }
};

/// A regular grid of heights: sample (ix, iy) is at (origin.x + ix*spacing, origin.y + iy*spacing),
/// heights stored x fastest: heights[iy * nx + ix]. Rough ground. nx, ny >= 2.
struct HeightField {
  Vec2 origin = Vec2::Zero();
  double spacing = 0.1;
  int nx = 0;
  int ny = 0;
  std::vector<double> heights;
  SurfaceKind kind = SurfaceKind::Rough;
  double height(int ix, int iy) const { return heights[static_cast<std::size_t>(iy) * nx + ix]; }

  double minHeight() const { return heights.empty() ? 0.0 : *std::min_element(heights.begin(), heights.end()); }
  double maxHeight() const { return heights.empty() ? 0.0 : *std::max_element(heights.begin(), heights.end()); }
  /// Where a Bullet btHeightfieldTerrainShape body must be placed (it centres the shape on its AABB).
  Vec3 bulletOrigin() const {
    return Vec3(origin.x() + 0.5 * (nx - 1) * spacing, origin.y() + 0.5 * (ny - 1) * spacing,
                0.5 * (minHeight() + maxHeight()));
  }
};

/// A triangle mesh, for anything boxes and heightfields cannot describe.
struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  SurfaceKind kind = SurfaceKind::Ground;
};

struct Geometry {
  std::vector<Box> boxes;
  std::vector<HeightField> heightfields;
  std::vector<TriMesh> meshes;
};

/// Where a trial starts and what progress means.
struct Course {
  Vec3 start = Vec3::Zero();    ///< nominal start point on the start platform's top surface
  double heading = 0.0;         ///< course direction (0 = +x)
  double goal_distance = 5.0;   ///< progress along the course that counts as success, m
  double length = 7.0;          ///< course length beyond the start, m (>= goal + margin)
  double half_width = 1.0;      ///< lateral half-width of the walkable course, m
  double pit_depth = 0.0;       ///< depth of the pits below gaps (0 when none), m
  // Added by the terrain module:
  double start_behind = 1.0;    ///< start platform length behind the start point, m
  double feature_start = 0.8;   ///< x where the terrain's features begin (start platform's front edge)
  double feature_end = 5.8;     ///< x where the features end and the end platform begins
  double pit_floor_z = -1.0;    ///< top of the pit floor (below every walkable surface by >= pit_depth)
};

}  // namespace gecco::terrain
