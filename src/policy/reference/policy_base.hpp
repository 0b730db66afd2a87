#pragma once
// Private to src/policy/reference: what every reference controller's Policy wrapper shares. A
// controller reads the observation row a checkpoint would get, decoded back to raw values by term
// name, and answers through the inverse of the policy file's action map, so the runner treats it
// exactly like a checkpoint.
#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/error.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/policy/reference/leg_kinematics.hpp"
#include "gecco/robot/model.hpp"

namespace gecco::policy::reference {


// Reads terms of an observation row back to raw values by name.
class ObservationDecoder {
 public:
  ObservationDecoder(const ObservationLayout& layout) : layout_(layout) {
    for (std::size_t i = 0; i < layout.terms.size(); ++i)
      index_.emplace(layout.terms[i].name, static_cast<int>(i));
  }
  bool has(const std::string& name) const { return index_.count(name) > 0; }
  void require(const std::string& name, const std::string& who) const {
    if (!has(name))
      throw Error(who + ": observation layout '" + layout_.name + "' (" + layout_.file.string() +
                  ") has no term '" + name + "', which the controller needs");
  }
  /// Raw values of term `name` from row `row` of `obs`; zeros when the layout lacks it.
  VecX read(const MatX& obs, Eigen::Index row, const std::string& name, int size) const {
    const auto it = index_.find(name);
    if (it == index_.end()) return VecX::Zero(size);
    const TermSpec& t = layout_.terms[it->second];
    const int off = layout_.offsetOf(it->second);
    VecX out(t.size);
    for (int k = 0; k < t.size; ++k)
      out[k] = (t.scale[k] != 0.0 ? obs(row, off + k) / t.scale[k] : 0.0) + t.offset[k];
    return out;
  }

 private:
  ObservationLayout layout_;
  std::map<std::string, int> index_;
};

// The parts of a policy file both controllers share: joint map, action map inverse, kinematics.
struct Common {
  std::shared_ptr<const QuadrupedKinematics> kin;
  std::vector<int> ckpt_to_robot;  // checkpoint joint i -> robot index
  VecX scale, offset;              // checkpoint order
  std::optional<std::pair<double, double>> clip;
  int num_joints = 0;
  int num_feet = 0;
  double actuator_kp = 0.0;        // 0 when the actuator is not a PD law (lstm)

  Common(const PolicySpec& spec, const robot::RobotConfig& robot, const std::string& who) {
    robot::UrdfOptions uo;
    uo.package_paths = robot.package_paths;
    uo.load_meshes = false;
    const robot::RobotModel model = robot::loadUrdf(robot.urdf, uo);
    kin = std::make_shared<QuadrupedKinematics>(model, robot);
    num_joints = static_cast<int>(robot.joint_order.size());
    num_feet = static_cast<int>(robot.feet.size());
    if (spec.joint_order.empty()) {
      for (int i = 0; i < num_joints; ++i) ckpt_to_robot.push_back(i);
    } else {
      ckpt_to_robot = mapByName(spec.joint_order, robot.joint_order, spec.file.string() + ": joint_order");
    }
    scale.resize(num_joints);
    offset.resize(num_joints);
    if (spec.action.scale.size() != 1 && static_cast<int>(spec.action.scale.size()) != num_joints)
      throw Error(spec.file.string() + ": action.scale has " + std::to_string(spec.action.scale.size()) +
                  " values for " + std::to_string(num_joints) + " joints");
    for (int i = 0; i < num_joints; ++i) {
      scale[i] = spec.action.scale.size() == 1 ? spec.action.scale[0] : spec.action.scale[i];
      if (scale[i] == 0.0) throw Error(spec.file.string() + ": " + who + " needs a non-zero action.scale");
      if (spec.action.offset_is_default_pose) {
        offset[i] = robot.default_joint_pos[ckpt_to_robot[i]];
      } else {
        if (static_cast<int>(spec.action.offset.size()) != num_joints)
          throw Error(spec.file.string() + ": action.offset has " +
                      std::to_string(spec.action.offset.size()) + " values for " +
                      std::to_string(num_joints) + " joints");
        offset[i] = spec.action.offset[i];
      }
    }
    clip = spec.action.clip;
    // The feedforward divides torques by the actuator's stiffness: the policy file's actuator
    // overrides robot.yaml's.
    std::string type = robot.actuator.type;
    double kp = robot.actuator.kp;
    if (spec.actuator_node) {
      if (spec.actuator_node->has("type")) type = spec.actuator_node->getString("type");
      kp = spec.actuator_node->getDouble("kp", kp, 0.0);
    }
    actuator_kp = (type == "pd" || type == "dc_motor") ? kp : 0.0;
  }

  // Robot-order q from a checkpoint-order joint_pos_rel term.
  VecX robotJoints(const VecX& ckpt, bool relative) const {
    VecX q(num_joints);
    for (int i = 0; i < num_joints; ++i) {
      const int r = ckpt_to_robot[i];
      q[r] = ckpt[i] + (relative ? kin->defaultJointPos()[r] : 0.0);
    }
    return q;
  }

  void toActions(const VecX& q_des, Eigen::Index row, MatX& actions) const {
    for (int i = 0; i < num_joints; ++i) {
      double a = (q_des[ckpt_to_robot[i]] - offset[i]) / scale[i];
      if (clip) a = std::clamp(a, clip->first, clip->second);
      actions(row, i) = a;
    }
  }
};

inline std::vector<bool> flags(const VecX& v) {
  std::vector<bool> out(v.size());
  for (int i = 0; i < v.size(); ++i) out[i] = v[i] > 0.5;
  return out;
}
inline std::vector<Vec3> vec3s(const VecX& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = v.segment<3>(3 * i);
  return out;
}

template <class Controller, class Params>
class ReferencePolicyBase : public Policy {
 public:
  ReferencePolicyBase(std::shared_ptr<const Common> common, ObservationDecoder decoder, Params params,
                      int input_size)
      : common_(std::move(common)), decoder_(std::move(decoder)), params_(params),
        input_size_(input_size) {}
  int inputSize() const override { return input_size_; }
  int outputSize() const override { return common_->num_joints; }
  int maxBatch() const override { return 1 << 20; }
  void setNumEnvs(int num_envs) override {
    num_envs = std::max(num_envs, 0);
    while (static_cast<int>(envs_.size()) < num_envs) envs_.emplace_back(*common_->kin, params_);
    if (static_cast<int>(envs_.size()) > num_envs) envs_.erase(envs_.begin() + num_envs, envs_.end());
  }
  void reset(const std::vector<int>& env_ids) override {
    for (int id : env_ids) {
      if (id >= static_cast<int>(envs_.size())) setNumEnvs(id + 1);
      envs_[id].reset();
    }
  }
  bool isRecurrent() const override { return true; }

 protected:
  Controller& env(Eigen::Index row) {
    if (row >= static_cast<Eigen::Index>(envs_.size())) setNumEnvs(static_cast<int>(row) + 1);
    return envs_[row];
  }
  std::shared_ptr<const Common> common_;
  ObservationDecoder decoder_;
  Params params_;
  int input_size_;
  std::vector<Controller> envs_;
};

}  // namespace gecco::policy::reference
