// Previews (written into the build tree for a look), mesh export round trips, and the CLI.
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include <opencv2/imgcodecs.hpp>

#include "gecco/core/error.hpp"
#include "gecco/terrain/export.hpp"
#include "gecco/terrain/preview.hpp"
#include "gecco/terrain/terrain.hpp"

using namespace gecco;
using namespace gecco::terrain;
namespace fs = std::filesystem;

namespace {

fs::path outDir(const std::string& sub) {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / sub;
  fs::create_directories(d);
  return d;
}

Terrain make(const std::string& name, std::uint32_t trial = 0) {
  return generate(loadTerrainSpec(name), TrialKey{1, name, 0, trial});
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(TerrainPreview, EverySuiteTerrainRendersWithCourseGoalAndPits) {
  const fs::path dir = outDir("terrain_previews");
  for (const auto& name : terrainNames()) {
    const Terrain t = make(name);
    PreviewCanvas c(t);
    const RgbImage& img = c.image();
    ASSERT_GT(img.width, 500) << name;
    ASSERT_EQ(img.pixels.size(), 3u * img.width * img.height);
    // The goal line is red at x = 5 m, away from the text.
    const Vec2 g = c.toPixel(Vec2(5.0, -0.3));
    const Rgb red = img.at(static_cast<int>(g.x()), static_cast<int>(g.y()));
    EXPECT_GT(red.r, 200) << name;
    EXPECT_LT(red.g, 60) << name;
    // Beside the course (0.2 m outside the platforms) the pit shows in its dark hatch, not a height colour.
    const Vec2 pit = c.toPixel(Vec2(3.03, t.course.half_width + 0.2));
    const Rgb pp = img.at(static_cast<int>(pit.x()), static_cast<int>(pit.y()));
    EXPECT_LE(std::max({pp.r, pp.g, pp.b}), 70) << name;
    // A drawing callers can use, at a known pixel.
    c.drawCircle(Vec2(1.0, 0.5), 0.05, Rgb{255, 0, 255});
    const Vec2 d = c.toPixel(Vec2(1.0, 0.5));
    const Rgb dot = c.image().at(static_cast<int>(std::lround(d.x())), static_cast<int>(std::lround(d.y())));
    EXPECT_EQ(dot.r, 255);
    EXPECT_EQ(dot.g, 0);
    EXPECT_EQ(dot.b, 255);
    writePreviewPng(t, dir / (name + ".png"));
    EXPECT_GT(fs::file_size(dir / (name + ".png")), 1000u) << name;
  }
}

TEST(TerrainPreview, StairsColourRisesWithHeight) {
  // Viridis runs dark blue (low) to yellow (high): a higher step is brighter in green.
  const Terrain t = make("stairs_up");
  PreviewCanvas c(t);
  auto green = [&](double x) {
    const Vec2 p = c.toPixel(Vec2(x, 0.5));
    return c.image().at(static_cast<int>(p.x()), static_cast<int>(p.y())).g;
  };
  EXPECT_LT(green(0.9), green(2.9));
  EXPECT_LT(green(2.9), green(4.9));
}

TEST(TerrainPreview, ColourBarLabelsAreSignedAndZeroHasNoSign) {
  EXPECT_EQ(terrain::heightLabel(-0.001), "0.00");  // printf's "%+.2f" gives "-0.00"
  EXPECT_EQ(terrain::heightLabel(0.0), "0.00");
  EXPECT_EQ(terrain::heightLabel(0.004), "0.00");
  EXPECT_EQ(terrain::heightLabel(-0.25), "-0.25");
  EXPECT_EQ(terrain::heightLabel(1.0), "+1.00");
}

TEST(TerrainProfile, TheStairsCutIsSolidUpToEachTreadAndOpenAboveIt) {
  const Terrain t = make("stairs_up");
  ProfileOptions o;
  o.x_min = -0.5;
  o.x_max = 3.0;
  ProfileCanvas c(t, o);
  auto grey = [&](double x, double z) {
    const Vec2 p = c.toPixel(Vec2(x, z));
    const Rgb v = c.image().at(static_cast<int>(p.x()), static_cast<int>(p.y()));
    return v.r == 190 && v.g == 190 && v.b == 190;
  };
  auto white = [&](double x, double z) {
    const Vec2 p = c.toPixel(Vec2(x, z));
    const Rgb v = c.image().at(static_cast<int>(p.x()), static_cast<int>(p.y()));
    return v.r == 255 && v.g == 255 && v.b == 255;
  };
  // The flight starts where the start platform ends (2.0 m long, 1.2 m of it behind x = 0), one
  // 0.20 m riser per 0.25 m tread (the paper's stairs).
  const double x0 = 2.0 - 1.2;
  ASSERT_DOUBLE_EQ(t.course.feature_start, x0);
  EXPECT_TRUE(grey(0.0, -0.02));
  EXPECT_TRUE(white(0.0, 0.02));
  for (int k = 0; k < 8; ++k) {
    const double x = x0 + 0.25 * k + 0.125, z = 0.20 * (k + 1);
    EXPECT_TRUE(grey(x, z - 0.02)) << "tread " << k;
    EXPECT_TRUE(white(x, z + 0.02)) << "tread " << k;
  }
  // Drawing lands on its point of the cut.
  c.drawCircle(Vec2(1.0, 1.0), 0.03, Rgb{255, 0, 255});
  const Vec2 d = c.toPixel(Vec2(1.0, 1.0));
  const Rgb dot = c.image().at(static_cast<int>(std::lround(d.x())), static_cast<int>(std::lround(d.y())));
  EXPECT_EQ(dot.r, 255);
  EXPECT_EQ(dot.g, 0);
  c.writePng(outDir("terrain_previews") / "stairs_up_side.png");
}

TEST(TerrainExport, ObjRoundTripKeepsVerticesTrianglesAndBounds) {
  for (const char* name : {"stepping_stones", "rough", "slope_up"}) {
    const Terrain t = make(name, 4);
    const auto meshes = toTriangleMeshes(t.geometry);
    std::size_t nv = 0, nt = 0;
    Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
    for (const auto& m : meshes) {
      nv += m.vertices.size();
      nt += m.triangles.size();
      for (const auto& v : m.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    }
    // Independent counts: 8 vertices and 12 triangles per box; nx*ny and 2(nx-1)(ny-1) per field.
    std::size_t ev = 8 * t.geometry.boxes.size(), et = 12 * t.geometry.boxes.size();
    for (const auto& f : t.geometry.heightfields) {
      ev += static_cast<std::size_t>(f.nx) * f.ny;
      et += 2 * static_cast<std::size_t>(f.nx - 1) * (f.ny - 1);
    }
    EXPECT_EQ(nv, ev);
    EXPECT_EQ(nt, et);

    const fs::path p = outDir("terrain_export") / (std::string(name) + ".obj");
    exportMesh(t.geometry, p, meshFormatFromPath(p));
    Assimp::Importer imp;
    const aiScene* s = imp.ReadFile(p.string(), aiProcess_JoinIdenticalVertices);
    ASSERT_NE(s, nullptr) << imp.GetErrorString();
    std::size_t iv = 0, it = 0;
    Vec3 ilo = Vec3::Constant(1e9), ihi = Vec3::Constant(-1e9);
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
      const aiMesh* m = s->mMeshes[i];
      iv += m->mNumVertices;
      it += m->mNumFaces;
      for (unsigned k = 0; k < m->mNumVertices; ++k) {
        const Vec3 v(m->mVertices[k].x, m->mVertices[k].y, m->mVertices[k].z);
        ilo = ilo.cwiseMin(v);
        ihi = ihi.cwiseMax(v);
      }
    }
    EXPECT_EQ(s->mNumMeshes, meshes.size()) << name;
    EXPECT_EQ(iv, ev) << name;
    EXPECT_EQ(it, et) << name;
    EXPECT_TRUE(ilo.isApprox(lo, 1e-5)) << name << " " << ilo.transpose() << " vs " << lo.transpose();
    EXPECT_TRUE(ihi.isApprox(hi, 1e-5)) << name << " " << ihi.transpose() << " vs " << hi.transpose();
  }
}

TEST(TerrainExport, EveryFormatWritesAFileAssimpReadsBack) {
  const Terrain t = make("stairs_up");
  for (const char* ext : {".stl", ".ply", ".glb"}) {
    const fs::path p = outDir("terrain_export") / (std::string("stairs_up") + ext);
    exportMesh(t.geometry, p, meshFormatFromPath(p));
    Assimp::Importer imp;
    const aiScene* s = imp.ReadFile(p.string(), 0);
    ASSERT_NE(s, nullptr) << ext << ": " << imp.GetErrorString();
    std::size_t faces = 0;
    for (unsigned i = 0; i < s->mNumMeshes; ++i) faces += s->mMeshes[i]->mNumFaces;
    EXPECT_EQ(faces, 12 * t.geometry.boxes.size()) << ext;
  }
  EXPECT_THROW(meshFormatFromPath("terrain.fbx"), Error);
}

TEST(TerrainCli, ListNamesTheSuiteAndPreviewWritesAPng) {
  const fs::path dir = outDir("terrain_cli");
  const fs::path out = dir / "list.txt";
  ASSERT_EQ(std::system((std::string("\"") + GECCO_BENCH_EXE + "\" terrain list > \"" + out.string() + "\" 2>&1").c_str()), 0);
  const std::string text = slurp(out);
  for (const char* n : {"stairs_up", "stepping_stones_easy", "narrow_beam", "rough"})
    EXPECT_NE(text.find(n), std::string::npos) << text;
  const fs::path png = dir / "beam.png";
  fs::remove(png);
  ASSERT_EQ(std::system((std::string("\"") + GECCO_BENCH_EXE + "\" terrain preview narrow_beam --suite-seed 3 --png \"" +
                         png.string() + "\" > /dev/null 2>&1").c_str()),
            0);
  EXPECT_TRUE(fs::exists(png));
  const fs::path obj = dir / "beam.obj";
  ASSERT_EQ(std::system((std::string("\"") + GECCO_BENCH_EXE + "\" terrain export narrow_beam --suite-seed 3 --trial 2 --out \"" +
                         obj.string() + "\" > /dev/null 2>&1").c_str()),
            0);
  EXPECT_TRUE(fs::exists(obj));
  // The preview's content: the library's canvas for the same key, pixel for pixel, with the goal
  // line red at x = 5 m.
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << png;
  PreviewOptions po;
  po.title = "narrow_beam  (suite seed 3, seed 0, trial 0)";  // what the command puts on it
  PreviewCanvas c(generate(loadTerrainSpec("narrow_beam"), TrialKey{3, "narrow_beam", 0, 0}), po);
  ASSERT_EQ(img.cols, c.image().width);
  ASSERT_EQ(img.rows, c.image().height);
  std::size_t differing = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b bgr = img.at<cv::Vec3b>(y, x);
      const Rgb want = c.image().at(x, y);
      if (bgr[2] != want.r || bgr[1] != want.g || bgr[0] != want.b) ++differing;
    }
  EXPECT_EQ(differing, 0u);
  const Vec2 g = c.toPixel(Vec2(5.0, -0.3));
  const cv::Vec3b goal = img.at<cv::Vec3b>(static_cast<int>(g.y()), static_cast<int>(g.x()));
  EXPECT_GT(goal[2], 200);
  EXPECT_LT(goal[1], 60);
}

namespace {
// The highest surface of a mesh file above (x, y): the max over its triangles whose footprint holds
// the point (walls, seen edge-on from above, have none), NaN where nothing is.
double topAt(const aiScene* s, double x, double y) {
  double best = std::nan("");
  for (unsigned i = 0; i < s->mNumMeshes; ++i) {
    const aiMesh* m = s->mMeshes[i];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      if (m->mFaces[f].mNumIndices != 3) continue;
      const aiVector3D& a = m->mVertices[m->mFaces[f].mIndices[0]];
      const aiVector3D& b = m->mVertices[m->mFaces[f].mIndices[1]];
      const aiVector3D& c = m->mVertices[m->mFaces[f].mIndices[2]];
      const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
      if (std::abs(det) < 1e-12) continue;
      const double u = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / det;
      const double v = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / det;
      if (u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) continue;
      const double z = a.z + u * (b.z - a.z) + v * (c.z - a.z);
      if (!(z <= best)) best = z;
    }
  }
  return best;
}
}  // namespace

