#include "gecco/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <thread>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/log.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/identity.hpp"
#include "gecco/eval/plan_reach.hpp"
#include "gecco/eval/run_record.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/report/html.hpp"
#include "gecco/report/level_search.hpp"
#include "gecco/report/tables.hpp"

namespace fs = std::filesystem;

namespace gecco::report {

namespace {

std::string csvNumber(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string();
}

/// For values that span many decades (McNemar's p reaches 1e-42): fixed decimals would print 0.
std::string csvSignificant(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string();
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string texEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '_': case '&': case '%': case '#': case '$': case '{': case '}': o += '\\'; o += c; break;
      case '~': o += "\\textasciitilde{}"; break;
      case '^': o += "\\textasciicircum{}"; break;
      case '\\': o += "\\textbackslash{}"; break;
      default: o += c;
    }
  }
  return o;
}

// Text safe inside a Markdown table cell (GitHub's tables end a cell at any unescaped '|', code spans included).
std::string md(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += "\\|";
    else o += c;
  }
  return o;
}

std::string code(const std::string& s) { return "`" + md(s) + "`"; }

// A percentage in a Markdown cell carries its unit; "-" (no value) has none.
std::string withPercent(const std::string& p) { return p == "-" ? p : p + " %"; }

// A table's head: the text columns `lead`, then one right-aligned column per name of `columns`.
std::string matrixHead(const std::vector<std::string>& lead, const std::vector<std::string>& columns) {
  std::string head = "|", rule = "|";
  for (const auto& l : lead) head += " " + md(l) + " |", rule += "---|";
  for (const auto& c : columns) head += " " + md(c) + " |", rule += "---:|";
  return head + "\n" + rule + "\n";
}

std::string mdCounts(const CountsLine& c) { return c.text(" x ", "**", "**"); }

// Every outcome a trial can fail with, in the enum's order, plus any other name found in the data
// (a newer binary's outcome), so no failure is dropped from a table.
std::vector<std::string> failureNames(const Summary& s) {
  std::vector<std::string> names;
  for (int i = 0;; ++i) {
    const auto o = static_cast<eval::Outcome>(i);
    if (o != eval::Outcome::Success) names.push_back(eval::outcomeName(o));
    if (o == eval::Outcome::PlanExhausted) break;
  }
  std::set<std::string> extra;
  for (const auto& c : s.cells)
    for (const auto& [name, n] : c.failures)
      if (std::find(names.begin(), names.end(), name) == names.end()) extra.insert(name);
  names.insert(names.end(), extra.begin(), extra.end());
  return names;
}

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("cannot write '" + file.string() + "'");
  out << text;
  out.close();
  if (!out) throw Error("write failed: '" + file.string() + "'");
}

std::string displayPathOf(const fs::path& p) { return policy::displayPath(p); }

std::string identitiesSection(const IdentityTable& t) {
  std::string out = "## Policies: the files that ran\n\n";
  if (t.rows.empty()) return out + md(t.note) + "\n";
  out += "| policy | kind | policy file | its sha256 | checkpoint | bytes | checkpoint sha256 | ONNX producer | metadata |\n"
         "|---|---|---|---|---|---:|---|---|---|\n";
  for (const auto& r : t.rows) {
    out += fmt::format("| {} | {} | {} | {} | ", md(r.role), md(r.kind), code(r.policy_file), code(r.policy_sha256));
    out += r.has_checkpoint ? fmt::format("{} | {} | {} | {} | {} |\n", code(r.checkpoint), r.bytes,
                                          code(r.checkpoint_sha256), md(r.producer), md(r.metadata))
                            : std::string("none (reference controller) | | | | |\n");
  }
  if (!t.note.empty()) out += "\n" + md(t.note) + "\n";
  return out;
}

std::string stagesSection(const std::vector<StageRow>& rows) {
  if (rows.empty()) return "";
  std::string out =
      "\n## Contact stages reached (plan-following policies)\n\n"
      "The paper's ablation metric: the highest contact stage a trial reached, averaged over the cell's trials, "
      "beside the mean length of the plans they were given and the mean share of its plan a trial "
      "completed. Plans end 0.5 m past the goal, so a cell whose every trial succeeds has a share a little "
      "below 100 %.\n\n"
      "| terrain | policy | n | mean stages reached | mean plan stages | share of the plan |\n"
      "|---|---|---:|---:|---:|---:|\n";
  for (const auto& r : rows)
    out += fmt::format("| {} | {} | {} | {} | {} | {} |\n", md(r.terrain), md(r.policy), r.n, r.stages, r.plan_stages,
                       withPercent(r.share));
  return out;
}

