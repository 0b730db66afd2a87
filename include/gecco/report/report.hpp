#pragma once
// The report of a run: report.md (for people), summary.csv (for spreadsheets and pandas),
// summary.json (for the regression gate), table.tex (booktabs, for papers) and success_rates.png
// (a grouped bar chart in the style of the paper's results figure).
#include <filesystem>
#include <string>

#include "gecco/report/summary.hpp"

namespace gecco::report {

struct ReportFiles {
  std::filesystem::path markdown;  ///< report.md
  std::filesystem::path csv;       ///< summary.csv
  std::filesystem::path json;      ///< summary.json
  std::filesystem::path tex;       ///< table.tex
  std::filesystem::path png;       ///< success_rates.png
  std::filesystem::path html;      ///< report.html (writeRunReport only: its gallery needs the trials)
  /// Only for a run of physics variants (empty paths otherwise): sensitivity.csv, physics_flips.png.
  std::filesystem::path sensitivity_csv;
  std::filesystem::path flips_png;
  /// Only for a level search (empty otherwise): level_curves.png.
  std::filesystem::path curves_png;
};

struct RunReportOptions {
  std::string suite_file;  ///< named in report.html's commands (empty: bench/<suite name>.yaml)
  int gallery_per_reason = 3;  ///< failed trials per reason and cell in report.html's gallery
};

/// "stepping_stones_easy" -> "Stepping-Stones-Easy" (the paper's spelling of terrain names).
std::string displayName(const std::string& name);

std::string reportMarkdown(const Summary& s, const std::string& chart_file = "success_rates.png");
/// report.md's "Policies" section: each policy's identity (files, digests, producer, metadata keys).
std::string identitiesMarkdown(const Summary& s);
/// One row per cell; rates as fractions; an undefined value (std of one seed) is an empty field.
/// Columns: terrain, policy, n, successes, seeds, mean_rate, std_rate, pooled_rate, wilson_lo,
/// wilson_hi, mean_distance, mean_time, mean_leg_contact, seed_rates (';'-separated), then
/// fail_<outcome> per outcome.
std::string summaryCsv(const Summary& s);
/// A booktabs table (needs \usepackage{booktabs}): terrains as rows, policies as columns, success
/// rate in percent as mean +- std over seeds, the best mean of each row in bold.
std::string tableTex(const Summary& s);
/// The grouped bar chart: terrains on x, one bar per policy, mean +- std over seeds, in percent.
/// Throws gecco::Error when the PNG cannot be written.
void writeBarChart(const Summary& s, const std::filesystem::path& png);

/// The physics-sensitivity section of report.md (empty for a run without variants): per cell and
/// variant the success rate, lost and gained against the reference variant, McNemar's exact p and
/// the flip rate, and which cells are physics-stable (every variant's flip rate <= 5 %).
/// report.md's contact-stage section (plan-following cells with the stage metric; "" without any).
std::string stagesMarkdown(const Summary& s);
std::string sensitivityMarkdown(const Summary& s, const std::string& chart_file = "physics_flips.png");
/// One row per cell and variant: terrain, policy, variant, reference (0/1), n, successes, rate,
/// paired, lost, gained, mcnemar_p, flip_rate (fractions; empty when undefined).
std::string sensitivityCsv(const Summary& s);
/// Grouped bars, one panel per policy: terrains on x, one bar per non-reference variant, its flip
/// rate in percent. Writes nothing for a summary without variants.
void writeFlipChart(const Summary& s, const std::filesystem::path& png);
/// A flip rate at or below this is "physics-stable" in reports (docs/physics_variants.md).
inline constexpr double kPhysicsStableFlipRate = 0.05;
/// Writes every report file into `out_dir` (created when needed). Throws gecco::Error naming the
/// folder or file that cannot be written.
ReportFiles writeReport(const Summary& s, const std::filesystem::path& out_dir);
/// Reads `<run_dir>/trials.jsonl`, summarises it and writes the report into `out_dir` (the run
/// directory when empty), report.html included, with the side views found in `<out_dir>/gallery`.
/// What `gecco-bench report` and the end of `gecco-bench run` call.
Summary writeRunReport(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir = {},
                       const RunReportOptions& options = {});

}  // namespace gecco::report
