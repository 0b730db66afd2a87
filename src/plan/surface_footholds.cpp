// Kept apart from the planner so that the planner links without the terrain implementation.
#include <algorithm>
#include <cmath>

#include "gecco/plan/evaluation_planner.hpp"

namespace gecco::plan {

std::optional<Vec3> SurfaceFootholds::project(const Vec3& nominal_W, const Vec3& previous_W, double search_radius,
                                              double edge_margin) const {
  // Guess the height from the surface under the nominal place unless that is far below the foot's
  // current surface (a pit floor): the projection prefers surfaces near the guessed height.
  Vec3 guess = nominal_W;
  if (auto hz = map_.heightAt(nominal_W.x(), nominal_W.y()); hz && *hz > previous_W.z() - 0.3) guess.z() = *hz;
  // In order: a horizontal foothold close to the nominal place; the walkable ground right under it
  // (rough ground has few horizontal facets and many steep ones: there the foot simply stands where
  // it is sent, away from edges); a horizontal foothold anywhere within the search radius.
  auto p = map_.nearestFoothold(guess, std::min(search_radius, 0.1), edge_margin);
  if (!p) {
    if (auto under = map_.raycastDown(nominal_W.x(), nominal_W.y(), guess.z() + 1.0)) {
      const auto k = under->kind;
      if ((k == terrain::SurfaceKind::Rough || k == terrain::SurfaceKind::Slope || k == terrain::SurfaceKind::Ground) &&
          map_.edgeDistance(nominal_W.x(), nominal_W.y()) >= edge_margin)
        p = under->p_W;
    }
  }
  if (!p) p = map_.nearestFoothold(guess, search_radius, edge_margin);
  if (!p) return std::nullopt;
  auto s = map_.supportAt(*p);
  if (!s || s->kind == terrain::SurfaceKind::Pit || s->kind == terrain::SurfaceKind::Wall) return std::nullopt;
  return p;
}

ContactPlan planForTrial(const TrialKey& key, const terrain::Course& course, const terrain::SurfaceMap& map,
                         const EvaluationPlannerParams& params, std::optional<StartPose> start,
                         const std::vector<std::string>& foot_names) {
  const SurfaceFootholds footholds(map);
  return planEvaluation(course, footholds, drawStepLength(key, params), params, start, foot_names);
}

}  // namespace gecco::plan