std::string sensitivitySection(const SensitivityTable& t, const std::string& chart_file) {
  std::string out = "\n## Physics sensitivity: outcome flips against " + code(t.reference) + "\n\n";
  out += "Every trial ran under every physics variant on the same trial key (same terrain, start and plan); the "
         "tables above are the reference variant's. *lost*: paired trials the reference passed and the variant "
         "failed; *gained*: the reverse; *p*: exact two-sided McNemar; *flip rate*: (lost + gained) / paired.\n\n";
  out += "Variants:\n\n";
  for (const auto& line : t.variants) out += "- " + code(line) + "\n";
  out += "\n| terrain | policy | variant | success | paired | lost | gained | p | flip rate |\n"
         "|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : t.rows)
    out += fmt::format("| {} | {} | {}{} | {} | {} | {} | {} | {} | {} |\n", md(r.terrain), md(r.policy), md(r.variant),
                       r.reference ? " (reference)" : "", r.success.text(" %"), r.paired, r.lost, r.gained, r.p,
                       withPercent(r.flip_rate));
  auto list = [](const std::vector<std::string>& v) {
    std::string o;
    for (const auto& x : v) o += (o.empty() ? "" : ", ") + md(x);
    return o.empty() ? std::string("none") : o;
  };
  out += fmt::format("\nPhysics-stable (every variant's flip rate <= {} %): {}.\n\nNot physics-stable (largest "
                     "flip rate): {}.\n",
                     percentText(kPhysicsStableFlipRate, 0), list(t.stable), list(t.unstable));
  if (!chart_file.empty()) out += "\n![outcome flips](" + chart_file + ")\n";
  return out;
}

std::string levelSearchSection(const LevelSearchTable& t, const std::string& chart_file) {
  std::string out = fmt::format(
      "\n## Level search: {} (a level passes at success >= {} %)\n\n"
      "The hardest level of {} (harder as it {}) whose success rate, pooled over seeds, is at least the "
      "threshold, by bisection over the ordered levels; it assumes success falls monotonically with difficulty "
      "(docs/robustness.md). Each visited level ran every seed x trial on the same trial keys.\n\n"
      "| policy | terrain | passing level | its success | next harder level | its success |\n"
      "|---|---|---|---:|---|---:|\n",
      md(t.axis), t.threshold, code(t.axis), t.harder);
  for (const auto& r : t.rows)
    out += fmt::format("| {} | {} | {} | {} | {} | {} |\n", md(r.policy), md(r.terrain),
                       r.passing_is_level ? code(r.passing) : md(r.passing), r.passing_rate.text(" %"),
                       r.next_is_level ? code(r.next) : md(r.next), r.next_rate.text(" %"));
  out += "\nSuccess (%) per level, easiest first (`·`: not run; the search skipped it):\n\n" +
         matrixHead({"policy", "terrain"}, t.level_values);
  for (const auto& r : t.rows) {
    out += "| " + md(r.policy) + " | " + md(r.terrain) + " |";
    for (std::size_t i = 0; i < r.levels.size(); ++i)
      out += " " + (int(i) == r.passing_index ? "**" + md(r.levels[i]) + "**" : md(r.levels[i])) + " |";
    out += "\n";
  }
  std::string breaks;
  for (const auto& b : t.breaks)
    breaks += fmt::format("- {} on {}: {} % at {} above {} % at the easier {}{}\n", md(b.policy), md(b.terrain),
                          b.harder_rate, code(b.harder_level), b.easier_rate, code(b.easier_level),
                          b.intervals_overlap ? " (the 95 % intervals overlap: within sampling noise)"
                                              : " (the 95 % intervals do not overlap)");
  out += "\nNot monotone (a harder level's rate above an easier one's, among the levels run):" +
         std::string(breaks.empty() ? " none.\n" : "\n\n" + breaks);
  out += fmt::format("\nTrials: {} of a full grid's {} (levels x policies x terrains x seeds x trials){}.\n", t.trials,
                     t.full_grid, t.share.empty() ? "" : ", " + t.share + " %");
  if (!chart_file.empty()) out += "\n![success vs level](" + chart_file + ")\n";
  return out;
}

}  // namespace

