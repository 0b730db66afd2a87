#pragma once
// Terminations as one small pure function of what a trial knows at a policy step, so each rule is
// testable on its own. Order matters and is fixed: an invalid state first (nothing else can be
// trusted), then the invalid action, then body contact (a fall is a fall even past the goal line),
// then success, then the stall timer, then the time limit.
#include <optional>

#include "gecco/eval/trial_result.hpp"
#include "gecco/robot/state.hpp"

namespace gecco::eval {

struct TerminationConfig {
  double success_distance = 5.0;
  double time_limit = 60.0;
  double stall_time = 8.0;           ///< only for contact-plan policies
  bool uses_contact_plan = false;
  double course_half_width = 1.0;
  double out_of_course_margin = 1.0;
  double below_terrain_margin = 0.10;  ///< base origin this far under the surface = tunnelled
};

/// What the episode measured this step.
struct TerminationInput {
  const robot::RobotState* state = nullptr;
  double progress = 0.0;             ///< along the course from the start, m
  double lateral = 0.0;              ///< across the course from its line, m
  double behind_limit = -1.0;        ///< progress below this = left the course backwards, m
  std::optional<double> terrain_height_under_base;  ///< SurfaceMap height at the base xy
  bool action_finite = true;
  double time_in_stage = 0.0;        ///< contact plans: s since the last stage progression
  bool plan_finished = false;        ///< contact plans: every stage completed
};

/// The outcome if the trial ends now, or nothing if it goes on.
std::optional<Outcome> checkTermination(const TerminationConfig& cfg, const TerminationInput& in);

/// True when every value of the state a policy reads is finite.
bool stateIsFinite(const robot::RobotState& s);

}  // namespace gecco::eval
