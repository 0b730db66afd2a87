// `gecco-bench run` as a user types it: --policy keeps the suite's other policies, --only,
// --checkpoint, impossible overrides refused naming their flag, -q, and a run with overrides
// interrupted by Ctrl-C (SIGINT) continued by `run --resume --out DIR` alone.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "gecco/eval/results_file.hpp"
#include "gecco/eval/run_record.hpp"
#include "support/shared_data.hpp"
#include "test_files.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace gecco;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "run_cli";
const std::string kExe = GECCO_BENCH_EXE;
const std::string kSmoke = std::string(GECCO_SOURCE_DIR) + "/bench/smoke.yaml";
const std::string kPolicies = std::string(GECCO_SOURCE_DIR) + "/policies/";

struct Cli {
  int code;
  std::string out, err;
};

// Runs a shell command line, stdout and stderr captured apart.
Cli capture(const std::string& line) {
  fs::create_directories(kOut);
  // Per process and call: ctest -j runs this binary's tests in parallel processes.
  static int calls = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const fs::path o = kOut / ("stdout_" + tag + ".txt"), e = kOut / ("stderr_" + tag + ".txt");
  const int code = test::shell("export GECCO_SHARED_DIR='" + std::string(GECCO_SHARED_DIR) + "'; " + line + " >" +
                               o.string() + " 2>" + e.string());
  return {code, test::readFile(o), test::readFile(e)};
}

// Runs gecco-bench with `args` (a shell word list).
Cli run(const std::string& args) { return capture(kExe + " " + args); }

// A command line exactly as the binary printed it, run from another folder by a shell with no
// gecco-bench on PATH.
Cli asPrinted(const std::string& line) {
  fs::create_directories(kOut / "elsewhere");
  return capture("cd '" + (kOut / "elsewhere").string() + "' && PATH=/usr/bin:/bin " + line);
}

fs::path fresh(const std::string& name) {
  const fs::path d = kOut / name;
  fs::remove_all(d);
  return d;
}

using test::trialLines;

std::size_t lineCount(const fs::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

// Short trials: 1 seed x 1 trial of 0.5 s per cell.
const std::string kTiny = " --terrain flat --seeds 1 --trials 1 --time-limit 0.5 -j 1 --no-report";
const std::string kTwoTrials = " --terrain flat --seeds 1 --trials 2 --time-limit 0.5 -j 1 --no-report";

}  // namespace

