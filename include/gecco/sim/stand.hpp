#pragma once
// The standing check: drop the robot in its default pose from its spawn height onto whatever terrain
// the World has, hold the default pose, and measure how still it stands. Used by `gecco-bench sim
// stand`, the standing tests and the step-rate benchmark, so all three measure the same thing.
#include <functional>
#include <vector>

#include "gecco/sim/world.hpp"

namespace gecco::sim {

struct StandOptions {
  double seconds = 10.0;        ///< simulated time
  double settle_seconds = 5.0;  ///< the still-standing window is [settle_seconds, seconds]
  double steady_seconds = 2.0;  ///< steady height = mean base height over the last steady_seconds
  double sample_rate = 5.0;     ///< Hz of the samples handed to `on_sample` and kept in the report
};

struct StandSample {
  double time = 0.0;
  double base_height = 0.0;       ///< p_WB.z, m
  double roll = 0.0, pitch = 0.0; ///< rad
  double tilt = 0.0;              ///< angle between base z and world z, rad
  double foot_force = 0.0;        ///< summed foot normal force, N
  double other_force = 0.0;       ///< summed terrain normal force on anything but the feet' spheres, N
  int feet_in_contact = 0;
};

struct StandReport {
  std::vector<StandSample> samples;
  double steady_height = 0.0;      ///< m
  double height_band = 0.0;        ///< max |z - steady| over the still window, m
  double max_tilt = 0.0;           ///< max tilt over the still window, rad
  double max_other_force = 0.0;    ///< max non-foot terrain force over the WHOLE run (landing included), N
  double min_body_height = 0.0;    ///< lowest body_min_z of any non-foot body over the whole run, m
  double final_foot_force = 0.0;   ///< N, at the end (about m g when standing)
  double foot_slide = 0.0;         ///< max horizontal foot displacement over the still window, m
  int steps = 0;
};

/// Resets `world` to the robot's default pose at its spawn height (yaw 0, at x = y = 0), holds the
/// default joint targets and steps for options.seconds.
StandReport runStand(World& world, const StandOptions& options = {},
                     const std::function<void(const StandSample&)>& on_sample = {});

}  // namespace gecco::sim
