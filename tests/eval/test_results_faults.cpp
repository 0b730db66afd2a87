// Faults of a long run on its results file: a full disk (GECCO_FAULT_DISK_BYTES, the writer's
// fault-injection seam), a torn last line (a crash mid-write), and two writers of one folder (the
// run.lock flock). Each test checks the message and that no finished trial is lost: the count and
// the identity of the trial lines.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"
#include "test_files.hpp"
#include "support/errors.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "results_faults";

fs::path freshDir(const std::string& name) {
  const fs::path d = kOut / name;
  fs::remove_all(d);
  fs::create_directories(kOut);
  return d;
}

RunHeader header() {
  RunHeader h;
  h.suite_name = "faults";
  h.suite_digest = "digest-F";
  h.revision = "rev-F";
  h.sim_params = "dt=0.005";
  h.terrains = {"flat", "rough"};
  h.policies = {"p"};
  h.seeds = 1;
  h.trials = 4;
  h.created = "2026-01-01T00:00:00Z";
  return h;
}

TrialResult trial(const std::string& terrain, std::uint32_t t) {
  TrialResult r;
  r.terrain = terrain;
  r.policy = "p";
  r.trial_index = t;
  r.key = TrialKey{3, terrain, 0, t}.hash();
  r.success = t % 2 == 0;
  r.outcome = r.success ? Outcome::Success : Outcome::BodyContact;
  r.distance = 1.25 * t;
  r.time = 2.5;
  r.stages_reached = int(t);
  r.mean_tracking_error = 0.5;
  r.step_length = 0.125;
  r.leg_contact = 0.0;
  return r;
}

std::vector<TrialResult> allTrials() {
  std::vector<TrialResult> v;
  for (const char* terrain : {"flat", "rough"})
    for (std::uint32_t t = 0; t < 4; ++t) v.push_back(trial(terrain, t));
  return v;
}

std::set<std::string> ids(const std::vector<TrialResult>& v) {
  std::set<std::string> s;
  for (const auto& t : v) s.insert(TrialId::of(t).str());
  return s;
}

// Sets an environment variable for one scope.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const std::string& n, const std::string& v) : name(n) { setenv(n.c_str(), v.c_str(), 1); }
  ~ScopedEnv() { unsetenv(name.c_str()); }
};

}  // namespace

TEST(ResultsFaults, AFullDiskMidRecordLeavesWholeLinesNamesTheCountAndResumeCompletes) {
  const fs::path dir = freshDir("disk_full");
  const auto trials = allTrials();
  // Room for the header, three records and 10 bytes of the fourth: the disk fills mid-record.
  const std::size_t header_bytes = headerToJson(header()).size() + 1;
  std::size_t three = 0;
  for (int i = 0; i < 3; ++i) three += trialToJson(trials[i]).size() + 1;
  {
    ScopedEnv full("GECCO_FAULT_DISK_BYTES", std::to_string(header_bytes + three + 10));
    ResultsWriter w(dir, header(), false);
    for (int i = 0; i < 3; ++i) w.append(trials[i]);
    const std::string msg = test::errorOf([&] { w.append(trials[3]); });
    EXPECT_NE(msg.find("trials.jsonl: write failed: No space left on device"), std::string::npos) << msg;
    EXPECT_NE(msg.find("keeps its 3 complete trial records"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--resume"), std::string::npos) << msg;
    EXPECT_TRUE(w.failed());
    // Later appends (other workers still finishing) write nothing and repeat the first failure.
    EXPECT_EQ(test::errorOf([&] { w.append(trials[4]); }), msg);
    EXPECT_EQ(w.written(), 3u);
  }
  // The 10 bytes that did fit were taken back: the file ends with its third whole record.
  EXPECT_EQ(fs::file_size(dir / kTrialsFileName), header_bytes + three);
  const ResultsFile partial = readResults(dir);
  EXPECT_FALSE(partial.truncated_tail);
  ASSERT_EQ(partial.trials.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(trialToJson(partial.trials[i]), trialToJson(trials[i]));

  // Space freed: the resumed writer skips the three and takes the rest.
  {
    ResultsWriter w(dir, header(), true);
    EXPECT_EQ(w.doneAtOpen().size(), 3u);
    for (const auto& t : trials)
      if (!w.isDone(TrialId::of(t))) w.append(t);
  }
  const ResultsFile done = readResults(dir);
  ASSERT_EQ(done.trials.size(), trials.size());
  for (std::size_t i = 0; i < trials.size(); ++i) EXPECT_EQ(trialToJson(done.trials[i]), trialToJson(trials[i]));
}

TEST(ResultsFaults, AHeaderThatDoesNotFitLeavesNoFileBehind) {
  const fs::path dir = freshDir("disk_full_header");
  ScopedEnv full("GECCO_FAULT_DISK_BYTES", "40");
  const std::string msg = test::errorOf([&] { ResultsWriter w(dir, header(), false); });
  EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / kTrialsFileName));
}

TEST(ResultsFaults, ATornLastLineIsReportedSkippedAndCutOnResume) {
  const fs::path dir = freshDir("torn");
  const auto trials = allTrials();
  {
    ResultsWriter w(dir, header(), false);
    for (int i = 0; i < 5; ++i) w.append(trials[i]);
  }
  // A crash in the middle of the sixth record's write.
  const std::string sixth = trialToJson(trials[5]);
  std::ofstream(dir / kTrialsFileName, std::ios::app | std::ios::binary) << sixth.substr(0, sixth.size() / 2);

  testing::internal::CaptureStderr();
  const ResultsFile rf = readResults(dir);
  const std::string warned = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(rf.truncated_tail);
  EXPECT_NE(warned.find("trials.jsonl:7: the last line is cut short"), std::string::npos) << warned;
  EXPECT_EQ(ids(rf.trials), ids({trials.begin(), trials.begin() + 5}));

  {
    ResultsWriter w(dir, header(), true);
    EXPECT_EQ(w.doneAtOpen().size(), 5u);
    for (const auto& t : trials)
      if (!w.isDone(TrialId::of(t))) w.append(t);
  }
  // Every line is whole again: 1 header + 8 records, each a record of the run, none twice.
  const auto text = test::readFile(dir / kTrialsFileName);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 9);
  const ResultsFile after = readResults(dir);
  EXPECT_FALSE(after.truncated_tail);
  EXPECT_EQ(ids(after.trials), ids(trials));
  for (const auto& t : after.trials) {
    const auto it = std::find_if(trials.begin(), trials.end(), [&](const TrialResult& x) {
      return TrialId::of(x) == TrialId::of(t);
    });
    EXPECT_EQ(trialToJson(t), trialToJson(*it));
  }
}

