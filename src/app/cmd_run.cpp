// gecco-bench run: the main job. Suite -> trials -> batched runner -> trials.jsonl -> report.
#include <fmt/format.h>

#include <csignal>
#include <cstdlib>
#include <ctime>
#include <thread>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/contract.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/progress.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/report/report.hpp"

namespace gecco::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop = true; }

struct RunArgs {
  std::string suite;
  std::string out;
  int threads = 0;
  std::string shard;
  bool resume = false;
  bool no_report = false;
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
  return (projectRoot() / "results" / "runs" / name).string();
}

int runCommand(const RunArgs& a) {
  eval::Suite suite = eval::loadSuite(findProjectFile(a.suite));
  eval::applyOverrides(suite, a.overrides);

  eval::Shard shard;
  if (!a.shard.empty()) shard = eval::Shard::parse(a.shard, "--shard");
  if (a.resume && a.out.empty()) throw Error("--resume needs --out <run dir> (the directory of the run to continue)");
  const std::string out = a.out.empty() ? defaultRunDir(suite, a.shard) : a.out;

  // Load everything (robot, terrains, policies, checkpoints) before opening the output, so that bad
  // input fails before anything is written.
  eval::SuiteEnvironmentFactory factory(suite);

  eval::RunHeader header;
  header.suite_name = suite.name;
  header.suite_digest = suite.digest();
  header.revision = gitRevision();
  header.sim_params = factory.simParameters();
  for (const auto& c : eval::suiteContracts(factory)) {
    header.contracts.push_back(c.line());
    log::info("contract {}", header.contracts.back());
  }
  for (std::size_t i = 0; i < suite.policies.size(); ++i) {
    header.identities.push_back(policy::identify(suite.policies[i].name, factory.policy(static_cast<int>(i)).spec));
    log::info("identity {}", header.identities.back().line());
  }
  header.shard = shard;
  for (const auto& t : suite.terrains) header.terrains.push_back(t.name);
  for (const auto& p : suite.policies) header.policies.push_back(p.name);
  header.seeds = static_cast<std::uint32_t>(suite.num_seeds);
  header.trials = static_cast<std::uint32_t>(suite.trials_per_seed);
  eval::ResultsWriter writer(out, header, a.resume);

  const auto all = eval::enumerateTrials(suite);
  std::vector<eval::TrialSpec> todo;
  std::size_t mine = 0;
  for (const auto& t : eval::shardTrials(all, shard)) {
    ++mine;
    const eval::TrialId id{t.key.terrain, suite.policies[static_cast<std::size_t>(t.policy_index)].name,
                           t.key.seed_index, t.key.trial_index};
    if (!writer.isDone(id)) todo.push_back(t);
  }
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  log::info("suite {} ({}): {} terrains x {} policies x {} seeds x {} trials; this run: {} trials ({} done before), "
            "{} threads, batch {}, writing {}",
            suite.name, suite.digest(), suite.terrains.size(), suite.policies.size(), suite.num_seeds,
            suite.trials_per_seed, todo.size(), mine - todo.size(), threads, suite.batch_size, writer.path().string());

  eval::Progress progress(mine, mine - todo.size(), eval::Progress::stderrIsTerminal());
  eval::RunnerOptions ro;
  ro.threads = threads;
  ro.batch_size = suite.batch_size;
  ro.stop = &g_stop;
  long appended = 0;
  ro.on_result = [&](const eval::TrialResult& r) {
    writer.append(r);
    progress.add(r.success);
    if (a.exit_after >= 0 && ++appended >= a.exit_after) std::_Exit(137);
  };
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto t0 = std::chrono::steady_clock::now();
  eval::runTrials(todo, factory, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();
  writer.close();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (g_stop) {
    std::fprintf(stderr,
                 "interrupted: %zu trials are kept in %s; continue with:\n  gecco-bench run %s --resume --out %s\n",
                 writer.written() + (mine - todo.size()), writer.path().string().c_str(), a.suite.c_str(), out.c_str());
    exitCode() = 130;
    return 130;
  }
  eval::sortResultsFile(out);
  std::printf("ran %zu trials in %.1f s (%.2f trials/s) with %d threads\n", todo.size(), wall,
              wall > 0 ? static_cast<double>(todo.size()) / wall : 0.0, threads);
  if (!a.no_report && shard.count == 1) {
    report::RunReportOptions ro;
    ro.suite_file = a.suite;
    report::writeRunReport(out, {}, ro);
    std::printf("report: %s/report.md, %s/report.html\n", out.c_str(), out.c_str());
  } else if (shard.count > 1) {
    std::printf("shard %s done: merge the parts with `gecco-bench merge <dirs> --out <dir>`\n", shard.str().c_str());
  }
  std::printf("results: %s\n", writer.path().string().c_str());
  return 0;
}

RegisterCommand reg(10, [](CLI::App& root) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* c = root.add_subcommand("run", "Run a benchmark suite (the paper's: bench/paper.yaml)");
  c->add_option("suite", args->suite, "Suite file (bench/paper.yaml, bench/smoke.yaml)")->required();
  c->add_option("--out", args->out, "Run directory (default: results/runs/<suite>_<time>)");
  c->add_option("--threads,-j", args->threads, "Worker threads (default: all cores)");
  c->add_option("--shard", args->shard, "Run part i of N (0-based: 0/3, 1/3, 2/3), merge with `gecco-bench merge`");
  c->add_flag("--resume", args->resume, "Continue an interrupted run in --out");
  c->add_flag("--no-report", args->no_report, "Skip the report files at the end");
  c->add_option("--policy", args->overrides.policies, "name=path.yaml to replace the suite's policies, or a name to keep only it (repeatable)");
  c->add_option("--terrain", args->overrides.terrains, "Terrain name or file replacing the suite's terrains (repeatable)");
  c->add_option("--robot", args->overrides.robot, "robot.yaml replacing the suite's (its digest becomes the suite's)");
  c->add_option("--trials", args->overrides.trials_per_seed, "Trials per seed");
  c->add_option("--seeds", args->overrides.num_seeds, "Seeds per terrain");
  c->add_option("--batch", args->overrides.batch_size, "Environments per worker stepped in lockstep");
  c->add_option("--time-limit", args->overrides.time_limit, "Seconds per trial");
  c->add_option("--debug-exit-after", args->exit_after,
                 "Testing: end the process abruptly (as kill -9) after N trials were written")
      ->group("");
  c->callback([args] { exitCode() = runCommand(*args); });
});

}  // namespace
}  // namespace gecco::app
