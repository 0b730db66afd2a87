// gecco-bench robustness: the level search (docs/robustness.md). Per policy and terrain, the hardest
// level of one perturbation axis whose pooled success is >= the threshold, by bisection; every
// visited level a full set of paired trials, all into one trials.jsonl that report and gate read
// like any run's.
#include <fmt/format.h>

#include <csignal>
#include <map>
#include <optional>
#include <thread>
#include <tuple>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/level_search.hpp"
#include "gecco/eval/progress.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/eval/run_header.hpp"
#include "gecco/eval/run_record.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/report/report.hpp"

namespace gecco::app {
namespace {
namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void onSearchSignal(int) { g_stop = true; }

struct RobustnessArgs {
  std::string suite;
  std::string out;
  int threads = 0;
  bool resume = false;
  bool no_report = false;
  std::string axis;
  std::vector<double> levels;
  std::optional<double> threshold;
  eval::SuiteOverrides overrides;
};

// Fills the search's flags the command line left out from DIR/search.json (axis, levels,
// threshold): a resumed search is the search that was started.
void readSearchArgs(RobustnessArgs& a) {
  if (const auto sf = eval::readLevelSearchFile(a.out)) {
    if (a.axis.empty()) a.axis = sf->spec.axis;
    if (a.levels.empty() && a.axis == sf->spec.axis) a.levels = sf->levels;
    if (!a.threshold) a.threshold = sf->spec.threshold;
  }
}

using PairLevel = std::tuple<std::string, std::string, std::string>;  // terrain, policy, level label

int robustnessCommand(RobustnessArgs a) {
  if (a.resume && a.out.empty()) throw Error("--resume needs --out <dir> (the folder of the search to continue)");
  if (!a.resume && a.suite.empty()) throw Error("robustness: give a suite file (bench/robustness.yaml)");
  if (a.out.empty()) throw Error("robustness: give --out <dir> (the search's folder; --resume continues it)");
  eval::Suite suite;
  if (a.resume) {
    eval::ResumeArgs r{a.suite, a.overrides, ""};
    suite = eval::resumedSuite(a.out, r, "the suite file and the flags the search started with");
    a.suite = r.suite_file;
    a.overrides = r.overrides;
    readSearchArgs(a);
  } else {
    suite = eval::loadSuite(findProjectFile(a.suite));
    eval::applyOverrides(suite, a.overrides);
  }
  const eval::LevelSearchSpec spec = eval::applySearchFlags(suite, a.axis, a.levels, a.threshold);
  if (!suite.variants.empty())
    throw Error("robustness: the suite has physics_variants; a level search runs one physics (give its engine and "
                "options without variants)");
  const std::vector<double> values = eval::axisLevels(suite, spec.axis);

  eval::SuiteEnvironmentFactory factory(suite);
  const eval::RunHeader header = eval::runHeader(factory, eval::Shard{});
  for (const auto& line : header.perturbations) log::info("perturbation {}", line);
  eval::ResultsWriter writer(a.out, header, a.resume);
  if (!a.resume || !pathExists(fs::path(a.out) / eval::kRunRecordFile)) eval::writeRunRecord(a.out, {a.suite, "", a.overrides});
  eval::writeLevelSearchFile(a.out, spec, values);

  // Complete-level counts from the records so far; the search's state follows from them alone.
  const std::int64_t per_level = std::int64_t(suite.num_seeds) * suite.trials_per_seed;
  std::map<PairLevel, eval::LevelCount> counts;
  for (const auto& r : writer.resumed()) {
    auto& c = counts[{r.terrain, r.policy, r.level}];
    ++c.n;
    c.successes += r.success ? 1 : 0;
  }
  const auto all = eval::enumerateTrials(suite);
  const std::size_t n_levels = suite.levels.size(), n_pol = suite.policies.size();
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool quiet = log::level() >= log::Level::Warn;
  std::size_t ran = 0;
  double wall = 0.0;
  std::signal(SIGINT, onSearchSignal);
  std::signal(SIGTERM, onSearchSignal);
  for (int round = 1; !g_stop; ++round) {
    // Every pair's next level, all in one batch of work: the pairs advance together, so the
    // threads stay busy however many levels each pair still has to visit.
    std::vector<eval::TrialSpec> todo;
    std::string pending;
    for (std::size_t t = 0; t < suite.terrains.size(); ++t)
      for (std::size_t p = 0; p < n_pol; ++p) {
        const std::string& terrain = suite.terrains[t].name;
        const std::string& policy = suite.policies[p].name;
        const eval::Bisection b = eval::bisectLevels(int(n_levels), spec.threshold, [&](int l) {
          const auto it = counts.find({terrain, policy, suite.levels[std::size_t(l)]});
          return it != counts.end() && it->second.n >= per_level ? std::optional<eval::LevelCount>(it->second)
                                                                   : std::nullopt;
        });
        if (b.done()) continue;
        pending += fmt::format("{}{}/{} at {}", pending.empty() ? "" : ", ", terrain, policy,
                               suite.levels[std::size_t(b.pending)]);
        // enumerateTrials' order: terrain, policy, level, seed, trial (no variants).
        const std::size_t first = ((t * n_pol + p) * n_levels + std::size_t(b.pending)) * std::size_t(per_level);
        for (std::size_t i = first; i < first + std::size_t(per_level); ++i) {
          const eval::TrialSpec& s = all[i];
          const eval::TrialId id{terrain, policy, s.key.seed_index, s.key.trial_index, "",
                                 suite.levels[std::size_t(s.level_index)]};
          if (!writer.isDone(id)) todo.push_back(s);
        }
      }
    if (pending.empty()) break;
    log::info("search round {}: {} trials ({})", round, todo.size(), pending);
    std::optional<eval::Progress> progress;
    if (!quiet) progress.emplace(todo.size(), 0, eval::Progress::stderrIsTerminal());
    eval::RunnerOptions ro;
    ro.threads = threads;
    ro.batch_size = suite.batch_size;
    ro.stop = &g_stop;
    ro.on_result = [&](const eval::TrialResult& r) {
      writer.append(r);
      auto& c = counts[{r.terrain, r.policy, r.level}];
      ++c.n;
      c.successes += r.success ? 1 : 0;
      if (progress) progress->add(r.success);
    };
    const auto t0 = std::chrono::steady_clock::now();
    eval::runTrials(todo, factory, ro);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ran += todo.size();
    if (progress) progress->finish();
  }
  writer.close();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const std::size_t in_file = writer.resumed().size() + writer.written();
  if (g_stop) {
    std::fprintf(stderr, "interrupted: %zu trials are kept in %s; continue with:\n  %s robustness --resume --out %s\n",
                 in_file, writer.path().string().c_str(), selfCommand().c_str(), shellWord(a.out).c_str());
    exitCode() = 130;
    return 130;
  }
  eval::sortResultsFile(a.out);
  const std::size_t grid = eval::totalTrials(suite);
  std::printf("level search of %s over %zu levels (threshold %g): ran %zu trials in %.1f s with %d threads; the search "
              "holds %zu trials of the full grid's %zu (%zu levels x %zu policies x %zu terrains x %d seeds x %d "
              "trials), %.0f %%\n",
              spec.axis.c_str(), n_levels, spec.threshold, ran, wall, threads, in_file, grid, n_levels, n_pol,
              suite.terrains.size(), suite.num_seeds, suite.trials_per_seed,
              grid > 0 ? 100.0 * double(in_file) / double(grid) : 0.0);
  if (!a.no_report) {
    report::RunReportOptions rro;
    rro.suite_file = a.suite;
    const report::Summary s = report::writeRunReport(a.out, {}, rro);
    if (s.level_search)
      for (const auto& p : s.level_search->pairs) {
        const std::string pass = p.passing < 0 ? "none" : p.levels[std::size_t(p.passing)].label;
        std::printf("  %-24s %-22s passing: %s\n", p.policy.c_str(), p.terrain.c_str(), pass.c_str());
      }
    std::printf("report: %s, %s\n", (fs::path(a.out) / "report.md").string().c_str(),
                (fs::path(a.out) / "report.html").string().c_str());
  }
  std::printf("results: %s\n", writer.path().string().c_str());
  return 0;
}

RegisterCommand reg(11, [](CLI::App& root) {
  auto args = std::make_shared<RobustnessArgs>();
  CLI::App* c = root.add_subcommand(
      "robustness", "Level search: per policy and terrain, the hardest level of one perturbation axis that still "
                    "passes (docs/robustness.md)");
  c->add_option("suite", args->suite, "Suite file (bench/robustness_friction.yaml, ...); with --resume, default: --out's run.json");
  c->add_option("--axis", args->axis,
                "The perturbation axis to search: friction_ground, payload, push, observation_noise, motor_strength, "
                "actuation_latency, observation_latency (default: the suite's search: block)");
  c->add_option("--levels", args->levels, "The axis's levels, easiest first: L1,L2,... (default: the suite's)")
      ->delimiter(',');
  c->add_option_function<double>("--threshold", [args](const double& v) { args->threshold = v; },
                                 "A level passes at pooled success >= this, in (0, 1] (default: the suite's, else 0.8)");
  c->add_option("--out", args->out, "The search's folder (trials.jsonl, search.json, the report)");
  c->add_option("--threads,-j", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 4096));
  c->add_flag("--resume", args->resume, "Continue the search in --out from its records");
  c->add_flag("--no-report", args->no_report, "Skip the report files at the end");
  auto& o = args->overrides;
  c->add_option("--only", o.only, "Search just these policies of the suite: NAME[,NAME...]")->delimiter(',');
  c->add_option("--terrain", o.terrains, "Terrain name or file replacing the suite's terrains (repeatable)");
  c->add_option_function<int>("--trials", [args](const int& v) { args->overrides.trials_per_seed = v; },
                              "Trials per seed (at least 1)");
  c->add_option_function<int>("--seeds", [args](const int& v) { args->overrides.num_seeds = v; },
                              "Seeds per terrain (at least 1)");
  c->add_option_function<double>("--time-limit", [args](const double& v) { args->overrides.time_limit = v; },
                                 "Seconds per trial (0.1 to 3600)");
  c->callback([args] { exitCode() = robustnessCommand(*args); });
});

}  // namespace
}  // namespace gecco::app
