#pragma once
// Summary: what a run says per terrain x policy cell, the way the paper reports it (success rate as
// mean +- std over seeds), plus what a reader needs to trust it (pooled rate with a 95 % Wilson
// interval, trial counts) and what the regression gate needs (each trial's success, keyed by its
// TrialKey hash, so a later run can be compared trial by trial).
//
// Conventions:
//  - a seed's success rate is successes / trials of that seed; `mean_rate` and `std_rate` are the
//    mean and the *sample* standard deviation (ddof = 1, numpy's std(ddof=1)) of the per-seed rates.
//    With a single seed the std is undefined (NaN; "null" in JSON, "-" in tables).
//  - rates are fractions in [0, 1] in data files (json, csv) and percent in tables and the chart.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gecco/eval/plan_reach.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/report/level_search.hpp"
#include "gecco/report/stats.hpp"

namespace gecco::report {

inline constexpr int kSummaryFormatVersion = 1;

struct SeedRate {
  std::uint32_t seed = 0;
  std::int64_t n = 0;
  std::int64_t successes = 0;
  double rate = 0.0;
};

struct CellSummary {
  std::string terrain;
  std::string policy;
  std::vector<SeedRate> seeds;  ///< by seed index
  double mean_rate = 0.0;       ///< mean over seeds of the per-seed rate
  double std_rate = 0.0;        ///< sample std (ddof = 1) over seeds; NaN with one seed
  std::int64_t n = 0;
  std::int64_t successes = 0;
  double pooled_rate = 0.0;     ///< successes / n over all seeds
  Interval wilson95;            ///< of the pooled rate
  double mean_distance = 0.0;   ///< m, over all trials of the cell
  double mean_time = 0.0;       ///< s, over all trials of the cell
  /// Mean over the cell's trials of TrialResult::leg_contact (the trials that have it; NaN if none).
  double mean_leg_contact = 0.0;
  /// The paper's ablation metric, for a policy that follows the contact plan (summarize with
  /// eval::PlanLengths; NaN otherwise): the mean over the cell's trials of the highest contact stage
  /// reached (TrialResult::stages_reached), the mean length of the plans they were given, and the
  /// mean over trials of reached / plan length. Plans run `beyond_goal` (0.5 m) past the goal, so a
  /// trial that succeeds has a share a little below 1.
  double mean_stages = std::numeric_limits<double>::quiet_NaN();
  double mean_plan_stages = std::numeric_limits<double>::quiet_NaN();
  double stage_share = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, std::int64_t> failures;  ///< outcome name -> count, failed trials only
  std::map<std::uint64_t, bool> trials;          ///< TrialKey hash -> success
};

/// One physics variant of one cell against the reference variant, paired on the trial keys both ran
/// (docs/physics_variants.md).
struct VariantOutcome {
  std::string variant;
  std::int64_t n = 0;           ///< trials of this variant in the cell
  std::int64_t successes = 0;
  double rate = 0.0;            ///< successes / n
  std::int64_t paired = 0;      ///< trial keys this variant and the reference both ran
  std::int64_t lost = 0;        ///< paired trials the reference passed and this variant failed
  std::int64_t gained = 0;      ///< paired trials the reference failed and this variant passed
  double p = 1.0;               ///< exact McNemar p of (lost, gained) (report::mcnemarExactP)
  double flip_rate = 0.0;       ///< (lost + gained) / paired; NaN with no paired trial
};

/// A cell's physics sensitivity: every variant's outcome in the run's variant order, the reference's
/// own row included (0 flips by construction).
struct CellSensitivity {
  std::string terrain;
  std::string policy;
  std::vector<VariantOutcome> variants;
  /// The variant that lost the most paired trials against the reference (the largest lost /
  /// paired; ties: the first), what the gate calls the cell's physics sensitivity; null without one.
  const VariantOutcome* mostLost() const;
};

struct Summary {
  std::string suite_name;
  std::string suite_digest;
  std::string revision;
  std::string sim_params;
  std::vector<std::string> terrains;  ///< suite order
  std::vector<std::string> policies;  ///< suite order
  std::uint32_t seeds = 0;            ///< per cell, from the run header (0: not known)
  std::uint32_t trials_per_seed = 0;  ///< from the run header (0: not known)
  std::int64_t total_trials = 0;      ///< trials summarised
  std::int64_t expected_trials = 0;   ///< trials of the complete run (0: not known)
  int std_ddof = 1;
  /// Per policy, `policies` order: the files that ran (from the run header, or computed at report
  /// time for an older header: policy::PolicyIdentity::recorded says which). Empty when unknown.
  std::vector<policy::PolicyIdentity> identities;
  /// Why `identities` is empty or computed later (e.g. the suite file changed since the run).
  std::string identities_note;
  /// The robot that ran (the run header's; for an older header its name from the simulator line,
  /// or computed at report time: RobotIdentity::recorded says which).
  eval::RobotIdentity robot;
  std::vector<CellSummary> cells;     ///< cells with at least one trial, canonical order; with physics
                                      ///< variants, the REFERENCE variant's trials only
  /// Physics variants of the run (RunHeader::variants; empty without), the reference among them.
  std::vector<std::string> variants;
  std::string reference_variant;
  std::vector<std::string> variant_params;  ///< per variant: "name: <engine version> | <parameters>"
  std::vector<CellSensitivity> sensitivity; ///< per cell with trials, canonical order (empty without variants)
  /// The run's perturbation axes (RunHeader::perturbations; empty without): a cell whose terrain is
  /// "<terrain> @ <level>" ran that level (eval::cellTerrain).
  std::vector<std::string> perturbations;
  /// A level search's outcome (writeRunReport, from the run folder's search.json); none otherwise.
  std::optional<LevelSearchSummary> level_search;
  const CellSensitivity* findSensitivity(const std::string& terrain, const std::string& policy) const;

  const CellSummary* find(const std::string& terrain, const std::string& policy) const;
  /// The identity of `policy`, or nullptr when not known.
  const policy::PolicyIdentity* identity(const std::string& policy) const;
};

/// Summarises a run's trials (any order; a partial run gives the cells it has). With `plans` (the
/// run's suite's plan lengths), cells of plan-following policies get the stage metric.
Summary summarize(const eval::RunHeader& header, const std::vector<eval::TrialResult>& trials,
                  const eval::PlanLengths* plans = nullptr);
inline Summary summarize(const eval::ResultsFile& rf, const eval::PlanLengths* plans = nullptr) {
  return summarize(rf.header, rf.trials, plans);
}

/// summary.json text (stable key order; the file the regression gate reads).
std::string summaryToJson(const Summary& s);
/// Reads a summary.json; errors name the file, the line and the key.
Summary readSummaryJson(const std::filesystem::path& file);
/// readSummaryJson on text in memory; `file` names it in messages.
Summary parseSummaryJson(const std::string& text, const std::string& file);
/// A run directory (or a trials.jsonl) is summarised; a .json file is read as a summary.json.
Summary loadSummary(const std::filesystem::path& run_dir_or_summary);

}  // namespace gecco::report
