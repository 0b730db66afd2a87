#include "gecco/eval/identity.hpp"

#include <algorithm>
#include <optional>

#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/terrain/terrain.hpp"

namespace fs = std::filesystem;

namespace gecco::eval {

std::vector<policy::PolicyIdentity> suiteIdentities(const Suite& suite) {
  std::vector<policy::PolicyIdentity> out;
  for (const auto& p : suite.policies) out.push_back(policy::identify(p.name, policy::loadPolicySpec(p.file)));
  return out;
}

namespace {

// The suite of `suite_file` narrowed to the run's terrains, policies and counts, when that has the
// run's digest (so its robot.yaml and policy files are the bytes the run read); else none and
// `*problem` says why.
std::optional<Suite> narrowedSuite(const RunHeader& h, const fs::path& suite_file, std::string* problem) {
  *problem = "";
  std::error_code ec;
  if (!fs::is_regular_file(suite_file, ec)) {
    *problem = "no suite file '" + suite_file.string() + "' to compute them from (name it with --suite)";
    return std::nullopt;
  }
  Suite s = loadSuite(suite_file);
  if (s.name != h.suite_name) {
    *problem = suite_file.string() + " is suite '" + s.name + "', the run is of suite '" + h.suite_name + "'";
    return std::nullopt;
  }
  // The run may have narrowed the suite (--terrain, --policy NAME, --trials, --seeds): narrow the
  // file the same way before comparing digests.
  // Each name of the run from the suite file, or else the shipped file of that name (added with
  // --terrain NAME or --policy NAME=policies/NAME.yaml; the digest below checks it). A terrain name
  // is looked up as every terrain name is (terrain::findTerrainFile).
  auto narrow = [&](auto& entries, const std::vector<std::string>& names, const char* what, auto shipped) {
    std::remove_reference_t<decltype(entries)> out;
    for (const auto& name : names) {
      auto it = std::find_if(entries.begin(), entries.end(), [&](const auto& e) { return e.name == name; });
      if (it != entries.end()) {
        out.push_back(*it);
        continue;
      }
      std::string missing;
      const fs::path f = shipped(name, &missing);
      if (f.empty()) {
        *problem = suite_file.string() + " has no " + what + " '" + name + "' the run has, and " + missing;
        return false;
      }
      out.push_back({name, f});
    }
    entries = std::move(out);
    return true;
  };
  auto shippedTerrain = [](const std::string& name, std::string* missing) {
    try {
      return terrain::findTerrainFile(name);
    } catch (const Error& e) {
      *missing = e.what();
      return fs::path();
    }
  };
  auto shippedPolicy = [&](const std::string& name, std::string* missing) {
    const fs::path f = findProjectFile("policies/" + name + ".yaml");
    if (fs::is_regular_file(f, ec)) return f;
    *missing = "there is no policies/" + name + ".yaml";
    return fs::path();
  };
  if (!narrow(s.terrains, h.terrains, "terrain", shippedTerrain) || !narrow(s.policies, h.policies, "policy", shippedPolicy))
    return std::nullopt;
  if (h.seeds > 0) s.num_seeds = static_cast<int>(h.seeds);
  if (h.trials > 0) s.trials_per_seed = static_cast<int>(h.trials);
  if (s.digest() != h.suite_digest) {
    *problem = suite_file.string() + " (narrowed to the run's terrains, policies and counts) has suite digest " +
               s.digest() + ", the run has " + h.suite_digest +
               ": its settings, robot, terrain or policy files changed since the run";
    return std::nullopt;
  }
  return s;
}

}  // namespace

std::vector<policy::PolicyIdentity> reportTimeIdentities(const RunHeader& h, const fs::path& suite_file,
                                                         std::string* problem) {
  const std::optional<Suite> s = narrowedSuite(h, suite_file, problem);
  if (!s) return {};
  auto ids = suiteIdentities(*s);
  for (auto& id : ids) id.recorded = policy::IdentitySource::Report;
  return ids;
}

RobotIdentity reportTimeRobot(const RunHeader& h, const fs::path& suite_file, std::string* problem) {
  const std::optional<Suite> s = narrowedSuite(h, suite_file, problem);
  if (!s) return {};
  RobotIdentity id = identifyRobot(robot::loadRobot(s->robot));
  id.recorded = RobotSource::Report;
  id.note = "the run's header predates robot identities; " + policy::displayPath(suite_file) + " has the run's suite "
            "digest " + h.suite_digest + " (which covers robot.yaml's bytes, not the URDF's), so robot.yaml is the one "
            "run; the URDF was hashed as found when `report` ran";
  return id;
}

}  // namespace gecco::eval
