#include "gecco/eval/run_header.hpp"

#include "gecco/core/paths.hpp"
#include "gecco/eval/contract.hpp"

namespace gecco::eval {

RunHeader runHeader(const SuiteEnvironmentFactory& factory, const Shard& shard) {
  const Suite& suite = factory.suite();
  RunHeader header;
  header.suite_name = suite.name;
  header.suite_digest = suite.digest();
  header.revision = gitRevision();
  header.sim_params = factory.simParameters();
  for (const auto& c : suiteContracts(factory)) header.contracts.push_back(c.line());
  for (std::size_t i = 0; i < suite.policies.size(); ++i) {
    const SuitePolicy& sp = suite.policies[i];
    policy::PolicyIdentity id = policy::identify(sp.name, factory.policy(static_cast<int>(i)).spec);
    if (!sp.made_in_code.empty()) {
      // The file's checkpoint bytes did not make these actions; claiming them would let the gate
      // call a callable's run "the same checkpoint" as the network's.
      id.kind = sp.made_in_code;
      id.has_checkpoint = false;
      id.checkpoint.clear();
      id.checkpoint_bytes = 0;
      id.checkpoint_sha256.clear();
      id.producer.clear();
      id.producer_version.clear();
      id.metadata.clear();
    }
    header.identities.push_back(std::move(id));
  }
  header.robot = identifyRobot(factory.robot());
  header.shard = shard;
  for (const auto& t : suite.terrains) header.terrains.push_back(t.name);
  for (const auto& p : suite.policies) header.policies.push_back(p.name);
  header.seeds = static_cast<std::uint32_t>(suite.num_seeds);
  header.trials = static_cast<std::uint32_t>(suite.trials_per_seed);
  // Only with physics variants, so that every other header is as before.
  for (const auto& v : suite.variants) header.variants.push_back(v.name);
  if (!suite.variants.empty())
    header.reference_variant = suite.variants[static_cast<std::size_t>(suite.reference_variant)].name;
  header.variant_params = factory.variantParameters();
  // Only with perturbations (levels), so that every other header is as before.
  if (suite.perturbations.any()) header.perturbations = suite.perturbations.describe();
  header.levels = suite.levels;
  return header;
}

}  // namespace gecco::eval
