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
#include "gecco/report/stats.hpp"
#include "gecco/report/summary.hpp"
#include "verdict_options.hpp"

namespace gecco::app {
namespace {

struct GateArgs {
  std::string reference;
  std::string candidate;
  std::vector<std::string> roles;
  VerdictArgs verdict;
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
  addVerdictOptions(cmd, args->verdict);
  cmd->callback([args] {
    const report::GateOptions opt = args->verdict.options();
    const report::Summary ref = report::loadSummary(args->reference);
    const report::Summary cand_run = report::loadSummary(args->candidate);
    report::Summary cand;
    const report::GateResult r = report::gateByRole(ref, cand_run, args->roles, opt, &cand);
    exitCode() = reportVerdict(r, report::gateMarkdown(r, args->reference, ref, args->candidate, cand), args->verdict);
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
    report::GateOptions gate;
    gate.tolerance = a->tolerance;
    gate.alpha = a->alpha;
    report::checkGateOptions(gate);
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
