// Kept in its own file: the terrain module's SurfaceMap is only linked into programs that scan it.
#include "gecco/policy/observation.hpp"
#include "gecco/terrain/surface_map.hpp"

namespace gecco::policy {

std::optional<double> SurfaceMapScanner::hitZ(double x, double y, double z_from) const {
  const auto hit = map_->raycastDown(x, y, z_from);
  if (!hit) return std::nullopt;
  return hit->p_W.z();
}

}  // namespace gecco::policy
