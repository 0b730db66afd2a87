#pragma once
// ContactPlan: GeCCo's contact commands as plain data. A plan is a sequence of stages; in each stage
// every foot has a target region (a sphere of radius r around a centre, world frame) and a contact
// duration in POLICY steps. See the benchmark spec, "Contact commands and how a plan is tracked".
#include <string>
#include <vector>

#include "gecco/core/types.hpp"

namespace gecco::plan {

enum class ContactMode {
  Ground,        ///< satisfied when inside the region AND touching the ground
  Manipulation,  ///< satisfied when inside the region (no ground contact needed)
};

struct FootTarget {
  Vec3 center_W = Vec3::Zero();
  double radius = 0.1;  ///< m
  int duration = 1;     ///< policy steps the foot must stay satisfied
  ContactMode mode = ContactMode::Ground;
};

struct Stage {
  std::vector<FootTarget> feet;  ///< one per foot, in the plan's foot order
  bool independent = false;      ///< feet progress with their own counters
};

struct ContactPlan {
  std::vector<std::string> foot_names;  ///< e.g. LF_FOOT, LH_FOOT, RF_FOOT, RH_FOOT (robot.yaml order)
  std::vector<Stage> stages;
};

/// What the tracker reports each policy step: exactly what the GeCCo observation and the trial
/// metrics need. Vectors are per foot, in the plan's foot order.
struct TrackerOutput {
  int stage = 0;                      ///< index of the current stage
  bool finished = false;              ///< every stage completed
  std::vector<Vec3> error_B;          ///< target centre minus foot position, base frame, m
  std::vector<bool> satisfied;        ///< foot satisfies its current target this step
  std::vector<bool> in_contact;       ///< foot touches the ground (input echoed)
  std::vector<int> counter;           ///< satisfied-step counters (shared counters repeated per foot)
  std::vector<double> first_contact_time;  ///< s since stage start when correct contact was first made; -1 if not yet
  double time_in_stage = 0.0;         ///< s since the last progression (for the stall termination)
};

}  // namespace gecco::plan