std::string displayName(const std::string& name) {
  std::string o;
  bool start = true;
  for (char c : name) {
    if (c == '_' || c == '-' || c == ' ') {
      o += '-';
      start = true;
    } else {
      o += start ? char(std::toupper(static_cast<unsigned char>(c))) : c;
      start = false;
    }
  }
  return o;
}

std::string identitiesMarkdown(const Summary& s) { return identitiesSection(reportTables(s).identities); }

std::string reportMarkdown(const Summary& s, const std::string& chart_file) {
  const ReportTables t = reportTables(s);
  std::string out;
  out += fmt::format("# gecco-bench report: {}\n\n", s.suite_name);
  out += fmt::format("- suite `{}`, digest `{}`\n- binary revision `{}`\n- simulator: {}\n- robot: {}\n- {}\n\n",
                     s.suite_name, s.suite_digest, s.revision, t.simulator, md(t.robot.text()), mdCounts(t.counts));
  // Only with perturbations, so that every other report is as before.
  if (!s.perturbations.empty()) {
    out.insert(out.size() - 1, "- perturbations (docs/robustness.md; a cell `terrain @ level` ran that level):\n");
    for (const auto& line : s.perturbations) out.insert(out.size() - 1, "  - " + code(line) + "\n");
  }

  out += "## Success rate (%), mean ± std over seeds\n\n" + matrixHead({"terrain"}, t.policies);
  for (const auto& terrain : t.terrains) {
    out += "| " + md(terrain) + " |";
    for (const auto& p : t.policies) {
      const CellRow* c = t.find(terrain, p);
      out += " " + (c ? c->mean_std : std::string("n/a")) + " |";
    }
    out += "\n";
  }
  if (!chart_file.empty()) out += "\n![success rates](" + chart_file + ")\n";

  out += "\n" + identitiesSection(t.identities);

  out += "\n## Per terrain and policy\n\n"
         "| terrain | policy | n | pooled success | 95 % Wilson | per seed (%) | mean distance (m) | "
         "mean time (s) | legs on the terrain (% of steps) | failures |\n"
         "|---|---|---:|---:|---|---|---:|---:|---:|---|\n";
  for (const auto& c : t.cells)
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", md(c.terrain), md(c.policy), c.n,
                       c.pooled.text(" %"), c.wilson, c.per_seed, c.distance, c.time, c.leg_contact, md(c.failures));
  out += stagesSection(t.stages);
  if (t.sensitivity) out += sensitivitySection(*t.sensitivity, "physics_flips.png");
  if (t.level_search) out += levelSearchSection(*t.level_search, chart_file.empty() ? "" : "level_curves.png");
  out += "\nA trial succeeds when the robot progresses the suite's goal distance without a termination. "
         "Mean ± std is over the per-seed success rates with the sample standard deviation (ddof = 1), "
         "as the paper reports its 3 seeds; the Wilson interval is that of the rate pooled over all seeds. "
         "Legs on the terrain: the mean share of a trial's policy steps after which some leg touched the "
         "terrain other than with its foot (a shank on a stair's nosing, a knee on the ground); "
         "not a termination, but a policy that gets there on its knees shows here.\n";
  return out;
}

std::string stagesMarkdown(const Summary& s) { return stagesSection(reportTables(s).stages); }

std::string sensitivityMarkdown(const Summary& s, const std::string& chart_file) {
  const ReportTables t = reportTables(s);
  return t.sensitivity ? sensitivitySection(*t.sensitivity, chart_file) : "";
}

std::string levelSearchMarkdown(const LevelSearchSummary& s, const std::string& chart_file) {
  return levelSearchSection(levelSearchTable(s), chart_file);
}

std::string sensitivityCsv(const Summary& s) {
  std::string csv = "terrain,policy,variant,reference,n,successes,rate,paired,lost,gained,mcnemar_p,flip_rate\n";
  for (const auto& c : s.sensitivity)
    for (const auto& v : c.variants)
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", csvField(c.terrain), csvField(c.policy),
                         csvField(v.variant), v.variant == s.reference_variant ? 1 : 0, v.n, v.successes,
                         csvNumber(v.rate, 6), v.paired, v.lost, v.gained, csvSignificant(v.p, 6),
                         csvNumber(v.flip_rate, 6));
  return csv;
}