TEST(RunCli, PolicyAddsOneNamedPolicyAndKeepsTheSuitesOthers) {
  const fs::path d = fresh("add");
  const Cli r = run("run " + kSmoke + " --policy mine=" + kPolicies + "velocity_ref.yaml" + kTiny + " --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto h = eval::readResults(d).header;
  EXPECT_EQ(h.policies, (std::vector<std::string>{"contact_ref", "velocity_ref", "mine"}));
  EXPECT_EQ(trialLines(d).size(), 3u);
}

TEST(RunCli, PolicyOfAnExistingNameReplacesItsFileInPlace) {
  const fs::path d = fresh("replace");
  // velocity_ref's name, contact_ref's file: the same trial as contact_ref's, under velocity_ref.
  const Cli r = run("run " + kSmoke + " --policy velocity_ref=" + kPolicies + "contact_ref.yaml" + kTiny + " --out " +
                    d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto f = eval::readResults(d);
  EXPECT_EQ(f.header.policies, (std::vector<std::string>{"contact_ref", "velocity_ref"}));
  ASSERT_EQ(f.trials.size(), 2u);
  eval::TrialResult a = f.trials[0], b = f.trials[1];
  if (a.policy != "contact_ref") std::swap(a, b);
  b.policy = a.policy;
  EXPECT_EQ(eval::trialToJson(a), eval::trialToJson(b));
}

TEST(RunCli, OnlyRunsJustTheNamedPoliciesAndSuggestsAName) {
  const fs::path d = fresh("only");
  const Cli r = run("run " + kSmoke + " --policy mine=" + kPolicies + "velocity_ref.yaml --only mine,contact_ref" +
                    kTiny + " --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // The suite's order, then the added one.
  EXPECT_EQ(eval::readResults(d).header.policies, (std::vector<std::string>{"contact_ref", "mine"}));

  const fs::path bad = fresh("only_bad");
  const Cli b = run("run " + kSmoke + " --only velocity_rf" + kTiny + " --out " + bad.string());
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("--only velocity_rf"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("did you mean 'velocity_ref'?"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(bad));
  // A bare name was "keep only this one" before: refused, pointing at --only.
  const Cli bare = run("run " + kSmoke + " --policy velocity_ref" + kTiny + " --out " + bad.string());
  EXPECT_EQ(bare.code, 2);
  EXPECT_NE(bare.err.find("use --only velocity_ref"), std::string::npos) << bare.err;
}

TEST(RunCli, ImpossibleOverridesAreRefusedNamingTheFlag) {
  const fs::path d = fresh("impossible");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--trials 0", "--trials 0"},          {"--trials -3", "--trials -3"},
      {"--seeds 0", "--seeds 0"},            {"--seeds -1", "--seeds -1"},
      {"--batch 0", "--batch 0"},            {"--time-limit 0", "--time-limit 0"},
      {"--terrain lava", "--terrain lava"},  {"--terrain stairs_upp", "did you mean 'stairs_up'?"},
      {"--threads 0", "--threads"},          {"--checkpoint contact_ref", "--checkpoint contact_ref"},
      {"--checkpoint nobody=x.onnx", "no policy named 'nobody'"},
      {"--engine x", "--engine x: unknown engine"},   {"--engine mujocoo", "did you mean 'mujoco'?"},
  };
  for (const auto& [flag, expected] : cases) {
    const Cli r = run("run " + kSmoke + " " + flag + " --out " + d.string());
    EXPECT_EQ(r.code, 2) << flag;
    EXPECT_NE((r.err + r.out).find(expected), std::string::npos) << flag << ": " << r.err << r.out;
    EXPECT_FALSE(fs::exists(d)) << flag;
  }
}

TEST(RunCli, QuietPrintsNothingButErrors) {
  const fs::path d = fresh("quiet");
  const Cli r = run("run " + kSmoke + " -q --only velocity_ref --terrain flat --seeds 1 --trials 2 --time-limit 0.5 -j 1 --out " +
                    d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(d / "report.md"));
  EXPECT_EQ(trialLines(d).size(), 2u);
  // Without -q the same run talks (so the test above can fail).
  const fs::path loud = fresh("loud");
  const Cli l = run("run " + kSmoke + " --only velocity_ref --terrain flat --seeds 1 --trials 2 --time-limit 0.5 -j 1 --out " +
                    loud.string());
  ASSERT_EQ(l.code, 0) << l.err;
  EXPECT_NE(l.err.find("2/2 trials"), std::string::npos) << l.err;
  const Cli e = run("run " + kSmoke + " -q --trials 0");
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("--trials 0"), std::string::npos) << e.err;
}

TEST(RunCli, VerboseAddsDebugLinesForFoundFilesAndEachFinishedTrial) {
  // From another folder, the suite named relative to the project: -v says where it was found and
  // what each trial did; the same run without -v prints no debug line.
  fs::create_directories(kOut / "elsewhere");
  const std::string args = " run bench/smoke.yaml --only velocity_ref --terrain flat --seeds 1 --trials 2 --time-limit 0.5 -j 1 --no-report --out ";
  const fs::path d = fresh("verbose"), q = fresh("not_verbose");
  const Cli v = capture("cd '" + (kOut / "elsewhere").string() + "' && " + kExe + " -v" + args + d.string());
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.err.find("[debug] bench/smoke.yaml is " + fs::path(kSmoke).lexically_normal().string() + "\n"),
            std::string::npos) << v.err;
  for (int t : {0, 1})
    EXPECT_TRUE(std::regex_search(v.err, std::regex("\\[debug\\] trial flat velocity_ref s0 t" + std::to_string(t) +
                                                     ": [a-z_]+ at 0\\.50 s, -?[0-9.]+ m\n")))
        << v.err;
  const Cli n = capture("cd '" + (kOut / "elsewhere").string() + "' && " + kExe + args + q.string());
  ASSERT_EQ(n.code, 0) << n.err;
  EXPECT_EQ(n.err.find("[debug]"), std::string::npos) << n.err;
}

TEST(RunCli, CheckpointReplacesTheOnnxAndKeepsThePolicyFile) {
  GECCO_REQUIRE_SHARED();
  const fs::path ckpt = fs::path(GECCO_SHARED_DIR) / "checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx";
  ASSERT_TRUE(fs::exists(ckpt)) << ckpt;
  const fs::path copy = kOut / "my_checkpoint.onnx";
  fs::create_directories(kOut);
  fs::copy_file(ckpt, copy, fs::copy_options::overwrite_existing);
  const std::string base = "run " + kSmoke + " --policy isaac=" + kPolicies + "isaaclab_anymal_c_flat.yaml --only isaac" + kTiny;
  const fs::path a = fresh("ckpt_file"), b = fresh("ckpt_copy");
  ASSERT_EQ(run(base + " --out " + a.string()).code, 0);
  const Cli r = run(base + " --checkpoint isaac=" + copy.string() + " --out " + b.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // The same bytes walk the same trial, under another digest (a resume never mixes the two).
  EXPECT_EQ(trialLines(a), trialLines(b));
  EXPECT_NE(eval::readResults(a).header.suite_digest, eval::readResults(b).header.suite_digest);
  // The file given is the one loaded: a file that is no ONNX model fails, naming it.
  const fs::path bogus = kOut / "not_a_model.onnx";
  test::writeFile(kOut, "not_a_model.onnx", "not a protobuf\n");
  const Cli wrong = run(base + " --checkpoint isaac=" + bogus.string() + " --out " + fresh("ckpt_bogus").string());
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("not_a_model.onnx"), std::string::npos) << wrong.err;
  EXPECT_NE(wrong.err.find("not an ONNX model"), std::string::npos) << wrong.err;
  const Cli missing = run(base + " --checkpoint isaac=" + (kOut / "nowhere.onnx").string() + " --out " +
                          fresh("ckpt_missing").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("--checkpoint isaac="), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("not found"), std::string::npos) << missing.err;
}

// The reference controllers run no network: a checkpoint given for one would be ignored while the
// run's identities named it as what ran.
TEST(RunCli, CheckpointForAPolicyThatRunsNoneIsRefused) {
  const fs::path model = test::writeFile(kOut, "unused_model.onnx", "never opened\n");
  const fs::path d = fresh("ckpt_refctl");
  const Cli r = run("run " + kSmoke + " --checkpoint contact_ref=" + model.string() + kTiny + " --out " + d.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("policy 'contact_ref'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("runs no checkpoint"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unused_model.onnx"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d));
  // policy check takes the same option and the same rule.
  const Cli c = run("policy check " + kPolicies + "contact_ref.yaml --checkpoint " + model.string());
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.err.find("runs no checkpoint"), std::string::npos) << c.err;
}

