#pragma once
// Whether two results headers may meet: one table for the three uses that put two runs together.
//
//   resume  the file in the folder (first) against the header of the run that continues it (second)
//   merge   the first part given (first) against each other part (second)
//   gate    the reference summary (first) against the candidate run (second): `compare` and `gate`
//
// A resume or a merge joins trials into one file, so every header key that can change a trial or
// its place must be the same: the file would otherwise hold trials of two runs under one header.
// The gate does the opposite: it judges one run against another, so it requires only what makes the
// comparison meaningful (the same suite) and states the rest. Its usual case is a reference
// committed at an older revision, and comparing engines (another sim line) is one of its uses.
//
//   header key                  resume         merge               gate
//   suite                       same           same                same
//   terrains, policies, levels  same           same                (its cells: every reference cell the candidate must have)
//   seeds, trials               same           same                (paired on the trial keys both ran)
//   variants, variant_params    same           same                -  (a reference of variants is the physics-sensitive gate)
//   perturbations               same           same                -
//   contracts, identities       same when both record them         -  (the verdict lists both sides' identities)
//   robot                       same when both record it           noted: other robot, not the same trials
//   sim_params                  same           same                noted: outcome changes mix physics and policy
//   revision                    same           same                noted: information
//   suite_digest                same           same                noted: a swapped checkpoint changes it
//   shard                       same           same count, any index   -
//
// The suite digest covers most keys above it; they are compared first so that a refusal names the
// key that differs, not only the digest.
#include <optional>
#include <string>
#include <vector>

#include "gecco/eval/results_file.hpp"

namespace gecco::eval {

enum class HeaderUse { Resume, Merge, Gate };

struct HeaderDifference {
  std::string key;      ///< the header key ("terrains", "sim_params", ...)
  std::string what;     ///< it in words ("terrain list", "simulator parameters", ...)
  std::string first;    ///< its value in the first header (a list: its names; per-policy lines: the first that differs)
  std::string second;   ///< and in the second
  bool refused = false; ///< the use refuses the pair for it; otherwise it is information (the gate's notes)
  std::string why;      ///< for information: what the difference means for the use
};

/// Every key of the table above in which `first` and `second` differ and that `use` looks at, in
/// the table's order.
std::vector<HeaderDifference> headerDifferences(const RunHeader& first, const RunHeader& second, HeaderUse use);
/// The first difference `use` refuses, if any.
std::optional<HeaderDifference> refusal(const std::vector<HeaderDifference>& differences);

}  // namespace gecco::eval
