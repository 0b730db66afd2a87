#pragma once
// The reference controllers behind the Policy interface, as policy kinds "contact_ref" (the
// shipped contact reference, policies/contact_ref.yaml), "contact_ref_stairs" (its stairs
// variant, policies/contact_ref_stairs.yaml) and "velocity_ref" (policies/velocity_ref.yaml).
//
// They read nothing but the observation row a checkpoint would get, decoded back to raw values
// through the policy's layout (raw = value / scale + offset; a clip that binds loses information,
// as it would for a network), and answer through the inverse of the policy's action map, so the
// runner treats them exactly like a checkpoint. Kinematics come from the loaded robot, the control
// period and gravity from the run (LoadedPolicy::run). Each environment slot keeps its own
// controller state: reset() clears the given slots, setNumEnvs() sizes them (isRecurrent()).
#include <functional>
#include <memory>
#include <string>

#include "gecco/policy/policy.hpp"
#include "gecco/policy/reference/contact_ref.hpp"
#include "gecco/policy/reference/velocity_ref.hpp"

namespace gecco::policy::reference {

/// Adds the three kinds through `add` (the policy registry calls this once).
void addReferenceKinds(const std::function<void(const std::string&, PolicyFactory)>& add);

/// Factories (also usable directly, e.g. by tests). Throw gecco::Error / ConfigError for a layout
/// that lacks a term the controller needs, bad params, or a load without run settings.
std::unique_ptr<Policy> makeContactRefPolicy(const robot::Robot& robot, const LoadedPolicy& loaded);
std::unique_ptr<Policy> makeContactRefStairsPolicy(const robot::Robot& robot, const LoadedPolicy& loaded);
std::unique_ptr<Policy> makeVelocityRefPolicy(const robot::Robot& robot, const LoadedPolicy& loaded);

/// The parameters a factory gives its controllers on `robot`: the sizes the policy file leaves out
/// are the design robot's times legScale, the body height robot.yaml's nominal height less the foot
/// radius, the feedforward stiffness the actuator's kp, then the file's `params:` as given.
ContactRefParams contactRefParams(const robot::Robot& robot, const LoadedPolicy& loaded);
VelocityRefParams velocityRefParams(const robot::Robot& robot, const LoadedPolicy& loaded);

}  // namespace gecco::policy::reference
