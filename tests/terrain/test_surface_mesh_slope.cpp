// SurfaceMap on triangle meshes and nearestFoothold's slope limit, against hand-computed planes.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/terrain/surface_map.hpp"

using namespace gecco;
using namespace gecco::terrain;

namespace {

// The plane z = z0 + sx x over [x0, x0 + 1] x [-0.5, 0.5] as two triangles; `flip` winds them
// clockwise seen from above (the map must still report the upward normal).
TriMesh plane(double x0, double z0, double sx, bool flip = false) {
  TriMesh m;
  m.kind = SurfaceKind::Rough;
  for (double x : {x0, x0 + 1.0})
    for (double y : {-0.5, 0.5}) m.vertices.emplace_back(x, y, z0 + sx * (x - x0));
  // vertices: 0 (x0,-), 1 (x0,+), 2 (x1,-), 3 (x1,+)
  m.triangles = flip ? std::vector<std::array<int, 3>>{{0, 1, 2}, {2, 1, 3}}
                     : std::vector<std::array<int, 3>>{{0, 2, 1}, {2, 3, 1}};
  return m;
}

}  // namespace

TEST(SurfaceMapMesh, HeightNormalKindAndIdComeFromTheTriangleUnderThePoint) {
  Geometry g;
  Box b;  // one box first: the mesh's id follows the boxes (and fields)
  b.center = Vec3(-3.0, 0.0, -0.5);
  b.half_extents = Vec3(0.5, 0.5, 0.5);
  g.boxes.push_back(b);
  g.meshes.push_back(plane(0.0, 0.5, 0.2));
  g.meshes.push_back(plane(2.0, 0.1, 0.0, true));
  const SurfaceMap m(g);
  // z = 0.5 + 0.2 x, normal (-0.2, 0, 1) / sqrt(1.04), on either triangle of the quad.
  for (double x : {0.1, 0.3, 0.8}) {
    for (double y : {-0.4, 0.0, 0.35}) {
      const auto hit = m.raycastDown(x, y, 5.0);
      ASSERT_TRUE(hit) << x << " " << y;
      EXPECT_NEAR(hit->p_W.z(), 0.5 + 0.2 * x, 1e-12);
      EXPECT_NEAR(hit->normal_W.x(), -0.2 / std::sqrt(1.04), 1e-12);
      EXPECT_NEAR(hit->normal_W.z(), 1.0 / std::sqrt(1.04), 1e-12);
      EXPECT_EQ(hit->kind, SurfaceKind::Rough);
      EXPECT_EQ(hit->surface_id, 1);
    }
  }
  // The clockwise mesh: flat at 0.1, normal still up, id 2.
  const auto flat = m.raycastDown(2.5, 0.1, 5.0);
  ASSERT_TRUE(flat);
  EXPECT_NEAR(flat->p_W.z(), 0.1, 1e-12);
  EXPECT_NEAR(flat->normal_W.z(), 1.0, 1e-12);
  EXPECT_EQ(flat->surface_id, 2);
  // Off the meshes nothing; a ray starting under the surface misses it.
  EXPECT_FALSE(m.heightAt(1.5, 0.0));
  EXPECT_FALSE(m.heightAt(0.5, 0.6));
  EXPECT_FALSE(m.raycastDown(0.5, 0.0, 0.5));
  EXPECT_NEAR(*m.heightAt(0.5, 0.0), 0.6, 1e-12);
  const Vec2 z = m.boundsZ();
  EXPECT_NEAR(z.y(), 0.7, 1e-12);
}

TEST(NearestFoothold, ASlopeSteeperThanMaxSlopeIsNoFootholdAndAGentlerOneIs) {
  // A 20 deg ramp (0.349 rad) as a tilted box, top face centred on the origin, nothing else around.
  const double th = 20.0 * M_PI / 180.0;
  Box r;
  r.kind = SurfaceKind::Slope;
  r.half_extents = Vec3(1.0, 0.5, 0.1);
  r.pitch = -th;
  r.center = -0.1 * (r.orientation() * Vec3::UnitZ());
  Geometry g;
  g.boxes.push_back(r);
  const SurfaceMap m(g);
  const Vec3 p(0.2, 0.0, 0.5);
  FootholdQuery q;
  q.radius = 0.3;
  q.edge_margin = 0.05;
  q.max_slope = 0.36;  // just above 20 deg: p's projection onto the ramp
  const auto on = m.nearestFoothold(p, q);
  ASSERT_TRUE(on);
  EXPECT_NEAR(on->x(), 0.2, 1e-12);
  EXPECT_NEAR(on->y(), 0.0, 1e-12);
  EXPECT_NEAR(on->z(), 0.2 * std::tan(th), 1e-12);
  q.max_slope = 0.34;  // just below: refused, and a tilted top is never a candidate otherwise
  EXPECT_FALSE(m.nearestFoothold(p, q));
}

TEST(NearestFoothold, TheSlopeLimitAppliesToMeshesToo) {
  // A 45 deg mesh plane (z = x): accepted under a 0.8 rad limit, refused under 0.7 rad.
  Geometry g;
  g.meshes.push_back(plane(0.0, 0.0, 1.0));
  const SurfaceMap m(g);
  FootholdQuery q;
  q.radius = 0.2;
  q.edge_margin = 0.0;
  q.max_slope = 0.8;
  const auto on = m.nearestFoothold(Vec3(0.5, 0.0, 1.0), q);
  ASSERT_TRUE(on);
  EXPECT_NEAR(on->z(), 0.5, 1e-12);
  q.max_slope = 0.7;
  EXPECT_FALSE(m.nearestFoothold(Vec3(0.5, 0.0, 1.0), q));
}
