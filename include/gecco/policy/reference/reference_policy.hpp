#pragma once
// The reference controllers behind the Policy interface, as policy kinds "contact_trot" (the
// shipped contact reference, policies/contact_ref.yaml), "velocity_ref" (policies/velocity_ref.yaml)
// and "contact_crawl" (the experimental single-step tracker, policies/contact_crawl.yaml).
//
// They read nothing but the observation row a checkpoint would get: the layout's terms are decoded
// back to raw values (raw = value / scale + offset, the inverse of the layout's processing; a clip
// that binds loses information, as it would for a network), and their joint targets are returned
// as raw actions through the inverse of the policy file's action map (a = (q_des - offset) / scale,
// checkpoint joint order), so the runner applies the same map as for a checkpoint.
// Each environment slot keeps its own controller state (phases, lift-off points): reset() clears
// the given slots, setNumEnvs() sizes them; isRecurrent() is true for that reason.
#include <functional>
#include <memory>
#include <string>

#include "gecco/policy/policy.hpp"

namespace gecco::policy::reference {

/// Adds "contact_trot", "velocity_ref" and "contact_crawl" through `add` (the policy registry calls this once).
void addReferenceKinds(const std::function<void(const std::string&, PolicyFactory)>& add);

/// Factories (also usable directly, e.g. by tests). Throw gecco::Error / ConfigError for a layout
/// that lacks a term the controller needs, or bad params.
std::unique_ptr<Policy> makeContactRefPolicy(const PolicySpec& spec, const robot::RobotConfig& robot);
std::unique_ptr<Policy> makeVelocityRefPolicy(const PolicySpec& spec, const robot::RobotConfig& robot);

}  // namespace gecco::policy::reference
