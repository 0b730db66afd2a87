#pragma once
// `policy check`: one observation through a loaded policy (its callers give the reset observation
// that `policy contract` lists, eval::resetObservation), and the observation / action pairs of a
// reference_io.json (written by the trainer) through the network, compared with the actions the
// trainer recorded. The CLI and the Python module print or return it.
#include <filesystem>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/policy/policy.hpp"

namespace gecco::policy {

struct ReferenceCase {
  std::string name;
  double max_abs_diff = 0.0;  ///< max over the actions of |network - recorded|
};

struct PolicyCheck {
  VecX observation;       ///< the observation given to checkPolicy, layout order
  VecX action;            ///< the policy's answer to it (checkpoint order)
  VecX q_des;             ///< its joint targets (robot order)
  bool action_finite = true;
  std::filesystem::path reference;  ///< the reference_io.json compared (empty: none found or given)
  std::vector<ReferenceCase> cases;
  double worst = 0.0;     ///< the largest max_abs_diff
  double tolerance = 0.0;
  /// A finite action, and every case within the tolerance (no reference: the action alone).
  bool ok() const { return action_finite && worst <= tolerance; }
};

/// Runs the check on `observation` (layout order). `reference` empty: the reference_io.json beside
/// the checkpoint, when there is one. Throws gecco::Error naming the file for a reference that does
/// not parse or whose sizes are not the policy's. The policy must be freshly loaded (a recurrent
/// one keeps its state).
PolicyCheck checkPolicy(LoadedPolicy& policy, const VecX& observation, const std::filesystem::path& reference,
                        double tolerance);

}  // namespace gecco::policy