// Ctrl-C of a run with overrides, then the printed command: the resumed run ends with the trial
// lines of an uninterrupted run with the same overrides.
TEST(RunCli, ResumeAfterCtrlCOfAnOverriddenRunContinuesFromTheRunFolderAlone) {
  const std::string overrides = " --only velocity_ref --terrain flat --terrain rough --seeds 2 --trials 6 --time-limit 2 "
                                "--batch 1 -j 1";
  const fs::path whole = fresh("resume_whole"), part = fresh("resume_part");
  ASSERT_EQ(run("run " + kSmoke + overrides + " --no-report -q --out " + whole.string()).code, 0);
  const auto expected = trialLines(whole);
  ASSERT_EQ(expected.size(), 24u);

  // The child, started as a shell would; SIGINT once it has written a few trials.
  const fs::path err = kOut / "interrupted_stderr.txt";
  std::vector<std::string> words = {kExe, "run", kSmoke, "--only", "velocity_ref", "--terrain", "flat", "--terrain",
                                    "rough", "--seeds", "2", "--trials", "6", "--time-limit", "2", "--batch", "1",
                                    "-j", "1", "--out", part.string()};
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  setenv("GECCO_SHARED_DIR", GECCO_SHARED_DIR, 1);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, kExe.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  const fs::path trials = part / "trials.jsonl";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (lineCount(trials) < 1 + 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130) << test::readFile(err);
  const std::size_t kept = trialLines(part).size();
  EXPECT_GE(kept, 3u);
  EXPECT_LT(kept, expected.size()) << "the run ended before the interrupt reached it";

  // The hint, run exactly as printed, by a shell whose PATH has no gecco-bench: it names the binary
  // that was run (a bare `gecco-bench` is "command not found" outside an installation).
  const std::string text = test::readFile(err);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("\n  ([^\n]* run --resume[^\n]*)\n"))) << text;
  EXPECT_EQ(m[1].str(), kExe + " run --resume --out " + part.string());
  const Cli resumed = asPrinted(m[1].str() + " -q");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(trialLines(part), expected);
  // The resumed folder is a whole run: it reports like the uninterrupted one.
  EXPECT_TRUE(fs::exists(part / "report.md"));
}

