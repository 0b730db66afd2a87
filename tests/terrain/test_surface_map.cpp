// SurfaceMap against hand-computed values on small hand-built geometries.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/terrain/surface_map.hpp"

using namespace gecco;
using namespace gecco::terrain;

namespace {

Box box(Vec3 c, Vec3 h, double yaw = 0.0, SurfaceKind k = SurfaceKind::Platform, double pitch = 0.0) {
  Box b;
  b.center = c;
  b.half_extents = h;
  b.yaw = yaw;
  b.kind = k;
  b.pitch = pitch;
  return b;
}

}  // namespace

TEST(SurfaceMap, BoxTopHeightAndMisses) {
  Geometry g;
  g.boxes.push_back(box({0, 0, 0.5}, {1.0, 0.5, 0.5}));
  const SurfaceMap m(g);
  EXPECT_DOUBLE_EQ(*m.heightAt(0.3, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(*m.heightAt(1.0, 0.5), 1.0);  // the boundary belongs to the box
  EXPECT_FALSE(m.heightAt(1.01, 0.0));
  EXPECT_FALSE(m.heightAt(0.0, -0.51));
  // A ray that starts inside the box does not hit it; one from below the top neither.
  EXPECT_FALSE(m.raycastDown(0.0, 0.0, 0.7));
  const auto hit = m.raycastDown(0.0, 0.0, 3.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, SurfaceKind::Platform);
  EXPECT_EQ(hit->surface_id, 0);
  EXPECT_TRUE(hit->normal_W.isApprox(Vec3::UnitZ()));
}

TEST(SurfaceMap, YawedBoxIsExact) {
  // A 2 m x 0.2 m plank turned 45 degrees: (0.6, 0.6) is on its axis, (0.6, 0.4) is 0.141 m off it.
  Geometry g;
  g.boxes.push_back(box({0, 0, 0.0}, {1.0, 0.1, 0.25}, M_PI / 4));
  const SurfaceMap m(g);
  EXPECT_DOUBLE_EQ(*m.heightAt(0.6, 0.6), 0.25);
  EXPECT_FALSE(m.heightAt(0.6, 0.4));
  EXPECT_TRUE(m.heightAt(0.6, 0.6 - 0.1 * std::sqrt(2.0) + 1e-6));
  EXPECT_FALSE(m.heightAt(0.6, 0.6 - 0.1 * std::sqrt(2.0) - 1e-6));
  // Its end at 1 m along the axis: (0.7071, 0.7071).
  EXPECT_TRUE(m.heightAt(0.7071, 0.7071));
  EXPECT_FALSE(m.heightAt(0.7072, 0.7072));
  EXPECT_NEAR(m.edgeDistance(0.0, 0.0), 0.1, 1e-12);
}

TEST(SurfaceMap, TiltedBoxTopIsItsPlane) {
  // 20 deg ramp: pitch -20 deg raises the +x end. Top face centre at the origin.
  const double th = 20.0 * M_PI / 180.0;
  Box r = box(Vec3::Zero(), {1.0, 0.5, 0.1}, 0.0, SurfaceKind::Slope, -th);
  r.center = -0.1 * (r.orientation() * Vec3::UnitZ());
  Geometry g;
  g.boxes.push_back(r);
  const SurfaceMap m(g);
  for (double x : {-0.9, -0.3, 0.0, 0.5, 0.9}) {
    const auto hit = m.raycastDown(x, 0.2, 5.0);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->p_W.z(), x * std::tan(th), 1e-12);
    EXPECT_NEAR(hit->normal_W.x(), -std::sin(th), 1e-12);
    EXPECT_NEAR(hit->normal_W.z(), std::cos(th), 1e-12);
  }
  // The top face ends at x = cos(th) = 0.9397; past it the ray meets the tilted end face, lower.
  const auto end = m.raycastDown(0.95, 0.0, 5.0);
  ASSERT_TRUE(end);
  EXPECT_LT(end->p_W.z(), std::sin(th));
  EXPECT_NEAR(end->normal_W.x(), std::cos(th), 1e-12);
}

TEST(SurfaceMap, HeightfieldUsesTheDocumentedDiagonal) {
  // One cell, h(0,0) = h(1,1) = 0 and h(1,0) = h(0,1) = 1. Split along (0,0)-(1,1), the centre is
  // on the diagonal, at 0 (bilinear would give 0.5; the other diagonal 1).
  HeightField f;
  f.origin = Vec2(0, 0);
  f.spacing = 1.0;
  f.nx = f.ny = 2;
  f.heights = {0.0, 1.0, 1.0, 0.0};  // (0,0) (1,0) (0,1) (1,1)
  Geometry g;
  g.heightfields.push_back(f);
  const SurfaceMap m(g);
  EXPECT_NEAR(*m.heightAt(0.5, 0.5), 0.0, 1e-12);
  // Triangle (00, 10, 11) at u = 0.75, v = 0.25: 0 + 0.75 * 1 + 0.25 * (0 - 1) = 0.5.
  EXPECT_NEAR(*m.heightAt(0.75, 0.25), 0.5, 1e-12);
  // Triangle (00, 11, 01) at u = 0.25, v = 0.75: 0 + 0.25 * (0 - 1) + 0.75 * 1 = 0.5.
  EXPECT_NEAR(*m.heightAt(0.25, 0.75), 0.5, 1e-12);
  EXPECT_NEAR(*m.heightAt(0.9, 0.05), 0.85, 1e-12);  // 0.9 * 1 + 0.05 * (-1)
  EXPECT_FALSE(m.heightAt(1.01, 0.5));
  // Normal of triangle (00, 10, 11): slopes dz/dx = 1, dz/dy = -1.
  const auto hit = m.raycastDown(0.75, 0.25, 2.0);
  ASSERT_TRUE(hit);
  EXPECT_TRUE(hit->normal_W.isApprox(Vec3(-1, 1, 1).normalized(), 1e-12));
  EXPECT_EQ(hit->kind, SurfaceKind::Rough);
}

TEST(SurfaceMap, HighestSurfaceWinsAndSupportTolerance) {
  Geometry g;
  g.boxes.push_back(box({0, 0, -0.5}, {2, 2, 0.5}, 0.0, SurfaceKind::Pit));   // top 0
  g.boxes.push_back(box({0, 0, 0.15}, {0.2, 0.2, 0.15}, 0.0, SurfaceKind::Stone));  // top 0.3
  const SurfaceMap m(g);
  EXPECT_DOUBLE_EQ(*m.heightAt(0.1, 0.1), 0.3);
  EXPECT_DOUBLE_EQ(*m.heightAt(0.5, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(m.raycastDown(0.1, 0.1, 0.2)->p_W.z(), 0.0);  // below the stone's top: the floor
  const auto s = m.supportAt(Vec3(0.1, 0.1, 0.31));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->kind, SurfaceKind::Stone);
  EXPECT_EQ(s->surface_id, 1);
  EXPECT_FALSE(m.supportAt(Vec3(0.1, 0.1, 0.35)));  // 5 cm above: in the air
  EXPECT_FALSE(m.supportAt(Vec3(0.1, 0.1, 0.35), 0.02));
  EXPECT_TRUE(m.supportAt(Vec3(0.1, 0.1, 0.35), 0.06));
}

TEST(SurfaceMap, EdgesIgnoreJoinsAtTheSameHeight) {
  // Two touching boxes, 1 m x 1 m each. Level: the shared side is no edge. Stepped by 0.1 m: it is.
  for (const double step : {0.0, 0.1}) {
    Geometry g;
    g.boxes.push_back(box({0.5, 0, -0.5}, {0.5, 0.5, 0.5}));
    g.boxes.push_back(box({1.5, 0, -0.5 + step / 2}, {0.5, 0.5, 0.5 + step / 2}));
    const SurfaceMap m(g);
    const double expect = step == 0.0 ? 0.5 : 0.05;
    EXPECT_NEAR(m.edgeDistance(0.95, 0.0), expect, 1e-12) << "step " << step;
    EXPECT_NEAR(m.edgeDistance(1.05, 0.0), expect, 1e-12) << "step " << step;
    EXPECT_NEAR(m.edgeDistance(0.95, 0.3), 0.05 + (step == 0.0 ? 0.15 : 0.0), 1e-12);  // side at y = 0.5
    EXPECT_DOUBLE_EQ(m.edgeDistance(3.0, 0.0), 0.0);  // nothing there
  }
}

TEST(SurfaceMap, EdgesOfABeamJoinedToAPlatform) {
  // Platform x in [-1, 0], |y| <= 1; beam x in [0, 3], |y| <= 0.15; same height.
  Geometry g;
  g.boxes.push_back(box({-0.5, 0, -0.5}, {0.5, 1.0, 0.5}));
  g.boxes.push_back(box({1.5, 0, -0.5}, {1.5, 0.15, 0.5}, 0.0, SurfaceKind::Beam));
  const SurfaceMap m(g);
  EXPECT_NEAR(m.edgeDistance(0.02, 0.0), 0.15, 1e-12);  // the beam's sides, not the joint
  EXPECT_NEAR(m.edgeDistance(-0.02, 0.5), 0.02, 1e-12);  // the platform's front edge beside the beam
  EXPECT_NEAR(m.edgeDistance(-0.5, 0.0), 0.5, 1e-12);   // platform back edge at x = -1
}

TEST(SurfaceMap, NearestFootholdKeepsTheMarginAndPrefersNearHeights) {
  // Two stones 0.3 m wide with a 0.2 m gap, tops 0 and 0.1, over a pit floor at -1.
  Geometry g;
  g.boxes.push_back(box({0, 0, -1.05}, {3, 3, 0.05}, 0.0, SurfaceKind::Pit));
  g.boxes.push_back(box({0.0, 0, -0.5}, {0.15, 0.15, 0.5}, 0.0, SurfaceKind::Stone));    // x in [-0.15, 0.15]
  g.boxes.push_back(box({0.35, 0, -0.45}, {0.15, 0.15, 0.55}, 0.0, SurfaceKind::Stone));  // x in [0.2, 0.5]
  const SurfaceMap m(g);
  // On the first stone, inside the margin already: p itself.
  auto f = m.nearestFoothold(Vec3(0.05, 0.02, 0.0), 0.3, 0.05);
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->isApprox(Vec3(0.05, 0.02, 0.0)));
  // Near its edge: pulled back to 0.05 m from the edge.
  f = m.nearestFoothold(Vec3(0.14, 0.0, 0.0), 0.3, 0.05);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->x(), 0.10, 1e-12);
  EXPECT_NEAR(f->z(), 0.0, 1e-12);
  // In the gap at x = 0.17: the low stone's safe edge is 0.07 away (cost 0.07 + 0.5 * 0), the high
  // one's 0.08 (cost 0.08 + 0.5 * 0.1): the low stone wins.
  f = m.nearestFoothold(Vec3(0.17, 0.0, 0.0), 0.3, 0.05);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->x(), 0.10, 1e-12);
  // Same gap, foot expected at the high stone's height: now it wins (0.08 vs 0.07 + 0.05).
  f = m.nearestFoothold(Vec3(0.17, 0.0, 0.1), 0.3, 0.05);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->x(), 0.25, 1e-12);
  EXPECT_NEAR(f->z(), 0.1, 1e-12);
  // Nothing within the radius (the pit floor does not count).
  EXPECT_FALSE(m.nearestFoothold(Vec3(1.5, 1.5, 0.0), 0.3, 0.05));
  // A margin larger than half the stone: nowhere to stand.
  EXPECT_FALSE(m.nearestFoothold(Vec3(0.0, 0.0, 0.0), 0.3, 0.16));
}

TEST(SurfaceMap, CopiesShareAnIndexThatOutlivesTheGeometry) {
  SurfaceMap copy;
  {
    Geometry g;
    g.boxes.push_back(box({0, 0, 0.5}, {1.0, 0.5, 0.5}));
    const SurfaceMap m(g);
    copy = m;
  }
  EXPECT_DOUBLE_EQ(*copy.heightAt(0.0, 0.0), 1.0);
  EXPECT_EQ(copy.edges().size(), 4u);
  EXPECT_TRUE(copy.boundsXY().isApprox(Vec4(-1, -0.5, 1, 0.5)));
}
