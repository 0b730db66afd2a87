// Old results files keep working: tests/data/results_v1/ holds the two shards of a small run written
// by main's binary at 2a2fb32193b1 (format version 1) for the suite beside them. Reading, resuming,
// merging and reporting them are checked against literals copied from those files, so a change
// of the reader, the key hash or the summary shows here rather than in a user's week-old run.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/report/summary.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kData = fs::path(GECCO_SOURCE_DIR) / "tests/data/results_v1";
const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "results_v1";

fs::path copyShard(int i, const std::string& name) {
  const fs::path d = kOut / name;
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(kData / ("shard" + std::to_string(i)) / kTrialsFileName, d / kTrialsFileName);
  return d;
}

std::string bench(const std::string& args, const fs::path& log) {
  const int code = test::shell("cd '" + kData.string() + "' && '" + GECCO_BENCH_EXE + "' " + args + " > '" +
                               log.string() + "' 2>&1");
  return std::to_string(code) + ": " + test::readFile(log);
}

}  // namespace

TEST(ResultsV1, TheCheckedInShardReadsWithItsHeaderAndTrials) {
  const ResultsFile rf = readResults(kData / "shard0");
  EXPECT_EQ(rf.header.format_version, 1);
  EXPECT_EQ(rf.header.suite_name, "results_v1");
  EXPECT_EQ(rf.header.suite_digest, "d7b8f6bd8d12d113");
  EXPECT_EQ(rf.header.revision, "2a2fb32193b1");
  EXPECT_EQ(rf.header.shard.str(), "0/2");
  EXPECT_EQ(rf.header.terrains, (std::vector<std::string>{"flat", "stepping_stones_easy"}));
  EXPECT_EQ(rf.header.policies, (std::vector<std::string>{"contact", "velocity"}));
  EXPECT_EQ(rf.header.seeds, 1u);
  EXPECT_EQ(rf.header.trials, 2u);
  EXPECT_EQ(rf.header.contracts.size(), 2u);
  EXPECT_EQ(rf.header.sim_params.rfind("bullet 324 double; dt=0.005", 0), 0u) << rf.header.sim_params;
  EXPECT_FALSE(rf.truncated_tail);
  ASSERT_EQ(rf.trials.size(), 4u);
  const TrialResult& t = rf.trials[0];
  EXPECT_EQ(t.terrain, "flat");
  EXPECT_EQ(t.policy, "contact");
  EXPECT_EQ(t.seed_index, 0u);
  EXPECT_EQ(t.trial_index, 0u);
  EXPECT_EQ(t.key, 0x3576b8c9fb32912cULL);
  EXPECT_EQ(t.key, (TrialKey{29, "flat", 0, 0}.hash()));  // the key this binary derives
  EXPECT_FALSE(t.success);
  EXPECT_EQ(t.outcome, Outcome::TimeLimit);
  EXPECT_EQ(t.distance, 0.5270977418922046);
  EXPECT_EQ(t.time, 3.999999999999937);
  EXPECT_EQ(t.stages_reached, 7);
  const TrialResult& v = rf.trials[3];
  EXPECT_EQ(v.terrain, "stepping_stones_easy");
  EXPECT_EQ(v.policy, "velocity");
  EXPECT_TRUE(v.success);
  EXPECT_EQ(v.outcome, Outcome::Success);
  EXPECT_EQ(v.distance, 1.0000790176065784);
  EXPECT_EQ(v.time, 2.6999999999999647);
}

TEST(ResultsV1, ResumingItWithAnotherBinaryIsRefusedAndLeavesTheFileAlone) {
  const fs::path d = copyShard(0, "resume_cli");
  // The shipped policy files the fixture's suite names have changed since it was written (the
  // reference controllers' clean-up), so its recorded digest no longer matches and would be refused
  // first. Give the copy today's digest: what is left to refuse is the binary revision alone.
  {
    std::string text = test::readFile(d / kTrialsFileName);
    const std::string from = "\"suite_digest\":\"d7b8f6bd8d12d113\"";
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), "\"suite_digest\":\"" + loadSuite(kData / "suite.yaml").digest() + "\"");
    test::writeFile(d, kTrialsFileName, text);
  }
  const std::string before = test::readFile(d / kTrialsFileName);
  const std::string out =
      bench("run suite.yaml --resume --shard 0/2 --threads 1 --out '" + d.string() + "'", kOut / "resume_cli.txt");
  EXPECT_EQ(out.rfind("2: ", 0), 0u) << out;
  // The suite digest matches (else that would be named first): only the binary differs.
  EXPECT_NE(out.find("it was written with binary revision '2a2fb32193b1'"), std::string::npos) << out;
  EXPECT_EQ(test::readFile(d / kTrialsFileName), before);
}

TEST(ResultsV1, AWriterWithTheFilesOwnHeaderContinuesAfterItsTrials) {
  const fs::path d = copyShard(0, "resume_lib");
  const RunHeader h = readResults(d).header;
  {
    ResultsWriter w(d, h, true);
    ASSERT_EQ(w.resumed().size(), 4u);
    EXPECT_EQ(w.doneAtOpen().size(), 4u);
    EXPECT_EQ(w.resumed()[1].distance, 1.0059979378388166);
    EXPECT_EQ(w.header().created, h.created);  // the run keeps its identity
  }
  EXPECT_EQ(readResults(d).trials.size(), 4u);
}

TEST(ResultsV1, TheShardsMergeAndReportWithTheirSuccessRates) {
  const fs::path merged = kOut / "merged";
  fs::remove_all(merged);
  const std::string m = bench("merge '" + (kData / "shard0").string() + "' '" + (kData / "shard1").string() +
                                  "' --out '" + merged.string() + "'",
                              kOut / "merge.txt");
  ASSERT_EQ(m.rfind("0: ", 0), 0u) << m;
  const ResultsFile rf = readResults(merged);
  ASSERT_EQ(rf.trials.size(), 8u);
  EXPECT_EQ(rf.header.shard.str(), "0/1");
  const std::string r = bench("report '" + merged.string() + "'", kOut / "report.txt");
  ASSERT_EQ(r.rfind("0: ", 0), 0u) << r;
  const report::Summary s = report::loadSummary(merged);
  EXPECT_EQ(s.total_trials, 8);
  EXPECT_EQ(s.revision, "2a2fb32193b1");
  const report::CellSummary* fc = s.find("flat", "contact");
  const report::CellSummary* fv = s.find("flat", "velocity");
  const report::CellSummary* sv = s.find("stepping_stones_easy", "velocity");
  ASSERT_TRUE(fc && fv && sv);
  EXPECT_EQ(fc->n, 2);
  EXPECT_EQ(fc->successes, 0);
  EXPECT_EQ(fc->failures.at("time_limit"), 2);
  EXPECT_NEAR(fc->mean_distance, 0.5229793480582557, 1e-12);  // (0.5270977418922046 + 0.5188609542243069) / 2
  EXPECT_EQ(fv->successes, 2);
  EXPECT_DOUBLE_EQ(fv->pooled_rate, 1.0);
  EXPECT_NEAR(fv->mean_distance, 1.0055787177700548, 1e-12);  // (1.0059979378388166 + 1.0051594977012932) / 2
  EXPECT_EQ(sv->successes, 2);
}
