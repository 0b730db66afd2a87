// gecco-bench report | merge | compare: everything downstream of a run's trials.jsonl.
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>

#include "command.hpp"
#include "verdict_options.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_merge.hpp"
#include "gecco/eval/run_record.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/render/side_view.hpp"
#include "gecco/render/video.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/html.hpp"
#include "gecco/report/report.hpp"

namespace {

using namespace gecco;
namespace fs = std::filesystem;

struct ReportArgs {
  std::string run_dir;
  std::string out;
  int gallery = 0;
  bool gallery_videos = false;
  std::string suite;
};

/// Re-runs the gallery's failed trials (a trial depends only on its key) and draws their side views
/// (and videos) into <out>/gallery, where report.html finds them.
void drawGallery(const ReportArgs& a, const fs::path& out) {
  const eval::ResultsFile rf = eval::readResults(a.run_dir);
  const report::Summary s = report::summarize(rf);
  // The suite as it ran: run.json's file and overrides (a run with --policy, --terrain or --trials
  // is not the suite file's); --suite, or bench/<name>.yaml for a folder from before run.json.
  const fs::path run = rf.path.parent_path();
  const bool recorded = a.suite.empty() && isRegularFile(run / eval::kRunRecordFile);
  const std::string suite_file = recorded ? "" : a.suite.empty() ? report::defaultSuiteFile(s) : a.suite;
  if (!recorded && !isRegularFile(findProjectFile(suite_file)))
    throw Error("--gallery re-runs trials of the run's suite: no file '" + suite_file + "' (name it with --suite)");
  const eval::Suite suite = eval::suiteOfRun(run, suite_file);
  const std::string suite_label =
      recorded ? "the suite of " + (run / eval::kRunRecordFile).string() : "suite " + suite.file.string();
  const auto trials = report::galleryTrials(s, rf.trials, a.gallery);
  if (trials.empty()) return;
  eval::SuiteEnvironmentFactory factory(suite);
  const fs::path dir = out / "gallery";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !isDirectory(dir)) throw Error("cannot create gallery folder '" + dir.string() + "'");
  for (const auto& r : trials) {
    const eval::TrialSpec spec = eval::findTrial(suite, r.terrain, r.policy, static_cast<int>(r.seed_index),
                                                 static_cast<int>(r.trial_index), r.level);
    const eval::TrialTrace tr = eval::traceTrial(factory, spec);
    // A picture of another trial would mislead: the re-run must give the run's record.
    if (eval::trialToJson(tr.result) != eval::trialToJson(r))
      throw Error("re-running " + eval::TrialId::of(r).str() + " with " + suite_label +
                  " gives another record than the run's (is it the run's suite, binary and robot?)\n  run:    " +
                  eval::trialToJson(r) + "\n  re-run: " + eval::trialToJson(tr.result));
    const terrain::Terrain terrain = terrain::generate(factory.terrainSpec(spec.terrain_index), spec.key);
    const std::string stem = report::galleryStem(r);
    render::drawSideView(tr, terrain, factory.robot().config.foot_contact_threshold, dir / (stem + ".png"));
    if (a.gallery_videos) {
      render::SceneRenderer renderer(factory.policyRobot(spec.policy_index), terrain, render::RenderOptions{});
      render::writeVideo(renderer, tr, dir / (stem + ".mp4"));
    }
    log::info("gallery: {} ({})", stem, eval::outcomeName(r.outcome));
  }
  if (log::level() < log::Level::Warn)
    std::printf("gallery: %zu failed trials re-run and drawn into %s\n", trials.size(), dir.string().c_str());
}

struct MergeArgs {
  std::vector<std::string> parts;
  std::string out;
  bool report = true;
};

struct CompareArgs {
  std::string reference;
  std::string candidate;
  std::vector<std::string> policies;
  gecco::app::VerdictArgs verdict;
};

gecco::app::RegisterCommand reg_report(70, [](CLI::App& root) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = root.add_subcommand(
      "report",
      "Write report.md, report.html, summary.csv, summary.json, table.tex and success_rates.png of a run");
  cmd->add_option("run_dir", args->run_dir, "Run folder (holding trials.jsonl) or a trials.jsonl")->required();
  cmd->add_option("--out", args->out, "Folder for the report files (default: the run folder)");
  cmd->add_option("--gallery", args->gallery,
                  "Re-run the first N failed trials of each failure reason and cell and draw their side views "
                  "into report.html's gallery")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--gallery-videos", args->gallery_videos, "With --gallery: also render each one's video (MP4)");
  cmd->add_option("--suite", args->suite,
                  "The run's suite file, for --gallery's re-runs and the video commands (default: bench/<suite>.yaml)");
  cmd->callback([args] {
    const fs::path run(args->run_dir);
    const fs::path out = !args->out.empty() ? fs::path(args->out) : isDirectory(run) ? run : run.parent_path();
    if (args->gallery_videos && args->gallery == 0) throw Error("--gallery-videos needs --gallery N");
    if (args->gallery > 0) drawGallery(*args, out);
    report::RunReportOptions ro;
    ro.suite_file = args->suite;
    if (args->gallery > 0) ro.gallery_per_reason = args->gallery;
    const report::Summary s = report::writeRunReport(args->run_dir, args->out, ro);
    // -q: the files only, as `run -q` does.
    if (log::level() >= log::Level::Warn) return;
    std::printf("%s", report::reportMarkdown(s, "").c_str());
    std::printf("\nreport written to %s\n", out.string().c_str());
  });
});

gecco::app::RegisterCommand reg_merge(71, [](CLI::App& root) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = root.add_subcommand(
      "merge", "Join the shard parts of one run (--shard i/N) into one run folder, refusing mismatched parts");
  cmd->add_option("parts", args->parts, "The part run folders")->required();
  cmd->add_option("--out", args->out, "Output run folder (must not hold a trials.jsonl yet)")->required();
  // A callback, not a negated flag: CLI11 prints a negated flag's default as "--no-report{false}".
  cmd->add_flag_callback("--no-report", [args] { args->report = false; }, "Do not write the report files of the merged run");
  cmd->callback([args] {
    std::vector<fs::path> parts(args->parts.begin(), args->parts.end());
    const eval::ResultsFile merged = eval::merge(parts, args->out);
    std::printf("merged %zu parts: %zu trials -> %s\n", parts.size(), merged.trials.size(), merged.path.string().c_str());
    if (args->report) report::writeRunReport(args->out, args->out);
  });
});

gecco::app::RegisterCommand reg_compare(72, [](CLI::App& root) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = root.add_subcommand(
      "compare",
      "Regression gate: judge every terrain x policy cell of a candidate run against a reference summary. "
      "Exit 0: no regression, 1: regression, 2: bad input");
  cmd->add_option("--reference", args->reference, "Reference summary.json (or run folder)")->required();
  cmd->add_option("--candidate", args->candidate, "Candidate run folder (or its summary.json)")->required();
  cmd->add_option("--policy", args->policies,
                  "Judge only this policy's cells (repeatable; default: every cell of the reference)");
  gecco::app::addVerdictOptions(cmd, args->verdict);
  cmd->callback([args] {
    report::GateOptions opt = args->verdict.options();
    opt.policies = args->policies;
    const report::Summary ref = report::loadSummary(args->reference);
    const report::Summary cand = report::loadSummary(args->candidate);
    const report::GateResult r = report::compareSummaries(ref, cand, opt);
    gecco::app::exitCode() = gecco::app::reportVerdict(
        r, report::gateMarkdown(r, args->reference, ref, args->candidate, cand), args->verdict);
  });
});

}  // namespace
