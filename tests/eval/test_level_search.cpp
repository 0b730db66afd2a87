// The level search (docs/robustness.md): the bisection against a brute-force scan of hand-made
// success tables, its validated input (the suite's search: block and the command's flags), and
// `gecco-bench robustness` on a tiny suite against a full grid run of the same levels.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/eval/level_search.hpp"
#include "gecco/eval/suite.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "level_search";
const std::string kSrc = GECCO_SOURCE_DIR;
const std::string kExe = GECCO_BENCH_EXE;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A success table: level index -> successes out of `n` (every level complete).
struct Table {
  std::vector<int> successes;
  int n = 10;
};

Bisection bisect(const Table& t, double threshold, std::vector<int>* asked = nullptr) {
  return bisectLevels(int(t.successes.size()), threshold, [&](int i) -> std::optional<LevelCount> {
    if (asked) asked->push_back(i);
    return LevelCount{t.n, t.successes[std::size_t(i)]};
  });
}

// The brute-force answer for a table where success falls with difficulty: the hardest level whose
// rate is >= the threshold, scanning every level; the rate compared as a fraction of integers.
int bruteForceHardestPassing(const Table& t, int num, int den) {
  int best = -1;
  for (int i = 0; i < int(t.successes.size()); ++i)
    if (t.successes[std::size_t(i)] * den >= num * t.n) best = i;
  return best;
}

bool passesExactly(const Table& t, int i, int num, int den) { return t.successes[std::size_t(i)] * den >= num * t.n; }

int ceilLog2(int x) {
  int k = 0;
  while ((1 << k) < x) ++k;
  return k;
}

}  // namespace

TEST(LevelBisection, FindsTheBruteForceAnswerOnEveryMonotoneTableUpToEightLevels) {
  // Every non-increasing table of 1..8 levels with successes 0..4 of 4, at thresholds 1/4 .. 4/4:
  // the exhaustive set, not a sample.
  int tables = 0;
  for (int levels = 1; levels <= 8; ++levels) {
    std::vector<int> s(std::size_t(levels), 4);
    while (true) {
      Table t{s, 4};
      for (int num = 1; num <= 4; ++num) {
        std::vector<int> asked;
        const Bisection b = bisect(t, num / 4.0, &asked);
        ASSERT_TRUE(b.done());
        EXPECT_EQ(b.passing, bruteForceHardestPassing(t, num, 4)) << "levels " << levels << " threshold " << num << "/4";
        EXPECT_LE(int(b.visited.size()), ceilLog2(levels + 1));
        EXPECT_EQ(asked, b.visited);
        ++tables;
      }
      // Next non-increasing sequence over {0..4}.
      int i = levels - 1;
      while (i >= 0 && s[std::size_t(i)] == 0) --i;
      if (i < 0) break;
      --s[std::size_t(i)];
      for (int j = i + 1; j < levels; ++j) s[std::size_t(j)] = s[std::size_t(i)];
    }
  }
  EXPECT_GT(tables, 1000);
}

TEST(LevelBisection, EveryLevelPassingNonePassingTheThresholdExactlyMetAndOneLevel) {
  EXPECT_EQ(bisect({{10, 10, 10, 10, 10}}, 0.8).passing, 4);          // every level passes: the hardest
  EXPECT_EQ(bisect({{7, 5, 3, 1, 0}}, 0.8).passing, -1);              // none passes, not even the easiest
  EXPECT_EQ(bisect({{10, 9, 8, 7, 2}}, 0.8).passing, 2);              // 8 of 10 at 0.8: exactly met passes
  EXPECT_EQ(bisect({{10, 10, 7, 7, 7, 7, 7}, 10}, 0.7).passing, 6);   // 0.7 = 7/10 despite 0.7's rounding
  EXPECT_EQ(bisect({{80, 79}, 100}, 0.8).passing, 0);                 // 79 % is below 80 %
  EXPECT_EQ(bisect({{10}}, 0.8).passing, 0);                          // one level, passing
  EXPECT_EQ(bisect({{3}}, 0.8).passing, -1);                          // one level, failing
  EXPECT_EQ(bisect({{10}}, 0.8).visited, std::vector<int>({0}));
  EXPECT_EQ(bisect({{10, 10}}, 1.0).passing, 1);                      // threshold 1: every trial
  EXPECT_EQ(bisect({{10, 9}}, 1.0).passing, 0);
  // Seven levels: always exactly three visited (the middle, then a quarter, then an eighth).
  EXPECT_EQ(bisect({{10, 10, 10, 10, 10, 0, 0}}, 0.8).visited, std::vector<int>({3, 5, 4}));
  EXPECT_EQ(bisectLevels(0, 0.8, [](int) { return std::optional<LevelCount>(); }).passing, -1);
}