std::string summaryCsv(const Summary& s) {
  const auto fails = failureNames(s);
  std::string csv = "terrain,policy,n,successes,seeds,mean_rate,std_rate,pooled_rate,wilson_lo,wilson_hi,"
                    "mean_distance,mean_time,mean_leg_contact,mean_stages,mean_plan_stages,stage_share,seed_rates";
  for (const auto& f : fails) csv += ",fail_" + f;
  csv += "\n";
  for (const auto& c : s.cells) {
    std::string seeds;
    for (const auto& sr : c.seeds) seeds += (seeds.empty() ? "" : ";") + csvNumber(sr.rate, 6);
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", csvField(c.terrain), csvField(c.policy),
                       c.n, c.successes, c.seeds.size(), csvNumber(c.mean_rate, 6), csvNumber(c.std_rate, 6),
                       csvNumber(c.pooled_rate, 6), csvNumber(c.wilson95.lo, 6), csvNumber(c.wilson95.hi, 6),
                       csvNumber(c.mean_distance, 4), csvNumber(c.mean_time, 4), csvNumber(c.mean_leg_contact, 4),
                       csvNumber(c.mean_stages, 4), csvNumber(c.mean_plan_stages, 4), csvNumber(c.stage_share, 6),
                       seeds);
    for (const auto& f : fails) {
      auto it = c.failures.find(f);
      csv += fmt::format(",{}", it == c.failures.end() ? 0 : it->second);
    }
    csv += "\n";
  }
  return csv;
}

std::string tableTex(const Summary& s) {
  const ReportTables tables = reportTables(s);
  std::string tex;
  tex += fmt::format("% gecco-bench: suite {}, revision {}, {}.\n% Requires \\usepackage{{booktabs}}.\n",
                     s.suite_name, s.revision, mdCounts(tables.counts));
  tex += "\\begin{table}[t]\n\\centering\n";
  const std::string trials = s.seeds > 0 && s.trials_per_seed > 0
                                 ? fmt::format("{}$\\times${} trials", s.seeds, s.trials_per_seed)
                                 : fmt::format("{} trials", s.total_trials);
  tex += "\\caption{Success rate (\\%) over " + trials +
         " per terrain: mean $\\pm$ standard deviation over seeds. Success counts as walking the goal "
         "distance without terminating.}\n\\label{tab:success_rates}\n";
  tex += "\\begin{tabular}{l" + std::string(s.policies.size(), 'c') + "}\n\\toprule\nTerrain";
  for (const auto& p : s.policies) tex += " & " + texEscape(p);
  tex += " \\\\\n\\midrule\n";
  for (const auto& t : s.terrains) {
    // Bold a strictly best mean of the row, compared at the printed precision: a tie (every policy
    // at 100.0, or at 0.0) has no best, and 0.0 is never "best" at anything.
    std::map<std::string, int> printed;
    std::string best;
    double best_rate = -1.0;
    for (const auto& p : s.policies)
      if (const CellSummary* c = s.find(t, p)) {
        const std::string& m = tables.find(t, p)->mean;
        ++printed[m];
        if (c->mean_rate > best_rate) {
          best_rate = c->mean_rate;
          best = m;
        }
      }
    const bool has_best = s.policies.size() > 1 && !best.empty() && printed[best] == 1 && best != percentText(0.0);
    tex += texEscape(displayName(t));
    for (const auto& p : s.policies) {
      const CellRow* c = tables.find(t, p);
      if (!c) {
        tex += " & --";
        continue;
      }
      const std::string mean = has_best && c->mean == best ? "\\textbf{" + c->mean + "}" : c->mean;
      tex += " & " + mean + (c->stddev.empty() ? std::string() : " $\\pm$ " + c->stddev);
    }
    tex += " \\\\\n";
  }
  tex += "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return tex;
}

ReportFiles writeReport(const Summary& s, const fs::path& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !isDirectory(out_dir))
    throw Error("cannot create report folder '" + out_dir.string() + "'" + (ec ? ": " + ec.message() : ""));
  ReportFiles f{out_dir / "report.md", out_dir / "summary.csv", out_dir / "summary.json", out_dir / "table.tex",
                out_dir / "success_rates.png", out_dir / "report.html", {}, {}, {}};
  writeText(f.json, summaryToJson(s));
  writeText(f.csv, summaryCsv(s));
  writeText(f.tex, tableTex(s));
  writeText(f.markdown, reportMarkdown(s, f.png.filename().string()));
  writeBarChart(s, f.png);
  if (!s.variants.empty()) {
    f.sensitivity_csv = out_dir / "sensitivity.csv";
    f.flips_png = out_dir / "physics_flips.png";
    writeText(f.sensitivity_csv, sensitivityCsv(s));
    writeFlipChart(s, f.flips_png);
  }
  if (s.level_search) {
    f.curves_png = out_dir / "level_curves.png";
    writeLevelCurves(*s.level_search, f.curves_png);
  }
  return f;
}