// The exported file against the terrains' analytic heights: the paper's stairs (a 0.20 m riser per
// 0.25 m tread from the end of the start platform at x = 0.8 m) and the 15 deg ramp from there.
TEST(TerrainCli, ExportedMeshesHaveTheAnalyticHeightsAtSamplePoints) {
  const fs::path dir = outDir("terrain_cli");
  Assimp::Importer imp;
  const fs::path stairs = dir / "stairs_up.obj";
  fs::remove(stairs);
  ASSERT_EQ(std::system((std::string("\"") + GECCO_BENCH_EXE + "\" terrain export stairs_up --seed 5 --out \"" +
                         stairs.string() + "\" > /dev/null 2>&1").c_str()),
            0);
  const aiScene* s = imp.ReadFile(stairs.string(), 0);
  ASSERT_NE(s, nullptr) << imp.GetErrorString();
  EXPECT_NEAR(topAt(s, 0.0, 0.1), 0.0, 1e-6);
  for (int k = 0; k < 8; ++k)
    EXPECT_NEAR(topAt(s, 0.8 + 0.25 * k + 0.125, 0.1), 0.20 * (k + 1), 1e-5) << "tread " << k;

  const fs::path slope = dir / "slope_up.obj";
  fs::remove(slope);
  ASSERT_EQ(std::system((std::string("\"") + GECCO_BENCH_EXE + "\" terrain export slope_up --seed 5 --out \"" +
                         slope.string() + "\" > /dev/null 2>&1").c_str()),
            0);
  Assimp::Importer imp2;
  const aiScene* r = imp2.ReadFile(slope.string(), 0);
  ASSERT_NE(r, nullptr) << imp2.GetErrorString();
  const double tan15 = std::tan(15.0 * M_PI / 180.0);
  EXPECT_NEAR(topAt(r, 0.0, -0.2), 0.0, 1e-6);
  for (double x : {1.0, 1.7, 2.5, 3.9})
    EXPECT_NEAR(topAt(r, x, -0.2), (x - 0.8) * tan15, 1e-5) << "x " << x;
}

TEST(TerrainCli, PreviewOfAnUnknownTerrainExitsNonZeroNamingIt) {
  const fs::path err = outDir("terrain_cli") / "bad_stderr.txt";
  const int status = std::system((std::string("\"") + GECCO_BENCH_EXE + "\" terrain preview no_such_terrain --seed 1 --png " +
                                  (outDir("terrain_cli") / "x.png").string() + " > /dev/null 2> \"" + err.string() + "\"")
                                     .c_str());
  ASSERT_NE(status, -1);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string text = slurp(err);
  EXPECT_NE(text.find("unknown terrain 'no_such_terrain'"), std::string::npos) << text;
}
