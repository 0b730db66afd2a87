#pragma once
// TrialResult: the record one trial leaves, written as a JSON line as soon as the trial ends.
#include <cstdint>
#include <string>
#include <vector>

namespace gecco::eval {

/// Why a trial ended ("success": it reached the goal; outcomeName gives each one's name).
enum class Outcome {
  Success,        ///< progressed goal_distance along the course without a termination
  BodyContact,    ///< a termination body (robot.yaml) touched the terrain
  StageStall,     ///< the contact stage did not progress for the stall time (8 s)
  TimeLimit,      ///< the trial's time limit ran out before the goal
  InvalidState,   ///< NaN state, robot far outside the course, or base below the terrain
  InvalidAction,  ///< the policy returned NaN or infinity
  PlanExhausted,  ///< a contact plan ran out of stages before the goal
};

const char* outcomeName(Outcome o);
/// Parses outcomeName() output; returns false on an unknown name.
bool parseOutcome(const std::string& s, Outcome* out);

/// One value a trial's perturbation had (eval::Perturbations): an axis or a count, with one number
/// (friction_ground) or several (payload_offset: x, y, z).
struct PerturbationValue {
  std::string name;
  std::vector<double> values;
  bool integer = false;  ///< written as integers (latencies, push counts)
  bool operator==(const PerturbationValue& o) const {
    return name == o.name && values == o.values && integer == o.integer;
  }
};

struct TrialResult {
  std::string terrain;
  std::string policy;
  /// The physics variant (Suite::variants) it ran under; empty in a suite without variants (and then
  /// not written, so such records are as they always were).
  std::string variant;
  /// The perturbation level (Perturbations::levelLabels(), e.g. "friction_ground=0.4"); empty in a
  /// suite without levels (and then not written).
  std::string level;
  std::uint32_t seed_index = 0;
  std::uint32_t trial_index = 0;
  std::uint64_t key = 0;        ///< TrialKey::hash(): the same for every policy on this trial
  bool success = false;
  Outcome outcome = Outcome::TimeLimit;
  double distance = 0.0;        ///< progress along the course at the end, m
  double time = 0.0;            ///< simulated time at the end, s
  int stages_reached = 0;       ///< contact plans: stages completed; velocity policies: 0
  double mean_tracking_error = 0.0;  ///< contact: mean foot-target error at stage ends, m; velocity: mean |v - v_cmd|, m/s
  double step_length = 0.0;     ///< the planner's step length for this trial (contact plans), m
  /// Share of the trial's policy steps after which some leg touched the terrain other than with its
  /// foot (RobotConfig::foot_contact; a shank on a nosing, a knee on the ground) by more than the
  /// robot's foot-contact threshold; NaN in records written before the field existed.
  double leg_contact = 0.0;
  /// What the trial met, axis by axis (drawn or fixed), then the pushes it received; empty in a
  /// suite without perturbations (and then not written).
  std::vector<PerturbationValue> perturbation;
};

}  // namespace gecco::eval
