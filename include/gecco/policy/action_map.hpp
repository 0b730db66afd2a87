#pragma once
// ActionMap: from a network's raw action (checkpoint joint order) to joint position targets
// (robot policy order):  q_des[robot(i)] = offset[i] + scale[i] * clip(a[i], clip_lo, clip_hi).
// IsaacLab's JointPositionAction: scale 0.5, offset = the default pose, no clip. The clip acts on
// the raw action, like rsl_rl's clip_actions, so the clipped action is also what last_action
// observes next step.
#include <limits>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"

namespace gecco::policy {

class ActionMap {
 public:
  ActionMap() = default;
  /// `scale`, `offset` in checkpoint order; `checkpoint_to_robot[i]` = robot index of checkpoint
  /// joint i (empty = identity). Throws gecco::Error on size mismatches or a non-permutation.
  ActionMap(VecX scale, VecX offset, std::vector<int> checkpoint_to_robot = {},
            double clip_lo = -std::numeric_limits<double>::infinity(),
            double clip_hi = std::numeric_limits<double>::infinity());

  int size() const { return static_cast<int>(scale_.size()); }
  const VecX& scale() const { return scale_; }
  const VecX& offset() const { return offset_; }  ///< checkpoint order
  const std::vector<int>& checkpointToRobot() const { return ckpt_to_robot_; }
  bool hasClip() const;
  double clipLo() const { return clip_lo_; }
  double clipHi() const { return clip_hi_; }

  /// Clips a raw action in place (checkpoint order). No-op without a clip.
  void clip(Eigen::Ref<VecX> action) const;
  /// q_des (robot policy order, size()) from a raw action (checkpoint order); applies the clip.
  void apply(const Eigen::Ref<const VecX>& action, Eigen::Ref<VecX> q_des) const;
  /// The inverse: the raw action (checkpoint order) whose apply() gives `q_des` (robot policy
  /// order), clipped. For controllers that answer through a policy file's action map.
  void invert(const Eigen::Ref<const VecX>& q_des, Eigen::Ref<VecX> action) const;

 private:
  VecX scale_, offset_;
  std::vector<int> ckpt_to_robot_;
  double clip_lo_ = -std::numeric_limits<double>::infinity();
  double clip_hi_ = std::numeric_limits<double>::infinity();
};

/// True when every value is finite. The runner ends a trial "invalid_action" when its row is not.
bool allFinite(const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& row);
/// Per row of a B x m action matrix: true when that row is all finite.
std::vector<bool> finiteRows(const MatX& actions);

/// Maps names to indices: result[i] = index of `names[i]` in `reference`. Throws gecco::Error
/// naming `what` and the offending name for unknown names, duplicates or missing joints.
std::vector<int> mapByName(const std::vector<std::string>& names,
                           const std::vector<std::string>& reference, const std::string& what);

}  // namespace gecco::policy
