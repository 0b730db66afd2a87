#pragma once
// The regression gate: a candidate run against a reference summary, cell by cell.
//
// The rule, for each terrain x policy cell of the reference:
//  - Paired (the usual case): the trials both sides ran are matched by TrialKey hash (every policy
//    and every run of a suite meets the same trials). On the shared trials, b = trials the
//    reference passed and the candidate failed, c = the reverse; the candidate's rate change is
//    delta = (c - b) / shared. The exact two-sided McNemar test gives p = min(1, 2 P(X <= min(b, c)))
//    with X ~ Binomial(b + c, 1/2).
//  - Unpaired fallback (no shared trial keys, e.g. a different suite seed): the pooled rates of both
//    sides, delta = candidate - reference, and the two-sided two-proportion z test for p.
//  - A cell REGRESSES when -delta > tolerance AND p < alpha: the drop must be both larger than the
//    tolerance and statistically significant. It IMPROVES on the mirror condition; otherwise OK.
// Bad input (gecco::Error; the CLI exits 2): different suite names, reference cells the candidate
// lacks, a --policy the reference lacks, tolerance or alpha out of range.
#include <string>
#include <vector>

#include "gecco/report/summary.hpp"

namespace gecco::report {

struct GateOptions {
  double tolerance = 0.05;  ///< largest allowed drop of the success rate (fraction: 0.05 = 5 points)
  double alpha = 0.05;      ///< significance level of the test
  /// Judge only the cells of these policies (empty: every reference cell). For gating one new
  /// checkpoint run under a reference policy's name against a reference summary of several.
  /// (The gate command judges only the paired roles this way, after applyRoles.)
  std::vector<std::string> policies;
};

enum class Verdict { Ok, Regression, Improvement };
const char* verdictName(Verdict v);

struct CellComparison {
  std::string terrain;
  std::string policy;
  bool paired = true;
  std::int64_t n_ref = 0, n_cand = 0;   ///< trials compared on each side (= shared when paired)
  std::int64_t k_ref = 0, k_cand = 0;   ///< successes among them
  std::int64_t shared = 0;              ///< trial keys both sides have
  std::int64_t b = 0;                   ///< paired: reference passed, candidate failed
  std::int64_t c = 0;                   ///< paired: reference failed, candidate passed
  double ref_rate = 0.0, cand_rate = 0.0, delta = 0.0;
  double p = 1.0;
  Verdict verdict = Verdict::Ok;
  /// The smallest drop (fraction) this cell could have flagged at its n and the reference's
  /// successes (report::minDetectableDrop, paired cells); NaN: no drop detectable.
  double min_detectable = 0.0;
};

struct GateResult {
  GateOptions options;
  std::vector<CellComparison> cells;     ///< reference order
  std::vector<std::string> untested;     ///< candidate cells the reference lacks ("terrain/policy")
  std::vector<std::string> notes;        ///< e.g. differing suite digests
  /// Per judged role: the two sides' identities (when known) and whether the checkpoints are the
  /// same bytes.
  struct RoleIdentity {
    std::string role;
    const policy::PolicyIdentity* reference = nullptr;  ///< into the reference Summary (may be null)
    const policy::PolicyIdentity* candidate = nullptr;  ///< into the candidate Summary (renamed role)
    bool identical_checkpoint = false;
    bool identical_files = false;                       ///< checkpoint and policy file
  };
  std::vector<RoleIdentity> identities;
  bool regression() const;
  int regressions() const;
};

/// Pairing by role: `candidate` with each (candidate policy name, reference policy name) of `roles`
/// applied, its cells, policies and identities renamed to the reference's role, so a checkpoint run
/// under another name still pairs. Throws gecco::Error naming a role the candidate does not have.
Summary applyRoles(const Summary& candidate, const std::vector<std::pair<std::string, std::string>>& roles);

/// Compares `candidate` (roles already applied: see applyRoles) with `reference`. The
/// GateResult's identities point into both summaries: keep them alive while it is used.
GateResult compareSummaries(const Summary& reference, const Summary& candidate, const GateOptions& options);

/// The verdict as markdown for a CI comment: headline, a table of every cell, the rule.
std::string gateMarkdown(const GateResult& r, const std::string& reference_label, const Summary& reference,
                         const std::string& candidate_label, const Summary& candidate);

}  // namespace gecco::report