TEST(LevelBisection, OnANonMonotoneTableItEndsAtAPassFailBoundaryOfTheTable) {
  // Every pass/fail pattern of 1..8 levels: where success does not fall monotonically the answer
  // can differ from the brute-force hardest passing level, but it is always a level that passes
  // (or -1) followed by one that fails (or the end): what bisection's invariant promises.
  for (int levels = 1; levels <= 8; ++levels)
    for (int mask = 0; mask < (1 << levels); ++mask) {
      Table t;
      for (int i = 0; i < levels; ++i) t.successes.push_back((mask >> i) & 1 ? 10 : 0);
      const Bisection b = bisect(t, 0.8);
      ASSERT_TRUE(b.done());
      const int p = b.passing;
      EXPECT_TRUE(p == -1 || passesExactly(t, p, 8, 10)) << levels << " " << mask;
      EXPECT_TRUE(p + 1 == levels || !passesExactly(t, p + 1, 8, 10)) << levels << " " << mask;
      bool monotone = true;
      for (int i = 1; i < levels; ++i) monotone &= !(t.successes[std::size_t(i)] > t.successes[std::size_t(i - 1)]);
      if (monotone) EXPECT_EQ(p, bruteForceHardestPassing(t, 8, 10)) << levels << " " << mask;
    }
  // The example the docs give: pass, fail, pass, pass, fail -> bisection visits 2 (pass), 3 (pass),
  // 4 (fail) and reports 3, the brute-force scan also 3; with fail at 2 it reports 0.
  EXPECT_EQ(bisect({{10, 0, 10, 10, 0}}, 0.8).passing, 3);
  EXPECT_EQ(bisect({{10, 10, 0, 10, 10}}, 0.8).passing, 1);
}

TEST(LevelBisection, ALevelNotYetCompleteIsThePendingOneAndNothingBeyondItIsAsked) {
  std::vector<int> asked;
  const Bisection b = bisectLevels(7, 0.8, [&](int i) -> std::optional<LevelCount> {
    asked.push_back(i);
    if (i == 3) return LevelCount{10, 10};
    return std::nullopt;  // level 5 is next and not run yet
  });
  EXPECT_FALSE(b.done());
  EXPECT_EQ(b.pending, 5);
  EXPECT_EQ(asked, std::vector<int>({3, 5}));
  EXPECT_EQ(b.visited, std::vector<int>({3}));
}

TEST(LevelBisection, MonotonicityBreaksAreTheHarderLevelsRatedAboveAnEasierOne) {
  // Rates 90, 50, -, 70, 40, 60 %: 70 at level 3 is above 50 at level 1; 60 at level 5 is above the
  // lowest easier rate, 40 at level 4. A brute-force scan of every pair finds the same harder levels.
  std::vector<std::optional<LevelCount>> c = {LevelCount{10, 9}, LevelCount{10, 5}, std::nullopt,
                                              LevelCount{10, 7}, LevelCount{10, 4}, LevelCount{10, 6}};
  const auto breaks = monotonicityBreaks(c);
  EXPECT_EQ(breaks, (std::vector<std::pair<int, int>>{{1, 3}, {4, 5}}));
  std::set<int> brute;
  for (int j = 0; j < int(c.size()); ++j)
    for (int i = 0; i < j; ++i)
      if (c[std::size_t(i)] && c[std::size_t(j)] && c[std::size_t(j)]->successes > c[std::size_t(i)]->successes) brute.insert(j);
  std::set<int> found;
  for (const auto& b : breaks) found.insert(b.second);
  EXPECT_EQ(found, brute);
  EXPECT_TRUE(monotonicityBreaks({LevelCount{10, 10}, LevelCount{10, 10}, LevelCount{10, 3}}).empty());  // equal is monotone
}

