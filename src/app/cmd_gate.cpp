// gecco-bench gate: "is checkpoint B worse than checkpoint A on the same suite?" The reference is A's
// summary (a committed summary.json or an artifact of A's run), the candidate is B's run; cells
// pair by policy role, so B may run under another name or from a renamed file.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/roles.hpp"
#include "gecco/report/stats.hpp"
#include "gecco/report/summary.hpp"

namespace gecco::app {
namespace {

struct GateArgs {
  std::string reference;
  std::string candidate;
  std::vector<std::string> roles;
  double tolerance = 0.05;
  double alpha = 0.05;
  std::string markdown_out;
  bool strict_physics = false;
};

RegisterCommand reg(73, [](CLI::App& root) {
  auto args = std::make_shared<GateArgs>();
  CLI::App* cmd = root.add_subcommand(
      "gate",
      "Is checkpoint B worse than checkpoint A? Judge B's run against A's summary, cell by cell, paired by "
      "policy role. Exit 0: pass, 1: regression, 2: bad input");
  cmd->add_option("--reference", args->reference, "A's summary.json (committed or an artifact), or A's run folder")
      ->required();
  cmd->add_option("--candidate", args->candidate, "B's run folder (or its summary.json)")->required();
  cmd->add_option("--role", args->roles,
                  "CANDIDATE=REFERENCE: judge the candidate's policy CANDIDATE as the reference's REFERENCE "
                  "(repeatable; default: the policy names both have)");
  cmd->add_option("--tolerance", args->tolerance,
                  "Largest allowed drop of a cell's success rate, as a fraction (0.05 = 5 percentage points)")
      ->capture_default_str();
  cmd->add_option("--alpha", args->alpha, "Significance level of the paired McNemar test")->capture_default_str();
  cmd->add_option("--markdown", args->markdown_out,
                  "Also write the verdict to this file (append it to $GITHUB_STEP_SUMMARY in a CI job)");
  cmd->add_flag("--strict-physics", args->strict_physics,
                "A regression within the reference's physics sensitivity (its outcome flips between physics "
                "variants) fails too; without it such a cell is reported but passes (docs/ci.md)");
  cmd->callback([args] {
    const report::Summary ref = report::loadSummary(args->reference);
    const report::Summary cand_run = report::loadSummary(args->candidate);
    std::string note;
    const auto roles = report::pairRoles(args->roles, ref, cand_run, &note);
    const report::Summary cand = report::applyRoles(cand_run, roles);
    report::GateOptions opt;
    opt.tolerance = args->tolerance;
    opt.alpha = args->alpha;
    opt.strict_physics = args->strict_physics;
    for (const auto& r : roles) opt.policies.push_back(r.second);
    report::GateResult r = report::compareSummaries(ref, cand, opt);
    if (!note.empty()) r.notes.insert(r.notes.begin(), note);
    const std::string md = report::gateMarkdown(r, args->reference, ref, args->candidate, cand);
    std::printf("%s", md.c_str());
    if (!args->markdown_out.empty()) {
      std::ofstream out(args->markdown_out, std::ios::binary | std::ios::trunc);
      out << md;
      if (!out) throw Error("cannot write '" + args->markdown_out + "'");
    }
    exitCode() = r.regression() ? 1 : 0;
  });
});

struct PowerArgs {
  std::vector<double> drops;
  double gained = 0.0;
  double alpha = 0.05;
  double tolerance = 0.05;
  double power = 0.8;
  std::vector<long> trials;
};

// Sizing a CI suite: how many paired trials per cell the gate needs to flag a given drop, and what
// a given number of trials can flag. Exact (report::gatePower), no normal approximation.
RegisterCommand reg_power(74, [](CLI::App& root) {
  auto a = std::make_shared<PowerArgs>();
  CLI::App* cmd = root.add_subcommand(
      "power", "How many paired trials per cell the gate needs to detect a drop (exact McNemar power), and what N "
               "trials per cell can detect");
  cmd->add_option("--drop", a->drops, "True drop of the success rate to detect, a fraction (repeatable; default 0.05 0.10)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--gained", a->gained,
                  "Share of trials the candidate passes where the reference failed (noise in both directions); the "
                  "candidate then loses drop + gained of the trials")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--alpha", a->alpha, "The gate's significance level")->capture_default_str();
  cmd->add_option("--tolerance", a->tolerance, "The gate's tolerance (a fraction)")->capture_default_str();
  cmd->add_option("--power", a->power, "Wanted probability of flagging the drop")->capture_default_str();
  cmd->add_option("--trials", a->trials, "Paired trials per cell: print the smallest detectable drop and the power "
                                         "for each --drop (repeatable)")
      ->check(CLI::PositiveNumber);
  cmd->callback([a] {
    if (!(a->alpha > 0.0 && a->alpha < 1.0)) throw Error(fmt::format("--alpha {}: expected a value in (0, 1)", a->alpha));
    if (!(a->tolerance >= 0.0 && a->tolerance < 1.0))
      throw Error(fmt::format("--tolerance {}: expected a fraction in [0, 1)", a->tolerance));
    if (!(a->power > 0.0 && a->power < 1.0)) throw Error(fmt::format("--power {}: expected a value in (0, 1)", a->power));
    if (a->drops.empty()) a->drops = {0.05, 0.10};
    for (double d : a->drops)
      if (d + 2.0 * a->gained > 1.0)
        throw Error(fmt::format("--drop {} with --gained {}: the lost ({}) and gained shares exceed all trials", d,
                                a->gained, d + a->gained));
    std::printf("gate: tolerance %.3g, alpha %.3g (exact two-sided McNemar; at least %lld lost with none gained "
                "for p < alpha); per trial: lost with p = drop + %.3g, gained with p = %.3g\n",
                a->tolerance, a->alpha, static_cast<long long>(report::mcnemarMinLost(a->alpha)), a->gained, a->gained);
    for (long n : a->trials) {
      const double m = report::minDetectableDrop(n, n, a->alpha, a->tolerance);
      std::printf("%ld trials per cell: smallest detectable drop %.1f pp (every change a loss)\n", n, 100.0 * m);
      for (double d : a->drops)
        std::printf("  power to flag a %.1f pp drop: %.3f\n", 100.0 * d,
                    report::gatePower(n, d + a->gained, a->gained, a->alpha, a->tolerance));
    }
    if (!a->trials.empty()) return;
    for (double d : a->drops) {
      const std::int64_t n = report::trialsForPower(d + a->gained, a->gained, a->alpha, a->tolerance, a->power);
      if (n == 0)
        std::printf("%.1f pp drop: power %.2f not reached with up to 5000 trials per cell%s\n", 100.0 * d, a->power,
                    d <= a->tolerance + 1e-12 ? " (the drop is not above the tolerance: lower --tolerance)" : "");
      else
        std::printf("%.1f pp drop: %lld paired trials per cell (power %.3f)\n", 100.0 * d, static_cast<long long>(n),
                    report::gatePower(n, d + a->gained, a->gained, a->alpha, a->tolerance));
    }
  });
});

}  // namespace
}  // namespace gecco::app
