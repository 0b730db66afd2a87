#pragma once
// Terrain geometry as triangle meshes, and export through assimp (OBJ, STL, PLY, binary glTF), so a
// terrain can be taken to another simulator or viewer. Coordinates are metres, z up, except glb,
// whose root node turns z-up into glTF's y-up.
#include <filesystem>

#include "gecco/terrain/terrain.hpp"

namespace gecco::terrain {

enum class MeshFormat { Obj, Stl, Ply, Glb };

/// From a file extension (.obj .stl .ply .glb); throws gecco::Error listing the supported ones.
MeshFormat meshFormatFromPath(const std::filesystem::path& path);

/// One triangle mesh per primitive, in Geometry order (boxes, heightfields, meshes): a box has 8
/// vertices and 12 outward-facing triangles; a heightfield nx*ny vertices and 2 (nx-1)(ny-1)
/// triangles split as documented in geometry.hpp.
std::vector<TriMesh> toTriangleMeshes(const Geometry& geometry);

/// Writes every primitive as one mesh of one scene; throws gecco::Error naming the path on failure.
void exportMesh(const Geometry& geometry, const std::filesystem::path& path, MeshFormat format);

}  // namespace gecco::terrain
