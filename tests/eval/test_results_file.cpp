// trials.jsonl: writing as trials finish, reading back (with a killed run's cut-short last line),
// refusing corrupt and foreign files, resuming, and merging shard parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_merge.hpp"
#include "gecco/eval/results_writer.hpp"
#include "support/errors.hpp"
#include "support/threads.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / "results_file" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

RunHeader header(const std::string& digest = "digest-A", Shard shard = {0, 1}) {
  RunHeader h;
  h.suite_name = "unit";
  h.suite_digest = digest;
  h.revision = "rev-1";
  h.sim_params = "dt=0.005 substeps=4";
  h.shard = shard;
  h.terrains = {"stairs_up", "flat"};  // deliberately not alphabetical: canonical = suite order
  h.policies = {"gecco", "baseline"};
  h.seeds = 2;
  h.trials = 3;
  return h;
}

TrialResult trial(const std::string& terrain, const std::string& policy, std::uint32_t s, std::uint32_t t) {
  TrialResult r;
  r.terrain = terrain;
  r.policy = policy;
  r.seed_index = s;
  r.trial_index = t;
  r.key = TrialKey{7, terrain, s, t}.hash();
  r.success = (s + t + policy.size()) % 3 != 0;
  r.outcome = r.success ? Outcome::Success : Outcome::BodyContact;
  r.distance = 0.1 + 0.2 * t + s;  // 0.1 + 0.2 is not exact in binary: tests the round trip
  r.time = 1.0 / 3.0 + t;
  r.stages_reached = int(t * 2);
  r.mean_tracking_error = 0.01 * (s + 1);
  r.step_length = 0.15 + 0.01 * t;
  r.leg_contact = 0.1 + 0.3 * s;
  return r;
}

// Every trial of header(): terrain x policy x seed x trial, in canonical order.
std::vector<TrialResult> allTrials(const RunHeader& h) {
  std::vector<TrialResult> v;
  for (const auto& terrain : h.terrains)
    for (const auto& policy : h.policies)
      for (std::uint32_t s = 0; s < h.seeds; ++s)
        for (std::uint32_t t = 0; t < h.trials; ++t) v.push_back(trial(terrain, policy, s, t));
  return v;
}

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

void writeText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

void expectSame(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.terrain, b.terrain);
  EXPECT_EQ(a.policy, b.policy);
  EXPECT_EQ(a.seed_index, b.seed_index);
  EXPECT_EQ(a.trial_index, b.trial_index);
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.distance, b.distance);  // bit-identical, not approximately
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.stages_reached, b.stages_reached);
  if (std::isnan(a.mean_tracking_error)) EXPECT_TRUE(std::isnan(b.mean_tracking_error));
  else EXPECT_EQ(a.mean_tracking_error, b.mean_tracking_error);
  EXPECT_EQ(a.step_length, b.step_length);
  EXPECT_EQ(a.leg_contact, b.leg_contact);
}

// Writes header() and `n` trials through a writer into a fresh dir.
fs::path writeRun(const std::string& name, std::size_t n) {
  const fs::path d = freshDir(name);
  ResultsWriter w(d, header(), false);
  const auto all = allTrials(header());
  for (std::size_t i = 0; i < n; ++i) w.append(all[i]);
  return d;
}

}  // namespace

TEST(Shard, ParsesZeroBasedPartsAndRejectsNonsense) {
  EXPECT_EQ(Shard::parse("2/3"), (Shard{2, 3}));
  EXPECT_EQ(Shard::parse("0/1").str(), "0/1");
  for (const char* bad : {"3/3", "4/3", "3", "a/b", "/3", "1/", "0/0", "-1/3", "1/3/4", " 1/3"})
    EXPECT_THROW(Shard::parse(bad, "--shard"), gecco::Error) << bad;
  EXPECT_NE(test::errorOf([] { Shard::parse("3/3", "--shard"); }).find("--shard '3/3'"), std::string::npos);
}

TEST(Shard, RoundRobinGivesEveryOrdinalToExactlyOneShard) {
  for (std::size_t ord = 0; ord < 20; ++ord) {
    int owners = 0;
    for (std::uint32_t i = 0; i < 3; ++i) owners += Shard{i, 3}.owns(ord);
    EXPECT_EQ(owners, 1);
  }
  EXPECT_TRUE((Shard{0, 3}.owns(3)));
  EXPECT_TRUE((Shard{2, 3}.owns(5)));
}

