// gecco-bench run: the main job. Suite -> trials -> batched runner -> trials.jsonl -> report.
#include <fmt/format.h>

#include <csignal>
#include <fstream>
#include <optional>
#include <cstdlib>
#include <ctime>
#include <thread>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/contract.hpp"
#include "gecco/eval/episode.hpp"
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
extern "C" void onSignal(int) { g_stop = true; }

struct RunArgs {
  std::string suite;
  std::string out;
  int threads = 0;
  std::string shard;
  bool resume = false;
  bool no_report = false;
  bool check = false;
  long exit_after = -1;  // test hook: die like `kill -9` after this many trials were written
  eval::SuiteOverrides overrides;
};

std::string defaultRunDir(const eval::Suite& s, const std::string& shard) {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::gmtime(&t));
  std::string name = s.name + "_" + buf;
  if (!shard.empty()) {
    std::string sh = shard;
    for (char& c : sh)
      if (c == '/') c = '-';
    name += "_shard" + sh;
  }
  return (runsRoot() / name).string();
}

// The command that continues this run: run.json in the folder holds the suite and every override.
std::string resumeCommand(const std::string& out) { return selfCommand() + " run --resume --out " + shellWord(out); }

int runCommand(RunArgs a) {
  if (a.resume && a.out.empty()) throw Error("--resume needs --out <run dir> (the directory of the run to continue)");
  if (!a.resume && a.suite.empty()) throw Error("run: give a suite file (bench/paper.yaml, bench/smoke.yaml)");
  const bool quiet = log::level() >= log::Level::Warn;
  eval::Suite suite;
  if (a.resume) {
    eval::ResumeArgs r{a.suite, a.overrides, a.shard};
    suite = eval::resumedSuite(a.out, r, "the suite file and the overrides the run was started with");
    a.suite = r.suite_file;
    a.overrides = r.overrides;
    a.shard = r.shard;
  } else {
    suite = eval::loadSuite(findProjectFile(a.suite));
    eval::applyOverrides(suite, a.overrides);
  }

  eval::Shard shard;
  if (!a.shard.empty()) shard = eval::Shard::parse(a.shard, "--shard");
  const std::string out = a.out.empty() ? defaultRunDir(suite, a.shard) : a.out;

  // Load everything (robot, terrains, policies, checkpoints) before opening the output, so that bad
  // input fails before anything is written.
  eval::SuiteEnvironmentFactory factory(suite);

  const eval::RunHeader header = eval::runHeader(factory, shard);
  for (const auto& c : header.contracts) log::info("contract {}", c);
  for (const auto& id : header.identities) log::info("identity {}", id.line());
  for (const auto& line : header.variant_params) log::info("physics variant {}", line);
  for (const auto& line : header.perturbations) log::info("perturbation {}", line);
  if (a.check) {
    // Everything a task would load has loaded: what it would fail on, it fails on here, once.
    const std::size_t mine = eval::shardTrials(eval::enumerateTrials(suite), shard).size();
    std::printf("check ok: suite %s (%s), %zu of %zu trials in %s%s, would write %s\n", suite.name.c_str(),
                header.suite_digest.c_str(), mine, eval::totalTrials(suite),
                shard.count > 1 ? "shard " : "the run", shard.count > 1 ? shard.str().c_str() : "", out.c_str());
    return 0;
  }
  eval::ResultsWriter writer(out, header, a.resume);
  if (!a.resume || !pathExists(fs::path(out) / eval::kRunRecordFile)) eval::writeRunRecord(out, {a.suite, a.shard, a.overrides});

  const auto all = eval::enumerateTrials(suite);
  std::vector<eval::TrialSpec> todo;
  std::size_t mine = 0;
  for (const auto& t : eval::shardTrials(all, shard)) {
    ++mine;
    const eval::TrialId id{t.key.terrain, suite.policies[static_cast<std::size_t>(t.policy_index)].name,
                           t.key.seed_index, t.key.trial_index,
                           t.variant_index < 0 ? "" : suite.variants[static_cast<std::size_t>(t.variant_index)].name,
                           t.level_index < 0 ? "" : suite.levels[static_cast<std::size_t>(t.level_index)]};
    if (!writer.isDone(id)) todo.push_back(t);
  }
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  log::info("suite {} ({}): {} terrains x {} policies{}{} x {} seeds x {} trials; this run: {} trials ({} done before), "
            "{} threads, batch {}, writing {}",
            suite.name, suite.digest(), suite.terrains.size(), suite.policies.size(),
            suite.variants.empty() ? std::string() : fmt::format(" x {} physics variants", suite.variants.size()),
            suite.levels.empty() ? std::string() : fmt::format(" x {} perturbation levels", suite.levels.size()),
            suite.num_seeds,
            suite.trials_per_seed, todo.size(), mine - todo.size(), threads, suite.batch_size, writer.path().string());

  // -q: no progress lines (errors and the interruption notice still go to stderr).
  std::optional<eval::Progress> progress;
  if (!quiet) progress.emplace(mine, mine - todo.size(), eval::Progress::stderrIsTerminal());
  eval::RunnerOptions ro;
  ro.threads = threads;
  ro.batch_size = suite.batch_size;
  ro.stop = &g_stop;
  long appended = 0;
  ro.on_result = [&](const eval::TrialResult& r) {
    writer.append(r);
    log::debug("trial {} {} s{} t{}: {} at {:.2f} s, {:.2f} m", r.terrain, r.policy, r.seed_index, r.trial_index,
               eval::outcomeName(r.outcome), r.time, r.distance);
    if (progress) progress->add(r.success);
    if (a.exit_after >= 0 && ++appended >= a.exit_after) std::_Exit(137);
  };
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    eval::runTrials(todo, factory, ro);
  } catch (const Error& e) {
    // A full disk: the file keeps whole records only; say how to continue once there is space.
    if (!writer.failed()) throw;
    if (progress) progress->finish();
    throw Error(std::string(e.what()) + ":\n  " + resumeCommand(out));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress->finish();
  writer.close();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (g_stop) {
    std::fprintf(stderr,
                 "interrupted: %zu trials are kept in %s; continue with (the suite and overrides are in %s):\n"
                 "  %s\n",
                 writer.written() + (mine - todo.size()), writer.path().string().c_str(),
                 (fs::path(out) / eval::kRunRecordFile).string().c_str(), resumeCommand(out).c_str());
    exitCode() = 130;
    return 130;
  }
  try {
    eval::sortResultsFile(out);
  } catch (const Error& e) {
    // The sort writes a sorted copy beside the file and renames it: on a full disk the copy fails
    // and the file stays as the run wrote it, whole and complete, only in finishing order.
    throw Error(std::string(e.what()) + "\n  every trial of the run is kept in " + writer.path().string() +
                " (whole lines, in the order they finished); sorting it writes a copy, which needs as much free space "
                "again: free space, then sort it and write the report with\n  " + resumeCommand(out));
  }
  if (quiet) {
    if (!a.no_report && shard.count == 1) {
      report::RunReportOptions ro;
      ro.suite_file = a.suite;
      report::writeRunReport(out, {}, ro);
    }
    return 0;
  }
  std::printf("ran %zu trials in %.1f s (%.2f trials/s) with %d threads\n", todo.size(), wall,
              wall > 0 ? static_cast<double>(todo.size()) / wall : 0.0, threads);
  if (!a.no_report && shard.count == 1) {
    report::RunReportOptions ro;
    ro.suite_file = a.suite;
    report::writeRunReport(out, {}, ro);
    // Joined as paths: `--out DIR/` printed "DIR//report.md".
    std::printf("report: %s, %s\n", (fs::path(out) / "report.md").string().c_str(),
                (fs::path(out) / "report.html").string().c_str());
  } else if (shard.count > 1) {
    std::printf("shard %s done: merge the parts with `%s merge <dirs> --out <dir>`\n", shard.str().c_str(),
                selfCommand().c_str());
  }
  std::printf("results: %s\n", writer.path().string().c_str());
  return 0;
}

