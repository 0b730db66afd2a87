#pragma once
// Vertices of the 3-D convex hull of a point set (incremental algorithm), so that a collision mesh
// reaches the simulator as the few points a convex shape needs rather than every mesh vertex.
#include <vector>

#include "gecco/core/types.hpp"

namespace gecco::robot::detail {

/// The hull's vertices, in input order. Points within a relative tolerance (1e-9 of the bounding
/// box diagonal) of a hull face count as inside. Returns the input unchanged when it has fewer than
/// four points or is (nearly) flat: such a set is its own hull for a convex shape.
std::vector<Vec3> convexHullVertices(const std::vector<Vec3>& points);

}  // namespace gecco::robot::detail
