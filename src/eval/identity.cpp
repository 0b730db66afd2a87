#include "gecco/eval/identity.hpp"

#include <algorithm>

#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"

namespace fs = std::filesystem;

namespace gecco::eval {

std::vector<policy::PolicyIdentity> suiteIdentities(const Suite& suite) {
  std::vector<policy::PolicyIdentity> out;
  for (const auto& p : suite.policies) out.push_back(policy::identify(p.name, policy::loadPolicySpec(p.file)));
  return out;
}

std::vector<policy::PolicyIdentity> reportTimeIdentities(const RunHeader& h, const fs::path& suite_file,
                                                         std::string* problem) {
  *problem = "";
  std::error_code ec;
  if (!fs::is_regular_file(suite_file, ec)) {
    *problem = "no suite file '" + suite_file.string() + "' to compute them from (name it with --suite)";
    return {};
  }
  Suite s = loadSuite(suite_file);
  if (s.name != h.suite_name) {
    *problem = suite_file.string() + " is suite '" + s.name + "', the run is of suite '" + h.suite_name + "'";
    return {};
  }
  // The run may have narrowed the suite (--terrain, --policy NAME, --trials, --seeds): narrow the
  // file the same way before comparing digests.
  std::vector<SuiteTerrain> terrains;
  for (const auto& name : h.terrains) {
    auto it = std::find_if(s.terrains.begin(), s.terrains.end(), [&](const SuiteTerrain& t) { return t.name == name; });
    if (it != s.terrains.end()) {
      terrains.push_back(*it);
      continue;
    }
    // Added with --terrain NAME: the shipped terrain of that name (the digest below checks it).
    const fs::path tf = findProjectFile("terrains/" + name + ".yaml");
    if (!fs::is_regular_file(tf, ec)) {
      *problem = suite_file.string() + " has no terrain '" + name + "' the run has, nor terrains/" + name + ".yaml";
      return {};
    }
    terrains.push_back({name, tf.string()});
  }
  std::vector<SuitePolicy> policies;
  for (const auto& name : h.policies) {
    auto it = std::find_if(s.policies.begin(), s.policies.end(), [&](const SuitePolicy& p) { return p.name == name; });
    if (it != s.policies.end()) {
      policies.push_back(*it);
      continue;
    }
    // Added with --policy NAME=policies/NAME.yaml: the shipped file of that name (checked by the digest).
    const fs::path f = findProjectFile("policies/" + name + ".yaml");
    if (!fs::is_regular_file(f, ec)) {
      *problem = suite_file.string() + " has no policy '" + name + "' the run has, nor policies/" + name + ".yaml";
      return {};
    }
    policies.push_back({name, f});
  }
  s.terrains = terrains;
  s.policies = policies;
  if (h.seeds > 0) s.num_seeds = static_cast<int>(h.seeds);
  if (h.trials > 0) s.trials_per_seed = static_cast<int>(h.trials);
  if (s.digest() != h.suite_digest) {
    *problem = suite_file.string() + " (narrowed to the run's terrains, policies and counts) has suite digest " +
               s.digest() + ", the run has " + h.suite_digest +
               ": its settings, robot, terrain or policy files changed since the run";
    return {};
  }
  auto ids = suiteIdentities(s);
  for (auto& id : ids) id.recorded = "report";
  return ids;
}

}  // namespace gecco::eval
