#include "gecco/policy/action_map.hpp"

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"

namespace gecco::policy {

ActionMap::ActionMap(VecX scale, VecX offset, std::vector<int> checkpoint_to_robot, double clip_lo,
                     double clip_hi)
    : scale_(std::move(scale)),
      offset_(std::move(offset)),
      ckpt_to_robot_(std::move(checkpoint_to_robot)),
      clip_lo_(clip_lo),
      clip_hi_(clip_hi) {
  const int n = static_cast<int>(scale_.size());
  if (offset_.size() != n)
    throw Error("action map: scale has " + std::to_string(n) + " values but offset has " +
                std::to_string(offset_.size()));
  if (ckpt_to_robot_.empty()) {
    ckpt_to_robot_.resize(n);
    for (int i = 0; i < n; ++i) ckpt_to_robot_[i] = i;
  }
  if (static_cast<int>(ckpt_to_robot_.size()) != n)
    throw Error("action map: " + std::to_string(n) + " actions but the joint map has " +
                std::to_string(ckpt_to_robot_.size()) + " joints");
  std::vector<bool> seen(n, false);
  for (int r : ckpt_to_robot_) {
    if (r < 0 || r >= n || seen[r]) throw Error("action map: the joint map is not a permutation");
    seen[r] = true;
  }
  if (!(clip_lo_ <= clip_hi_)) throw Error("action map: clip lower bound exceeds the upper bound");
}

void ActionMap::invert(const Eigen::Ref<const VecX>& q_des, Eigen::Ref<VecX> action) const {
  const int n = size();
  if (action.size() != n || q_des.size() != n)
    throw Error("action map: expected " + std::to_string(n) + " joint targets, got " + std::to_string(q_des.size()));
  for (int i = 0; i < n; ++i) action[i] = (q_des[ckpt_to_robot_[i]] - offset_[i]) / scale_[i];
  clip(action);
}

bool ActionMap::hasClip() const { return std::isfinite(clip_lo_) || std::isfinite(clip_hi_); }

void ActionMap::clip(Eigen::Ref<VecX> action) const {
  if (!hasClip()) return;
  // std::clamp would turn NaN into a bound on some platforms' orderings; keep NaN visible so the
  // runner can end the trial as invalid_action.
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    double& a = action[i];
    if (a < clip_lo_) a = clip_lo_;
    else if (a > clip_hi_) a = clip_hi_;
  }
}

void ActionMap::apply(const Eigen::Ref<const VecX>& action, Eigen::Ref<VecX> q_des) const {
  const int n = size();
  if (action.size() != n || q_des.size() != n)
    throw Error("action map: expected " + std::to_string(n) + " actions, got " +
                std::to_string(action.size()));
  for (int i = 0; i < n; ++i) {
    double a = action[i];
    if (a < clip_lo_) a = clip_lo_;
    else if (a > clip_hi_) a = clip_hi_;
    q_des[ckpt_to_robot_[i]] = offset_[i] + scale_[i] * a;
  }
}

bool allFinite(const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& row) {
  for (Eigen::Index i = 0; i < row.size(); ++i)
    if (!std::isfinite(row[i])) return false;
  return true;
}

std::vector<bool> finiteRows(const MatX& actions) {
  std::vector<bool> out(static_cast<std::size_t>(actions.rows()));
  for (Eigen::Index r = 0; r < actions.rows(); ++r) out[r] = allFinite(actions.row(r));
  return out;
}

std::vector<int> mapByName(const std::vector<std::string>& names,
                           const std::vector<std::string>& reference, const std::string& what) {
  std::vector<int> out(names.size(), -1);
  std::vector<bool> used(reference.size(), false);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = std::find(reference.begin(), reference.end(), names[i]);
    if (it == reference.end()) {
      std::string list;
      for (const auto& r : reference) list += (list.empty() ? "" : ", ") + r;
      throw Error(what + ": unknown joint '" + names[i] + "' (the robot has: " + list + ")");
    }
    const auto j = static_cast<std::size_t>(it - reference.begin());
    if (used[j]) throw Error(what + ": joint '" + names[i] + "' is listed twice");
    used[j] = true;
    out[i] = static_cast<int>(j);
  }
  for (std::size_t j = 0; j < reference.size(); ++j)
    if (!used[j]) throw Error(what + ": joint '" + reference[j] + "' of the robot is missing");
  return out;
}

}  // namespace gecco::policy
