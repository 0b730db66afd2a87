// The evaluation planner on small hand-made box terrains, through a test-local projector (the
// nearest point of a box top shrunk by the margin), independent of the terrain module.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/gait.hpp"

using namespace gecco;
using namespace gecco::plan;
using terrain::Box;
using terrain::SurfaceKind;

namespace {

struct BoxFootholds : FootholdProjector {
  std::vector<Box> boxes;
  std::optional<Vec3> project(const Vec3& n, const Vec3& prev, double radius, double margin) const override {
    std::optional<Vec3> best;
    double best_d = 1e9, best_dz = 1e9;
    for (const Box& b : boxes) {
      if (b.kind == SurfaceKind::Pit) continue;
      const double hx = b.half_extents.x() - margin, hy = b.half_extents.y() - margin;
      if (hx < 0 || hy < 0) continue;
      const Vec3 p(std::clamp(n.x(), b.center.x() - hx, b.center.x() + hx),
                   std::clamp(n.y(), b.center.y() - hy, b.center.y() + hy), b.center.z() + b.half_extents.z());
      const double d = std::hypot(p.x() - n.x(), p.y() - n.y()), dz = std::abs(p.z() - n.z());
      if (d > radius) continue;
      if (d < best_d - 1e-12 || (d < best_d + 1e-12 && dz < best_dz)) best = p, best_d = d, best_dz = dz;
    }
    return best;
  }
};

Box box(double x0, double x1, double y0, double y1, double top, SurfaceKind k = SurfaceKind::Platform) {
  Box b;
  b.center = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), top - 0.5);
  b.half_extents = Vec3(0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5);
  b.kind = k;
  return b;
}

// Edge distance of a point on the top of the box it lies on (the test's own check), -1 if none.
double edgeDistanceOnBoxes(const std::vector<Box>& boxes, const Vec3& p) {
  double best = -1;
  for (const Box& b : boxes) {
    if (b.kind == SurfaceKind::Pit) continue;
    if (std::abs(b.center.z() + b.half_extents.z() - p.z()) > 1e-9) continue;
    const double dx = b.half_extents.x() - std::abs(p.x() - b.center.x());
    const double dy = b.half_extents.y() - std::abs(p.y() - b.center.y());
    if (dx >= -1e-12 && dy >= -1e-12) best = std::max(best, std::min(dx, dy));
  }
  return best;
}

terrain::Course course() {
  terrain::Course c;
  c.start = Vec3(0, 0, 0);
  c.goal_distance = 5.0;
  c.length = 7.0;
  return c;
}

void checkPlan(const ContactPlan& p, const std::vector<Box>& boxes, double margin, const terrain::Course& c) {
  ASSERT_GT(p.stages.size(), 10u);
  for (std::size_t s = 0; s < p.stages.size(); ++s) {
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3 f = p.stages[s].feet[i].center_W - Vec3(0, 0, 0.03);
      const double e = edgeDistanceOnBoxes(boxes, f);
      EXPECT_GE(e, margin - 1e-9) << "stage " << s << " foot " << i << " at " << f.transpose();
      // The paper's filter: a contact commanded in a stage is < 1 m from that stage's body; a foot
      // still standing where an earlier stage put it may lag a little further (stairs).
      const double dist = (p.stages[s].feet[i].center_W - p.stages[s].base->p_W).norm();
      const bool commanded = s == 0 || p.stages[s].feet[i].center_W != p.stages[s - 1].feet[i].center_W;
      EXPECT_LT(dist, commanded ? 1.0 : 1.1) << "stage " << s << " foot " << i;
      if (s > 0) {
        const Vec3 d = p.stages[s].feet[i].center_W - p.stages[s - 1].feet[i].center_W;
        EXPECT_LE(std::hypot(d.x(), d.y()), 0.5) << "stage " << s << " foot " << i;
        EXPECT_GE(d.x(), -1e-9);
      }
    }
  }
  EXPECT_GT(courseProgress(c, p.stages.back().base->p_W), c.goal_distance);
}

}  // namespace

TEST(EvaluationPlanner, FlatGroundIsTheGaitLayout) {
  BoxFootholds flat;
  flat.boxes = {box(-2, 8, -2, 2, 0.0)};
  const ContactPlan p = planEvaluation(course(), flat, 0.175);
  checkPlan(p, flat.boxes, 0.05, course());
  // Single-step gait: one foot per stage, 0.175 m, LH first; left feet at +0.10, right at -0.10.
  EXPECT_EQ(p.stages.size(), 1u + 4u * static_cast<std::size_t>(std::ceil(5.5 / 0.175)));
  EXPECT_NEAR(p.stages[1].feet[1].center_W.x() - p.stages[0].feet[1].center_W.x(), 0.175, 1e-12);
  for (const auto& st : p.stages) {
    EXPECT_NEAR(st.feet[0].center_W.y(), 0.10, 1e-12);
    EXPECT_NEAR(st.feet[3].center_W.y(), -0.10, 1e-12);
    EXPECT_NEAR(st.feet[0].center_W.z(), 0.03, 1e-12);
    EXPECT_FALSE(st.independent);
  }
}

