#pragma once
// Static terrain geometry as plain data: what a generator produces and what sim::World turns into
// Bullet collision objects. No engine types here, so a second engine needs only a second World.
//
// A course runs along +x from a flat start platform; the course line is y = 0 unless stated.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"

namespace gecco::terrain {

/// What a surface is, for SurfaceMap answers, previews and metrics.
enum class SurfaceKind : std::uint8_t { Ground, Platform, Stair, Stone, Beam, Slope, Rough, Pit, Wall };

/// An oriented box (rotation about z only). Stairs, stones, beams, platforms and pit floors.
struct Box {
  Vec3 center = Vec3::Zero();
  Vec3 half_extents = Vec3::Constant(0.5);
  double yaw = 0.0;
  SurfaceKind kind = SurfaceKind::Ground;
};

/// A regular grid of heights: sample (ix, iy) is at (origin.x + ix*spacing, origin.y + iy*spacing),
/// heights stored x fastest: heights[iy * nx + ix]. Rough ground and slopes.
struct HeightField {
  Vec2 origin = Vec2::Zero();
  double spacing = 0.1;
  int nx = 0;
  int ny = 0;
  std::vector<double> heights;
  SurfaceKind kind = SurfaceKind::Rough;
  double height(int ix, int iy) const { return heights[static_cast<std::size_t>(iy) * nx + ix]; }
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
};

}  // namespace gecco::terrain
