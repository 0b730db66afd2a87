// The evaluation planner on every shipped terrain and 1,000 trial keys each: every foothold on a
// support surface (never a pit) with the edge margin, consecutive footholds within reach, and the
// plan past the 5 m goal. The checks use SurfaceMap's own queries on the generated geometry, not
// the planner's projection.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/plan_io.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/terrain.hpp"

using namespace gecco;
using namespace gecco::plan;

namespace {

struct Stats {
  int plans = 0, footholds = 0;
  double min_edge = 1e9, max_step = 0, max_dz = 0, max_dist_new = 0;
};

void checkPlan(const ContactPlan& p, const terrain::Terrain& t, const EvaluationPlannerParams& P, Stats& st,
               const std::string& what) {
  ASSERT_GT(p.stages.size(), 20u) << what;
  const auto& map = t.surface;
  for (std::size_t s = 0; s < p.stages.size(); ++s) {
    const Stage& stage = p.stages[s];
    ASSERT_TRUE(stage.base.has_value());
    for (std::size_t i = 0; i < stage.feet.size(); ++i) {
      const Vec3 c = stage.feet[i].center_W;
      const bool commanded = s == 0 || c != p.stages[s - 1].feet[i].center_W;
      if (!commanded) continue;
      const Vec3 f = c - Vec3(0, 0, P.contact_height);
      ++st.footholds;
      const auto sup = map.supportAt(f, 1e-6);
      ASSERT_TRUE(sup.has_value()) << what << " stage " << s << " foot " << i << " at " << f.transpose();
      ASSERT_NE(sup->kind, terrain::SurfaceKind::Pit) << what << " stage " << s << " foot " << i;
      // Directly above the foothold nothing else: it is the top surface, not something under a box.
      const auto top = map.heightAt(f.x(), f.y());
      ASSERT_TRUE(top.has_value());
      ASSERT_NEAR(*top, f.z(), 1e-6) << what << " stage " << s << " foot " << i;
      const double e = map.edgeDistance(f.x(), f.y());
      ASSERT_GE(e, P.edge_margin - 1e-6) << what << " stage " << s << " foot " << i << " at " << f.transpose();
      st.min_edge = std::min(st.min_edge, e);
      const double dist = std::hypot(c.x() - stage.base->p_W.x(), c.y() - stage.base->p_W.y());
      ASSERT_LT(dist, 1.0) << what << " stage " << s << " foot " << i;
      st.max_dist_new = std::max(st.max_dist_new, dist);
      if (s > 0) {
        const Vec3 d = c - p.stages[s - 1].feet[i].center_W;
        const double step = std::hypot(d.x(), d.y());
        ASSERT_LE(step, 0.4) << what << " stage " << s << " foot " << i;
        ASSERT_LE(std::abs(d.z()), P.max_step_height + 1e-9) << what;
        ASSERT_GE(courseProgress(t.course, c), courseProgress(t.course, p.stages[s - 1].feet[i].center_W) - 1e-9);
        st.max_step = std::max(st.max_step, step);
        st.max_dz = std::max(st.max_dz, std::abs(d.z()));
      }
    }
  }
  ASSERT_GT(courseProgress(t.course, p.stages.back().base->p_W), t.course.goal_distance) << what;
  for (const auto& f : p.stages.back().feet)
    ASSERT_LE(courseProgress(t.course, f.center_W), t.course.length) << what;
  ++st.plans;
}

/// Of a plan's targets in the terrain's feature section, how many stand on a surface of kind `want`,
/// and how many there are.
std::pair<int, int> feetOnFeature(const ContactPlan& p, const terrain::Terrain& t, const EvaluationPlannerParams& P,
                                  terrain::SurfaceKind want) {
  int on_feature = 0, in_section = 0;
  for (const auto& s : p.stages)
    for (const auto& f : s.feet) {
      const Vec3 g = f.center_W - Vec3(0, 0, P.contact_height);
      if (g.x() < t.course.feature_start + 1e-9 || g.x() > t.course.feature_end - 1e-9) continue;
      ++in_section;
      const auto sup = t.surface.supportAt(g, 1e-6);
      on_feature += sup && sup->kind == want;
    }
  return {on_feature, in_section};
}

}  // namespace

