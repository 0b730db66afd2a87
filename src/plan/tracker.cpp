#include "gecco/plan/tracker.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "gecco/core/error.hpp"

namespace gecco::plan {

ContactTracker::ContactTracker(ContactPlan plan, double policy_dt, const std::vector<std::string>& state_foot_names)
    : plan_(std::move(plan)), dt_(policy_dt) {
  validate(plan_);
  if (!(dt_ > 0.0)) throw Error(fmt::format("contact tracker: policy dt must be > 0, got {}", dt_));
  const std::size_t nf = plan_.numFeet();
  state_index_.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    if (state_foot_names.empty()) {
      state_index_[i] = static_cast<int>(i);
      continue;
    }
    auto it = std::find(state_foot_names.begin(), state_foot_names.end(), plan_.foot_names[i]);
    if (it == state_foot_names.end())
      throw Error("contact tracker: the plan's foot '" + plan_.foot_names[i] + "' is not a foot of the robot");
    state_index_[i] = static_cast<int>(it - state_foot_names.begin());
  }
  n_stages_ = static_cast<int>(plan_.stages.size());
  reset();
}

void ContactTracker::reset() {
  const std::size_t nf = plan_.numFeet();
  stage_.assign(nf, 0);
  count_.assign(nf, 0);
  stage_steps_.assign(nf, 0);
  first_.assign(nf, 0);
  steps_since_progress_ = 0;
  out_ = TrackerOutput{};
  out_.error_B.assign(nf, Vec3::Zero());
  out_.satisfied.assign(nf, false);
  out_.in_contact.assign(nf, false);
  out_.counter.assign(nf, 0);
  out_.first_contact_time.assign(nf, -1.0);
  out_.foot_stage.assign(nf, 0);
  out_.target_W.assign(nf, Vec3::Zero());
  out_.duration.assign(nf, 0);
  out_.manipulation.assign(nf, false);
  out_.finished = n_stages_ == 0;
}

const FootTarget& ContactTracker::targetOf(std::size_t foot) const {
  // A finished foot keeps its last target: it should stay where the plan left it.
  const int s = std::min(stage_[foot], n_stages_ - 1);
  return plan_.stages[static_cast<std::size_t>(s)].feet[foot];
}

bool ContactTracker::isSatisfied(std::size_t foot, const Vec3& p_WF, bool contact) const {
  if (n_stages_ == 0) return false;
  const FootTarget& t = targetOf(foot);
  const bool inside = (p_WF - t.center_W).norm() <= t.radius;
  return inside && (contact || t.mode == ContactMode::Manipulation);
}

void ContactTracker::fill(const std::vector<Vec3>& p_WF, const std::vector<bool>& contact, const Vec3& p_WB,
                          const Quat& q_WB) {
  const std::size_t nf = plan_.numFeet();
  const Quat q_BW = q_WB.normalized().conjugate();
  int slowest = n_stages_;
  for (std::size_t i = 0; i < nf; ++i) slowest = std::min(slowest, stage_[i]);
  const bool all_same = std::all_of(stage_.begin(), stage_.end(), [&](int s) { return s == slowest; });
  const bool shared_now = slowest < n_stages_ && all_same && !plan_.stages[static_cast<std::size_t>(slowest)].independent;
  const int shared_count = *std::min_element(count_.begin(), count_.end());
  for (std::size_t i = 0; i < nf; ++i) {
    out_.in_contact[i] = contact[i];
    out_.satisfied[i] = isSatisfied(i, p_WF[i], contact[i]);
    out_.foot_stage[i] = std::min(stage_[i], std::max(0, n_stages_ - 1));
    if (n_stages_ > 0) {
      const FootTarget& t = targetOf(i);
      out_.target_W[i] = t.center_W;
      out_.error_B[i] = q_BW * (t.center_W - p_WF[i]);
      out_.duration[i] = t.duration;
      out_.manipulation[i] = t.mode == ContactMode::Manipulation;
    }
    out_.counter[i] = shared_now ? shared_count : count_[i];
    out_.first_contact_time[i] = first_[i] > 0 ? first_[i] * dt_ : -1.0;
  }
  out_.stages_completed = slowest;
  out_.stage = std::min(slowest, std::max(0, n_stages_ - 1));
  out_.finished = slowest >= n_stages_;
  out_.time_in_stage = steps_since_progress_ * dt_;
  (void)p_WB;  // the base position is not needed: errors are offsets, only the rotation matters
}

