#pragma once
// ContactPlan: GeCCo's contact commands as plain data. A plan is a sequence of stages; in each stage
// every foot has a target region (a sphere of radius r around a centre, world frame) and a contact
// duration in POLICY steps. See the benchmark spec, "Contact commands and how a plan is tracked".
//
// Target centres follow the foot position convention of robot::FootState: the centre of the foot's
// contact sphere. The project's planners therefore put a ground target `contact_height` (the sphere
// radius, 0.03 m for ANYmal C) above the support surface, so that a foot standing exactly on its
// foothold has zero command error.
#include <optional>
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
  int duration = 1;     ///< policy steps the foot must stay satisfied (consecutively, see ContactTracker)
  ContactMode mode = ContactMode::Ground;

  bool operator==(const FootTarget& o) const {
    return center_W == o.center_W && radius == o.radius && duration == o.duration && mode == o.mode;
  }
  bool operator!=(const FootTarget& o) const { return !(*this == o); }
};

/// Where the planner meant the base to be while a stage is held: a hint for model-based
/// controllers and for plots; policies that only observe the 77 GeCCo values never see it.
struct BaseTarget {
  Vec3 p_W = Vec3::Zero();  ///< base-link origin, world
  double yaw = 0.0;         ///< heading, rad
  bool operator==(const BaseTarget& o) const { return p_W == o.p_W && yaw == o.yaw; }
};

struct Stage {
  std::vector<FootTarget> feet;  ///< one per foot, in the plan's foot order
  bool independent = false;      ///< feet progress with their own counters (see ContactTracker)
  std::optional<BaseTarget> base;  ///< nominal base pose for the stage, when the planner knows one

  bool operator==(const Stage& o) const {
    return feet == o.feet && independent == o.independent && base == o.base;
  }
};

struct ContactPlan {
  std::vector<std::string> foot_names;  ///< e.g. LF_FOOT, LH_FOOT, RF_FOOT, RH_FOOT (robot.yaml order)
  std::vector<Stage> stages;

  std::size_t numFeet() const { return foot_names.size(); }
  bool operator==(const ContactPlan& o) const {
    return foot_names == o.foot_names && stages == o.stages;
  }
};

/// ANYmal's feet in robot.yaml order; the default of every planner.
inline std::vector<std::string> defaultFootNames() {
  return {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"};
}

/// Checks the invariants every consumer relies on (at least one foot, every stage has one target
/// per foot, finite centres, radius > 0, duration >= 1). Throws gecco::Error naming stage and foot.
void validate(const ContactPlan& plan);

/// What the tracker reports each policy step: exactly what the GeCCo observation and the trial
/// metrics need. Vectors are per foot, in the plan's foot order.
struct TrackerOutput {
  int stage = 0;                      ///< index of the current stage (slowest foot's stage when feet progress independently)
  bool finished = false;              ///< every stage completed
  std::vector<Vec3> error_B;          ///< target centre minus foot position, base frame, m
  std::vector<bool> satisfied;        ///< foot satisfies its current target this step
  std::vector<bool> in_contact;       ///< foot touches the ground (input echoed)
  std::vector<int> counter;           ///< satisfied-step counters (shared counters repeated per foot)
  std::vector<double> first_contact_time;  ///< s since stage start when correct contact was first made; -1 if not yet
  double time_in_stage = 0.0;         ///< s since the last progression (for the stall termination)

  // --- added by the plan module (critic terms, metrics) ------------------------------------------
  std::vector<int> foot_stage;        ///< stage index each foot is tracking (all equal unless independent)
  std::vector<Vec3> target_W;         ///< centre of each foot's current target, world
  std::vector<int> duration;          ///< desired duration of each foot's current target, policy steps
  std::vector<bool> manipulation;     ///< each foot's current target is a manipulation target
  int stages_completed = 0;           ///< stages every foot has completed (= stage, or #stages when finished)
  bool progressed = false;            ///< some foot (or the whole plan) progressed at this update
  int steps = 0;                      ///< updates since the tracker was reset
};

}  // namespace gecco::plan
