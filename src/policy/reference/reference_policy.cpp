#include "gecco/policy/reference/reference_policy.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "gecco/core/error.hpp"
#include "gecco/policy/reference/contact_ref.hpp"
#include "gecco/policy/reference/velocity_ref.hpp"

namespace gecco::policy::reference {
namespace {

// Reads terms of an observation row back to raw values by name.
class ObservationDecoder {
 public:
  ObservationDecoder(const ObservationLayout& layout, const std::string& who) : layout_(layout), who_(who) {
    for (std::size_t i = 0; i < layout.terms.size(); ++i) index_.emplace(layout.terms[i].name, static_cast<int>(i));
  }
  void require(std::initializer_list<const char*> names) const {
    for (const char* name : names)
      if (!index_.count(name))
        throw Error(who_ + ": observation layout '" + layout_.name + "' (" + layout_.file.string() +
                    ") has no term '" + name + "', which the controller needs");
  }
  /// Raw values of term `name` from row `row` of `obs`; zeros when the layout lacks it.
  VecX read(const MatX& obs, Eigen::Index row, const std::string& name, int size) const {
    const auto it = index_.find(name);
    if (it == index_.end()) return VecX::Zero(size);
    const TermSpec& t = layout_.terms[it->second];
    const int off = layout_.offsetOf(it->second);
    VecX out(t.size);
    for (int k = 0; k < t.size; ++k) out[k] = (t.scale[k] != 0.0 ? obs(row, off + k) / t.scale[k] : 0.0) + t.offset[k];
    return out;
  }

 private:
  ObservationLayout layout_;
  std::string who_;
  std::map<std::string, int> index_;
};

std::vector<bool> flags(const VecX& v) {
  std::vector<bool> out(v.size());
  for (int i = 0; i < v.size(); ++i) out[i] = v[i] > 0.5;
  return out;
}
std::vector<Vec3> vec3s(const VecX& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = v.segment<3>(3 * i);
  return out;
}

// What every environment slot of one policy shares: built once at load time.
struct Shared {
  std::shared_ptr<const QuadrupedKinematics> kin;
  ActionMap map;
  std::vector<int> ckpt_to_robot;
  ObservationDecoder decoder;
  ControlTiming timing;
  int input_size = 0;
  std::string description;

  // Robot-order joints from a checkpoint-order term (relative: plus the default pose).
  VecX robotJoints(const VecX& ckpt, bool relative) const {
    VecX q(ckpt.size());
    for (int i = 0; i < ckpt.size(); ++i) {
      const int r = ckpt_to_robot[i];
      q[r] = ckpt[i] + (relative ? kin->defaultJointPos()[r] : 0.0);
    }
    return q;
  }
  void decode(const MatX& obs, Eigen::Index r, ReferenceInput* in) const {
    const int nj = kin->numJoints(), nf = kin->numLegs();
    in->v_B = decoder.read(obs, r, "base_lin_vel", 3);
    in->w_B = decoder.read(obs, r, "base_ang_vel", 3);
    in->g_B = decoder.read(obs, r, "projected_gravity", 3);
    in->contact = flags(decoder.read(obs, r, "foot_contact", nf));
    in->satisfied = flags(decoder.read(obs, r, "contact_satisfied", nf));
    in->foot_B = vec3s(decoder.read(obs, r, "foot_pos_base", 3 * nf));
    in->error_B = vec3s(decoder.read(obs, r, "contact_command_error_base", 3 * nf));
    const VecX c = decoder.read(obs, r, "velocity_commands", 3);
    in->command = plan::VelocityCommand{c[0], c[1], c[2]};
    in->q = robotJoints(decoder.read(obs, r, "joint_pos_rel", nj), true);
    in->qd = robotJoints(decoder.read(obs, r, "joint_vel", nj), false);
  }
};

// One Policy for every reference controller: decode each row, step that row's controller, answer
// through the action map's inverse.
template <class Controller, class Params>
class ReferencePolicy final : public Policy {
 public:
  ReferencePolicy(std::shared_ptr<const Shared> shared, Params params)
      : shared_(std::move(shared)), params_(params) {}
  int inputSize() const override { return shared_->input_size; }
  int outputSize() const override { return shared_->kin->numJoints(); }
  int maxBatch() const override { return 1 << 20; }
  void setNumEnvs(int num_envs) override {
    num_envs = std::max(num_envs, 0);
    while (static_cast<int>(envs_.size()) < num_envs) envs_.emplace_back(*shared_->kin, params_, shared_->timing);
    if (static_cast<int>(envs_.size()) > num_envs) envs_.erase(envs_.begin() + num_envs, envs_.end());
  }
  void reset(const std::vector<int>& env_ids) override {
    for (int id : env_ids) {
      if (id >= static_cast<int>(envs_.size())) setNumEnvs(id + 1);
      envs_[id].reset();
    }
  }
  bool isRecurrent() const override { return true; }
  void act(const MatX& obs, MatX& actions) override {
    const int nj = shared_->kin->numJoints();
    actions.resize(obs.rows(), nj);
    ReferenceInput in;
    VecX a(nj);
    for (Eigen::Index r = 0; r < obs.rows(); ++r) {
      shared_->decode(obs, r, &in);
      if (r >= static_cast<Eigen::Index>(envs_.size())) setNumEnvs(static_cast<int>(r) + 1);
      shared_->map.invert(envs_[r].step(in), a);
      actions.row(r) = a.transpose();
    }
  }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<ReferencePolicy>(shared_, params_); }
  std::string describe() const override { return shared_->description; }

