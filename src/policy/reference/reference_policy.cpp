#include "gecco/policy/reference/reference_policy.hpp"

#include <algorithm>
#include <map>

#include "gecco/core/error.hpp"
#include "gecco/policy/reference/contact_ref.hpp"
#include "gecco/policy/reference/contact_trot.hpp"
#include "gecco/policy/reference/velocity_ref.hpp"
#include "policy_base.hpp"
#include "gecco/robot/model.hpp"

namespace gecco::policy::reference {
namespace {
class ContactRefPolicy final : public ReferencePolicyBase<ContactRefController, ContactRefParams> {
 public:
  using ReferencePolicyBase::ReferencePolicyBase;
  void act(const MatX& obs, MatX& actions) override {
    const int nj = common_->num_joints, nf = common_->num_feet;
    actions.resize(obs.rows(), nj);
    ContactRefInput in;
    for (Eigen::Index r = 0; r < obs.rows(); ++r) {
      in.v_B = decoder_.read(obs, r, "base_lin_vel", 3);
      in.w_B = decoder_.read(obs, r, "base_ang_vel", 3);
      in.g_B = decoder_.read(obs, r, "projected_gravity", 3);
      in.contact = flags(decoder_.read(obs, r, "foot_contact", nf));
      in.foot_B = vec3s(decoder_.read(obs, r, "foot_pos_base", 3 * nf));
      in.error_B = vec3s(decoder_.read(obs, r, "contact_command_error_base", 3 * nf));
      in.satisfied = flags(decoder_.read(obs, r, "contact_satisfied", nf));
      in.q = common_->robotJoints(decoder_.read(obs, r, "joint_pos_rel", nj), true);
      in.qd = common_->robotJoints(decoder_.read(obs, r, "joint_vel", nj), false);
      common_->toActions(env(r).step(in), r, actions);
    }
  }
  std::unique_ptr<Policy> clone() const override {
    return std::make_unique<ContactRefPolicy>(common_, decoder_, params_, input_size_);
  }
  std::string describe() const override {
    return "contact_crawl (model-based single-step contact-plan tracker: swing trajectories, analytic leg IK, "
           "static-balance body shifts), feedforward stiffness " +
           std::to_string(params_.feedforward_stiffness);
  }
};

class VelocityRefPolicy final : public ReferencePolicyBase<VelocityRefController, VelocityRefParams> {
 public:
  using ReferencePolicyBase::ReferencePolicyBase;
  void act(const MatX& obs, MatX& actions) override {
    const int nj = common_->num_joints;
    actions.resize(obs.rows(), nj);
    VelocityRefInput in;
    for (Eigen::Index r = 0; r < obs.rows(); ++r) {
      in.v_B = decoder_.read(obs, r, "base_lin_vel", 3);
      in.w_B = decoder_.read(obs, r, "base_ang_vel", 3);
      in.g_B = decoder_.read(obs, r, "projected_gravity", 3);
      const VecX c = decoder_.read(obs, r, "velocity_commands", 3);
      in.command = plan::VelocityCommand{c[0], c[1], c[2]};
      in.q = common_->robotJoints(decoder_.read(obs, r, "joint_pos_rel", nj), true);
      in.qd = common_->robotJoints(decoder_.read(obs, r, "joint_vel", nj), false);
      common_->toActions(env(r).step(in), r, actions);
    }
  }
  std::unique_ptr<Policy> clone() const override {
    return std::make_unique<VelocityRefPolicy>(common_, decoder_, params_, input_size_);
  }
  std::string describe() const override {
    return "velocity_ref (blind Raibert trot), swing " + std::to_string(params_.swing_time) + " s";
  }
};

double paramDt(const PolicySpec& spec) {
  return spec.params && spec.params->has("dt") ? spec.params->getDouble("dt", 0.02, 1e-4, 1.0) : 0.02;
}

}  // namespace

std::unique_ptr<Policy> makeContactRefPolicy(const PolicySpec& spec, const robot::RobotConfig& robot) {
  const std::string who = "contact_crawl (" + spec.file.string() + ")";
  auto common = std::make_shared<const Common>(spec, robot, who);
  ObservationDecoder dec(spec.layout);
  for (const char* t : {"projected_gravity", "foot_contact", "foot_pos_base",
                        "contact_command_error_base", "contact_satisfied", "joint_pos_rel"})
    dec.require(t, who);
  ContactRefParams p;
  if (common->actuator_kp > 0) p.feedforward_stiffness = common->actuator_kp;
  p.base_height = robot.nominal_base_height - robot.feet.front().radius;
  p.dt = paramDt(spec);
  if (spec.params) p = parseContactRefParams(*spec.params, p);
  return std::make_unique<ContactRefPolicy>(common, dec, p, spec.layout.size());
}

std::unique_ptr<Policy> makeVelocityRefPolicy(const PolicySpec& spec, const robot::RobotConfig& robot) {
  const std::string who = "velocity_ref (" + spec.file.string() + ")";
  auto common = std::make_shared<const Common>(spec, robot, who);
  ObservationDecoder dec(spec.layout);
  for (const char* t : {"projected_gravity", "velocity_commands", "joint_pos_rel", "base_lin_vel"})
    dec.require(t, who);
  VelocityRefParams p;
  if (common->actuator_kp > 0) p.feedforward_stiffness = common->actuator_kp;
  p.base_height = robot.nominal_base_height - robot.feet.front().radius;
  p.dt = paramDt(spec);
  if (spec.params) p = parseVelocityRefParams(*spec.params, p);
  return std::make_unique<VelocityRefPolicy>(common, dec, p, spec.layout.size());
}

void addReferenceKinds(const std::function<void(const std::string&, PolicyFactory)>& add) {
  add("contact_crawl", makeContactRefPolicy);
  add("velocity_ref", makeVelocityRefPolicy);
  add("contact_trot", makeContactTrotPolicy);
}

}  // namespace gecco::policy::reference