std::optional<eval::PlanLengths> planLengthsOfRun(const eval::ResultsFile& rf) {
  // The plans are rebuilt from the suite as it ran (run.json, its overrides included); a suite
  // whose digest is not the run's could give other plans, so then the metric is left out.
  if (!pathExists(rf.path.parent_path() / eval::kRunRecordFile)) {
    log::info("{}: no {} beside it, so no contact-stage metric (it needs the run's plans)", rf.path.string(),
              eval::kRunRecordFile);
    return std::nullopt;
  }
  try {
    const eval::Suite suite = eval::suiteOfRun(rf.path.parent_path());
    return eval::planLengths(suite, robot::loadRobot(suite.robot), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  } catch (const Error& e) {
    log::warn("{}: no contact-stage metric: {}", rf.path.string(), e.what());
    return std::nullopt;
  }
}

Summary writeRunReport(const fs::path& run_dir, const fs::path& out_dir, const RunReportOptions& options) {
  const eval::ResultsFile rf = eval::readResults(run_dir);
  if (rf.truncated_tail)
    log::warn("{}: the run was interrupted; reporting the {} finished trials", rf.path.string(), rf.trials.size());
  const std::optional<eval::PlanLengths> plans = planLengthsOfRun(rf);
  Summary s = summarize(rf, plans ? &*plans : nullptr);
  // A level search's folder says so in search.json: its report adds the search's section.
  if (const auto search = eval::readLevelSearchFile(rf.path.parent_path()))
    s.level_search = summarizeLevelSearch(rf.header, s, search->spec, search->levels);
  if (s.identities.empty()) {
    // A header from before identities: hash the files now, if they provably are the ones run.
    const fs::path suite = findProjectFile(options.suite_file.empty() ? defaultSuiteFile(s) : options.suite_file);
    std::string problem;
    s.identities = eval::reportTimeIdentities(rf.header, suite, &problem);
    if (s.identities.empty()) {
      s.identities_note = "the run's header predates policy identities, and they cannot be computed now: " + problem + ".";
      log::warn("{}: {}", rf.path.string(), s.identities_note);
    } else {
      s.identities_note = "the run's header predates policy identities; " + displayPathOf(suite) +
                          " has the run's suite digest " + s.suite_digest +
                          " (which covers the bytes of its policy files, not of the checkpoints), so the policy files "
                          "are those run; the checkpoints were hashed as found when `report` ran.";
      log::info("{}: policy identities computed at report time from {}", rf.path.string(), suite.string());
    }
  }
  if (!s.robot.known()) {
    // A header from before robot identities: the suite's robot, if it provably is the one run.
    const fs::path suite = findProjectFile(options.suite_file.empty() ? defaultSuiteFile(s) : options.suite_file);
    std::string problem;
    eval::RobotIdentity later = eval::reportTimeRobot(rf.header, suite, &problem);
    if (!later.name.empty()) s.robot = later;
    else if (!problem.empty()) s.robot.note += "; not computable now: " + problem;
  }
  const fs::path out = out_dir.empty() ? rf.path.parent_path() : out_dir;
  const ReportFiles files = writeReport(s, out);
  // report.html is written last: it embeds the chart just drawn.
  HtmlOptions h;
  h.suite_file = options.suite_file;
  if (isRegularFile(rf.path.parent_path() / eval::kRunRecordFile)) h.run_dir = rf.path.parent_path().string();
  h.per_reason = options.gallery_per_reason;
  h.chart_png = files.png;
  h.flips_png = files.flips_png;
  h.curves_png = files.curves_png;
  h.gallery_dir = out / "gallery";
  // The gallery's trials are the reference physics', as the cells are (`trace` replays those).
  std::vector<eval::TrialResult> gallery_trials;
  for (const auto& t : rf.trials)
    if (t.variant == rf.header.reference_variant) gallery_trials.push_back(t);
  writeText(files.html, reportHtml(s, gallery_trials, h));
  log::info("report of {} trials written to {}", s.total_trials, out.string());
  return s;
}

}  // namespace gecco::report