RegisterCommand reg(10, [](CLI::App& root) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* c = root.add_subcommand("run", "Run a benchmark suite (the paper's: bench/paper.yaml)");
  c->add_option("suite", args->suite,
                "Suite file (bench/paper.yaml, bench/smoke.yaml); with --resume, default: the one in --out's run.json");
  c->add_option("--out", args->out, "Run directory (default: results/runs/<suite>_<time>)");
  c->add_option("--threads,-j", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 4096));
  c->add_option("--shard", args->shard, "Run part i of N (0-based: 0/3, 1/3, 2/3), merge with `gecco-bench merge`");
  c->add_flag("--resume", args->resume,
              "Continue an interrupted run in --out, with the suite and overrides recorded in its run.json");
  c->add_flag("--no-report", args->no_report, "Skip the report files at the end");
  c->add_flag("--check", args->check,
              "Load and check everything the run needs (suite, overrides, robot, terrains, policies, checkpoints), "
              "run nothing, write nothing (scripts/slurm/submit does this before submitting)");
  auto& o = args->overrides;
  // Checked at parse time too, so that a document showing the old `--policy NAME` fails DocCommands.
  c->add_option("--policy", o.policies,
                "NAME=path.yaml: add a policy, or replace the file of the suite's policy NAME; the others stay (repeatable)")
      ->check([](const std::string& v) -> std::string {
        if (v.find('=') != std::string::npos) return {};
        return "expected NAME=path.yaml (to run only the suite's '" + v + "', use --only " + v + ")";
      });
  c->add_option("--only", o.only, "Run just these policies of the suite (after --policy): NAME[,NAME...]")
      ->delimiter(',');
  c->add_option("--checkpoint", o.checkpoints,
                "NAME=model.onnx: the checkpoint of policy NAME, keeping its policy file (repeatable)");
  c->add_option("--terrain", o.terrains, "Terrain name or file replacing the suite's terrains (repeatable)");
  c->add_option("--robot", o.robot, "robot.yaml replacing the suite's (its digest becomes the suite's)");
  // Through functions, so that a value given (even 0 or -1) is checked by applyOverrides, never
  // taken for "not given".
  c->add_option_function<int>("--trials", [args](const int& v) { args->overrides.trials_per_seed = v; },
                              "Trials per seed (at least 1)");
  c->add_option_function<int>("--seeds", [args](const int& v) { args->overrides.num_seeds = v; },
                              "Seeds per terrain (at least 1)");
  c->add_option_function<int>("--batch", [args](const int& v) { args->overrides.batch_size = v; },
                              "Environments per worker stepped in lockstep (at least 1)");
  c->add_option_function<double>("--time-limit", [args](const double& v) { args->overrides.time_limit = v; },
                                 "Seconds per trial (0.1 to 3600)");
  c->add_option_function<std::string>("--engine", [args](const std::string& v) { args->overrides.engine = v; },
                                      "Physics engine of every trial: bullet or mujoco (default: the suite's engine:)");
  c->add_option("--debug-exit-after", args->exit_after,
                 "Testing: end the process abruptly (as kill -9) after N trials were written")
      ->group("");
  c->callback([args] { exitCode() = runCommand(*args); });
});

}  // namespace
}  // namespace gecco::app
