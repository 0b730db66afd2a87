#include "gecco/eval/header_check.hpp"

#include <algorithm>
#include <functional>
#include <optional>
#include <utility>


namespace gecco::eval {

namespace {

// The two values of a key that differs; nothing when they are equal.
using Values = std::optional<std::pair<std::string, std::string>>;
using Differ = std::function<Values(const RunHeader&, const RunHeader&)>;

enum class Rule { Same, Noted, Skip };

struct Row {
  const char* key;
  const char* what;
  Rule resume, merge, gate;
  const char* gate_why;  // with Rule::Noted for the gate
  Differ differ;
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

Values scalar(const std::string& a, const std::string& b) { return a == b ? Values{} : Values{{a, b}}; }

Values names(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return a == b ? Values{} : Values{{joined(a), joined(b)}};
}

// One line per policy or variant: the first pair that differs says more than two long lists.
Values firstLine(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "(none)";
    const std::string y = i < b.size() ? b[i] : "(none)";
    if (x != y) return Values{{x, y}};
  }
  return {};
}

Values number(const std::uint32_t& a, const std::uint32_t& b) { return scalar(std::to_string(a), std::to_string(b)); }

// A header from before contracts (identities) has none: it is compared only with one that has them too.
Values recordedLines(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return a.empty() || b.empty() ? Values{} : firstLine(a, b);
}

// The key's values compared by `compare`.
template <typename T>
Differ field(T RunHeader::*member, Values (*compare)(const T&, const T&)) {
  return [member, compare](const RunHeader& a, const RunHeader& b) { return compare(a.*member, b.*member); };
}

const std::vector<Row>& table() {
  static const std::vector<Row> rows = {
      {"suite", "suite", Rule::Same, Rule::Same, Rule::Same, "", field(&RunHeader::suite_name, scalar)},
      {"terrains", "terrain list", Rule::Same, Rule::Same, Rule::Skip, "", field(&RunHeader::terrains, names)},
      {"policies", "policy list", Rule::Same, Rule::Same, Rule::Skip, "", field(&RunHeader::policies, names)},
      {"variants", "physics variant list", Rule::Same, Rule::Same, Rule::Skip, "",
       [](const RunHeader& a, const RunHeader& b) {
         auto text = [](const RunHeader& h) {
           return h.variants.empty() ? std::string("(none)") : joined(h.variants) + " (reference " + h.reference_variant + ")";
         };
         return scalar(text(a), text(b));
       }},
      {"levels", "perturbation level list", Rule::Same, Rule::Same, Rule::Skip, "", field(&RunHeader::levels, names)},
      {"seeds", "number of seeds", Rule::Same, Rule::Same, Rule::Skip, "", field(&RunHeader::seeds, number)},
      {"trials", "number of trials per seed", Rule::Same, Rule::Same, Rule::Skip, "", field(&RunHeader::trials, number)},
      {"perturbations", "perturbation", Rule::Same, Rule::Same, Rule::Skip, "",
       field(&RunHeader::perturbations, firstLine)},
      {"variant_params", "physics variant", Rule::Same, Rule::Same, Rule::Skip, "",
       field(&RunHeader::variant_params, firstLine)},
      {"contracts", "policy contract", Rule::Same, Rule::Same, Rule::Skip, "", field(&RunHeader::contracts, recordedLines)},
      {"identities", "policy identity", Rule::Same, Rule::Same, Rule::Skip, "",
       [](const RunHeader& a, const RunHeader& b) -> Values {
         if (a.identities.empty() || b.identities.empty()) return {};
         // The same bytes under another path (another checkout) are the same policy.
         for (std::size_t i = 0; i < std::max(a.identities.size(), b.identities.size()); ++i) {
           const bool same = i < a.identities.size() && i < b.identities.size() &&
                             a.identities[i].role == b.identities[i].role && a.identities[i].sameBytes(b.identities[i]);
           if (!same)
             return Values{{i < a.identities.size() ? a.identities[i].line() : "(none)",
                            i < b.identities.size() ? b.identities[i].line() : "(none)"}};
         }
         return {};
       }},
      {"robot", "robot", Rule::Same, Rule::Same, Rule::Noted,
       "the same trial keys on another robot are not the same trials",
       [](const RunHeader& a, const RunHeader& b) -> Values {
         // A header from before robot identities names no robot: nothing to compare.
         if (a.robot.name.empty() || b.robot.name.empty()) return {};
         const bool differ = a.robot.name != b.robot.name ||
                             (a.robot.known() && b.robot.known() &&
                              (a.robot.robot_yaml_sha256 != b.robot.robot_yaml_sha256 ||
                               a.robot.urdf_sha256 != b.robot.urdf_sha256));
         return differ ? Values{{a.robot.line(), b.robot.line()}} : Values{};
       }},
      {"sim_params", "simulator parameters", Rule::Same, Rule::Same, Rule::Noted,
       "outcome changes mix the physics with the policy (the physics table counts the flips)",
       field(&RunHeader::sim_params, scalar)},
      {"revision", "binary revision", Rule::Same, Rule::Same, Rule::Noted,
       "information only: trials are still paired by trial key, and what changed in the harness between the "
       "revisions counts with the policy",
       field(&RunHeader::revision, scalar)},
      {"suite_digest", "suite digest", Rule::Same, Rule::Same, Rule::Noted,
       "expected when the candidate swaps a policy checkpoint; trials are still paired by trial key",
       field(&RunHeader::suite_digest, scalar)},
      {"shard", "shard", Rule::Same, Rule::Skip, Rule::Skip, "",
       [](const RunHeader& a, const RunHeader& b) { return scalar(a.shard.str(), b.shard.str()); }},
      // The parts of one run differ in their shard index only.
      {"shard", "shard split", Rule::Skip, Rule::Same, Rule::Skip, "",
       [](const RunHeader& a, const RunHeader& b) {
         return a.shard.count == b.shard.count ? Values{} : Values{{a.shard.str(), b.shard.str()}};
       }},
  };
  return rows;
}

}  // namespace

std::vector<HeaderDifference> headerDifferences(const RunHeader& first, const RunHeader& second, HeaderUse use) {
  std::vector<HeaderDifference> out;
  for (const Row& row : table()) {
    const Rule rule = use == HeaderUse::Resume ? row.resume : use == HeaderUse::Merge ? row.merge : row.gate;
    if (rule == Rule::Skip) continue;
    const Values v = row.differ(first, second);
    if (!v) continue;
    out.push_back({row.key, row.what, v->first, v->second, rule == Rule::Same, rule == Rule::Noted ? row.gate_why : ""});
  }
  return out;
}

std::optional<HeaderDifference> refusal(const std::vector<HeaderDifference>& differences) {
  for (const auto& d : differences)
    if (d.refused) return d;
  return std::nullopt;
}

}  // namespace gecco::eval
