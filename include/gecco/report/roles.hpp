#pragma once
// Which candidate policy the gate judges as which reference policy (`gecco-bench gate --role`, and
// the Python module's gate()).
#include <string>
#include <utility>
#include <vector>

#include "gecco/report/summary.hpp"

namespace gecco::report {

/// The (candidate, reference) pairs: each "CANDIDATE=REFERENCE" of `role_args` as given (a bare
/// NAME means NAME=NAME); without any, the policy names both sides have, or the two policies when
/// each side has exactly one (then `*note` says so). Throws gecco::Error naming the `--role` that is
/// malformed or names a policy the reference lacks, or when nothing pairs.
std::vector<std::pair<std::string, std::string>> pairRoles(const std::vector<std::string>& role_args,
                                                           const Summary& ref, const Summary& cand,
                                                           std::string* note);

}  // namespace gecco::report
