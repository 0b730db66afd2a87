#pragma once
// ContactTracker: follows a ContactPlan through a trial, one update per POLICY step.
//
// Semantics (paper, "Contact-commands space"; pinned by tests/plan/test_tracker.cpp):
// - A foot is satisfied when its position (foot-sphere centre) lies within its target's radius of the
//   centre AND it touches the ground; for a Manipulation target inside the region is enough.
// - "Satisfied for its duration" means CONSECUTIVELY: a foot's counter counts the updates in a row it
//   has been satisfied and drops to 0 the moment it is not. The paper speaks of how long a foot
//   "should remain in contact" and penalises lost contacts because the agent should "continuously
//   maintain" them; a cumulative count would let a foot tap its target N times instead.
// - Shared progression (the default): the stage progresses at the first update at which every foot
//   has been satisfied for at least its own duration, i.e. all feet simultaneously for the last
//   N_dur updates. With one duration for all feet this is exactly one shared counter of updates with
//   all four satisfied, which is what the `counter` output shows (repeated per foot).
// - Independent stages: each foot progresses on its own, to its own next stage, once its own counter
//   reaches its duration. A shared stage is a barrier: it progresses only when every foot has
//   arrived at it. The reported `stage` is the slowest foot's.
// - The update at which a stage progresses belongs to the old stage: the new stage's counters start
//   at the next update (so a duration-1 stage cannot cascade through several stages in one step).
//   The output's errors and satisfied flags are already those of the new targets.
// - time_in_stage is the time since the last progression (any foot's); the 8 s stall termination
//   reads it. first_contact_time is, per foot, the time from the start of the foot's current stage
//   to its first satisfied update (update m of a stage is at m * dt).
// - error_B = R_WB^T (c - p_WF): the target centre minus the foot, in the base frame.
#include <string>
#include <vector>

#include "gecco/plan/contact_plan.hpp"
#include "gecco/robot/state.hpp"

namespace gecco::plan {

class ContactTracker {
 public:
  /// `state_foot_names`: the foot order of the RobotState passed to update(state) (robot.yaml's);
  /// empty means the plan's own order.
  explicit ContactTracker(ContactPlan plan, double policy_dt = 0.02,
                          const std::vector<std::string>& state_foot_names = {});

  /// Back to the first stage; computes nothing until the next update/observe.
  void reset();

  /// Errors and satisfied flags for the current targets WITHOUT advancing anything (the
  /// observation at reset, before the first policy step).
  const TrackerOutput& observe(const std::vector<Vec3>& p_WF, const std::vector<bool>& contact, const Vec3& p_WB,
                               const Quat& q_WB);
  /// One policy step: counters, progression, then errors for the (possibly new) targets.
  const TrackerOutput& update(const std::vector<Vec3>& p_WF, const std::vector<bool>& contact, const Vec3& p_WB,
                              const Quat& q_WB);
  const TrackerOutput& update(const robot::RobotState& state);
  const TrackerOutput& observe(const robot::RobotState& state);

  const TrackerOutput& output() const { return out_; }
  const ContactPlan& plan() const { return plan_; }
  double dt() const { return dt_; }
  /// Updates so far.
  int steps() const { return out_.steps; }

 private:
  const FootTarget& targetOf(std::size_t foot) const;
  bool isSatisfied(std::size_t foot, const Vec3& p_WF, bool contact) const;
  void fill(const std::vector<Vec3>& p_WF, const std::vector<bool>& contact, const Vec3& p_WB, const Quat& q_WB);
  void gather(const robot::RobotState& state);

  ContactPlan plan_;
  double dt_;
  std::vector<int> state_index_;  // plan foot i -> index in RobotState::feet
  int n_stages_ = 0;
  std::vector<int> stage_;        // per foot
  std::vector<int> count_;        // per foot, consecutive satisfied updates in the current stage
  std::vector<int> stage_steps_;  // per foot, updates since its current stage began
  std::vector<int> first_;        // per foot, stage-local update of first satisfaction (0: none)
  int steps_since_progress_ = 0;
  TrackerOutput out_;
  std::vector<Vec3> tmp_p_;
  std::vector<bool> tmp_c_;
};

}  // namespace gecco::plan