TEST(ResultsFile, RoundTripKeepsEveryFieldBitForBit) {
  const fs::path d = freshDir("roundtrip");
  auto all = allTrials(header());
  all[1].mean_tracking_error = std::nan("");  // e.g. no stage ended: written as null
  all[2].key = 0xffffffffffffffffULL;          // beyond double precision: written as hex
  all[3].outcome = Outcome::StageStall;
  all[3].success = false;
  {
    ResultsWriter w(d, header(), false);
    for (const auto& t : all) w.append(t);
    EXPECT_EQ(w.written(), all.size());
  }
  const ResultsFile rf = readResults(d);
  EXPECT_FALSE(rf.truncated_tail);
  EXPECT_EQ(rf.header.suite_name, "unit");
  EXPECT_EQ(rf.header.suite_digest, "digest-A");
  EXPECT_EQ(rf.header.revision, "rev-1");
  EXPECT_EQ(rf.header.sim_params, "dt=0.005 substeps=4");
  EXPECT_EQ(rf.header.shard, (Shard{0, 1}));
  EXPECT_EQ(rf.header.terrains, header().terrains);
  EXPECT_EQ(rf.header.policies, header().policies);
  EXPECT_EQ(rf.header.seeds, 2u);
  EXPECT_EQ(rf.header.trials, 3u);
  EXPECT_EQ(rf.header.created.size(), 20u);  // 2024-05-01T12:00:00Z, filled by the writer
  ASSERT_EQ(rf.trials.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) expectSame(rf.trials[i], all[i]);
  // One header line + one line per trial, each a complete JSON object.
  EXPECT_EQ(lines(d / kTrialsFileName).size(), all.size() + 1);
}

TEST(ResultsFile, EveryAppendedTrialIsOnDiskBeforeTheWriterCloses) {
  // A kill leaves what append() wrote: read the file while the writer is still open.
  const fs::path d = freshDir("flushed");
  ResultsWriter w(d, header(), false);
  const auto all = allTrials(header());
  for (int i = 0; i < 4; ++i) w.append(all[i]);
  EXPECT_EQ(readResults(d).trials.size(), 4u);
}

TEST(ResultsFile, ConcurrentAppendsGiveWholeLines) {
  const fs::path d = freshDir("threads");
  RunHeader h = header();
  h.trials = 200;
  const auto all = allTrials(h);
  {
    ResultsWriter w(d, h, false);
    gecco::testing::ThreadGroup threads;
    for (int k = 0; k < 4; ++k)
      threads.run([&, k] {
        for (std::size_t i = k; i < all.size(); i += 4) w.append(all[i]);
      });
    threads.join();
  }
  auto rf = readResults(d);
  ASSERT_EQ(rf.trials.size(), all.size());
  sortCanonical(rf.trials, h.terrains, h.policies);
  for (std::size_t i = 0; i < all.size(); ++i) expectSame(rf.trials[i], all[i]);
}

TEST(ResultsFile, TruncatedLastLineOfAKilledRunIsSkipped) {
  const fs::path d = writeRun("truncated", 5);
  const std::string full = trialToJson(allTrials(header())[5]);
  std::ofstream(d / kTrialsFileName, std::ios::app | std::ios::binary) << full.substr(0, full.size() / 2);
  const ResultsFile rf = readResults(d);
  EXPECT_TRUE(rf.truncated_tail);
  EXPECT_EQ(rf.trials.size(), 5u);
}

TEST(ResultsFile, CompleteLastRecordWithoutNewlineIsKept) {
  const fs::path d = writeRun("no_newline", 2);
  std::ofstream(d / kTrialsFileName, std::ios::app | std::ios::binary) << trialToJson(allTrials(header())[2]);
  const ResultsFile rf = readResults(d);
  EXPECT_FALSE(rf.truncated_tail);
  EXPECT_EQ(rf.trials.size(), 3u);
}

TEST(ResultsFile, CorruptMiddleLineIsAnErrorNamingFileAndLine) {
  const fs::path d = writeRun("corrupt", 5);
  auto l = lines(d / kTrialsFileName);
  l[3] = l[3].substr(0, 20);  // line 4 cut short, but lines follow it: not a kill, a corruption
  std::string text;
  for (const auto& s : l) text += s + "\n";
  writeText(d / kTrialsFileName, text);
  const std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find((d / kTrialsFileName).string() + ":4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;
}

// Found by fuzz_results (tests/fuzz_regressions/results): nlohmann reports a number beyond double
// as out_of_range, not parse_error, and it escaped readResults without file or line.
TEST(ResultsFile, ANumberBeyondDoubleIsACorruptRecordNamingItsLine) {
  const fs::path d = writeRun("overflow", 3);
  auto l = lines(d / kTrialsFileName);
  const auto pos = l[2].find("\"distance\":");
  ASSERT_NE(pos, std::string::npos);
  l[2].insert(pos + 11, "1e400,\"x\":");
  std::string text;
  for (const auto& s : l) text += s + "\n";
  writeText(d / kTrialsFileName, text);
  const std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find((d / kTrialsFileName).string() + ":3: corrupt trial record"), std::string::npos) << msg;
  // The same record as the last line without its newline is a torn tail, as a cut-short one is.
  l.resize(3);
  text.clear();
  for (std::size_t i = 0; i < l.size(); ++i) text += l[i] + (i + 1 < l.size() ? "\n" : "");
  writeText(d / kTrialsFileName, text);
  const ResultsFile rf = readResults(d);
  EXPECT_TRUE(rf.truncated_tail);
  EXPECT_EQ(rf.trials.size(), 1u);
}