 private:
  std::shared_ptr<const Shared> shared_;
  Params params_;
  std::vector<Controller> envs_;
};

std::shared_ptr<const Shared> makeShared(const robot::Robot& robot, const LoadedPolicy& lp, const std::string& kind,
                                         const std::string& description, std::initializer_list<const char*> terms) {
  const PolicySpec& spec = lp.spec;
  const std::string who = kind + " (" + spec.file.string() + ")";
  if (!lp.run)
    throw Error(who + ": a reference controller needs the run's policy period and gravity (LoadOptions::run)");
  for (int i = 0; i < lp.action_map.size(); ++i)
    if (lp.action_map.scale()[i] == 0.0) throw Error(spec.file.string() + ": " + who + " needs a non-zero action.scale");
  ObservationDecoder decoder(spec.layout, who);
  decoder.require(terms);
  auto kin = std::make_shared<const QuadrupedKinematics>(robot.model, robot.config);
  char sizes[160];
  std::snprintf(sizes, sizeof sizes, "; sizes x %.4f of the design's (leg %.4f m over ANYmal C's %.4f m)",
                legScale(*kin), kin->meanLegLength(), kDesignLegLength);
  return std::make_shared<const Shared>(Shared{kin, lp.action_map, lp.action_map.checkpointToRobot(), decoder,
                                               ControlTiming{lp.run->control_dt, lp.run->gravity},
                                               spec.layout.size(), description + sizes});
}

// The feedforward divides torques by the actuator's stiffness (0 for a non-PD actuator: none).
double feedforwardStiffness(const LoadedPolicy& lp) {
  return (lp.actuator.type == "pd" || lp.actuator.type == "dc_motor") ? lp.actuator.kp : 0.0;
}

template <class P>
P robotParams(const robot::Robot& robot, const LoadedPolicy& lp, const std::vector<Param<P>>& table) {
  // Sizes the policy file leaves out follow the robot's legs; one it gives is in this robot's metres.
  P p = scaleLengths(P{}, table, legScale(QuadrupedKinematics(robot.model, robot.config)));
  p.feedforward_stiffness = feedforwardStiffness(lp);
  p.base_height = robot.config.nominal_base_height - robot.config.feet.front().radius;
  if (lp.spec.params) p = readParams(*lp.spec.params, table, p);
  return p;
}

constexpr std::initializer_list<const char*> kContactTerms = {
    "projected_gravity", "base_lin_vel", "foot_contact", "foot_pos_base", "contact_command_error_base",
    "contact_satisfied", "joint_pos_rel"};

}  // namespace

ContactRefParams contactRefParams(const robot::Robot& robot, const LoadedPolicy& lp) {
  return robotParams(robot, lp, contactRefParamTable());
}
VelocityRefParams velocityRefParams(const robot::Robot& robot, const LoadedPolicy& lp) {
  return robotParams(robot, lp, velocityRefParamTable());
}

std::unique_ptr<Policy> makeContactRefPolicy(const robot::Robot& robot, const LoadedPolicy& lp) {
  auto shared = makeShared(robot, lp, "contact_ref", "contact_ref (model-based trot steered by the contact plan)",
                           kContactTerms);
  return std::make_unique<ReferencePolicy<ContactRefController, ContactRefParams>>(
      shared, contactRefParams(robot, lp));
}

std::unique_ptr<Policy> makeContactRefStairsPolicy(const robot::Robot& robot, const LoadedPolicy& lp) {
  auto shared = makeShared(robot, lp, "contact_ref_stairs",
                           "contact_ref_stairs (contact_ref with the body placed for the legs' reach on flights)",
                           kContactTerms);
  return std::make_unique<ReferencePolicy<ContactRefStairsController, ContactRefParams>>(
      shared, contactRefParams(robot, lp));
}

std::unique_ptr<Policy> makeVelocityRefPolicy(const robot::Robot& robot, const LoadedPolicy& lp) {
  const VelocityRefParams p = velocityRefParams(robot, lp);
  auto shared = makeShared(robot, lp, "velocity_ref",
                           "velocity_ref (blind Raibert trot), swing " + std::to_string(p.swing_time) + " s",
                           {"projected_gravity", "velocity_commands", "joint_pos_rel", "base_lin_vel"});
  return std::make_unique<ReferencePolicy<VelocityRefController, VelocityRefParams>>(shared, p);
}

void addReferenceKinds(const std::function<void(const std::string&, PolicyFactory)>& add) {
  add("contact_ref", makeContactRefPolicy);
  add("contact_ref_stairs", makeContactRefStairsPolicy);
  add("velocity_ref", makeVelocityRefPolicy);
}

}  // namespace gecco::policy::reference
