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
#include "text.hpp"

namespace fs = std::filesystem;

namespace gecco::report {

namespace {

std::string pct(double v, int decimals = 1) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", 100.0 * v, decimals) : std::string("-");
}

std::string meanStdPct(const CellSummary& c) {
  return std::isfinite(c.std_rate) ? pct(c.mean_rate) + " ± " + pct(c.std_rate) : pct(c.mean_rate);
}

std::string csvNumber(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string();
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

std::string mdEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += "\\|";
    else o += c;
  }
  return o;
}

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

std::string countsLine(const Summary& s) {
  std::string line = fmt::format("{} trials", s.total_trials);
  if (s.seeds > 0 && s.trials_per_seed > 0)
    line += fmt::format(" ({} terrains x {} policies x {} seeds x {} trials)", s.terrains.size(), s.policies.size(),
                        s.seeds, s.trials_per_seed);
  if (s.level_search)
    line += fmt::format(" — a level search: {} of the full grid's {} trials", s.total_trials, s.expected_trials);
  else if (s.expected_trials > 0 && s.total_trials < s.expected_trials)
    line += fmt::format(" — **incomplete: {} of {} trials**", s.total_trials, s.expected_trials);
  return line;
}

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("cannot write '" + file.string() + "'");
  out << text;
  out.close();
  if (!out) throw Error("write failed: '" + file.string() + "'");
}

std::string displayPathOf(const fs::path& p) { return policy::displayPath(p); }

}  // namespace

std::string percentText(double v, int decimals) { return pct(v, decimals); }
std::string markdownEscape(const std::string& s) { return mdEscape(s); }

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

std::string identitiesMarkdown(const Summary& s) {
  std::string md = "## Policies: the files that ran\n\n";
  if (s.identities.empty()) {
    md += "Not recorded: " + (s.identities_note.empty() ? std::string("the run's header predates policy identities.")
                                                       : s.identities_note) + "\n";
    return md;
  }
  md += "| policy | kind | policy file | its sha256 | checkpoint | bytes | checkpoint sha256 | ONNX producer | metadata |\n"
        "|---|---|---|---|---|---:|---|---|---|\n";
  bool later = false;
  for (const auto& id : s.identities) {
    later |= id.recorded != "run";
    std::string meta;
    for (const auto& [k, v] : id.metadata) meta += (meta.empty() ? "" : ", ") + k;
    if (!id.has_checkpoint) {
      md += fmt::format("| {} | {} | `{}` | `{}` | none (reference controller) | | | | |\n", mdEscape(id.role), id.kind,
                        id.policy_file, id.policy_sha256);
      continue;
    }
    const std::string producer = id.producer.empty() && id.producer_version.empty()
                                     ? std::string("-")
                                     : mdEscape(id.producer + (id.producer_version.empty() ? "" : " " + id.producer_version));
    md += fmt::format("| {} | {} | `{}` | `{}` | `{}` | {} | `{}` | {} | {} |\n", mdEscape(id.role), id.kind,
                      id.policy_file, id.policy_sha256, id.checkpoint, id.checkpoint_bytes, id.checkpoint_sha256,
                      producer, meta.empty() ? std::string("none") : mdEscape(meta));
  }
  if (later)
    md += "\nComputed at report time, not by the run: " +
          (s.identities_note.empty() ? std::string("the run's header predates policy identities.") : s.identities_note) +
          "\n";
  return md;
}

