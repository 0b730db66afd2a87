#pragma once
// The level search (`gecco-bench robustness`, docs/robustness.md): per policy and terrain, the
// hardest level of one perturbation axis whose success rate, pooled over seeds, is at least a
// threshold, found by bisection over the axis's ordered levels instead of running every level.
// Bisection is exact only if success falls monotonically with difficulty; the search assumes it and
// reports the visited levels that break it.
//
// The search's state is a function of the records so far: a level is known once every seed x
// trial of it is recorded, and the next level to run follows from the known ones, so a resumed
// search (or one reading a full grid's records) continues exactly where the records leave it.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/config.hpp"

namespace gecco::eval {

struct Suite;

/// What to search: the axis (one of perturbationAxisNames(), the suite's only axis with levels) and
/// the pass threshold on the pooled success rate, in (0, 1].
struct LevelSearchSpec {
  std::string axis;
  double threshold = 0.8;   ///< RoboGauge's: a level passes at success >= 0.8
};

/// A level's trials: n run, `successes` of them successful.
struct LevelCount {
  std::int64_t n = 0;
  std::int64_t successes = 0;
};

/// successes / n >= threshold, compared as successes >= threshold * n less 1e-9 n, so that a rate
/// exactly at the threshold (8 of 10 at 0.8) passes despite the threshold's decimal rounding.
bool levelPasses(const LevelCount& c, double threshold);

/// Where a bisection stands.
struct Bisection {
  /// The level to run next (its outcome is not known yet), or -1 when the search is over.
  int pending = -1;
  /// When over: the hardest level found passing (index into the levels, easiest first), -1 when
  /// none passes (the easiest level fails).
  int passing = -1;
  /// The levels whose outcome decided a step, in the order the bisection visited them.
  std::vector<int> visited;
  bool done() const { return pending < 0; }
};

/// Bisection over `n_levels` levels ordered easiest first. Invariant: every level at or below `lo`
/// passes, every level at or above `hi` fails, starting from lo = -1 and hi = n_levels (nothing
/// known); each step visits mid = lo + (hi - lo) / 2 and moves lo or hi to it, until hi = lo + 1:
/// then `lo` is the answer. At most ceil(log2(n_levels + 1)) levels are visited.
/// `known(i)`: level i's counts once it is complete, nullopt while it is not (it becomes `pending`).
Bisection bisectLevels(int n_levels, double threshold, const std::function<std::optional<LevelCount>(int)>& known);

/// The pairs of complete levels (easier, harder) where the harder level's rate is above the easier
/// one's: success did not fall monotonically with difficulty there. `counts[i]`: level i's counts
/// (nullopt: not run). Each harder level is reported once, against the easier level of lowest rate.
std::vector<std::pair<int, int>> monotonicityBreaks(const std::vector<std::optional<LevelCount>>& counts);

/// Reads a suite's `search:` block ({axis: NAME, threshold: 0.8}). ConfigError naming file, line
/// and key for an unknown axis (with the closest name), an axis the suite gives no levels or that
/// is not its only axis with levels, a threshold outside (0, 1].
LevelSearchSpec readLevelSearch(const ConfigNode& node, const Suite& suite);

/// The command line's search: `axis` (--axis, empty: the suite's `search:` block's), `levels`
/// (--levels, empty: the suite's levels of that axis) and `threshold` (--threshold). Sets the
/// suite's levels of the axis and returns the spec. gecco::Error naming the flag for an unknown axis,
/// levels out of range or not ordered in the axis's harder direction, a threshold outside (0, 1],
/// another axis with levels, no search at all.
LevelSearchSpec applySearchFlags(Suite& suite, const std::string& axis, const std::vector<double>& levels,
                                 std::optional<double> threshold);

/// The file a search writes into its run folder, so that `report` and `--resume` know the search.
inline constexpr const char* kLevelSearchFile = "search.json";
/// {"axis": ..., "threshold": ..., "levels": [...]} (levels: the axis's values, easiest first).
void writeLevelSearchFile(const std::filesystem::path& dir, const LevelSearchSpec& spec,
                          const std::vector<double>& levels);
struct LevelSearchFile {
  LevelSearchSpec spec;
  std::vector<double> levels;
};
/// Reads `<dir>/search.json`; nullopt when absent; gecco::Error naming the file when malformed.
std::optional<LevelSearchFile> readLevelSearchFile(const std::filesystem::path& dir);

/// The values of `axis`'s levels in `suite` (empty when it has none).
std::vector<double> axisLevels(const Suite& suite, const std::string& axis);

}  // namespace gecco::eval