TEST(ResultsFile, RecordWithABadFieldNamesLineAndKey) {
  const fs::path d = writeRun("badfield", 3);
  auto l = lines(d / kTrialsFileName);
  const auto pos = l[2].find("\"outcome\":\"");
  ASSERT_NE(pos, std::string::npos);
  l[2].replace(pos, 11, "\"outcome\":\"fell_");
  std::string text;
  for (const auto& s : l) text += s + "\n";
  writeText(d / kTrialsFileName, text);
  const std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find(":3: key 'outcome'"), std::string::npos) << msg;
}

// Records written before the legs' contact share existed lack the key: read as unknown (NaN), not
// as 0 and not as an error; a present but malformed value is still an error naming the key.
TEST(ResultsFile, ARecordWithoutTheLegsContactShareReadsAsUnknown) {
  const fs::path d = writeRun("noleg", 3);
  auto l = lines(d / kTrialsFileName);
  auto cut = [](std::string line) {
    const auto pos = line.find(",\"leg_contact\":");
    EXPECT_NE(pos, std::string::npos) << line;
    return line.substr(0, pos) + "}";
  };
  l[1] = cut(l[1]);
  std::string text;
  for (const auto& s : l) text += s + "\n";
  writeText(d / kTrialsFileName, text);
  const ResultsFile rf = readResults(d);
  ASSERT_EQ(rf.trials.size(), 3u);
  EXPECT_TRUE(std::isnan(rf.trials[0].leg_contact));
  EXPECT_EQ(rf.trials[1].leg_contact, allTrials(header())[1].leg_contact);

  const auto pos = l[2].find("\"leg_contact\":");
  l[2] = l[2].substr(0, pos) + "\"leg_contact\":\"most\"}";
  text.clear();
  for (const auto& s : l) text += s + "\n";
  writeText(d / kTrialsFileName, text);
  const std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find(":3: key 'leg_contact'"), std::string::npos) << msg;
}

TEST(ResultsFile, ForeignFileIsRefusedAtLineOne) {
  const fs::path d = freshDir("foreign");
  writeText(d / kTrialsFileName, "terrain,policy,success\nflat,gecco,1\n");
  std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find(kTrialsFileName + std::string(":1:")), std::string::npos) << msg;
  EXPECT_NE(msg.find("not a gecco-bench results file"), std::string::npos) << msg;

  // Valid JSON lines, but no header: the first line is a trial.
  writeText(d / kTrialsFileName, trialToJson(allTrials(header())[0]) + "\n");
  msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find("not a gecco-bench results file"), std::string::npos) << msg;

  writeText(d / kTrialsFileName, "");
  EXPECT_NE(test::errorOf([&] { readResults(d); }).find("empty file"), std::string::npos);
  EXPECT_NE(test::errorOf([&] { readResults(d / "missing"); }).find("no such results file"), std::string::npos);
}

TEST(ResultsFile, WrongFormatVersionOrIncompleteHeaderIsRefused) {
  const fs::path d = freshDir("version");
  std::string h = headerToJson(header());
  std::string v2 = h;
  v2.replace(v2.find("\"version\":1"), 11, "\"version\":2");
  writeText(d / kTrialsFileName, v2 + "\n");
  std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find(":1: key 'version': results format version 2"), std::string::npos) << msg;

  std::string no_digest = h;
  no_digest.replace(no_digest.find("\"suite_digest\""), 14, "\"suite_digestX\"");
  writeText(d / kTrialsFileName, no_digest + "\n");
  msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find(":1: key 'suite_digest': missing"), std::string::npos) << msg;
}

TEST(ResultsFile, TrialOutsideTheHeaderOrTwiceIsRefused) {
  const fs::path d = freshDir("outside");
  auto t = allTrials(header());
  TrialResult stranger = t[0];
  stranger.terrain = "lava";
  writeText(d / kTrialsFileName, headerToJson(header()) + "\n" + trialToJson(t[0]) + "\n" + trialToJson(stranger) + "\n");
  EXPECT_NE(test::errorOf([&] { readResults(d); }).find(":3: key 'terrain': terrain 'lava' is not one of the header's terrains"), std::string::npos);
  writeText(d / kTrialsFileName, headerToJson(header()) + "\n" + trialToJson(t[0]) + "\n" + trialToJson(t[1]) +
                                     "\n" + trialToJson(t[0]) + "\n");
  EXPECT_NE(test::errorOf([&] { readResults(d); }).find(":4: trial stairs_up/gecco/s0/t0 appears twice"),
            std::string::npos);
}