TEST(RunCli, ResumeWithoutARunRecordNeedsTheSuite) {
  const fs::path d = fresh("no_record");
  fs::create_directories(d);
  const Cli r = run("run --resume --out " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("run.json not found"), std::string::npos) << r.err;
}

// run.json is read back like every file the harness writes: a hand edit that breaks it is named by
// file, line and key, and the run folder is left as it was.
TEST(RunCli, ResumeFromADamagedRunRecordNamesItsFileLineAndKey) {
  const fs::path d = fresh("bad_record");
  fs::create_directories(d);
  {
    std::ofstream(d / "run.json") << "{\n  \"format\": \"gecco-bench-run-args\",\n  \"suite\": \"bench/smoke.yaml\",\n"
                                     "  \"overrides\": {\n    \"trials\": \"many\"\n  }\n}\n";
  }
  const Cli r = run("run --resume --out " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((d / "run.json").string() + ":5: key 'overrides.trials': expected an integer"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d / "trials.jsonl"));

  std::ofstream(d / "run.json") << "{\"suite\": \"bench/smoke.yaml\"}\n";
  const Cli foreign = run("run --resume --out " + d.string());
  EXPECT_EQ(foreign.code, 2);
  EXPECT_NE(foreign.err.find("not a gecco-bench run.json"), std::string::npos) << foreign.err;
}

namespace {

// The text of every <pre> of an HTML page, entities decoded: report.html's commands.
std::vector<std::string> preBlocks(const std::string& html) {
  std::vector<std::string> out;
  const std::regex pre("<pre>([^<]*)</pre>");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), pre); it != std::sregex_iterator(); ++it) {
    std::string t = (*it)[1].str();
    for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
             {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}})
      for (std::size_t at = t.find(entity); at != std::string::npos; at = t.find(entity, at + 1))
        t.replace(at, entity.size(), c);
    out.push_back(t);
  }
  return out;
}

}  // namespace

// The Slurm path: shards of a run with overrides, merged. The merged folder keeps the run's record,
// so the gallery re-runs the suite as it ran, and the page's commands run as printed.
TEST(RunCli, MergeCarriesTheRunRecordSoTheGalleryAndItsCommandsWork) {
  const std::string overrides = " --policy mine=" + kPolicies + "velocity_ref.yaml --only mine" + kTwoTrials;
  const fs::path p0 = fresh("merge_p0"), p1 = fresh("merge_p1"), m = fresh("merge_all");
  ASSERT_EQ(run("run " + kSmoke + overrides + " --shard 0/2 -q --out " + p0.string()).code, 0);
  ASSERT_EQ(run("run " + kSmoke + overrides + " --shard 1/2 -q --out " + p1.string()).code, 0);
  const Cli merged = run("merge " + p0.string() + " " + p1.string() + " --out " + m.string());
  ASSERT_EQ(merged.code, 0) << merged.err;
  const auto rec = eval::readRunRecord(m);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->shard, "");
  EXPECT_EQ(rec->overrides.only, std::vector<std::string>{"mine"});
  EXPECT_EQ(rec->overrides.trials_per_seed, 2);

  // The suite file alone is not the suite that ran (it has no 'mine'): only the record makes this work.
  const Cli gallery = run("report " + m.string() + " --gallery 1");
  ASSERT_EQ(gallery.code, 0) << gallery.err;
  const auto commands = preBlocks(test::readFile(m / "report.html"));
  ASSERT_FALSE(commands.empty()) << "no failed trial in the gallery (0.5 s trials should all time out)";
  const std::string& cmd = commands.front();
  EXPECT_EQ(cmd.rfind(kExe + " trace --run " + m.string() + " ", 0), 0u) << cmd;
  const Cli video = asPrinted(cmd);
  ASSERT_EQ(video.code, 0) << cmd << "\n" << video.err;
  std::smatch file;
  ASSERT_TRUE(std::regex_search(cmd, file, std::regex("--video (\\S+)$"))) << cmd;
  EXPECT_TRUE(fs::exists(kOut / "elsewhere" / file[1].str())) << cmd;
}

