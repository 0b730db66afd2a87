// gecco-bench run: the main job. Suite -> trials -> batched runner -> trials.jsonl -> report.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <csignal>
#include <fstream>
#include <limits>
#include <optional>
#include <cstdlib>
#include <ctime>
#include <thread>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/json.hpp"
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
  long exit_after = -1;  // test hook: die like `kill -9` after this many trials were written
  eval::SuiteOverrides overrides;
};

// A run folder's run.json: the suite file and the overrides it was started with, so that
// `run --resume --out DIR` alone continues a run started with --terrain, --policy, --trials, ...
// (its digest then matches the header's). Paths are stored absolute: a resume may start elsewhere.
constexpr const char* kRunArgsFile = "run.json";

std::string absolutePath(const std::string& p) { return fs::absolute(findProjectFile(p)).lexically_normal().string(); }

// NAME=path with the path made absolute.
std::string absoluteAssignment(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos) return arg;
  return arg.substr(0, eq + 1) + absolutePath(arg.substr(eq + 1));
}

nlohmann::json runArgsJson(const std::string& suite_file, const std::string& shard, const eval::SuiteOverrides& o) {
  nlohmann::json j;
  j["format"] = "gecco-bench-run-args";
  j["version"] = 1;
  j["suite"] = absolutePath(suite_file);
  if (!shard.empty()) j["shard"] = shard;
  nlohmann::json ov = nlohmann::json::object();
  auto list = [&](const char* key, const std::vector<std::string>& v, bool paths) {
    if (v.empty()) return;
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : v) a.push_back(paths ? absoluteAssignment(x) : x);
    ov[key] = a;
  };
  list("policy", o.policies, true);
  list("checkpoint", o.checkpoints, true);
  list("only", o.only, false);
  std::vector<std::string> terrains;
  for (const auto& t : o.terrains)
    terrains.push_back(t.find('/') != std::string::npos || fs::path(t).has_extension() ? absolutePath(t) : t);
  list("terrain", terrains, false);
  if (!o.robot.empty()) ov["robot"] = absolutePath(o.robot);
  if (o.trials_per_seed) ov["trials"] = *o.trials_per_seed;
  if (o.num_seeds) ov["seeds"] = *o.num_seeds;
  if (o.batch_size) ov["batch"] = *o.batch_size;
  if (o.time_limit) ov["time_limit"] = *o.time_limit;
  j["overrides"] = ov;
  return j;
}

void writeRunArgs(const fs::path& dir, const nlohmann::json& j) {
  const fs::path file = dir / kRunArgsFile, tmp = dir / (std::string(kRunArgsFile) + ".tmp");
  {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    // The data reaches the disk at close: a full disk shows only there (an empty run.json would
    // make the folder impossible to resume by itself).
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error("cannot write " + file.string() + " (the run's suite and overrides, for --resume)");
    }
  }
  fs::rename(tmp, file);
}

// Fills `a` from DIR/run.json: the suite when not given, the overrides when none are given.
void readRunArgs(RunArgs& a) {
  const fs::path file = fs::path(a.out) / kRunArgsFile;
  if (!fs::exists(file)) {
    if (a.suite.empty())
      throw Error("--resume --out " + a.out + ": " + file.string() +
                  " not found (a run folder from before run.json, or not a run folder): give the suite file and "
                  "the overrides the run was started with");
    return;
  }
  // core JsonValue, like every file the harness reads back: a hand-edited run.json gets file:line:key.
  const JsonValue j = JsonValue::loadFile(file);
  if (!j.isObject() || !j.has("format") || !j.at("format").isString() ||
      j.at("format").asString() != "gecco-bench-run-args")
    throw Error(file.string() + ": not a gecco-bench run.json (no \"format\": \"gecco-bench-run-args\")");
  if (a.suite.empty()) a.suite = j.at("suite").asString();
  if (a.shard.empty()) {
    if (const auto shard = j.find("shard")) a.shard = shard->asString();
  }
  if (a.overrides.any()) return;  // the command line's overrides win; the digest check guards them
  const JsonValue ov = j.at("overrides");
  auto list = [&](const char* key) {
    const auto v = ov.find(key);
    return v ? v->asStringVector() : std::vector<std::string>{};
  };
  // Range checks are the suite's, as for the same value given on the command line.
  auto count = [&](const char* key, std::optional<int>& out) {
    if (const auto v = ov.find(key))
      out = static_cast<int>(v->asInt(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  };
  eval::SuiteOverrides& o = a.overrides;
  o.policies = list("policy");
  o.checkpoints = list("checkpoint");
  o.only = list("only");
  o.terrains = list("terrain");
  if (const auto robot = ov.find("robot")) o.robot = robot->asString();
  count("trials", o.trials_per_seed);
  count("seeds", o.num_seeds);
  count("batch", o.batch_size);
  if (const auto t = ov.find("time_limit")) o.time_limit = t->asNumberOrNaN();
}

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

// The command that continues this run: run.json in the folder holds the suite and every override.
std::string resumeCommand(const std::string& out) { return "gecco-bench run --resume --out " + out; }

int runCommand(RunArgs a) {
  if (a.resume && a.out.empty()) throw Error("--resume needs --out <run dir> (the directory of the run to continue)");
  if (a.resume) readRunArgs(a);
  if (a.suite.empty()) throw Error("run: give a suite file (bench/paper.yaml, bench/smoke.yaml)");
  const bool quiet = log::level() >= log::Level::Warn;
  eval::Suite suite = eval::loadSuite(findProjectFile(a.suite));
  eval::applyOverrides(suite, a.overrides);

  eval::Shard shard;
  if (!a.shard.empty()) shard = eval::Shard::parse(a.shard, "--shard");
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
  if (!a.resume || !fs::exists(fs::path(out) / kRunArgsFile)) writeRunArgs(out, runArgsJson(a.suite, a.shard, a.overrides));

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
                 "  gecco-bench run --resume --out %s\n",
                 writer.written() + (mine - todo.size()), writer.path().string().c_str(),
                 (fs::path(out) / kRunArgsFile).string().c_str(), out.c_str());
    exitCode() = 130;
    return 130;
  }
  eval::sortResultsFile(out);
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
  c->add_option("suite", args->suite,
                "Suite file (bench/paper.yaml, bench/smoke.yaml); with --resume, default: the one in --out's run.json");
  c->add_option("--out", args->out, "Run directory (default: results/runs/<suite>_<time>)");
  c->add_option("--threads,-j", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 4096));
  c->add_option("--shard", args->shard, "Run part i of N (0-based: 0/3, 1/3, 2/3), merge with `gecco-bench merge`");
  c->add_flag("--resume", args->resume,
              "Continue an interrupted run in --out, with the suite and overrides recorded in its run.json");
  c->add_flag("--no-report", args->no_report, "Skip the report files at the end");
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
  c->add_option("--debug-exit-after", args->exit_after,
                 "Testing: end the process abruptly (as kill -9) after N trials were written")
      ->group("");
  c->callback([args] { exitCode() = runCommand(*args); });
});

}  // namespace
}  // namespace gecco::app
