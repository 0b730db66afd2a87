// Mesh export through assimp: an aiScene with one mesh per primitive and one material per kind.
#include "gecco/terrain/export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <map>

#include "gecco/core/error.hpp"

namespace gecco::terrain {

MeshFormat meshFormatFromPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".stl") return MeshFormat::Stl;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".glb") return MeshFormat::Glb;
  throw Error(path.string() + ": unsupported mesh format '" + ext + "' (supported: .obj .stl .ply .glb)");
}

std::vector<TriMesh> toTriangleMeshes(const Geometry& g) {
  std::vector<TriMesh> out;
  out.reserve(g.boxes.size() + g.heightfields.size() + g.meshes.size());
  for (const Box& b : g.boxes) {
    TriMesh m;
    m.kind = b.kind;
    const Mat3 R = b.orientation().toRotationMatrix();
    // Vertex i has signs (bit0: x, bit1: y, bit2: z), 1 = +.
    for (int i = 0; i < 8; ++i) {
      const Vec3 s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
      m.vertices.push_back(b.center + R * s.cwiseProduct(b.half_extents));
    }
    // Counter-clockwise seen from outside.
    m.triangles = {{0, 2, 3}, {0, 3, 1},   // -z
                   {4, 5, 7}, {4, 7, 6},   // +z
                   {0, 1, 5}, {0, 5, 4},   // -y
                   {2, 6, 7}, {2, 7, 3},   // +y
                   {0, 4, 6}, {0, 6, 2},   // -x
                   {1, 3, 7}, {1, 7, 5}};  // +x
    out.push_back(std::move(m));
  }
  for (const HeightField& f : g.heightfields) {
    TriMesh m;
    m.kind = f.kind;
    for (int iy = 0; iy < f.ny; ++iy)
      for (int ix = 0; ix < f.nx; ++ix)
        m.vertices.emplace_back(f.origin.x() + ix * f.spacing, f.origin.y() + iy * f.spacing, f.height(ix, iy));
    auto id = [&](int ix, int iy) { return iy * f.nx + ix; };
    for (int iy = 0; iy + 1 < f.ny; ++iy)
      for (int ix = 0; ix + 1 < f.nx; ++ix) {
        m.triangles.push_back({id(ix, iy), id(ix + 1, iy), id(ix + 1, iy + 1)});
        m.triangles.push_back({id(ix, iy), id(ix + 1, iy + 1), id(ix, iy + 1)});
      }
    out.push_back(std::move(m));
  }
  for (const TriMesh& m : g.meshes) out.push_back(m);
  return out;
}

namespace {

aiColor4D kindColour(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::Pit: return {0.25f, 0.25f, 0.25f, 1.f};
    case SurfaceKind::Platform: return {0.75f, 0.75f, 0.70f, 1.f};
    case SurfaceKind::Stair: return {0.85f, 0.60f, 0.35f, 1.f};
    case SurfaceKind::Stone: return {0.55f, 0.55f, 0.60f, 1.f};
    case SurfaceKind::Beam: return {0.60f, 0.40f, 0.25f, 1.f};
    case SurfaceKind::Slope: return {0.50f, 0.70f, 0.45f, 1.f};
    case SurfaceKind::Rough: return {0.55f, 0.45f, 0.35f, 1.f};
    default: return {0.70f, 0.70f, 0.70f, 1.f};
  }
}

}  // namespace

void exportMesh(const Geometry& geometry, const std::filesystem::path& path, MeshFormat format) {
  const std::vector<TriMesh> meshes = toTriangleMeshes(geometry);
  if (meshes.empty()) throw Error(path.string() + ": the terrain has no geometry to export");

  // The scene owns everything it points to (aiScene's destructor frees meshes, materials, nodes).
  aiScene scene;
  std::map<SurfaceKind, unsigned> material_of;
  for (const TriMesh& m : meshes) material_of.emplace(m.kind, 0u);
  scene.mNumMaterials = static_cast<unsigned>(material_of.size());
  scene.mMaterials = new aiMaterial*[scene.mNumMaterials];
  unsigned mi = 0;
  for (auto& [kind, index] : material_of) {
    auto* mat = new aiMaterial();
    const aiString name(surfaceKindName(kind));
    mat->AddProperty(&name, AI_MATKEY_NAME);
    const aiColor4D c = kindColour(kind);
    mat->AddProperty(&c, 1, AI_MATKEY_COLOR_DIFFUSE);
    scene.mMaterials[mi] = mat;
    index = mi++;
  }

  scene.mNumMeshes = static_cast<unsigned>(meshes.size());
  scene.mMeshes = new aiMesh*[scene.mNumMeshes];
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const TriMesh& src = meshes[i];
    auto* m = new aiMesh();
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mMaterialIndex = material_of[src.kind];
    m->mName = aiString(std::string(surfaceKindName(src.kind)) + "_" + std::to_string(i));
    m->mNumVertices = static_cast<unsigned>(src.vertices.size());
    m->mVertices = new aiVector3D[m->mNumVertices];
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const Vec3& p = src.vertices[v];
      m->mVertices[v] = aiVector3D(static_cast<ai_real>(p.x()), static_cast<ai_real>(p.y()), static_cast<ai_real>(p.z()));
    }
    m->mNumFaces = static_cast<unsigned>(src.triangles.size());
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      aiFace& face = m->mFaces[f];
      face.mNumIndices = 3;
      face.mIndices = new unsigned[3];
      for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(src.triangles[f][k]);
    }
    scene.mMeshes[i] = m;
  }

  scene.mRootNode = new aiNode("terrain");
  scene.mRootNode->mNumMeshes = scene.mNumMeshes;
  scene.mRootNode->mMeshes = new unsigned[scene.mNumMeshes];
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) scene.mRootNode->mMeshes[i] = i;
  if (format == MeshFormat::Glb) {
    // glTF is y-up: (x, y, z) -> (x, z, -y).
    scene.mRootNode->mTransformation = aiMatrix4x4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1);
  }

  const char* id = format == MeshFormat::Obj   ? "obj"
                   : format == MeshFormat::Stl ? "stlb"
                   : format == MeshFormat::Ply ? "plyb"
                                               : "glb2";
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, id, path.string()) != aiReturn_SUCCESS) {
    throw Error(path.string() + ": mesh export (" + id + ") failed: " + exporter.GetErrorString());
  }
}

}  // namespace gecco::terrain