TEST(RunCli, MergeRefusesPartsWhoseRunRecordsDiffer) {
  const std::string overrides = " --only velocity_ref" + kTwoTrials;
  const fs::path p0 = fresh("mrec_p0"), p1 = fresh("mrec_p1");
  ASSERT_EQ(run("run " + kSmoke + overrides + " --shard 0/2 -q --out " + p0.string()).code, 0);
  ASSERT_EQ(run("run " + kSmoke + overrides + " --shard 1/2 -q --out " + p1.string()).code, 0);
  // Results alike, records not: the second part claims to have run with another time limit.
  eval::RunRecord other = *eval::readRunRecord(p1);
  other.overrides.time_limit = 0.75;
  eval::writeRunRecord(p1, other);
  const fs::path out = fresh("mrec_out");
  const Cli differ = run("merge " + p0.string() + " " + p1.string() + " --out " + out.string());
  EXPECT_EQ(differ.code, 2);
  EXPECT_NE(differ.err.find("records another suite or other overrides"), std::string::npos) << differ.err;
  EXPECT_FALSE(fs::exists(out / "trials.jsonl"));
  // A part without any record is refused too, in either order.
  fs::remove(p1 / "run.json");
  for (const std::string& order : {p0.string() + " " + p1.string(), p1.string() + " " + p0.string()}) {
    const Cli missing = run("merge " + order + " --out " + out.string());
    EXPECT_EQ(missing.code, 2) << order;
    EXPECT_NE(missing.err.find("'" + p1.string() + "' has no run.json"), std::string::npos) << missing.err;
    EXPECT_FALSE(fs::exists(out / "trials.jsonl"));
  }
}

// `trace` takes --policy; an unknown name is reported under that flag, not the --only it becomes.
TEST(RunCli, TraceNamesItsOwnPolicyFlagForAnUnknownPolicy) {
  const Cli r = run("trace " + kSmoke + " --terrain flat --policy mine --out " + (kOut / "never.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--policy mine: the suite"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--only"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(kOut / "never.csv"));
}

// scripts/slurm/submit loads what every task would load before it submits anything: an impossible
// value or a missing file fails once at the prompt, not in each of N array tasks.
TEST(RunCli, SlurmSubmitRefusesBadOverridesAndMissingFilesBeforeSubmitting) {
  const fs::path bin = kOut / ("fake_slurm_" + std::to_string(::getpid()));
  const fs::path calls = bin / "sbatch_calls.txt";
  fs::remove_all(bin);
  const fs::path sbatch = test::writeFile(bin, "sbatch", "#!/bin/sh\necho \"$*\" >> '" + calls.string() +
                                                             "'\necho 4242\n");
  fs::permissions(sbatch, fs::perms::owner_all);
  const std::string submit = "PATH='" + bin.string() + "':$PATH GECCO_BENCH='" + kExe + "' " + GECCO_SOURCE_DIR +
                             "/scripts/slurm/submit " + kSmoke + " --shards 2 --out ";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--trials 0", "--trials 0"},
      {"--policy mine=" + (kOut / "no_such_policy.yaml").string(), "no_such_policy.yaml"},
      {"--terrain lava", "--terrain lava"},
  };
  for (const auto& [options, expected] : bad) {
    const Cli r = capture(submit + (bin / "run_bad").string() + " -- " + options);
    EXPECT_EQ(r.code, 2) << options << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << options << ": " << r.err;
    EXPECT_FALSE(fs::exists(calls)) << options << ": submitted anyway";
  }
  // The same script with good options does submit (the array and the merge job): the check above can fail.
  const Cli ok = capture(submit + (bin / "run_ok").string() + " -- --only velocity_ref --trials 2");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("array_job=4242"), std::string::npos) << ok.out;
  EXPECT_EQ(lineCount(calls), 2u);
}

