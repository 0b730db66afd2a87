#include "gecco/report/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/ranges.h>

#include "gecco/core/error.hpp"
#include "gecco/report/roles.hpp"
#include "gecco/report/stats.hpp"
#include "gecco/report/tables.hpp"

namespace gecco::report {

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Ok: return "ok";
    case Verdict::Regression: return "REGRESSION";
    case Verdict::Improvement: return "improved";
  }
  return "?";
}

bool GateResult::regression() const { return regressions() > 0; }

bool GateResult::differs(const std::string& key) const {
  return std::any_of(differences.begin(), differences.end(), [&](const eval::HeaderDifference& d) { return d.key == key; });
}

int GateResult::regressions() const {
  int n = 0;
  for (const auto& c : cells) n += c.verdict == Verdict::Regression && (!c.within_physics || options.strict_physics);
  return n;
}

int GateResult::withinPhysics() const {
  int n = 0;
  for (const auto& c : cells) n += c.verdict == Verdict::Regression && c.within_physics;
  return n;
}

Summary applyRoles(const Summary& cand, const std::vector<std::pair<std::string, std::string>>& roles) {
  Summary out = cand;
  for (const auto& [from, to] : roles) {
    if (std::find(cand.policies.begin(), cand.policies.end(), from) == cand.policies.end())
      throw Error("--role " + from + "=" + to + ": the candidate has no policy '" + from + "' (it has: " +
                  fmt::format("{}", fmt::join(cand.policies, ", ")) + ")");
    if (from != to && std::find(cand.policies.begin(), cand.policies.end(), to) != cand.policies.end())
      throw Error("--role " + from + "=" + to + ": the candidate already has a policy '" + to +
                  "'; map it away too or choose another role");
  }
  auto rename = [&](std::string& name) {
    for (const auto& [from, to] : roles)
      if (name == from) {
        name = to;
        return;
      }
  };
  for (auto& p : out.policies) rename(p);
  for (auto& c : out.cells) rename(c.policy);
  for (auto& id : out.identities) rename(id.role);
  return out;
}

void checkGateOptions(const GateOptions& opt) {
  if (!(opt.tolerance >= 0.0 && opt.tolerance < 1.0))
    throw Error(fmt::format("--tolerance {}: expected a fraction in [0, 1) (0.05 = 5 percentage points)", opt.tolerance));
  if (!(opt.alpha > 0.0 && opt.alpha < 1.0)) throw Error(fmt::format("--alpha {}: expected a value in (0, 1)", opt.alpha));
}

namespace {

// What the header check needs of a summary: the run header's keys that summary.json keeps.
eval::RunHeader headerOf(const Summary& s) {
  eval::RunHeader h;
  h.suite_name = s.suite_name;
  h.suite_digest = s.suite_digest;
  h.revision = s.revision;
  h.sim_params = s.sim_params;
  h.terrains = s.terrains;
  h.policies = s.policies;
  h.seeds = s.seeds;
  h.trials = s.trials_per_seed;
  h.identities = s.identities;
  h.robot = s.robot;
  h.variants = s.variants;
  h.reference_variant = s.reference_variant;
  h.variant_params = s.variant_params;
  h.perturbations = s.perturbations;
  return h;
}

}  // namespace

