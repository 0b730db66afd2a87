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
//  - Physics sensitivity (docs/ci.md): when the reference summary comes from a run of physics
//    variants, each cell carries how many paired trials the physics alone flipped from pass to fail
//    (the variant that lost the most: lost_v of paired_v). A paired cell whose net loss b - c is at
//    least 1 and at most lost_v scaled to its shared trials (lost_v * shared / paired_v) is "within
//    physics sensitivity", both numbers stated. Such a REGRESSION does not fail the gate unless
//    strict_physics is set (`--strict-physics`).
//  - The two runs' headers: what the gate requires of them and what it only states is
//    eval::headerDifferences' table (HeaderUse::Gate, header_check.hpp): the same suite; another
//    simulator line, binary revision or suite digest is a note of the verdict, never a failure (a
//    committed reference is of an older revision; comparing engines is one of the gate's uses).
// Bad input (gecco::Error; the CLI exits 2): different suite names, reference cells the candidate
// lacks, a --policy the reference lacks, tolerance or alpha out of range (checkGateOptions).
#include <string>
#include <vector>

#include "gecco/eval/header_check.hpp"
#include "gecco/report/summary.hpp"

namespace gecco::report {

struct GateOptions {
  double tolerance = 0.05;  ///< largest allowed drop of the success rate (fraction: 0.05 = 5 points)
  double alpha = 0.05;      ///< significance level of the test
  /// Judge only the cells of these policies (empty: every reference cell). For gating one new
  /// checkpoint run under a reference policy's name against a reference summary of several.
  /// (The gate command judges only the paired roles this way, after applyRoles.)
  std::vector<std::string> policies;
  /// A regression within the reference's physics sensitivity fails too (`--strict-physics`).
  bool strict_physics = false;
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
  /// From the reference's physics variants (when it has them): the variant that lost the most of
  /// this cell's paired trials against its reference physics, and those counts; -1: not known.
  std::string physics_variant;
  std::int64_t physics_lost = -1;
  std::int64_t physics_paired = 0;
  /// The net loss b - c is >= 1 and <= physics_lost scaled to `shared` (see the rule above).
  bool within_physics = false;
};

struct GateResult {
  GateOptions options;
  std::vector<CellComparison> cells;     ///< reference order
  std::vector<std::string> untested;     ///< candidate cells the reference lacks ("terrain/policy")
  std::vector<std::string> notes;        ///< e.g. differing suite digests
  /// The header keys in which the runs differ that the gate states (eval::headerDifferences).
  std::vector<eval::HeaderDifference> differences;
  bool differs(const std::string& key) const;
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
  /// Regressions that fail the gate (exit 1): every REGRESSION cell, except one within physics
  /// sensitivity unless options.strict_physics.
  bool regression() const;
  int regressions() const;
  /// REGRESSION cells within physics sensitivity (failing only with strict_physics).
  int withinPhysics() const;
};

/// Pairing by role: `candidate` with each (candidate policy name, reference policy name) of `roles`
/// applied, its cells, policies and identities renamed to the reference's role, so a checkpoint run
/// under another name still pairs. Throws gecco::Error naming a role the candidate does not have.
Summary applyRoles(const Summary& candidate, const std::vector<std::pair<std::string, std::string>>& roles);

/// Throws gecco::Error naming the option (--tolerance, --alpha) for a value outside its range: what
/// compare, gate and power check before they read anything.
void checkGateOptions(const GateOptions& options);

/// Compares `candidate` (roles already applied: see applyRoles) with `reference`. The
/// GateResult's identities point into both summaries: keep them alive while it is used.
GateResult compareSummaries(const Summary& reference, const Summary& candidate, const GateOptions& options);

/// `gate` (the command and the Python module's gate()): checkpoint B's run against A's summary,
/// its policies paired with the reference's by role (pairRoles with `role_args`, then applyRoles)
/// and only the paired roles judged (`options.policies` is replaced by them). `*candidate` receives
/// the candidate as judged (roles renamed): the result's identities point into it.
GateResult gateByRole(const Summary& reference, const Summary& candidate_run, const std::vector<std::string>& role_args,
                      GateOptions options, Summary* candidate);

/// The verdict as markdown for a CI comment: headline, a table of every cell, the rule.
std::string gateMarkdown(const GateResult& r, const std::string& reference_label, const Summary& reference,
                         const std::string& candidate_label, const Summary& candidate);

}  // namespace gecco::report