namespace {

std::string tinySuite(const std::string& name, const std::string& extra) {
  return "name: " + name + "\nseed: 5\nseeds: 2\ntrials: 2\nterrains: [flat]\npolicies:\n  contact_ref: " + kSrc +
         "/policies/contact_ref.yaml\n  velocity_ref: " + kSrc +
         "/policies/velocity_ref.yaml\n"
         "planner: {gait: trot, step_length_min: 0.15, step_length_max: 0.20, stance_width: 0.2, duration: 2, "
         "initial_duration: 10}\nvelocity_command: {speed: 0.5}\nsuccess_distance: 1.0\ntime_limit: 12.0\n"
         "batch_size: 4\n" + extra;
}

// tinySuite is 13 lines: `extra` starts at line 14.
std::string loadError(const std::string& extra) {
  return test::suiteLoadError(kOut, "bad_search.yaml", tinySuite("bad", extra));
}

std::string flagError(const std::string& extra, const std::string& axis, const std::vector<double>& levels,
                      std::optional<double> threshold) {
  Suite s = loadSuite(test::writeFile(kOut, "flags.yaml", tinySuite("flags", extra)));
  try {
    applySearchFlags(s, axis, levels, threshold);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LevelSearchInput, ASearchBlockWithAnUnknownAxisNoLevelsOrABadThresholdIsOneErrorNamingFileLineAndKey) {
  const std::string levels = "perturbations:\n  friction_ground: {levels: [1.0, 0.5]}\n";  // lines 14, 15
  struct Case {
    std::string extra, where, says;
  };
  const std::vector<Case> cases = {
      {levels + "search:\n  axis: friction_grund\n", "bad_search.yaml:17: key 'search.axis'", "did you mean 'friction_ground'"},
      {levels + "search:\n  axis: payload\n", "bad_search.yaml:17: key 'search.axis'", "payload has no levels"},
      {levels + "search:\n  axis: friction_ground\n  threshold: 1.5\n", "bad_search.yaml:18: key 'search.threshold'",
       "(0, 1]"},
      {levels + "search:\n  axis: friction_ground\n  threshold: 0\n", "bad_search.yaml:18: key 'search.threshold'",
       "(0, 1]"},
      {"perturbations:\n  friction_ground: {levels: [1.0, 0.5]}\n  payload: {mass: {levels: [0, 5]}}\nsearch:\n"
       "  axis: payload\n", "bad_search.yaml:18: key 'search.axis'", "a search varies one axis"},
      {levels + "search:\n  axis: friction_ground\n  levels: [1]\n", "bad_search.yaml:18: key 'search.levels'",
       "unknown key"},
  };
  for (const auto& c : cases) {
    const std::string e = loadError(c.extra);
    EXPECT_TRUE(has(e, c.where)) << c.extra << " -> " << e;
    EXPECT_TRUE(has(e, c.says)) << c.extra << " -> " << e;
  }
  EXPECT_EQ(loadError(levels + "search: {axis: friction_ground, threshold: 1}\n"), "");
}

TEST(LevelSearchInput, BadFlagsAreOneErrorNamingTheFlag) {
  EXPECT_TRUE(has(flagError("", "frictoin", {1, 0.5}, {}), "--axis: unknown perturbation axis 'frictoin'"));
  EXPECT_TRUE(has(flagError("", "friction_ground", {0.5, 1.0}, {}), "--levels: levels must be strictly ordered"));
  EXPECT_TRUE(has(flagError("", "friction_ground", {0.5, 1.0}, {}), "friction_ground gets harder as it decreases"));
  EXPECT_TRUE(has(flagError("", "payload", {5, 0}, {}), "payload.mass gets harder as it increases"));
  EXPECT_TRUE(has(flagError("", "motor_strength", {1.0, 0.0}, {}), "--levels: motor_strength must be >"));
  EXPECT_TRUE(has(flagError("", "actuation_latency", {0, 2.5}, {}), "--levels: actuation_latency is a whole number"));
  EXPECT_TRUE(has(flagError("", "friction_ground", {1.0, 0.5}, 1.5), "--threshold: "));
  EXPECT_TRUE(has(flagError("", "friction_ground", {1.0, 0.5}, 0.0), "(0, 1]"));
  EXPECT_TRUE(has(flagError("", "", {}, {}), "give --axis NAME --levels"));
  EXPECT_TRUE(has(flagError("", "friction_ground", {}, {}), "--axis: friction_ground has no levels"));
  EXPECT_TRUE(has(flagError("perturbations:\n  payload: {mass: {levels: [0, 5]}}\n", "friction_ground", {1.0, 0.5}, {}),
                  "a search varies one axis"));
  // Good flags set the axis's levels and the threshold; an axis the suite lacks is added.
  Suite s = loadSuite(test::writeFile(kOut, "flags.yaml", tinySuite("flags", "")));
  const LevelSearchSpec spec = applySearchFlags(s, "push", {0.0, 0.5, 1.0}, 0.9);
  EXPECT_EQ(spec.axis, "push");
  EXPECT_EQ(spec.threshold, 0.9);
  EXPECT_EQ(s.levels, (std::vector<std::string>{"push=0", "push=0.5", "push=1"}));
  EXPECT_EQ(axisLevels(s, "push"), (std::vector<double>{0.0, 0.5, 1.0}));
}

namespace {

struct Cell {
  int n = 0, successes = 0;
};

// summary.json's cells, (terrain @ level, policy) -> counts.
std::map<std::pair<std::string, std::string>, Cell> cellsOf(const fs::path& summary) {
  std::map<std::pair<std::string, std::string>, Cell> out;
  const auto j = nlohmann::json::parse(test::readFile(summary));
  for (const auto& c : j.at("cells"))
    out[{c.at("terrain").get<std::string>(), c.at("policy").get<std::string>()}] = {c.at("n").get<int>(), c.at("successes").get<int>()};
  return out;
}

std::set<std::string> trialLines(const fs::path& run) {
  std::istringstream in(test::readFile(run / "trials.jsonl"));
  std::string line;
  std::getline(in, line);  // header
  std::set<std::string> out;
  while (std::getline(in, line)) out.insert(line);
  return out;
}

}  // namespace

TEST(LevelSearchRun, ChoosesPerPairTheLevelAFullGridRunOfTheSameLevelsGivesWithFewerTrials) {
  const std::vector<double> friction = {1.0, 0.6, 0.4, 0.3, 0.2, 0.1, 0.05};
  const fs::path suite = test::writeFile(
      kOut, "tiny.yaml",
      tinySuite("level_search_tiny", "perturbations:\n  friction_ground: {levels: [1.0, 0.6, 0.4, 0.3, 0.2, 0.1, 0.05]}\n"
                                     "search: {axis: friction_ground, threshold: 0.75}\n"));
  const fs::path full = kOut / "full", search = kOut / "search";
  fs::remove_all(full);
  fs::remove_all(search);
  ASSERT_EQ(test::shell(kExe + " -q run " + suite.string() + " --out " + full.string() + " --threads 2 > /dev/null"), 0);
  ASSERT_EQ(test::shell(kExe + " -q robustness " + suite.string() + " --out " + search.string() +
                        " --threads 2 > " + (kOut / "search.txt").string()),
            0);

  // The independent computation: every level of the full grid, scanned for the hardest one with
  // >= 3 of its 4 trials (0.75); success must fall with friction for bisection to agree.
  const auto grid = cellsOf(full / "summary.json");
  const auto s = nlohmann::json::parse(test::readFile(search / "summary.json")).at("level_search");
  EXPECT_EQ(s.at("axis"), "friction_ground");
  ASSERT_EQ(s.at("pairs").size(), 2u);
  std::set<std::string> answers;
  for (const auto& pair : s.at("pairs")) {
    const std::string policy = pair.at("policy");
    int hardest = -1;
    bool monotone = true;
    int prev = 5;
    for (std::size_t i = 0; i < friction.size(); ++i) {
      const auto key = std::make_pair("flat @ friction_ground=" + fmt::format("{}", friction[i]), policy);
      ASSERT_TRUE(grid.count(key)) << key.first << " / " << key.second;
      const Cell c = grid.at(key);
      ASSERT_EQ(c.n, 4);
      if (c.successes * 4 >= 3 * c.n) hardest = int(i);
      monotone &= c.successes <= prev;
      prev = c.successes;
    }
    ASSERT_TRUE(monotone) << policy << ": the full grid is not monotone; pick other levels for this test";
    const std::string expected = hardest < 0 ? "null" : "\"friction_ground=" + fmt::format("{}", friction[std::size_t(hardest)]) + "\"";
    EXPECT_EQ(pair.at("passing").dump(), expected) << policy;
    answers.insert(expected);
    // Each level the search ran has the full grid's counts for that level.
    for (const auto& l : pair.at("levels"))
    {
      const auto key = std::make_pair("flat @ " + l.at("level").get<std::string>(), policy);
      ASSERT_TRUE(grid.count(key)) << key.first << " / " << key.second;
      EXPECT_EQ(l.at("successes").get<int>(), grid.at(key).successes);
    }
  }
  // The tiny suite's levels separate the two policies: neither answer is an end of the list.
  EXPECT_FALSE(answers.count("null"));
  EXPECT_FALSE(answers.count("\"friction_ground=0.05\""));

  // Fewer trials: 3 of the 7 levels per pair, each a full set of paired trials, and each record
  // byte for byte the full grid's record of the same trial (the same keys at every level).
  const auto grid_lines = trialLines(full), search_lines = trialLines(search);
  EXPECT_EQ(grid_lines.size(), 7u * 2u * 4u);
  EXPECT_EQ(search_lines.size(), 3u * 2u * 4u);
  for (const auto& l : search_lines) EXPECT_TRUE(grid_lines.count(l)) << l;
  EXPECT_EQ(s.at("trials").get<int>(), 24);
  EXPECT_EQ(s.at("full_grid_trials").get<int>(), 56);
  EXPECT_TRUE(has(test::readFile(kOut / "search.txt"), "the search holds 24 trials of the full grid's 56"));
  const std::string md = test::readFile(search / "report.md");
  EXPECT_TRUE(has(md, "## Level search: friction_ground"));
  EXPECT_TRUE(has(md, "Trials: 24 of a full grid's 56"));
  EXPECT_TRUE(has(test::readFile(search / "report.html"), "id=\"level-search\""));
  EXPECT_TRUE(fs::file_size(search / "level_curves.png") > 1000);
}

TEST(LevelSearchRun, AnInterruptedSearchResumesFromItsRecordsToTheSameTrials) {
  const fs::path suite = test::writeFile(
      kOut, "tiny_resume.yaml",
      tinySuite("level_search_resume", "perturbations:\n  friction_ground: {levels: [1.0, 0.6, 0.4, 0.3, 0.2, 0.1, 0.05]}\n"));
  const fs::path whole = kOut / "whole", cut = kOut / "cut";
  fs::remove_all(whole);
  fs::remove_all(cut);
  const std::string flags = " --axis friction_ground --threshold 0.75 --threads 2";
  ASSERT_EQ(test::shell(kExe + " -q robustness " + suite.string() + " --out " + whole.string() + flags + " > /dev/null"), 0);
  // A search cut after its first round (8 trials), then continued with --resume alone: the
  // folder's run.json and search.json give the suite and the search.
  std::vector<std::string> lines;
  {
    std::istringstream in(test::readFile(whole / "trials.jsonl"));
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 1u + 24u);
  ASSERT_EQ(test::shell(kExe + " -q robustness " + suite.string() + " --out " + cut.string() + flags +
                        " --levels 1,0.6,0.4,0.3,0.2,0.1,0.05 --no-report > /dev/null"),
            0);
  // Keep the header and the records of the first visited level (0.3, the middle) only.
  std::string kept = lines[0] + "\n";
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (has(lines[i], "\"level\":\"friction_ground=0.3\"")) kept += lines[i] + "\n";
  test::writeFile(cut, "trials.jsonl", kept);
  ASSERT_EQ(test::shell(kExe + " -q robustness --resume --out " + cut.string() + " --threads 1 > " +
                        (kOut / "resume.txt").string()),
            0);
  EXPECT_TRUE(has(test::readFile(kOut / "resume.txt"), "ran 16 trials"));
  EXPECT_EQ(trialLines(cut), trialLines(whole));
}
