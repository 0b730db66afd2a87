// gecco-bench trace: one trial of a suite re-run alone and recorded at every policy step, to see
// why it failed (where the feet were, which touched, where the plan wanted them, how the body moved).
#include <fmt/format.h>

#include <fstream>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"

namespace gecco::app {
namespace {

struct TraceArgs {
  std::string suite, terrain, policy, out, robot;
  int seed = 0, trial = 0;
  double time_limit = -1.0;
};

int traceCommand(const TraceArgs& a) {
  eval::Suite suite = eval::loadSuite(findProjectFile(a.suite));
  eval::SuiteOverrides o;
  o.terrains = {a.terrain};
  o.policies = {a.policy};
  o.time_limit = a.time_limit;
  o.robot = a.robot;
  eval::applyOverrides(suite, o);
  const eval::TrialSpec spec =
      eval::findTrial(suite, suite.terrains.front().name, suite.policies.front().name, a.seed, a.trial);
  const std::string out = a.out.empty() ? fmt::format("trace_{}_{}_s{}_t{}.csv", suite.terrains.front().name,
                                                      suite.policies.front().name, a.seed, a.trial)
                                        : a.out;
  eval::SuiteEnvironmentFactory factory(suite);
  // Opened after loading, so that bad input leaves no empty file behind.
  std::ofstream f(out);
  if (!f) throw Error("cannot write " + out);
  const eval::TrialTrace tr = eval::traceTrial(factory, spec);
  eval::writeTraceCsv(tr, f);
  f.close();
  if (!f) throw Error("writing " + out + " failed");
  std::printf("%s\n", eval::trialToJson(tr.result).c_str());
  std::printf("trace: %s (%zu steps of %.3f s)\n", out.c_str(), tr.steps.size(), tr.policy_dt);
  return 0;
}

RegisterCommand reg(15, [](CLI::App& root) {
  auto args = std::make_shared<TraceArgs>();
  CLI::App* c = root.add_subcommand(
      "trace", "Re-run one trial of a suite alone and write its state at every policy step (CSV): why did it fail?");
  c->add_option("suite", args->suite, "Suite file (bench/paper.yaml, bench/smoke.yaml)")->required();
  c->add_option("--terrain", args->terrain, "Terrain name (or file), as in `run --terrain`")->required();
  c->add_option("--policy", args->policy, "Policy name of the suite, or name=path.yaml, as in `run --policy`")->required();
  c->add_option("--seed", args->seed, "Seed index (0-based), the record's \"seed\"")->check(CLI::NonNegativeNumber);
  c->add_option("--trial", args->trial, "Trial index (0-based), the record's \"trial\"")->check(CLI::NonNegativeNumber);
  c->add_option("--out", args->out, "CSV file (default: trace_<terrain>_<policy>_s<seed>_t<trial>.csv)");
  c->add_option("--time-limit", args->time_limit, "Seconds (default: the suite's)");
  c->add_option("--robot", args->robot, "robot.yaml replacing the suite's, as in `run --robot`");
  c->callback([args] { exitCode() = traceCommand(*args); });
});

}  // namespace
}  // namespace gecco::app