// A typo in the command line costs one glance: the nearest subcommand or option is named, under the
// prefix every other error has.
TEST(RunCli, MistypedSubcommandsAndOptionsGetADidYouMean) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"rnu " + kSmoke, "unknown subcommand 'rnu' (did you mean 'run'?)"},
      {"policy infp " + kPolicies + "contact_ref.yaml", "unknown subcommand 'infp' of 'policy' (did you mean 'info'?)"},
      {"run " + kSmoke + " --trails 3", "unknown option '--trails' (did you mean '--trials'?)"},
      {"-q run " + kSmoke + " -j 2 --seeds 1 --polcy x=y.yaml", "unknown option '--polcy' (did you mean '--policy'?)"},
      {"run " + kSmoke + " --policy contact_reff", "use --only contact_reff"},
  };
  for (const auto& [args, expected] : cases) {
    const Cli r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind("gecco-bench: error: ", 0), 0u) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
  }
}

// `report -q` writes the files and prints nothing, as `run -q` does; without -q it prints the report.
// A folder given with a trailing slash is printed as a path, not "DIR//report.md".
TEST(RunCli, ReportQuietPrintsNothingAndPathsHaveNoDoubleSlash) {
  const fs::path d = fresh("report_quiet");
  const Cli r = run("run " + kSmoke + " --only velocity_ref --terrain flat --seeds 1 --trials 1 --time-limit 0.5 -j 1 --out " +
                    d.string() + "/");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("report: " + (d / "report.md").string()), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("//"), std::string::npos) << r.out;
  const Cli quiet = run("report " + d.string() + " -q");
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.out, "");
  EXPECT_EQ(quiet.err, "");
  const Cli loud = run("report " + d.string());
  EXPECT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE(loud.out.find("# gecco-bench report"), std::string::npos) << loud.out;
}

// A suite's engine key: one error on stderr naming the suite file, the line and the key, exit 2.
TEST(RunCli, AnUnknownEngineOrABulletOptionOnMujocoInASuiteNamesFileLineAndKey) {
  const fs::path d = fresh("engine_key");
  fs::create_directories(kOut);
  const std::string head = "name: e\nterrains: [flat]\npolicies:\n  contact_ref: " + kPolicies + "contact_ref.yaml\n";
  for (const auto& [file, text, where] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"engine_typo.yaml", head + "engine: mujocoo\n", "engine_typo.yaml:5"},
           {"engine_iters.yaml", head + "engine: mujoco\nsolver_iterations: 50\n", "engine_iters.yaml:6"}}) {
    std::ofstream(kOut / file) << text;
    const Cli r = run("run " + (kOut / file).string() + " --out " + d.string());
    EXPECT_EQ(r.code, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find(where), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file == "engine_typo.yaml" ? "engine" : "solver_iterations"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(d)) << file;
  }
}

// ---------------------------------------------------------------------------------------------
// One home for each rule (issue 39)

namespace {

// bench/smoke.yaml with its relative paths made absolute, so that a copy anywhere loads.
std::string smokeSuiteText() {
  std::string text = test::readFile(kSmoke);
  for (std::size_t at = text.find("../"); at != std::string::npos; at = text.find("../", at))
    text.replace(at, 3, std::string(GECCO_SOURCE_DIR) + "/");
  return text;
}

}  // namespace