TEST(ResultsWriter, RefusesToOverwriteAnExistingRunWithoutResume) {
  const fs::path d = writeRun("no_overwrite", 4);
  const std::string before = lines(d / kTrialsFileName).back();
  const std::string msg = test::errorOf([&] { ResultsWriter w(d, header(), false); });
  EXPECT_NE(msg.find("--resume"), std::string::npos) << msg;
  EXPECT_EQ(readResults(d).trials.size(), 4u);  // nothing lost
  EXPECT_EQ(lines(d / kTrialsFileName).back(), before);
}

TEST(ResultsWriter, ResumeReportsDoneTrialsAndAppendsTheRest) {
  const fs::path d = writeRun("resume", 7);
  // The kill cut the 8th record short.
  const auto all = allTrials(header());
  const std::string eighth = trialToJson(all[7]);
  std::ofstream(d / kTrialsFileName, std::ios::app | std::ios::binary) << eighth.substr(0, 30);
  {
    RunHeader h = header();
    h.created = "";  // the resumed file keeps its original header
    ResultsWriter w(d, h, true);
    EXPECT_EQ(w.resumed().size(), 7u);
    EXPECT_EQ(w.doneAtOpen().size(), 7u);
    for (std::size_t i = 0; i < all.size(); ++i) {
      EXPECT_EQ(w.isDone(TrialId::of(all[i])), i < 7) << i;
      if (!w.isDone(TrialId::of(all[i]))) w.append(all[i]);
    }
    EXPECT_THROW(w.append(all[0]), gecco::Error);  // would double-count
  }
  const ResultsFile rf = readResults(d);
  EXPECT_FALSE(rf.truncated_tail);
  ASSERT_EQ(rf.trials.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) expectSame(rf.trials[i], all[i]);
  // Identical to an uninterrupted run's file, header aside.
  const fs::path ref = writeRun("resume_reference", all.size());
  auto a = lines(d / kTrialsFileName), b = lines(ref / kTrialsFileName);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
}

TEST(ResultsWriter, ResumeOfAMissingFileStartsANewRun) {
  const fs::path d = freshDir("resume_new");
  ResultsWriter w(d, header(), true);
  EXPECT_TRUE(w.resumed().empty());
  w.append(allTrials(header())[0]);
  w.close();
  EXPECT_EQ(readResults(d).trials.size(), 1u);
}

TEST(ResultsWriter, ResumeRefusesADifferentSuiteBinaryOrShard) {
  const fs::path d = writeRun("resume_refuse", 3);
  std::string msg = test::errorOf([&] { ResultsWriter w(d, header("digest-B"), true); });
  EXPECT_NE(msg.find("suite digest 'digest-A'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'digest-B'"), std::string::npos) << msg;
  RunHeader other_bin = header();
  other_bin.revision = "rev-2";
  msg = test::errorOf([&] { ResultsWriter w(d, other_bin, true); });
  EXPECT_NE(msg.find("binary revision 'rev-1'"), std::string::npos) << msg;
  msg = test::errorOf([&] { ResultsWriter w(d, header("digest-A", {2, 3}), true); });
  EXPECT_NE(msg.find("shard '0/1'"), std::string::npos) << msg;
  EXPECT_EQ(readResults(d).trials.size(), 3u);  // untouched
}

TEST(ResultsWriter, UnwritableOutputFolderFailsBeforeAnyWork) {
  // chmod does not stop root, so use paths no one can create: below a regular file, and in /proc.
  const fs::path d = freshDir("unwritable");
  writeText(d / "a_file", "x");
  std::string msg = test::errorOf([&] { ResultsWriter w(d / "a_file" / "sub", header(), false); });
  EXPECT_NE(msg.find("cannot create output folder '" + (d / "a_file" / "sub").string() + "'"), std::string::npos)
      << msg;
  msg = test::errorOf([&] { ResultsWriter w(d / "a_file", header(), false); });
  EXPECT_NE(msg.find("is not a folder"), std::string::npos) << msg;
  msg = test::errorOf([&] { ResultsWriter w("/proc/gecco_bench_no_such_dir", header(), false); });
  EXPECT_NE(msg.find("/proc/gecco_bench_no_such_dir"), std::string::npos) << msg;
}

TEST(ResultsFile, SortCanonicalUsesSuiteOrderThenSeedThenTrial) {
  auto all = allTrials(header());
  auto shuffled = all;
  std::mt19937 g(3);
  std::shuffle(shuffled.begin(), shuffled.end(), g);
  sortCanonical(shuffled, header().terrains, header().policies);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(TrialId::of(shuffled[i]), TrialId::of(all[i])) << i;
  EXPECT_EQ(shuffled.front().terrain, "stairs_up");  // suite order, not alphabetical
  EXPECT_EQ(shuffled.front().policy, "gecco");
}

