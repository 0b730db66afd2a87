#include "gecco/policy/check.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"

namespace gecco::policy {

PolicyCheck checkPolicy(LoadedPolicy& lp, const VecX& observation, const std::filesystem::path& reference,
                        double tolerance) {
  PolicyCheck out;
  out.tolerance = tolerance;
  if (observation.size() != lp.observation.size())
    throw Error(fmt::format("policy check: {} observation values for a layout of {}", observation.size(),
                            lp.observation.size()));
  MatX obs = observation.transpose(), act;
  lp.policy->act(obs, act);
  out.observation = obs.row(0).transpose();
  out.action = act.row(0).transpose();
  out.q_des.resize(lp.action_map.size());
  lp.action_map.apply(out.action, out.q_des);
  out.action_finite = allFinite(act.row(0));
  if (!out.action_finite) return out;

  std::filesystem::path ref = reference;
  if (ref.empty() && !lp.spec.checkpoint.empty()) {
    const auto beside = lp.spec.checkpoint.parent_path() / "reference_io.json";
    if (pathExists(beside)) ref = beside;
  }
  if (ref.empty()) return out;
  out.reference = ref;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readTextFile(ref));
  } catch (const nlohmann::json::exception& e) {
    throw Error(ref.string() + ": not valid JSON: " + e.what());
  }
  if (!j.contains("cases") || !j["cases"].is_array())
    throw Error(ref.string() + ": expected a 'cases' list of {name, obs, actions}");
  for (const auto& c : j["cases"]) {
    const auto o = c.at("obs").get<std::vector<double>>();
    const auto want = c.at("actions").get<std::vector<double>>();
    if (static_cast<int>(o.size()) != lp.policy->inputSize() || static_cast<int>(want.size()) != lp.policy->outputSize())
      throw Error(ref.string() + ": case '" + c.value("name", "?") + "' has " + std::to_string(o.size()) + " -> " +
                  std::to_string(want.size()) + " values, the policy " + std::to_string(lp.policy->inputSize()) +
                  " -> " + std::to_string(lp.policy->outputSize()));
    MatX x(1, o.size()), y;
    for (std::size_t k = 0; k < o.size(); ++k) x(0, k) = o[k];
    lp.policy->act(x, y);
    double d = 0.0;
    for (std::size_t k = 0; k < want.size(); ++k) d = std::max(d, std::abs(y(0, k) - want[k]));
    out.cases.push_back({c.value("name", "?"), d});
    out.worst = std::max(out.worst, d);
  }
  return out;
}

}  // namespace gecco::policy
