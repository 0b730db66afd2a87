#pragma once
#include "gecco/core/types.hpp"

namespace gecco::plan {

/// IsaacLab's base velocity command: (vx, vy) in the base frame (heading-aligned), wz yaw rate.
struct VelocityCommand {
  double vx = 0.0;  ///< m/s
  double vy = 0.0;  ///< m/s
  double wz = 0.0;  ///< rad/s
};

}  // namespace gecco::plan