GateResult compareSummaries(const Summary& ref, const Summary& cand, const GateOptions& opt) {
  checkGateOptions(opt);
  const auto differences = eval::headerDifferences(headerOf(ref), headerOf(cand), eval::HeaderUse::Gate);
  if (const auto d = eval::refusal(differences))
    throw Error("the reference is a summary of " + d->what + " '" + d->first + "' but the candidate ran " + d->what +
                " '" + d->second + "'; compare runs of the same " + d->what);
  for (const auto& p : opt.policies)
    if (std::find(ref.policies.begin(), ref.policies.end(), p) == ref.policies.end())
      throw Error("--policy '" + p + "': the reference has no policy of that name");
  auto gated = [&](const std::string& policy) {
    return opt.policies.empty() || std::find(opt.policies.begin(), opt.policies.end(), policy) != opt.policies.end();
  };
  std::string missing;
  for (const auto& rc : ref.cells)
    if (gated(rc.policy) && !cand.find(rc.terrain, rc.policy))
      missing += (missing.empty() ? "" : ", ") + rc.terrain + "/" + rc.policy;
  if (!missing.empty())
    throw Error("the candidate has no trials for reference cell(s) " + missing +
                "; run the same terrains and policies (and a complete run) before gating");
  if (ref.cells.empty()) throw Error("the reference summary has no cells");

  GateResult r;
  r.options = opt;
  r.differences = differences;
  for (const auto& d : differences)
    r.notes.push_back("The runs differ in their " + d.what + " (reference `" + d.first + "`, candidate `" + d.second +
                      "`): " + d.why + ".");
  if (cand.expected_trials > 0 && cand.total_trials < cand.expected_trials)
    r.notes.push_back(fmt::format("The candidate run is incomplete ({} of {} trials): it is judged on the trials it "
                                  "has.", cand.total_trials, cand.expected_trials));
  for (const auto& cc : cand.cells)
    if (!ref.find(cc.terrain, cc.policy) || !gated(cc.policy)) r.untested.push_back(cc.terrain + "/" + cc.policy);

  bool any_unpaired = false;
  for (const auto& rc : ref.cells) {
    if (!gated(rc.policy)) continue;
    const CellSummary& cc = *cand.find(rc.terrain, rc.policy);
    CellComparison x;
    x.terrain = rc.terrain;
    x.policy = rc.policy;
    for (const auto& [key, ok_ref] : rc.trials) {
      auto it = cc.trials.find(key);
      if (it == cc.trials.end()) continue;
      ++x.shared;
      x.k_ref += ok_ref;
      x.k_cand += it->second;
      x.b += ok_ref && !it->second;
      x.c += !ok_ref && it->second;
    }
    if (x.shared > 0) {
      x.paired = true;
      x.n_ref = x.n_cand = x.shared;
      x.p = mcnemarExactP(x.b, x.c);
    } else {
      x.paired = false;
      any_unpaired = true;
      x.n_ref = rc.n;
      x.n_cand = cc.n;
      x.k_ref = rc.successes;
      x.k_cand = cc.successes;
      x.b = x.c = 0;
      x.p = twoProportionP(x.k_ref, x.n_ref, x.k_cand, x.n_cand);
    }
    x.ref_rate = x.n_ref > 0 ? double(x.k_ref) / double(x.n_ref) : 0.0;
    x.cand_rate = x.n_cand > 0 ? double(x.k_cand) / double(x.n_cand) : 0.0;
    x.delta = x.cand_rate - x.ref_rate;
    // A tiny epsilon keeps "exactly the tolerance" (e.g. 0.05 computed as 0.0500000001) from failing.
    const double eps = 1e-12;
    if (-x.delta > opt.tolerance + eps && x.p < opt.alpha) x.verdict = Verdict::Regression;
    else if (x.delta > opt.tolerance + eps && x.p < opt.alpha) x.verdict = Verdict::Improvement;
    x.min_detectable = x.paired ? minDetectableDrop(x.shared, x.k_ref, opt.alpha, opt.tolerance)
                                : std::numeric_limits<double>::quiet_NaN();
    if (const CellSensitivity* ps = ref.findSensitivity(rc.terrain, rc.policy))
      if (const VariantOutcome* v = ps->mostLost()) {
        x.physics_variant = v->variant;
        x.physics_lost = v->lost;
        x.physics_paired = v->paired;
        const std::int64_t net = x.b - x.c;
        // net / shared <= lost / paired, cross-multiplied: exact.
        x.within_physics = x.paired && net >= 1 && net * v->paired <= v->lost * x.shared;
      }
    if (x.paired && (x.shared < rc.n || x.shared < cc.n))
      r.notes.push_back(fmt::format("{}/{}: paired on the {} trials both runs share (reference {}, candidate {}).",
                                    x.terrain, x.policy, x.shared, rc.n, cc.n));
    r.cells.push_back(x);
  }
  std::vector<std::string> roles;
  for (const auto& c : r.cells)
    if (std::find(roles.begin(), roles.end(), c.policy) == roles.end()) roles.push_back(c.policy);
  for (const auto& role : roles) {
    GateResult::RoleIdentity ri;
    ri.role = role;
    ri.reference = ref.identity(role);
    ri.candidate = cand.identity(role);
    if (ri.reference && ri.candidate) {
      ri.identical_checkpoint = ri.reference->sameCheckpoint(*ri.candidate);
      ri.identical_files = ri.reference->sameBytes(*ri.candidate);
    }
    r.identities.push_back(ri);
  }
  if (any_unpaired)
    r.notes.push_back("Cells marked *unpaired* share no trial keys with the reference (another suite seed?): "
                      "they are judged with a two-proportion z test on the pooled rates instead of McNemar.");
  return r;
}

