#include <fmt/format.h>

#include <cmath>

#include "gecco/eval/flat_walk.hpp"

namespace gecco::eval {

WalkAcceptance newtonAcceptance(const FlatWalkResult& r, const FlatWalkOptions& o) {
  const double goal = 0.9 * o.command.x() * o.seconds;
  WalkAcceptance a;
  a.accepted = !r.invalid_action && r.min_origin_z > 0.1 && r.min_shape_z_no_feet > 0.1 &&
               r.distance_along_heading > goal &&
               std::abs(r.forward_speed_last_half - o.command.x()) <= 0.1 * std::abs(o.command.x()) + 1e-9;
  a.line = fmt::format("{}: no body below 0.1 m, more than {:.2f} m along the heading, speed within 10% of {:.2f} m/s",
                       a.accepted ? "ACCEPTED" : "NOT ACCEPTED", goal, o.command.x());
  return a;
}

}  // namespace gecco::eval
