#pragma once
// The tables of a report with every number already written as text: report.md, report.html and
// table.tex lay these rows out, each with its own markup and escaping, and none formats a number
// itself, so no two of them can show a cell's rate, interval, p or count differently.
//
// Conventions:
//  - every text is plain (not escaped for any format);
//  - a percentage is its number alone, one decimal ("97.9"; "-" when undefined): report.md writes
//    " %" after it in a cell, report.html names "(%)" in the column's head;
//  - "-" stands for a value that does not exist (the std of one seed, the flips of the reference).
#include <optional>
#include <string>
#include <vector>

#include "gecco/eval/robot_identity.hpp"
#include "gecco/report/level_search.hpp"
#include "gecco/report/summary.hpp"

namespace gecco::report {

/// A fraction as percent with `decimals` decimals ("80.0"); "-" when not finite.
std::string percentText(double v, int decimals = 1);
/// A setting given as a fraction (a threshold), as percent with the decimals it has, up to two:
/// 0.8 -> "80", 0.875 -> "87.5".
std::string settingPercentText(double v);
/// An exact McNemar p: four decimals, or two significant digits in scientific notation below 1e-4
/// (which four decimals would print as 0.0000).
std::string pValueText(double p);

/// A rate as the tables show it: its percentage, the interval and the counts behind it.
struct RateText {
  std::string percent;   ///< "97.9"; empty: no rate
  std::string interval;  ///< "[88.9, 99.6]", the 95 % Wilson interval in percent; empty: not shown
  std::string counts;    ///< "47/48"
  /// "97.9 % [88.9, 99.6] (47/48)" with `unit` " %", "97.9 [88.9, 99.6] (47/48)" with "" (a column
  /// head that names the unit); without an interval "97.9 % (47/48)"; an undefined percentage ("-",
  /// no trial) without the unit; "-" alone without a rate.
  std::string text(const std::string& unit) const;
};

/// The line under a report's title: how many trials, of what grid, and whether that is all of it.
struct CountsLine {
  std::string trials;              ///< "864 trials"
  std::vector<std::string> shape;  ///< {"9 terrains", "2 policies", "3 seeds", "16 trials"}; empty: not known
  std::string note;                ///< "a level search: ..." or "incomplete: 199 of 864 trials"; empty: none
  bool incomplete = false;         ///< the note is the run's incompleteness, which a report sets off
  /// "864 trials (9 terrains x 2 policies x 3 seeds x 16 trials) — note", with `times` between the
  /// factors and an incomplete note between `open` and `close`.
  std::string text(const std::string& times, const std::string& open, const std::string& close) const;
};

/// One terrain x policy cell: a square of the success table and a row of the per-cell table.
struct CellRow {
  std::string terrain, policy;
  std::string n;                ///< trials
  std::string mean, stddev;     ///< percent over seeds; stddev "" with one seed (undefined)
  std::string mean_std;         ///< "97.7 ± 0.3", the mean alone with one seed
  RateText pooled;              ///< over every seed, with its counts (its interval is `wilson`)
  std::string wilson;           ///< "[88.9, 99.6]"
  std::string per_seed;         ///< "100.0 / 93.8 / 100.0"
  std::string distance, time;   ///< m, s
  std::string leg_contact;      ///< percent of policy steps
  std::string failures;         ///< "body_contact 2, time_limit 1"; "-" with none
};

/// The contact-stage metric of one plan-following cell.
struct StageRow {
  std::string terrain, policy, n;
  std::string stages, plan_stages;  ///< means, one decimal
  std::string share;                ///< percent of its plan a trial completed
};

/// The robot that ran (eval::RobotIdentity): the line under a report's title and in the gate's notes.
struct RobotText {
  std::string name;                    ///< robot.yaml's `name`; empty: not known
  std::string mass;                    ///< "52.135 kg", the URDF's; empty with the digests unknown
  std::string robot_yaml, robot_yaml_sha256;  ///< display path and SHA-256; the digest empty: not known
  std::string urdf, urdf_sha256;
  std::string note;                    ///< why the digests are unknown; empty with them known
  std::string line;                    ///< eval::RobotIdentity::line()
  const std::string& text() const { return line; }
};

RobotText robotText(const eval::RobotIdentity& id);

/// One policy's files (policy::PolicyIdentity).
struct IdentityRow {
  std::string role, kind, policy_file, policy_sha256;
  bool has_checkpoint = false;  ///< false: a reference controller, the checkpoint fields are empty
  std::string checkpoint, bytes, checkpoint_sha256;
  std::string producer;         ///< "pytorch 2.1"; "-" when the checkpoint names none
  std::string metadata;         ///< the metadata keys, ", "-separated; "none"
};

struct IdentityTable {
  std::vector<IdentityRow> rows;  ///< the summary's policy order
  /// "Not recorded: <why>" without rows; "Computed at report time, not by the run: <why>" when
  /// `report` computed them; empty when the run recorded them.
  std::string note;
};

/// One physics variant of one cell against the reference variant.
struct VariantRow {
  std::string terrain, policy, variant;
  bool reference = false;       ///< the reference's own row: lost, gained, p and flip rate are "-"
  RateText success;             ///< without an interval
  std::string paired, lost, gained, p;
  std::string flip_rate;        ///< percent
};

struct SensitivityTable {
  std::string reference;              ///< the reference variant
  std::vector<std::string> variants;  ///< "name: <engine version> | <parameters>", the run's order
  std::vector<VariantRow> rows;       ///< per cell, every variant in the run's order
  /// Cells by their largest flip rate against kPhysicsStableFlipRate: "rough/gecco (3.3 %)".
  std::vector<std::string> stable, unstable;
};

/// One policy and terrain of a level search.
struct LevelSearchRow {
  std::string policy, terrain;
  std::string passing;           ///< the passing level's value ("0.4"), "none", or "(search not finished)"
  bool passing_is_level = false; ///< `passing` is a level's value
  RateText passing_rate;         ///< with its interval; no rate when none passes
  std::string next;              ///< the next harder level's value, "(hardest passed)", or "-"
  bool next_is_level = false;
  RateText next_rate;            ///< no rate when it did not run
  /// Per level, easiest first: its success ("40.0", "40.0 (partial)" with some of its trials) or
  /// "·" (not run).
  std::vector<std::string> levels;
  int passing_index = -1;        ///< the passing level in `levels`; -1: none
  std::string levels_run;        ///< "1: 100.0; 0.5: 40.0 (partial)": the levels that ran
};

/// Where a harder level's rate is above an easier one's.
struct MonotonicityBreak {
  std::string policy, terrain;
  std::string harder_rate, harder_level, easier_rate, easier_level;
  bool intervals_overlap = false;  ///< the two 95 % intervals overlap (within sampling noise)
};

struct LevelSearchTable {
  std::string axis;
  std::string threshold;                  ///< percent (settingPercentText)
  std::string harder;                     ///< "increases" or "decreases": the axis gets harder as its value ...
  std::vector<std::string> level_values;  ///< the axis's levels, easiest first
  std::vector<LevelSearchRow> rows;       ///< terrain, then policy
  std::vector<MonotonicityBreak> breaks;
  std::string trials, full_grid;          ///< trials run, trials of the full grid
  std::string share;                      ///< trials of the full grid, percent without decimals; "" without a grid
};

/// Every table of a run's report.
struct ReportTables {
  std::string simulator;             ///< the run's simulator line; "-" when not known
  CountsLine counts;
  RobotText robot;
  std::vector<std::string> terrains, policies;  ///< the success table's rows and columns
  std::vector<CellRow> cells;        ///< Summary::cells order
  std::vector<StageRow> stages;      ///< the plan-following cells
  IdentityTable identities;
  std::optional<SensitivityTable> sensitivity;  ///< a run of physics variants
  std::optional<LevelSearchTable> level_search;
  /// The cell of `terrain` and `policy`, or nullptr when it has no trial.
  const CellRow* find(const std::string& terrain, const std::string& policy) const;
};

ReportTables reportTables(const Summary& s);
LevelSearchTable levelSearchTable(const LevelSearchSummary& s);

}  // namespace gecco::report