GateResult gateByRole(const Summary& ref, const Summary& cand_run, const std::vector<std::string>& role_args,
                      GateOptions opt, Summary* cand) {
  std::string note;
  const auto roles = pairRoles(role_args, ref, cand_run, &note);
  *cand = applyRoles(cand_run, roles);
  opt.policies.clear();
  for (const auto& r : roles) opt.policies.push_back(r.second);
  GateResult r = compareSummaries(ref, *cand, opt);
  if (!note.empty()) r.notes.insert(r.notes.begin(), note);
  return r;
}

namespace {

std::string idLine(const policy::PolicyIdentity* id) {
  if (!id) return "not recorded (a run from before policy identities)";
  std::string s = "`" + id->policy_file + "` (sha256 `" + id->policy_sha256 + "`)";
  if (!id->has_checkpoint) s += ", no checkpoint (reference controller)";
  else {
    s += ", checkpoint `" + id->checkpoint + "`, " + std::to_string(id->checkpoint_bytes) + " bytes, sha256 `" +
         id->checkpoint_sha256 + "`";
    if (!id->producer.empty() || !id->producer_version.empty())
      s += ", producer " + id->producer + (id->producer_version.empty() ? "" : " " + id->producer_version);
  }
  if (id->recorded != policy::IdentitySource::Run) s += " (computed at report time)";
  return s;
}

std::string identityMarkdown(const GateResult& r) {
  std::string md;
  for (const auto& ri : r.identities) {
    md += "- `" + ri.role + "` reference: " + idLine(ri.reference) + "\n";
    md += "- `" + ri.role + "` candidate: " + idLine(ri.candidate) + "\n";
    if (ri.identical_files)
      md += "- **`" + ri.role + "`: identical checkpoints** (and policy files): the candidate is byte for byte the "
            "reference's policy; this run only re-checks determinism.\n";
    else if (ri.identical_checkpoint && ri.reference->has_checkpoint)
      md += "- **`" + ri.role + "`: warning: the candidate's checkpoint is byte-identical to the reference's** "
            "(sha256 `" + ri.candidate->checkpoint_sha256 + "`); only the policy file differs, so any change comes "
            "from its settings, not from a new network.\n";
  }
  return md.empty() ? md : md + "\n";
}

}  // namespace

