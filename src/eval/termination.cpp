#include "gecco/eval/termination.hpp"

#include <cmath>

namespace gecco::eval {

bool stateIsFinite(const robot::RobotState& s) {
  if (!s.p_WB.allFinite() || !s.q_WB.coeffs().allFinite() || !s.v_WBcom_B.allFinite() ||
      !s.w_WB_B.allFinite())
    return false;
  if (!s.q.allFinite() || !s.qd.allFinite()) return false;
  for (const auto& f : s.feet)
    if (!f.p_W.allFinite()) return false;
  return true;
}

std::optional<Outcome> checkTermination(const TerminationConfig& cfg, const TerminationInput& in) {
  const robot::RobotState& s = *in.state;
  if (!stateIsFinite(s)) return Outcome::InvalidState;
  if (std::abs(in.lateral) > cfg.course_half_width + cfg.out_of_course_margin) return Outcome::InvalidState;
  if (in.progress < in.behind_limit) return Outcome::InvalidState;
  if (in.terrain_height_under_base && s.p_WB.z() < *in.terrain_height_under_base - cfg.below_terrain_margin)
    return Outcome::InvalidState;
  if (!in.action_finite) return Outcome::InvalidAction;
  if (s.terminating_contact) return Outcome::BodyContact;
  if (in.progress >= cfg.success_distance) return Outcome::Success;
  if (cfg.uses_contact_plan) {
    if (in.time_in_stage >= cfg.stall_time) return Outcome::StageStall;
    if (in.plan_finished) return Outcome::PlanExhausted;
  }
  if (s.time >= cfg.time_limit - 1e-9) return Outcome::TimeLimit;
  return std::nullopt;
}

}  // namespace gecco::eval