namespace {

// Runs the whole suite as shard `sh` in a scrambled finishing order (as threads would).
fs::path writeShard(const std::string& name, Shard sh, const std::string& digest = "digest-A",
                    const std::string& revision = "rev-1") {
  const fs::path d = freshDir(name);
  RunHeader h = header(digest, sh);
  h.revision = revision;
  std::vector<TrialResult> mine;
  std::size_t ordinal = 0;
  for (const auto& terrain : h.terrains)
    for (const auto& policy : h.policies)
      for (std::uint32_t s = 0; s < h.seeds; ++s)
        for (std::uint32_t t = 0; t < h.trials; ++t, ++ordinal)
          if (sh.owns(ordinal)) mine.push_back(trial(terrain, policy, s, t));
  std::mt19937 g(sh.index);
  std::shuffle(mine.begin(), mine.end(), g);
  ResultsWriter w(d, h, false);
  for (const auto& t : mine) w.append(t);
  return d;
}

}  // namespace

TEST(Merge, ThreeShardsEqualTheSortedUnshardedRun) {
  const fs::path whole = writeShard("merge_whole", {0, 1});
  sortResultsFile(whole);
  std::vector<fs::path> parts = {writeShard("merge_p3", {2, 3}), writeShard("merge_p1", {0, 3}),
                                 writeShard("merge_p2", {1, 3})};
  const fs::path out = freshDir("merge_out");
  const ResultsFile merged = merge(parts, out);
  EXPECT_EQ(merged.trials.size(), header().expectedTrials());
  auto a = lines(out / kTrialsFileName), b = lines(whole / kTrialsFileName);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "line " << i + 1;
  const RunHeader ha = readResults(out).header, hb = readResults(whole).header;
  EXPECT_EQ(ha.shard, (Shard{0, 1}));
  EXPECT_EQ(ha.suite_digest, hb.suite_digest);
  EXPECT_EQ(ha.revision, hb.revision);
}

