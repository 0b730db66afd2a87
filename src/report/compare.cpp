#include "gecco/report/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/report/stats.hpp"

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

int GateResult::regressions() const {
  int n = 0;
  for (const auto& c : cells) n += c.verdict == Verdict::Regression;
  return n;
}

GateResult compareSummaries(const Summary& ref, const Summary& cand, const GateOptions& opt) {
  if (!(opt.tolerance >= 0.0 && opt.tolerance < 1.0))
    throw Error(fmt::format("--tolerance {}: expected a fraction in [0, 1) (0.05 = 5 percentage points)", opt.tolerance));
  if (!(opt.alpha > 0.0 && opt.alpha < 1.0)) throw Error(fmt::format("--alpha {}: expected a value in (0, 1)", opt.alpha));
  if (ref.suite_name != cand.suite_name)
    throw Error("the reference is a summary of suite '" + ref.suite_name + "' but the candidate ran suite '" +
                cand.suite_name + "'; compare runs of the same suite");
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
  if (ref.suite_digest != cand.suite_digest)
    r.notes.push_back("The suite digests differ (reference `" + ref.suite_digest + "`, candidate `" +
                      cand.suite_digest + "`): expected when the candidate swaps a policy checkpoint; trials are "
                      "still paired by trial key.");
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
    if (x.paired && (x.shared < rc.n || x.shared < cc.n))
      r.notes.push_back(fmt::format("{}/{}: paired on the {} trials both runs share (reference {}, candidate {}).",
                                    x.terrain, x.policy, x.shared, rc.n, cc.n));
    r.cells.push_back(x);
  }
  if (any_unpaired)
    r.notes.push_back("Cells marked *unpaired* share no trial keys with the reference (another suite seed?): "
                      "they are judged with a two-proportion z test on the pooled rates instead of McNemar.");
  return r;
}

std::string gateMarkdown(const GateResult& r, const std::string& ref_label, const Summary& ref,
                         const std::string& cand_label, const Summary& cand) {
  auto pct = [](double v) { return fmt::format("{:.1f} %", 100.0 * v); };
  auto p_str = [](double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p); };
  std::string md;
  const int n_reg = r.regressions();
  if (n_reg == 0)
    md += fmt::format("### gecco-bench regression gate: PASS (no regression in {} cells)\n\n", r.cells.size());
  else
    md += fmt::format("### gecco-bench regression gate: FAIL ({} of {} cells regressed)\n\n", n_reg, r.cells.size());
  md += fmt::format("- reference: `{}` (suite `{}`, revision `{}`, {} trials)\n", ref_label, ref.suite_name,
                    ref.revision, ref.total_trials);
  md += fmt::format("- candidate: `{}` (suite `{}`, revision `{}`, {} trials)\n\n", cand_label, cand.suite_name,
                    cand.revision, cand.total_trials);
  md += "| terrain | policy | reference | candidate | delta | trials | lost | gained | p | verdict |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& c : r.cells) {
    const std::string verdict = c.verdict == Verdict::Regression ? "**REGRESSION**" : verdictName(c.verdict);
    md += fmt::format("| {} | {} | {} | {} | {:+.1f} pp | {} | {} | {} | {} | {} |\n", c.terrain, c.policy,
                      pct(c.ref_rate), pct(c.cand_rate), 100.0 * c.delta,
                      c.paired ? std::to_string(c.shared) : fmt::format("{} / {} *unpaired*", c.n_ref, c.n_cand),
                      c.paired ? std::to_string(c.b) : "-", c.paired ? std::to_string(c.c) : "-", p_str(c.p), verdict);
  }
  md += fmt::format(
      "\nRule: a cell regresses when its success rate drops by more than {:.1f} percentage points **and** the "
      "exact two-sided McNemar test on the paired trials (matched by trial key; *lost* = passed in the reference, "
      "failed in the candidate; *gained* = the reverse) gives p < {}. Rates and delta are over the compared "
      "trials.\n",
      100.0 * r.options.tolerance, r.options.alpha);
  if (!r.untested.empty()) {
    md += "\nNot gated (no reference):";
    for (const auto& u : r.untested) md += " `" + u + "`";
    md += "\n";
  }
  for (const auto& n : r.notes) md += "\n> " + n + "\n";
  return md;
}

}  // namespace gecco::report