const TrackerOutput& ContactTracker::observe(const std::vector<Vec3>& p_WF, const std::vector<bool>& contact,
                                             const Vec3& p_WB, const Quat& q_WB) {
  const std::size_t nf = plan_.numFeet();
  if (p_WF.size() != nf || contact.size() != nf)
    throw Error(fmt::format("contact tracker: got {} foot positions and {} contact flags for {} feet", p_WF.size(),
                            contact.size(), nf));
  fill(p_WF, contact, p_WB, q_WB);
  return out_;
}

const TrackerOutput& ContactTracker::update(const std::vector<Vec3>& p_WF, const std::vector<bool>& contact,
                                            const Vec3& p_WB, const Quat& q_WB) {
  const std::size_t nf = plan_.numFeet();
  if (p_WF.size() != nf || contact.size() != nf)
    throw Error(fmt::format("contact tracker: got {} foot positions and {} contact flags for {} feet", p_WF.size(),
                            contact.size(), nf));
  ++out_.steps;
  ++steps_since_progress_;
  out_.progressed = false;

  // 1. Count, per foot, against the targets in force during this step.
  for (std::size_t i = 0; i < nf; ++i) {
    if (stage_[i] >= n_stages_) continue;
    ++stage_steps_[i];
    if (isSatisfied(i, p_WF[i], contact[i])) {
      ++count_[i];
      if (first_[i] == 0) first_[i] = stage_steps_[i];
    } else {
      count_[i] = 0;
    }
  }
  auto advance = [&](std::size_t i) {
    ++stage_[i];
    count_[i] = 0;
    stage_steps_[i] = 0;
    first_[i] = 0;
    out_.progressed = true;
  };
  // 2. Independent stages: each foot on its own.
  for (std::size_t i = 0; i < nf; ++i) {
    const int s = stage_[i];
    if (s < n_stages_ && plan_.stages[static_cast<std::size_t>(s)].independent &&
        count_[i] >= targetOf(i).duration)
      advance(i);
  }
  // 3. A shared stage: every foot there, every foot satisfied for its duration.
  const int s = stage_[0];
  if (s < n_stages_ && !plan_.stages[static_cast<std::size_t>(s)].independent) {
    bool all = true;
    for (std::size_t i = 0; i < nf && all; ++i) all = stage_[i] == s && count_[i] >= targetOf(i).duration;
    if (all)
      for (std::size_t i = 0; i < nf; ++i) advance(i);
  }
  if (out_.progressed) steps_since_progress_ = 0;
  fill(p_WF, contact, p_WB, q_WB);
  return out_;
}

void ContactTracker::gather(const robot::RobotState& state) {
  const std::size_t nf = plan_.numFeet();
  tmp_p_.resize(nf);
  tmp_c_.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    const auto k = static_cast<std::size_t>(state_index_[i]);
    if (k >= state.feet.size())
      throw Error(fmt::format("contact tracker: the robot state has {} feet, the plan needs foot '{}'",
                              state.feet.size(), plan_.foot_names[i]));
    tmp_p_[i] = state.feet[k].p_W;
    tmp_c_[i] = state.feet[k].contact;
  }
}

const TrackerOutput& ContactTracker::update(const robot::RobotState& state) {
  gather(state);
  return update(tmp_p_, tmp_c_, state.p_WB, state.q_WB);
}

const TrackerOutput& ContactTracker::observe(const robot::RobotState& state) {
  gather(state);
  return observe(tmp_p_, tmp_c_, state.p_WB, state.q_WB);
}

}  // namespace gecco::plan
