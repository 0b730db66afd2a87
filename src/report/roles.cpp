#include "gecco/report/roles.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "gecco/core/error.hpp"

namespace gecco::report {

static bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

std::vector<std::pair<std::string, std::string>> pairRoles(const std::vector<std::string>& role_args,
                                                           const Summary& ref, const Summary& cand, std::string* note) {
  std::vector<std::pair<std::string, std::string>> roles;
  for (const auto& r : role_args) {
    const auto eq = r.find('=');
    const std::string from = eq == std::string::npos ? r : r.substr(0, eq);
    const std::string to = eq == std::string::npos ? r : r.substr(eq + 1);
    if (from.empty() || to.empty()) throw Error("--role " + r + ": expected CANDIDATE=REFERENCE (policy names)");
    if (!has(ref.policies, to))
      throw Error("--role " + r + ": the reference has no policy '" + to + "' (it has: " +
                  fmt::format("{}", fmt::join(ref.policies, ", ")) + ")");
    roles.emplace_back(from, to);
  }
  if (!roles.empty()) return roles;
  for (const auto& p : cand.policies)
    if (has(ref.policies, p)) roles.emplace_back(p, p);
  if (roles.empty() && ref.policies.size() == 1 && cand.policies.size() == 1) {
    roles.emplace_back(cand.policies[0], ref.policies[0]);
    *note = "The candidate's only policy `" + cand.policies[0] + "` is judged as the reference's only policy `" +
            ref.policies[0] + "` (no role in common; map roles explicitly with --role CANDIDATE=REFERENCE).";
  }
  if (roles.empty())
    throw Error("no policy of the candidate (" + fmt::format("{}", fmt::join(cand.policies, ", ")) +
                ") is a policy of the reference (" + fmt::format("{}", fmt::join(ref.policies, ", ")) +
                "); pair them with --role CANDIDATE=REFERENCE");
  return roles;
}

}  // namespace gecco::report
