#pragma once
// The level search's part of a report (`gecco-bench robustness`, docs/robustness.md): per policy
// and terrain the levels the bisection visited, each with its pooled success and 95 % Wilson
// interval, and the hardest passing level. Computed from the run's cells (a level's cell is
// "<terrain> @ <level>") with the same bisection the search ran (eval::bisectLevels), so the report
// of a search's records says what the search decided, and the report of a full grid's records
// says what a search would have.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gecco/eval/level_search.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/report/stats.hpp"

namespace gecco::report {

struct Summary;

/// One level of one policy and terrain.
struct SearchLevel {
  std::string label;            ///< "friction_ground=0.4"
  double value = 0.0;           ///< the axis's value at this level
  std::int64_t n = 0;           ///< trials recorded (0: not run)
  std::int64_t successes = 0;
  double rate = 0.0;            ///< successes / n (NaN when not run)
  Interval wilson95{0.0, 1.0};
  bool complete = false;        ///< every seed x trial recorded
  bool visited = false;         ///< a step of the bisection decided on it
};

struct PairSearch {
  std::string terrain;          ///< the terrain without a level ("flat")
  std::string policy;
  std::vector<SearchLevel> levels;  ///< every level of the axis, easiest first
  bool done = false;            ///< the bisection is over (false: an interrupted search)
  int passing = -1;             ///< the hardest passing level (index), -1: none passes (or not done)
  std::vector<int> visited;     ///< in visiting order
  /// (easier, harder) level pairs where the harder level's rate is above the easier one's
  /// (eval::monotonicityBreaks over the complete levels).
  std::vector<std::pair<int, int>> breaks;
};

struct LevelSearchSummary {
  std::string axis;
  double threshold = 0.8;
  bool harder_up = true;        ///< the axis gets harder as its value increases
  std::vector<PairSearch> pairs;  ///< terrain, then policy, the run's order
  std::int64_t trials = 0;      ///< trials the records hold (what the search ran)
  std::int64_t full_grid = 0;   ///< levels x policies x terrains x seeds x trials
};

/// The search as the records of `header`'s run show it (`summary`: summarize() of those records).
/// `levels`: the axis's values, easiest first, in the header's level order. gecco::Error when the
/// run's levels are not those of `spec.axis` at `levels`.
LevelSearchSummary summarizeLevelSearch(const eval::RunHeader& header, const Summary& summary,
                                        const eval::LevelSearchSpec& spec, const std::vector<double>& levels);

/// report.md's level-search section: the passing level per policy and terrain with its rate and
/// the next harder level's, every level's rate [Wilson] (visited ones), the breaks of
/// monotonicity, and the trials run against the full grid. `chart_file` empty: no image.
std::string levelSearchMarkdown(const LevelSearchSummary& s, const std::string& chart_file = "level_curves.png");

/// summary.json's "level_search" value (nlohmann JSON text of one object).
std::string levelSearchJson(const LevelSearchSummary& s);

/// Success vs level, one panel per terrain, one line per policy, with 95 % Wilson intervals as
/// error bars (visited levels only) and the threshold as a dashed line. Throws gecco::Error when
/// the PNG cannot be written.
void writeLevelCurves(const LevelSearchSummary& s, const std::filesystem::path& png);

/// "0.4" for a level's value (the label's number).
std::string levelValueText(double v);

}  // namespace gecco::report