// trace --run re-runs a trial of the suite as the run ran it; a suite file edited since would trace
// another trial than the run's, so it is refused naming both digests, as report --gallery refuses it.
TEST(RunCli, TraceOfARunWhoseSuiteFileChangedIsRefusedNamingBothDigests) {
  const fs::path d = fresh("trace_changed"), suite = kOut / "trace_changed.yaml";
  std::string text = smokeSuiteText();
  std::ofstream(suite) << text;
  ASSERT_EQ(run("run " + suite.string() + " --only velocity_ref" + kTiny + " -q --out " + d.string()).code, 0);
  const std::string digest = eval::readResults(d).header.suite_digest;
  text.replace(text.find("seed: 2026"), 10, "seed: 2027");
  std::ofstream(suite) << text;
  const fs::path csv = kOut / "trace_changed.csv";
  fs::remove(csv);
  const Cli r = run("trace --run " + d.string() + " --terrain flat --policy velocity_ref --out " + csv.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(digest), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("changed since the run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(csv));
}

// `--terrain x.yml` is a file wherever it is given: in a run (from the folder that holds it) and in
// the resume of that run (from run.json, from any folder), one rule for a name and a path.
TEST(RunCli, ATerrainFileGivenWithoutASlashIsAFileInTheRunAndInItsResume) {
  const fs::path cwd = fresh("terrain_cwd"), d = fresh("terrain_file_run"), whole = fresh("terrain_file_whole");
  fs::create_directories(cwd);
  fs::copy_file(std::string(GECCO_SOURCE_DIR) + "/terrains/flat.yaml", cwd / "x.yml");
  const std::string args = " --only velocity_ref --seeds 1 --trials 3 --time-limit 0.5 -j 1 --no-report -q --terrain x.yml";
  const Cli first = capture("cd '" + cwd.string() + "' && " + kExe + " run " + kSmoke + args + " --out " + d.string());
  ASSERT_EQ(first.code, 0) << first.err;
  ASSERT_EQ(capture("cd '" + cwd.string() + "' && " + kExe + " run " + kSmoke + args + " --out " + whole.string()).code, 0);
  const auto expected = trialLines(whole);
  ASSERT_EQ(expected.size(), 3u);
  EXPECT_NE(expected[0].find("\"terrain\":\"x\""), std::string::npos) << expected[0];
  // Keep the header and one trial, as a killed run would, then resume from elsewhere.
  std::ifstream in(d / "trials.jsonl");
  std::string header, one;
  std::getline(in, header);
  std::getline(in, one);
  in.close();
  std::ofstream(d / "trials.jsonl", std::ios::trunc) << header << "\n" << one << "\n";
  const Cli resumed = asPrinted(kExe + " run --resume --out " + d.string() + " -q");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(trialLines(d), expected);
}

// compare and gate are one judgement: their shared options read the same, and a bad value is
// refused before either reads a file, with the message `power` gives for it too.
TEST(RunCli, CompareAndGateShareTheirOptionsAndTheirValidation) {
  const Cli compare_help = run("compare --help"), gate_help = run("gate --help");
  for (const std::string option : {"--tolerance", "--alpha", "--markdown", "--strict-physics"}) {
    auto line = [&](const std::string& help) {
      const auto at = help.find("  " + option);
      return at == std::string::npos ? std::string("(none)") : help.substr(at, help.find('\n', at) - at);
    };
    EXPECT_EQ(line(compare_help.out), line(gate_help.out)) << option;
  }
  const std::string missing = (kOut / "no_such_summary.json").string();
  std::vector<std::string> messages;
  for (const std::string cmd : {"compare", "gate"}) {
    const Cli r = run(cmd + " --reference " + missing + " --candidate " + missing + " --tolerance 1.5");
    EXPECT_EQ(r.code, 2) << cmd;
    messages.push_back(r.err);
  }
  messages.push_back(run("power --tolerance 1.5").err);
  for (const auto& m : messages) {
    EXPECT_NE(m.find("--tolerance 1.5: expected a fraction in [0, 1)"), std::string::npos) << m;
    EXPECT_EQ(m, messages.front());
  }
  const Cli alpha = run("gate --reference " + missing + " --candidate " + missing + " --alpha 0");
  EXPECT_EQ(alpha.err, run("power --alpha 0").err);
}