std::string reportMarkdown(const Summary& s, const std::string& chart_file) {
  std::string md;
  md += fmt::format("# gecco-bench report: {}\n\n", s.suite_name);
  md += fmt::format("- suite `{}`, digest `{}`\n- binary revision `{}`\n- simulator: {}\n- robot: {}\n- {}\n\n",
                    s.suite_name, s.suite_digest, s.revision, s.sim_params.empty() ? "-" : s.sim_params,
                    mdEscape(s.robot.line()), countsLine(s));
  // Only with perturbations, so that every other report is as before.
  if (!s.perturbations.empty()) {
    md.insert(md.size() - 1, "- perturbations (docs/robustness.md; a cell `terrain @ level` ran that level):\n");
    for (const auto& line : s.perturbations) md.insert(md.size() - 1, "  - `" + mdEscape(line) + "`\n");
  }

  md += "## Success rate (%), mean ± std over seeds\n\n| terrain |";
  for (const auto& p : s.policies) md += " " + mdEscape(p) + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < s.policies.size(); ++i) md += "---:|";
  md += "\n";
  for (const auto& t : s.terrains) {
    md += "| " + mdEscape(t) + " |";
    for (const auto& p : s.policies) {
      const CellSummary* c = s.find(t, p);
      md += " " + (c ? meanStdPct(*c) : std::string("n/a")) + " |";
    }
    md += "\n";
  }
  if (!chart_file.empty()) md += "\n![success rates](" + chart_file + ")\n";

  md += "\n" + identitiesMarkdown(s);

  md += "\n## Per terrain and policy\n\n"
        "| terrain | policy | n | pooled success | 95 % Wilson | per seed (%) | mean distance (m) | "
        "mean time (s) | legs on the terrain (% of steps) | failures |\n"
        "|---|---|---:|---:|---|---|---:|---:|---:|---|\n";
  for (const auto& c : s.cells) {
    std::string seeds, fails;
    for (const auto& sr : c.seeds) seeds += (seeds.empty() ? "" : " / ") + pct(sr.rate);
    for (const auto& [name, n] : c.failures) fails += (fails.empty() ? "" : ", ") + fmt::format("{} {}", name, n);
    md += fmt::format("| {} | {} | {} | {} % ({}/{}) | [{}, {}] | {} | {:.2f} | {:.2f} | {} | {} |\n",
                      mdEscape(c.terrain), mdEscape(c.policy), c.n, pct(c.pooled_rate), c.successes, c.n,
                      pct(c.wilson95.lo), pct(c.wilson95.hi), seeds, c.mean_distance, c.mean_time,
                      pct(c.mean_leg_contact), fails.empty() ? "-" : fails);
  }
  md += stagesMarkdown(s);
  md += sensitivityMarkdown(s);
  if (s.level_search) md += levelSearchMarkdown(*s.level_search, chart_file.empty() ? "" : "level_curves.png");
  md += "\nA trial succeeds when the robot progresses the suite's goal distance without a termination. "
        "Mean ± std is over the per-seed success rates with the sample standard deviation (ddof = 1), "
        "as the paper reports its 3 seeds; the Wilson interval is that of the rate pooled over all seeds. "
        "Legs on the terrain: the mean share of a trial's policy steps after which some leg touched the "
        "terrain other than with its foot (a shank on a stair's nosing, a knee on the ground); "
        "not a termination, but a policy that gets there on its knees shows here.\n";
  return md;
}

std::string stagesMarkdown(const Summary& s) {
  std::string rows;
  for (const auto& c : s.cells)
    if (std::isfinite(c.mean_stages))
      rows += fmt::format("| {} | {} | {} | {:.1f} | {:.1f} | {} % |\n", mdEscape(c.terrain), mdEscape(c.policy), c.n,
                          c.mean_stages, c.mean_plan_stages, pct(c.stage_share));
  if (rows.empty()) return "";
  return "\n## Contact stages reached (plan-following policies)\n\n"
         "The paper's ablation metric: the highest contact stage a trial reached, averaged over the cell's trials, "
         "beside the mean length of the plans they were given and the mean share of its plan a trial "
         "completed. Plans end 0.5 m past the goal, so a cell whose every trial succeeds has a share a little "
         "below 100 %.\n\n"
         "| terrain | policy | n | mean stages reached | mean plan stages | share of the plan |\n"
         "|---|---|---:|---:|---:|---:|\n" +
         rows;
}