std::string gateMarkdown(const GateResult& r, const std::string& ref_label, const Summary& ref,
                         const std::string& cand_label, const Summary& cand) {
  auto pct = [](double v) { return percentText(v) + " %"; };
  std::string md;
  const int n_reg = r.regressions();
  const int n_phys = r.withinPhysics();
  const std::string phys_note =
      n_phys == 0 || r.options.strict_physics
          ? std::string()
          : fmt::format("; {} regression{} within physics sensitivity, not failing", n_phys, n_phys == 1 ? "" : "s");
  if (n_reg == 0)
    md += fmt::format("### gecco-bench regression gate: PASS (no regression in {} cells{})\n\n", r.cells.size(),
                      phys_note);
  else
    md += fmt::format("### gecco-bench regression gate: FAIL ({} of {} cells regressed{})\n\n", n_reg,
                      r.cells.size(), phys_note);
  md += fmt::format("- reference: `{}` (suite `{}`, revision `{}`, {} trials)\n", ref_label, ref.suite_name,
                    ref.revision, ref.total_trials);
  md += fmt::format("- candidate: `{}` (suite `{}`, revision `{}`, {} trials)\n\n", cand_label, cand.suite_name,
                    cand.revision, cand.total_trials);
  md += identityMarkdown(r);
  md += "| terrain | policy | reference | candidate | delta | trials | lost | gained | p | smallest detectable drop | verdict |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  bool any_physics = false;
  for (const auto& c : r.cells) any_physics = any_physics || c.physics_lost >= 0;
  for (const auto& c : r.cells) {
    std::string verdict = c.verdict == Verdict::Regression ? "**REGRESSION**" : verdictName(c.verdict);
    if (c.within_physics)
      verdict += fmt::format(" (within physics sensitivity: {} lost net of {}; {} lost {} of {}{})", c.b - c.c,
                             c.shared, c.physics_variant, c.physics_lost, c.physics_paired,
                             c.verdict == Verdict::Regression && !r.options.strict_physics ? ", not failing" : "");
    const std::string detectable =
        !c.paired ? std::string("-")
        : std::isfinite(c.min_detectable)
            ? fmt::format("{:.1f} pp", 100.0 * c.min_detectable)
            : std::string("none (reference passed ") + std::to_string(c.k_ref) + ")";
    md += fmt::format("| {} | {} | {} | {} | {:+.1f} pp | {} | {} | {} | {} | {} | {} |\n", c.terrain, c.policy,
                      pct(c.ref_rate), pct(c.cand_rate), 100.0 * c.delta,
                      c.paired ? std::to_string(c.shared) : fmt::format("{} / {} *unpaired*", c.n_ref, c.n_cand),
                      c.paired ? std::to_string(c.b) : "-", c.paired ? std::to_string(c.c) : "-", pValueText(c.p),
                      detectable, verdict);
  }
  md += fmt::format(
      "\nRule: a cell regresses when its success rate drops by more than {:.1f} percentage points **and** the "
      "exact two-sided McNemar test on the paired trials (matched by trial key; *lost* = passed in the reference, "
      "failed in the candidate; *gained* = the reverse) gives p < {}. Rates and delta are over the compared "
      "trials. *Smallest detectable drop*: the least drop this cell could have flagged at its number of trials, "
      "had every change been a loss (at least {} lost with none gained for p < {}, and more than the tolerance); "
      "a smaller true drop passes unseen. To detect smaller drops, run more trials per cell (docs/ci.md).\n",
      100.0 * r.options.tolerance, r.options.alpha, mcnemarMinLost(r.options.alpha), r.options.alpha);
  if (any_physics)
    md += fmt::format(
        "\nPhysics sensitivity: the reference ran physics variants; per cell, the variant that lost the most paired "
        "trials against the reference physics sets the cell's physics sensitivity. A cell whose net loss (lost - "
        "gained) is at least 1 and at most that many trials (scaled to the compared trials) is marked *within "
        "physics sensitivity*; such a regression {} (docs/ci.md).\n",
        r.options.strict_physics ? "fails the gate (--strict-physics)" : "does not fail the gate unless --strict-physics");
  if (r.differs("sim_params")) {
    // Two runs of other physics (another engine, another variant): the gate's paired counts are outcome
    // flips between the physics, the same table a run of physics variants reports.
    md += "\n#### Physics sensitivity: the two runs differ in simulator parameters\n\n";
    md += "- reference: `" + ref.sim_params + "`\n- candidate: `" + cand.sim_params + "`\n\n";
    md += "| terrain | policy | reference | candidate | paired | lost | gained | p | flip rate |\n"
          "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& c : r.cells) {
      if (!c.paired) continue;
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", c.terrain, c.policy, pct(c.ref_rate),
                        pct(c.cand_rate), c.shared, c.b, c.c, pValueText(c.p),
                        c.shared > 0 ? pct(double(c.b + c.c) / double(c.shared)) : std::string("-"));
    }
  }
  if (!r.untested.empty()) {
    md += "\nNot gated (no reference):";
    for (const auto& u : r.untested) md += " `" + u + "`";
    md += "\n";
  }
  for (const auto& n : r.notes) md += "\n> " + n + "\n";
  return md;
}

}  // namespace gecco::report