TEST(EvaluationPlannerOnTerrains, EverySuiteTerrainThousandKeys) {
  const EvaluationPlannerParams P;
  const auto names = terrain::terrainNames();
  ASSERT_GE(names.size(), 5u);
  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const terrain::TerrainSpec spec = terrain::loadTerrainSpec(name);
    Stats st;
    for (std::uint32_t k = 0; k < 1000; ++k) {
      const TrialKey key{20240601, name, k % 3, k};
      const terrain::Terrain t = terrain::generate(spec, key);
      const ContactPlan p = planForTrial(key, t.course, t.surface, P);
      checkPlan(p, t, P, st, key.str());
      if (::testing::Test::HasFatalFailure()) return;
    }
    std::printf("  %-22s plans %d footholds %d min edge %.3f max step %.3f max dz %.3f max body dist %.3f\n",
                name.c_str(), st.plans, st.footholds, st.min_edge, st.max_step, st.max_dz, st.max_dist_new);
  }
}

TEST(EvaluationPlannerOnTerrains, BeamAndStonesFeetOnTheirFeatures) {
  const EvaluationPlannerParams P;
  for (const char* name : {"narrow_beam", "stepping_stones", "stepping_stones_easy", "stairs_up", "stairs_down"}) {
    SCOPED_TRACE(name);
    const auto spec = terrain::loadTerrainSpec(name);
    const auto want = std::string(name).find("beam") != std::string::npos ? terrain::SurfaceKind::Beam
                      : std::string(name).find("stone") != std::string::npos ? terrain::SurfaceKind::Stone
                                                                              : terrain::SurfaceKind::Stair;
    for (std::uint32_t k = 0; k < 50; ++k) {
      const TrialKey key{1, name, 0, k};
      const auto t = terrain::generate(spec, key);
      const auto p = planForTrial(key, t.course, t.surface, P);
      const auto [on_feature, in_section] = feetOnFeature(p, t, P, want);
      EXPECT_GT(in_section, 20);
      EXPECT_EQ(on_feature, in_section) << key.str();
    }
  }
}

// The Go2 suites' planner (robots/go2/robot.yaml with bench/go2_paper.yaml's edge margin and target
// radius) on the Go2's scaled terrains (terrains/go2/): the same checks as on ANYmal's, and the feet of
// the beam, the stones and the stairs on their feature.
TEST(EvaluationPlannerOnTerrains, TheGo2sPlansOnItsScaledTerrains) {
  EvaluationPlannerParams P = robotPlannerDefaults(robot::loadRobot(std::string(GECCO_SOURCE_DIR) + "/robots/go2/robot.yaml"));
  P.gait = Gait::Trot;
  P.edge_margin = 0.035;
  P.radius = 0.07;
  const std::vector<std::string> feet{"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  for (const char* name : {"rough", "stairs_up", "stairs_down", "stepping_stones_easy", "stepping_stones", "narrow_beam"}) {
    SCOPED_TRACE(name);
    const auto spec = terrain::loadTerrainSpec(std::string(GECCO_SOURCE_DIR) + "/terrains/go2/" + name + ".yaml");
    const std::string n(name);
    const auto want = n.find("beam") != std::string::npos    ? terrain::SurfaceKind::Beam
                      : n.find("stone") != std::string::npos ? terrain::SurfaceKind::Stone
                      : n.find("stairs") != std::string::npos ? terrain::SurfaceKind::Stair
                                                              : terrain::SurfaceKind::Ground;
    Stats st;
    for (std::uint32_t k = 0; k < 100; ++k) {
      const TrialKey key{2026, name, k % 3, k};
      const terrain::Terrain t = terrain::generate(spec, key);
      const ContactPlan p = planForTrial(key, t.course, t.surface, P, std::nullopt, feet);
      checkPlan(p, t, P, st, key.str());
      if (::testing::Test::HasFatalFailure()) return;
      if (want == terrain::SurfaceKind::Ground) continue;
      const auto [on_feature, in_section] = feetOnFeature(p, t, P, want);
      EXPECT_GT(in_section, 20);
      EXPECT_EQ(on_feature, in_section) << key.str();
    }
  }
}

TEST(EvaluationPlannerOnTerrains, PlansOfRealTerrainsRoundTrip) {
  for (const char* name : {"stepping_stones", "stairs_down", "rough"}) {
    const TrialKey key{5, name, 1, 42};
    const auto t = terrain::generate(terrain::loadTerrainSpec(name), key);
    const auto p = planForTrial(key, t.course, t.surface);
    EXPECT_EQ(parsePlan(planToJson(p), "p.json"), p);
    EXPECT_EQ(parsePlan(planToYaml(p), "p.yaml"), p);
  }
}