TEST(ResultsFaults, ASecondWriterOfALiveFolderIsRefusedAndTouchesNothing) {
  const fs::path dir = freshDir("locked");
  const auto trials = allTrials();
  auto first = std::make_unique<ResultsWriter>(dir, header(), false);
  first->append(trials[0]);
  first->append(trials[1]);
  const std::string before = test::readFile(dir / kTrialsFileName);
  for (bool resume : {false, true}) {
    const std::string msg = test::errorOf([&] { ResultsWriter second(dir, header(), resume); });
    EXPECT_NE(msg.find("is in use by another gecco-bench run (pid " + std::to_string(::getpid()) + ")"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("run.lock"), std::string::npos) << msg;
  }
  EXPECT_EQ(test::readFile(dir / kTrialsFileName), before);
  // close() ends the writing but not the ownership: the run still sorts and reports.
  first->close();
  EXPECT_NE(test::errorOf([&] { ResultsWriter second(dir, header(), true); }).find("in use"), std::string::npos);
  first.reset();
  ResultsWriter second(dir, header(), true);
  EXPECT_EQ(second.doneAtOpen().size(), 2u);
}

TEST(ResultsFaults, TheLockDiesWithAKilledProcess) {
  const fs::path dir = freshDir("lock_killed");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    try {
      ResultsWriter w(dir, header(), false);
      w.append(trial("flat", 0));
      (void)!::write(ready[1], "k", 1);
      for (;;) ::pause();  // holds the lock until killed
    } catch (...) {
      ::_exit(3);
    }
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  const std::string msg = test::errorOf([&] { ResultsWriter w(dir, header(), true); });
  EXPECT_NE(msg.find("(pid " + std::to_string(child) + ")"), std::string::npos) << msg;
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ResultsWriter w(dir, header(), true);
  EXPECT_EQ(ids(w.resumed()), ids({trial("flat", 0)}));
}

// ---------------------------------------------------------------------------------------------
// The same faults through `gecco-bench run` (a reference policy: no checkpoint, no ../shared).
namespace {

fs::path suiteFile() {
  return test::writeFile(kOut, "faults.yaml",
                         "name: faults\nseed: 9\nseeds: 2\ntrials: 3\nrobot: " + std::string(GECCO_SOURCE_DIR) +
                             "/robots/anymal_c/robot.yaml\nterrains: [flat, rough]\npolicies:\n  velocity_ref: " +
                             std::string(GECCO_SOURCE_DIR) +
                             "/policies/velocity_ref.yaml\ntime_limit: 1.0\nsuccess_distance: 0.5\n");
}

std::map<std::string, std::string> trialLines(const ResultsFile& rf) {
  std::map<std::string, std::string> m;
  for (const auto& t : rf.trials) m[TrialId::of(t).str()] = trialToJson(t);
  return m;
}

}  // namespace

TEST(ResultsFaultsCli, ARunOnAFullDiskStopsWithTheMessageAndResumeEqualsAnUninterruptedRun) {
  const std::string exe = GECCO_BENCH_EXE, suite = suiteFile().string();
  const fs::path full = freshDir("cli_full"), cut = freshDir("cli_disk_full"), err = kOut / "disk_full.err";
  ASSERT_EQ(test::shell(exe + " -q run " + suite + " --out " + full.string() + " -j 2 --no-report 2> /dev/null"), 0);
  const ResultsFile ref = readResults(full);
  ASSERT_EQ(ref.trials.size(), 12u);
  // Room for the header and about four records: the disk fills in the middle of the run.
  const auto first_line = test::readFile(full / kTrialsFileName);
  const std::size_t header_bytes = first_line.find('\n') + 1;
  const std::size_t record_bytes = trialToJson(ref.trials[0]).size() + 1;
  const std::string limit = std::to_string(header_bytes + 4 * record_bytes + record_bytes / 2);
  // (--trials 3 is the suite's own count: an override run.json must carry into the resume.)
  EXPECT_EQ(test::shell("GECCO_FAULT_DISK_BYTES=" + limit + " " + exe + " -q run " + suite + " --trials 3 --out " +
                        cut.string() + " -j 2 --no-report 2> " + err.string()),
            2);
  const std::string msg = test::readFile(err);
  EXPECT_NE(msg.find("write failed: No space left on device"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gecco-bench run --resume --out " + cut.string()), std::string::npos)
      << msg;

  // Whole lines only, each one equal to the uninterrupted run's line of that trial.
  const ResultsFile partial = readResults(cut);
  EXPECT_FALSE(partial.truncated_tail);
  EXPECT_GE(partial.trials.size(), 3u);
  EXPECT_LT(partial.trials.size(), 12u);
  EXPECT_NE(msg.find("keeps its " + std::to_string(partial.trials.size()) + " complete trial records"),
            std::string::npos)
      << msg;
  const auto ref_lines = trialLines(ref);
  for (const auto& [id, line] : trialLines(partial)) EXPECT_EQ(line, ref_lines.at(id)) << id;

  // The hint as printed: run.json supplies the suite and --trials 3.
  ASSERT_EQ(test::shell(exe + " -q run --resume --out " + cut.string() + " -j 1 --no-report 2> /dev/null"), 0);
  const ResultsFile resumed = readResults(cut);
  ASSERT_EQ(resumed.trials.size(), ref.trials.size());
  for (std::size_t i = 0; i < ref.trials.size(); ++i)
    EXPECT_EQ(trialToJson(resumed.trials[i]), trialToJson(ref.trials[i]));  // both sorted canonically
}

TEST(ResultsFaultsCli, ASecondRunIntoAFolderALiveRunHoldsIsRefused) {
  const std::string exe = GECCO_BENCH_EXE, suite = suiteFile().string();
  const fs::path dir = freshDir("cli_locked"), err = kOut / "locked.err";
  // This process stands for the live run: it holds the folder's lock with two trials written.
  RunHeader h = header();
  ResultsWriter live(dir, h, false);
  live.append(trial("flat", 0));
  live.append(trial("rough", 1));
  const std::string before = test::readFile(dir / kTrialsFileName);
  for (const char* resume : {"", " --resume"}) {
    EXPECT_EQ(test::shell(exe + " -q run " + suite + " --out " + dir.string() + resume + " --no-report 2> " +
                          err.string()),
              2)
        << resume;
    const std::string msg = test::readFile(err);
    EXPECT_NE(msg.find("is in use by another gecco-bench run (pid " + std::to_string(::getpid()) + ")"),
              std::string::npos)
        << msg;
  }
  EXPECT_EQ(test::readFile(dir / kTrialsFileName), before);
}

TEST(ResultsFaultsCli, ARunOnARealFullTmpfsKeepsWholeLinesAndResumesElsewhere) {
  // A private mount namespace (unshare -m) holds a 12 KiB tmpfs that no other process sees: one page
  // for run.lock, one for run.json, one for trials.jsonl (its header and some of the 12 records).
  if (test::shell("unshare -m sh -c 'mount -t tmpfs -o size=8k tmpfs /mnt' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs unshare -m and mount (root in a mount namespace); the GECCO_FAULT_DISK_BYTES tests "
                    "cover the same path";
  const std::string exe = GECCO_BENCH_EXE, suite = suiteFile().string();
  const fs::path full = freshDir("tmpfs_full"), mnt = freshDir("tmpfs_mnt"), kept = freshDir("tmpfs_kept");
  fs::create_directories(mnt);
  fs::create_directories(kept);
  ASSERT_EQ(test::shell(exe + " -q run " + suite + " --out " + full.string() + " -j 2 --no-report 2> /dev/null"), 0);
  const fs::path err = kOut / "tmpfs.err", rc = kOut / "tmpfs.rc";
  ASSERT_EQ(test::shell("unshare -m sh -c 'mount -t tmpfs -o size=12k tmpfs " + mnt.string() + " && " + exe + " -q run " +
                        suite + " --out " + (mnt / "run").string() + " -j 2 --no-report 2> " + err.string() +
                        "; echo $? > " + rc.string() + "; cp -r " + (mnt / "run").string() + " " + kept.string() + "'"),
            0);
  EXPECT_EQ(test::readFile(rc), "2\n");
  const std::string msg = test::readFile(err);
  EXPECT_NE(msg.find("write failed: No space left on device"), std::string::npos) << msg;
  const ResultsFile partial = readResults(kept / "run");
  EXPECT_FALSE(partial.truncated_tail);
  EXPECT_GE(partial.trials.size(), 1u);
  EXPECT_LT(partial.trials.size(), 12u);
  const auto ref_lines = trialLines(readResults(full));
  for (const auto& [id, line] : trialLines(partial)) EXPECT_EQ(line, ref_lines.at(id)) << id;
  // Moved to a disk with space, the run resumes and ends as the uninterrupted one.
  ASSERT_EQ(test::shell(exe + " -q run " + suite + " --out " + (kept / "run").string() +
                        " -j 1 --resume --no-report 2> /dev/null"),
            0);
  EXPECT_EQ(trialLines(readResults(kept / "run")), ref_lines);
}

// The run fits, its sort does not: the sort writes a sorted copy beside trials.jsonl, so a disk
// with room for one copy fails there. The run stops naming the command that finishes it, the file
// keeps every trial (whole lines, finishing order), no copy is left behind, and the command, run
// where there is space, sorts it into the uninterrupted run's file.
TEST(ResultsFaultsCli, ASortThatDoesNotFitKeepsEveryTrialAndTheResumeCommandSortsIt) {
  if (test::shell("unshare -m sh -c 'mount -t tmpfs -o size=8k tmpfs /mnt' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs unshare -m and mount (root in a mount namespace)";
  const std::string exe = GECCO_BENCH_EXE, suite = suiteFile().string();
  const fs::path full = freshDir("sort_full"), mnt = freshDir("sort_mnt"), kept = freshDir("sort_kept");
  fs::create_directories(mnt);
  fs::create_directories(kept);
  ASSERT_EQ(test::shell(exe + " -q run " + suite + " --out " + full.string() + " -j 2 --no-report 2> /dev/null"), 0);
  const std::uintmax_t bytes = fs::file_size(full / "trials.jsonl");
  // A page each for run.lock and run.json, and the pages of one copy of trials.jsonl.
  const std::uintmax_t pages = 2 + (bytes + 4095) / 4096;
  const fs::path err = kOut / "sort.err", rc = kOut / "sort.rc";
  ASSERT_EQ(test::shell("unshare -m sh -c 'mount -t tmpfs -o size=" + std::to_string(pages * 4) + "k tmpfs " +
                        mnt.string() + " && " + exe + " -q run " + suite + " --out " + (mnt / "run").string() +
                        " -j 2 --no-report 2> " + err.string() + "; echo $? > " + rc.string() + "; cp -r " +
                        (mnt / "run").string() + " " + kept.string() + "'"),
            0);
  EXPECT_EQ(test::readFile(rc), "2\n");
  const std::string msg = test::readFile(err);
  EXPECT_NE(msg.find("trials.jsonl.tmp: write failed: No space left on device"), std::string::npos) << msg;
  EXPECT_NE(msg.find("every trial of the run is kept in " + (mnt / "run" / "trials.jsonl").string()), std::string::npos)
      << msg;
  EXPECT_FALSE(fs::exists(kept / "run" / "trials.jsonl.tmp"));
  const ResultsFile unsorted = readResults(kept / "run");
  EXPECT_FALSE(unsorted.truncated_tail);
  const auto ref_lines = trialLines(readResults(full));
  EXPECT_EQ(trialLines(unsorted), ref_lines);  // all 12, each as the uninterrupted run wrote it
  // The printed command, on a disk with space, sorts it: byte for byte the uninterrupted run's file
  // (but for the header's start time).
  ASSERT_EQ(test::shell(exe + " -q run --resume --out " + (kept / "run").string() + " --no-report 2> /dev/null"), 0);
  const std::regex created("\"created\":\"[^\"]*\"");
  EXPECT_EQ(std::regex_replace(test::readFile(kept / "run" / "trials.jsonl"), created, ""),
            std::regex_replace(test::readFile(full / "trials.jsonl"), created, ""));
}