TEST(Merge, RefusesMismatchedOrIncompleteParts) {
  const fs::path p1 = writeShard("mm_p1", {0, 3}), p2 = writeShard("mm_p2", {1, 3}), p3 = writeShard("mm_p3", {2, 3});
  const fs::path other_suite = writeShard("mm_suite", {2, 3}, "digest-B");
  const fs::path other_bin = writeShard("mm_bin", {2, 3}, "digest-A", "rev-2");
  const fs::path out = freshDir("mm_out");
  auto expectRefused = [&](const std::vector<fs::path>& parts, const std::string& needle) {
    const std::string msg = test::errorOf([&] { merge(parts, out); });
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(out / kTrialsFileName)) << "nothing may be written on refusal";
  };
  expectRefused({p1, p2, other_suite}, "different suite digest");
  expectRefused({p1, p2, other_bin}, "different binary revision");
  expectRefused({p1, p2}, "shard 2/3 is missing");
  expectRefused({p1, p2, p2}, "shard 1/3 is given twice");
  expectRefused({p1, p2, p3, writeShard("mm_whole", {0, 1})}, "different shard split");

  // A part whose header claims shard 2/3 but holds shard 1's trials: overlapping content.
  const fs::path fake3 = freshDir("mm_fake3");
  fs::create_directories(fake3);
  {
    auto rf = readResults(p2);
    rf.header.shard = {2, 3};
    writeResultsFile(fake3 / kTrialsFileName, rf.header, rf.trials);
  }
  expectRefused({p1, p2, fake3}, "overlapping shards");

  // A part that lost trials (its run was stopped early): the union is incomplete.
  const fs::path short3 = freshDir("mm_short3");
  fs::create_directories(short3);
  {
    auto rf = readResults(p3);
    rf.trials.pop_back();
    writeResultsFile(short3 / kTrialsFileName, rf.header, rf.trials);
  }
  expectRefused({p1, p2, short3}, "of the run's 24 trials");

  // An interrupted part.
  const fs::path cut3 = freshDir("mm_cut3");
  fs::create_directories(cut3);
  fs::copy_file(p3 / kTrialsFileName, cut3 / kTrialsFileName);
  std::ofstream(cut3 / kTrialsFileName, std::ios::app) << "{\"terrain\":";
  expectRefused({p1, p2, cut3}, "interrupted");

  // Existing output is never overwritten.
  merge({p1, p2, p3}, out);
  const std::string msg = test::errorOf([&] { merge({p1, p2, p3}, out); });
  EXPECT_NE(msg.find("already exists"), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------------
// Policy contracts in the header

TEST(ResultsFile, AHeaderWithoutContractsReadsAsBeforeAndWritesNone) {
  // A header as every run before contracts wrote it: the reader must take it unchanged.
  const fs::path d = freshDir("old_header");
  writeText(d / kTrialsFileName,
            "{\"format\":\"gecco-bench-trials\",\"version\":1,\"suite\":\"unit\",\"suite_digest\":\"digest-A\","
            "\"revision\":\"rev-1\",\"sim_params\":\"dt=0.005 substeps=4\",\"shard\":\"0/1\",\"created\":\"x\","
            "\"terrains\":[\"stairs_up\",\"flat\"],\"policies\":[\"gecco\",\"baseline\"],\"seeds\":2,\"trials\":3}\n");
  const ResultsFile rf = readResults(d);
  EXPECT_TRUE(rf.header.contracts.empty());
  EXPECT_EQ(headerToJson(rf.header).find("contracts"), std::string::npos);
  // ... and a resume of it by a binary that knows contracts goes on.
  RunHeader now = header();
  now.contracts = {"gecco: c1", "baseline: c2"};
  ResultsWriter w(d, now, true);
  w.append(allTrials(header())[0]);
  w.close();
  EXPECT_EQ(readResults(d).trials.size(), 1u);
}

TEST(ResultsFile, ContractsRoundTripOnePerPolicy) {
  const fs::path d = freshDir("contracts_rt");
  RunHeader h = header();
  h.contracts = {"gecco: dt 0.005 s x 4 = 50 Hz | a", "baseline: dt 0.005 s x 4 = 50 Hz | b"};
  { ResultsWriter w(d, h, false); }
  EXPECT_EQ(readResults(d).header.contracts, h.contracts);

  const fs::path bad = freshDir("contracts_count");
  writeText(bad / kTrialsFileName,
            "{\"format\":\"gecco-bench-trials\",\"version\":1,\"suite\":\"unit\",\"suite_digest\":\"digest-A\","
            "\"revision\":\"rev-1\",\"sim_params\":\"\",\"shard\":\"0/1\",\"created\":\"x\",\"terrains\":[\"flat\"],"
            "\"policies\":[\"gecco\",\"baseline\"],\"seeds\":1,\"trials\":1,\"contracts\":[\"gecco: c\"]}\n");
  const std::string msg = test::errorOf([&] { readResults(bad); });
  EXPECT_NE(msg.find("contracts"), std::string::npos) << msg;
  EXPECT_NE(msg.find("one contract per policy (2), got 1"), std::string::npos) << msg;
}

TEST(ResultsWriter, ResumeRefusesAnotherPolicyContractNamingBoth) {
  const fs::path d = freshDir("contracts_resume");
  RunHeader h = header();
  h.contracts = {"gecco: kp=300", "baseline: x"};
  { ResultsWriter w(d, h, false); }
  RunHeader now = h;
  now.contracts[0] = "gecco: kp=150";
  const std::string msg = test::errorOf([&] { ResultsWriter w(d, now, true); });
  EXPECT_NE(msg.find("policy contract 'gecco: kp=300'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'gecco: kp=150'"), std::string::npos) << msg;
}

TEST(Merge, RefusesPartsWithAnotherPolicyContractButJoinsPartsWithoutAny) {
  auto withContracts = [](const fs::path& part, const std::vector<std::string>& c) {
    auto rf = readResults(part);
    rf.header.contracts = c;
    writeResultsFile(part / kTrialsFileName, rf.header, rf.trials);
  };
  const fs::path p1 = writeShard("mc_p1", {0, 2}), p2 = writeShard("mc_p2", {1, 2});
  withContracts(p1, {"gecco: a", "baseline: b"});
  withContracts(p2, {"gecco: a", "baseline: other"});
  const fs::path out = freshDir("mc_out");
  const std::string msg = test::errorOf([&] { merge({p1, p2}, out); });
  EXPECT_NE(msg.find("policy contract ('baseline: other')"), std::string::npos) << msg;
  EXPECT_NE(msg.find("('baseline: b')"), std::string::npos) << msg;
  // Old parts (no contracts) still merge, with each other and with a part that has them.
  const fs::path o1 = writeShard("mc_o1", {0, 2}), o2 = writeShard("mc_o2", {1, 2});
  EXPECT_EQ(merge({o1, o2}, freshDir("mc_out_old")).trials.size(), header().expectedTrials());
  EXPECT_EQ(merge({p1, o2}, freshDir("mc_out_mixed")).trials.size(), header().expectedTrials());
}

// ---------------------------------------------------------------------------------------------
// The bytes of a record: committed results are compared line by line, so the encoding is pinned to
// the text the writer has always produced (shortest round-trip doubles, "0.0" for zero, null for a
// non-finite value, integers as integers, fields in this order).

TEST(ResultsFile, ATrialRecordIsWrittenByteForByteAsItAlwaysWas) {
  TrialResult r;
  r.terrain = "stepping_stones_easy";
  r.policy = "contact_ref";
  r.seed_index = 2;
  r.trial_index = 15;
  r.key = 0x0f8a205dfed2c9dbULL;
  r.success = false;
  r.outcome = Outcome::BodyContact;
  r.distance = 3.0016585369365405;
  r.time = 16.320000000001038;
  r.stages_reached = 38;
  r.mean_tracking_error = std::nan("");
  r.step_length = 0.1;
  r.leg_contact = 0.0;
  EXPECT_EQ(trialToJson(r),
            "{\"terrain\":\"stepping_stones_easy\",\"policy\":\"contact_ref\",\"seed\":2,\"trial\":15,"
            "\"key\":\"0f8a205dfed2c9db\",\"success\":false,\"outcome\":\"body_contact\",\"distance\":3.0016585369365405,"
            "\"time\":16.320000000001038,\"stages\":38,\"tracking_error\":null,\"step_length\":0.1,\"leg_contact\":0.0}");
  r.variant = "soft";
  r.level = "push=0.5";
  r.distance = -0.0;
  r.time = 1e21;
  r.step_length = 5e-324;
  r.leg_contact = 1.0 / 3.0;
  r.perturbation = {{"push_speed", {0.5}, false},
                    {"pushes", {5}, true},
                    {"latency", {1, 2}, true},
                    {"payload", {0.25, std::nan("")}, false}};
  EXPECT_EQ(trialToJson(r),
            "{\"terrain\":\"stepping_stones_easy\",\"policy\":\"contact_ref\",\"variant\":\"soft\",\"level\":\"push=0.5\","
            "\"seed\":2,\"trial\":15,\"key\":\"0f8a205dfed2c9db\",\"success\":false,\"outcome\":\"body_contact\","
            "\"distance\":-0.0,\"time\":1e+21,\"stages\":38,\"tracking_error\":null,\"step_length\":5e-324,"
            "\"leg_contact\":0.3333333333333333,\"perturbation\":{\"push_speed\":0.5,\"pushes\":5,\"latency\":[1,2],"
            "\"payload\":[0.25,null]}}");
}

TEST(ResultsFile, AHeaderIsWrittenByteForByteAsItAlwaysWas) {
  RunHeader h = header();
  h.created = "2024-05-01T12:00:00Z";
  EXPECT_EQ(headerToJson(h),
            "{\"format\":\"gecco-bench-trials\",\"version\":1,\"suite\":\"unit\",\"suite_digest\":\"digest-A\","
            "\"revision\":\"rev-1\",\"sim_params\":\"dt=0.005 substeps=4\",\"shard\":\"0/1\","
            "\"created\":\"2024-05-01T12:00:00Z\",\"terrains\":[\"stairs_up\",\"flat\"],"
            "\"policies\":[\"gecco\",\"baseline\"],\"seeds\":2,\"trials\":3}");
  h.contracts = {"gecco: kp=150", "baseline: kp=150"};
  // Aggregate order: role, kind, policy file and digest, has a checkpoint, its path, bytes and digest,
  // producer and version, metadata, recorded.
  const policy::PolicyIdentity a{"gecco", "onnx", "policies/g.yaml", std::string(64, 'a'), true,
                                 "${GECCO_SHARED_DIR}/g.onnx", 1234, std::string(64, 'b'), "pytorch", "2.1",
                                 {{"task", "flat \"v0\""}}, policy::IdentitySource::Run};
  const policy::PolicyIdentity b{"baseline", "velocity_ref", "policies/b.yaml", std::string(64, 'c'), false, "", 0, "",
                                 "", "", {}, policy::IdentitySource::Run};
  h.identities = {a, b};
  h.variants = {"stiff", "soft"};
  h.reference_variant = "stiff";
  h.variant_params = {"stiff: bullet | k=3e5", "soft: bullet | k=9e4"};
  h.perturbations = {"push_speed: levels 0 0.5"};
  h.levels = {"push=0", "push=0.5"};
  EXPECT_EQ(headerToJson(h),
            "{\"format\":\"gecco-bench-trials\",\"version\":1,\"suite\":\"unit\",\"suite_digest\":\"digest-A\","
            "\"revision\":\"rev-1\",\"sim_params\":\"dt=0.005 substeps=4\",\"shard\":\"0/1\","
            "\"created\":\"2024-05-01T12:00:00Z\",\"terrains\":[\"stairs_up\",\"flat\"],"
            "\"policies\":[\"gecco\",\"baseline\"],\"seeds\":2,\"trials\":3,"
            "\"contracts\":[\"gecco: kp=150\",\"baseline: kp=150\"],\"identities\":[{\"role\":\"gecco\","
            "\"kind\":\"onnx\",\"policy_file\":\"policies/g.yaml\",\"policy_sha256\":\"" + std::string(64, 'a') +
                "\",\"checkpoint\":\"${GECCO_SHARED_DIR}/g.onnx\",\"checkpoint_bytes\":1234,\"checkpoint_sha256\":\"" +
                std::string(64, 'b') +
                "\",\"producer\":\"pytorch\",\"producer_version\":\"2.1\",\"metadata\":[[\"task\",\"flat \\\"v0\\\"\"]],"
                "\"recorded\":\"run\"},{\"role\":\"baseline\",\"kind\":\"velocity_ref\",\"policy_file\":\"policies/b.yaml\","
                "\"policy_sha256\":\"" + std::string(64, 'c') + "\",\"checkpoint\":null,\"recorded\":\"run\"}]"
                ",\"variants\":[\"stiff\",\"soft\"],\"reference_variant\":\"stiff\","
                "\"variant_params\":[\"stiff: bullet | k=3e5\",\"soft: bullet | k=9e4\"],"
                "\"perturbations\":[\"push_speed: levels 0 0.5\"],\"levels\":[\"push=0\",\"push=0.5\"]}");
}

// ---------------------------------------------------------------------------------------------
// Header compatibility: resume and merge name the key in which two headers differ.

TEST(ResultsWriter, ResumeRefusesOtherTerrainsPoliciesOrCountsNamingTheKey) {
  const fs::path d = writeRun("resume_lists", 3);
  // Same digest, as a header written by hand (or by a binary whose digest missed them) would have.
  RunHeader fewer = header();
  fewer.terrains = {"flat"};
  std::string msg = test::errorOf([&] { ResultsWriter w(d, fewer, true); });
  EXPECT_NE(msg.find("cannot resume"), std::string::npos) << msg;
  EXPECT_NE(msg.find("terrain list 'stairs_up, flat', this run has 'flat'"), std::string::npos) << msg;
  RunHeader more_seeds = header();
  more_seeds.seeds = 5;
  msg = test::errorOf([&] { ResultsWriter w(d, more_seeds, true); });
  EXPECT_NE(msg.find("seeds '2', this run has '5'"), std::string::npos) << msg;
  RunHeader other_policies = header();
  other_policies.policies = {"gecco"};
  msg = test::errorOf([&] { ResultsWriter w(d, other_policies, true); });
  EXPECT_NE(msg.find("policy list 'gecco, baseline', this run has 'gecco'"), std::string::npos) << msg;
  EXPECT_EQ(readResults(d).trials.size(), 3u);  // untouched
}

// The suite digest covers robot.yaml's bytes but not the URDF's: a run continued on another URDF
// (or a header naming another robot) would mix two robots' trials under one header.
TEST(ResultsWriter, ResumeRefusesAnotherRobotButNotAHeaderThatNamesNone) {
  RunHeader h = header();
  h.robot.name = "anymal_c";
  h.robot.mass_kg = 50.0;
  h.robot.robot_yaml_sha256 = std::string(64, 'a');
  h.robot.urdf_sha256 = std::string(64, 'b');
  const fs::path d = freshDir("resume_robot");
  { ResultsWriter w(d, h, false); }
  RunHeader other_urdf = h;
  other_urdf.robot.urdf_sha256 = std::string(64, 'c');
  const std::string msg = test::errorOf([&] { ResultsWriter w(d, other_urdf, true); });
  EXPECT_NE(msg.find("cannot resume"), std::string::npos) << msg;
  EXPECT_NE(msg.find("robot 'anymal_c, 50.000 kg |"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sha256 " + std::string(64, 'b') + "', this run has 'anymal_c, 50.000 kg |"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("sha256 " + std::string(64, 'c') + "'"), std::string::npos) << msg;
  RunHeader unnamed = h;
  unnamed.robot = {};
  EXPECT_NO_THROW({ ResultsWriter w(d, unnamed, true); });
}

TEST(Merge, RefusesPartsOfOtherTerrainsOrCountsNamingTheKey) {
  const fs::path p0 = freshDir("mk_p0"), p1 = freshDir("mk_p1");
  RunHeader h0 = header("digest-A", {0, 2}), h1 = header("digest-A", {1, 2});
  h1.trials = 4;
  { ResultsWriter w(p0, h0, false); }
  { ResultsWriter w(p1, h1, false); }
  const std::string msg = test::errorOf([&] { merge({p0, p1}, freshDir("mk_out")); });
  EXPECT_NE(msg.find("merge: '" + (p1 / kTrialsFileName).string() + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("trials"), std::string::npos) << msg;
  EXPECT_NE(msg.find("('4')"), std::string::npos) << msg;
  EXPECT_NE(msg.find("('3')"), std::string::npos) << msg;
}