std::string sensitivityMarkdown(const Summary& s, const std::string& chart_file) {
  if (s.variants.empty()) return "";
  std::string md = "\n## Physics sensitivity: outcome flips against `" + mdEscape(s.reference_variant) + "`\n\n";
  md += "Every trial ran under every physics variant on the same trial key (same terrain, start and plan); the "
        "tables above are the reference variant's. *lost*: paired trials the reference passed and the variant "
        "failed; *gained*: the reverse; *p*: exact two-sided McNemar; *flip rate*: (lost + gained) / paired.\n\n";
  md += "Variants:\n\n";
  for (const auto& line : s.variant_params) md += "- `" + mdEscape(line) + "`\n";
  md += "\n| terrain | policy | variant | success | paired | lost | gained | p | flip rate |\n"
        "|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  auto p_str = [](double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p); };
  std::vector<std::string> stable, unstable;
  for (const auto& c : s.sensitivity) {
    double worst = 0.0;
    for (const auto& v : c.variants) {
      const bool ref = v.variant == s.reference_variant;
      md += fmt::format("| {} | {} | {}{} | {} % ({}/{}) | {} | {} | {} | {} | {} |\n", mdEscape(c.terrain),
                        mdEscape(c.policy), mdEscape(v.variant), ref ? " (reference)" : "", pct(v.rate), v.successes,
                        v.n, v.paired, ref ? "-" : std::to_string(v.lost), ref ? "-" : std::to_string(v.gained),
                        ref ? "-" : p_str(v.p), ref ? "-" : pct(v.flip_rate) + " %");
      if (!ref && std::isfinite(v.flip_rate)) worst = std::max(worst, v.flip_rate);
    }
    (worst <= kPhysicsStableFlipRate + 1e-12 ? stable : unstable)
        .push_back(fmt::format("{}/{} ({} %)", c.terrain, c.policy, pct(worst)));
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string o;
    for (const auto& x : v) o += (o.empty() ? "" : ", ") + x;
    return o.empty() ? std::string("none") : o;
  };
  md += fmt::format("\nPhysics-stable (every variant's flip rate <= {:.0f} %): {}.\n\nNot physics-stable (largest "
                    "flip rate): {}.\n",
                    100.0 * kPhysicsStableFlipRate, list(stable), list(unstable));
  if (!chart_file.empty()) md += "\n![outcome flips](" + chart_file + ")\n";
  return md;
}

std::string sensitivityCsv(const Summary& s) {
  std::string csv = "terrain,policy,variant,reference,n,successes,rate,paired,lost,gained,mcnemar_p,flip_rate\n";
  for (const auto& c : s.sensitivity)
    for (const auto& v : c.variants)
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", csvField(c.terrain), csvField(c.policy),
                         csvField(v.variant), v.variant == s.reference_variant ? 1 : 0, v.n, v.successes,
                         csvNumber(v.rate, 6), v.paired, v.lost, v.gained, csvNumber(v.p, 6),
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
  std::string tex;
  tex += fmt::format("% gecco-bench: suite {}, revision {}, {}.\n% Requires \\usepackage{{booktabs}}.\n",
                     s.suite_name, s.revision, countsLine(s));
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
        ++printed[pct(c->mean_rate)];
        if (c->mean_rate > best_rate) {
          best_rate = c->mean_rate;
          best = pct(c->mean_rate);
        }
      }
    const bool has_best = s.policies.size() > 1 && !best.empty() && printed[best] == 1 && best != pct(0.0);
    tex += texEscape(displayName(t));
    for (const auto& p : s.policies) {
      const CellSummary* c = s.find(t, p);
      if (!c) {
        tex += " & --";
        continue;
      }
      const std::string m = pct(c->mean_rate);
      const std::string mean = has_best && m == best ? "\\textbf{" + m + "}" : m;
      tex += " & " + mean + (std::isfinite(c->std_rate) ? " $\\pm$ " + pct(c->std_rate) : std::string());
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
  const std::optional<eval::RunRecord> rec = eval::readRunRecord(rf.path.parent_path());
  if (!rec) {
    log::info("{}: no {} beside it, so no contact-stage metric (it needs the run's plans)", rf.path.string(),
              eval::kRunRecordFile);
    return std::nullopt;
  }
  try {
    const eval::Suite suite = eval::suiteOf(*rec);
    if (suite.digest() != rf.header.suite_digest) {
      log::warn("{}: the suite of its {} has digest {}, the run {}: no contact-stage metric", rf.path.string(),
                eval::kRunRecordFile, suite.digest(), rf.header.suite_digest);
      return std::nullopt;
    }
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
