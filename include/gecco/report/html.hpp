#pragma once
// report.html: the run's report as one self-contained page (it opens from the file system, needs no
// network and no server): the success table with Wilson intervals, the chart (embedded), each
// cell's failure reasons, and a failure gallery: for every cell with failures, its first failed
// trials of each reason, each with its side view (embedded when drawn, see `report --gallery`) and
// the command that renders its video. Written from src/report/templates/report.html.
#include <filesystem>
#include <string>
#include <vector>

#include "gecco/eval/trial_result.hpp"
#include "gecco/report/summary.hpp"

namespace gecco::report {

struct HtmlOptions {
  /// Suite file named in the gallery's commands (empty: bench/<suite name>.yaml).
  std::string suite_file;
  /// The run folder, when it holds run.json: the commands then read the suite as it ran from there
  /// (`trace --run DIR`), overrides included, instead of naming the suite file.
  std::string run_dir;
  /// Failed trials shown per failure reason of each cell.
  int per_reason = 3;
  /// success_rates.png, embedded when it exists.
  std::filesystem::path chart_png;
  /// physics_flips.png (a run of physics variants), embedded when it exists.
  std::filesystem::path flips_png;
  /// level_curves.png (a level search), embedded when it exists.
  std::filesystem::path curves_png;
  /// Where side views (<stem>.png, embedded) and videos (<stem>.mp4, linked) of gallery trials are
  /// looked for; see galleryStem.
  std::filesystem::path gallery_dir;
};

/// The gallery's trials: of every cell (suite order of terrains, then policies), the first
/// `per_reason` failed trials, in seed and trial order, of each failure reason (reasons in the
/// order of their first failure).
std::vector<eval::TrialResult> galleryTrials(const Summary& s, std::vector<eval::TrialResult> trials, int per_reason);

/// "stairs_up_gecco_s0_t12": the file name (without extension) of a trial's side view and video.
std::string galleryStem(const eval::TrialResult& r);

/// The command that re-runs the trial and renders its video. `source` is a suite file, or
/// "--run DIR" for a run folder with run.json.
std::string videoCommand(const std::string& source, const eval::TrialResult& r, const std::string& video);

/// The suite file the commands name by default: bench/<suite name>.yaml.
std::string defaultSuiteFile(const Summary& s);

/// The page. Throws gecco::Error if an embedded file exists but cannot be read.
std::string reportHtml(const Summary& s, const std::vector<eval::TrialResult>& trials, const HtmlOptions& o);

/// RFC 4648 base64 (data: URIs of embedded images).
std::string base64(const std::string& bytes);

}  // namespace gecco::report