TEST(EvaluationPlanner, StepLengthDrawnPerTrialInRange) {
  double lo = 1, hi = 0;
  for (std::uint32_t t = 0; t < 1000; ++t) {
    const double L = drawStepLength(TrialKey{7, "stairs_up", t % 3, t});
    EXPECT_GE(L, 0.15);
    EXPECT_LT(L, 0.20);
    lo = std::min(lo, L), hi = std::max(hi, L);
    EXPECT_EQ(L, drawStepLength(TrialKey{7, "stairs_up", t % 3, t}));  // same key, same length
  }
  EXPECT_LT(lo, 0.152);  // the whole range is used
  EXPECT_GT(hi, 0.198);
}

TEST(EvaluationPlanner, NarrowBeamFeetStayOnTheBeam) {
  BoxFootholds beam;
  beam.boxes = {box(-1.0, 0.6, -1, 1, 0.0), box(0.6, 6.5, -0.15, 0.15, 0.0, SurfaceKind::Beam),
                box(6.5, 8, -1, 1, 0.0), box(-1, 8, -1, 1, -1.0, SurfaceKind::Pit)};
  for (double L : {0.15, 0.17, 0.1999}) {
    const ContactPlan p = planEvaluation(course(), beam, L);
    checkPlan(p, beam.boxes, 0.05, course());
    for (const auto& st : p.stages)
      for (const auto& f : st.feet) EXPECT_LE(std::abs(f.center_W.y()), 0.10 + 1e-12);
  }
}

TEST(EvaluationPlanner, StairsFootholdsOnTreadsAwayFromNosingAndRiser) {
  // Stairs up: 0.25 m treads rising 0.20 m from x = 1, 16 steps, then a top platform.
  BoxFootholds stairs;
  stairs.boxes = {box(-1, 1.0, -1, 1, 0.0)};
  for (int k = 0; k < 16; ++k) stairs.boxes.push_back(box(1.0 + 0.25 * k, 1.25 + 0.25 * k, -1, 1, 0.2 * (k + 1), SurfaceKind::Stair));
  stairs.boxes.push_back(box(5.0, 8, -1, 1, 3.4));
  for (double L : {0.15, 0.1637, 0.1999}) {
    SCOPED_TRACE(L);
    const ContactPlan p = planEvaluation(course(), stairs, L);
    checkPlan(p, stairs.boxes, 0.05, course());
    for (const auto& st : p.stages)
      for (const auto& f : st.feet) {
        // On a tread, 0.05 m from both its nosing and the next riser.
        const double x = f.center_W.x();
        if (x > 1.0 && x < 5.0) {
          const double u = std::fmod(x - 1.0, 0.25);
          EXPECT_GE(u, 0.05 - 1e-9);
          EXPECT_LE(u, 0.20 + 1e-9);
        }
        // And never more than one riser between consecutive footholds of a foot.
      }
    for (std::size_t s = 1; s < p.stages.size(); ++s)
      for (std::size_t i = 0; i < 4; ++i)
        EXPECT_LE(std::abs(p.stages[s].feet[i].center_W.z() - p.stages[s - 1].feet[i].center_W.z()), 0.2 + 1e-9);
  }
}

TEST(EvaluationPlanner, StonesFootholdsOnStonesNeverInGaps) {
  // 0.35 m stones, 0.20 m gaps, a 3-wide grid centred on the course line, heights alternating.
  BoxFootholds stones;
  stones.boxes = {box(-1, 0.6, -1, 1, 0.0), box(-1, 8, -1, 1, -1.0, SurfaceKind::Pit)};
  for (int i = 0; i < 11; ++i)
    for (int j = -1; j <= 1; ++j) {
      const double x0 = 0.8 + 0.55 * i, y0 = -0.175 + 0.55 * j;
      stones.boxes.push_back(box(x0, x0 + 0.35, y0, y0 + 0.35, (i + j) % 2 ? 0.05 : -0.05, SurfaceKind::Stone));
    }
  stones.boxes.push_back(box(6.85, 8, -1, 1, 0.0));
  for (double L : {0.15, 0.18, 0.1999}) {
    SCOPED_TRACE(L);
    checkPlan(planEvaluation(course(), stones, L), stones.boxes, 0.05, course());
  }
}

TEST(EvaluationPlanner, StartOffsetConvergesToCourseLine) {
  BoxFootholds flat;
  flat.boxes = {box(-2, 8, -2, 2, 0.0)};
  const ContactPlan p = planEvaluation(course(), flat, 0.18, {}, StartPose{Vec3(0.05, 0.08, 0), 0.1});
  EXPECT_NEAR(p.stages[0].base->p_W.y(), 0.08, 1e-12);
  EXPECT_NEAR(p.stages[0].base->yaw, 0.1, 1e-12);
  EXPECT_NEAR(p.stages.back().base->p_W.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.stages.back().base->yaw, 0.0, 1e-12);
  EXPECT_NEAR(p.stages.back().feet[0].center_W.y(), 0.10, 1e-12);
}

TEST(EvaluationPlanner, TrotOption) {
  BoxFootholds flat;
  flat.boxes = {box(-2, 8, -2, 2, 0.0)};
  EvaluationPlannerParams P;
  P.gait = Gait::Trot;
  const ContactPlan p = planEvaluation(course(), flat, 0.2, P);
  ASSERT_GT(p.stages.size(), 2u);
  int moved = 0;
  for (std::size_t i = 0; i < 4; ++i) moved += p.stages[1].feet[i].center_W != p.stages[0].feet[i].center_W;
  EXPECT_EQ(moved, 2);
}
