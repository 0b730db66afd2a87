#include "gecco/report/html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <string_view>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/perturbation.hpp"
#include "gecco/report/report.hpp"
#include "gecco/report/tables.hpp"

namespace fs = std::filesystem;

namespace gecco::report {

namespace templates {
extern const std::string_view report_html;  // src/report/templates/report.html, embedded by CMake
}

namespace {

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error("cannot read '" + p.string() + "' to embed it in report.html");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string pngDataUri(const fs::path& p) { return "data:image/png;base64," + base64(readBytes(p)); }

/// Replaces every {{key}}; a placeholder left over is a template the code does not fill.
std::string fill(std::string_view tpl, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t i = 0;
  while (true) {
    const std::size_t a = tpl.find("{{", i);
    if (a == std::string_view::npos) break;
    const std::size_t b = tpl.find("}}", a);
    if (b == std::string_view::npos) break;
    const std::string key(tpl.substr(a + 2, b - a - 2));
    const auto it = values.find(key);
    if (it == values.end()) throw Error("report.html template: no value for {{" + key + "}}");
    out.append(tpl.substr(i, a - i));
    out += it->second;
    i = b + 2;
  }
  out.append(tpl.substr(i));
  return out;
}

std::string successTable(const ReportTables& t) {
  std::string h = "<table id=\"success-table\">\n<thead><tr><th>terrain</th>";
  for (const auto& p : t.policies) h += "<th>" + esc(p) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& terrain : t.terrains) {
    h += "<tr><th>" + esc(terrain) + "</th>";
    for (const auto& p : t.policies) {
      const CellRow* c = t.find(terrain, p);
      if (!c) {
        h += "<td class=\"rate\">n/a</td>";
        continue;
      }
      h += fmt::format("<td class=\"rate\" data-terrain=\"{}\" data-policy=\"{}\" title=\"95 % Wilson {} %, "
                       "{} pooled\">{}</td>",
                       esc(terrain), esc(p), esc(c->wilson), esc(c->pooled.counts), esc(c->mean_std));
    }
    h += "</tr>\n";
  }
  return h + "</tbody>\n</table>";
}

std::string cellTable(const ReportTables& t) {
  std::string h =
      "<table id=\"cell-table\">\n<thead><tr><th>terrain</th><th>policy</th><th>n</th><th>mean ± std (%)</th>"
      "<th>pooled (%)</th><th>95 % Wilson (%)</th><th>per seed (%)</th><th>mean distance (m)</th>"
      "<th>mean time (s)</th><th>legs on the terrain (% of steps)</th><th>failures</th></tr></thead>\n<tbody>\n";
  for (const auto& c : t.cells)
    h += fmt::format(
        "<tr data-terrain=\"{}\" data-policy=\"{}\"><td>{}</td><td>{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num wilson\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td>{}</td></tr>\n",
        esc(c.terrain), esc(c.policy), esc(c.terrain), esc(c.policy), esc(c.n), esc(c.mean_std), esc(c.pooled.text("")),
        esc(c.wilson), esc(c.per_seed), esc(c.distance), esc(c.time), esc(c.leg_contact), esc(c.failures));
  return h + "</tbody>\n</table>";
}

std::string gallery(const Summary& s, const std::vector<eval::TrialResult>& shown, const HtmlOptions& o,
                    const std::string& source) {
  std::string h;
  for (const auto& c : s.cells) {
    if (c.failures.empty()) continue;
    std::int64_t failed = 0;
    for (const auto& [name, n] : c.failures) failed += n;
    h += fmt::format("<section class=\"cell\" data-terrain=\"{}\" data-policy=\"{}\">\n<h3>{} / {}: {} of {} trials "
                     "failed</h3>\n",
                     esc(c.terrain), esc(c.policy), esc(c.terrain), esc(c.policy), failed, c.n);
    // Reasons in the order their first shown trial comes.
    std::vector<std::string> reasons;
    for (const auto& r : shown)
      if (r.terrain == c.terrain && r.policy == c.policy) {
        const std::string name = eval::outcomeName(r.outcome);
        if (std::find(reasons.begin(), reasons.end(), name) == reasons.end()) reasons.push_back(name);
      }
    for (const auto& reason : reasons) {
      const auto it = c.failures.find(reason);
      const std::int64_t n = it == c.failures.end() ? 0 : it->second;
      const std::int64_t k = std::min<std::int64_t>(o.per_reason, n);
      h += fmt::format("<h4>{} ({} {}{})</h4>\n<div class=\"reason\">\n", esc(reason), n, n == 1 ? "trial" : "trials",
                       k == n ? "" : k == 1 ? ", the first shown" : fmt::format(", the first {} shown", k));
      for (const auto& r : shown) {
        if (r.terrain != c.terrain || r.policy != c.policy || eval::outcomeName(r.outcome) != reason) continue;
        const std::string stem = galleryStem(r);
        const fs::path png = o.gallery_dir / (stem + ".png"), mp4 = o.gallery_dir / (stem + ".mp4");
        h += fmt::format("<figure id=\"{}\">\n", esc(stem));
        if (!o.gallery_dir.empty() && isRegularFile(png))
          h += fmt::format("<img src=\"{}\" alt=\"side view of {}\">\n", pngDataUri(png), esc(stem));
        else
          h += "<div class=\"missing\">side view not drawn yet (<code>" + esc(selfCommand()) +
               " report RUN --gallery N</code>)</div>\n";
        h += fmt::format("<figcaption>seed {} trial {}: {} after {:.2f} s at {:.2f} m, {} stages reached", r.seed_index,
                         r.trial_index, esc(reason), r.time, r.distance, r.stages_reached);
        if (!o.gallery_dir.empty() && isRegularFile(mp4))
          h += fmt::format(" · <a href=\"{}/{}.mp4\">video</a>", esc(o.gallery_dir.filename().string()), esc(stem));
        h += fmt::format("<pre>{}</pre></figcaption>\n</figure>\n", esc(videoCommand(source, r, stem + ".mp4")));
      }
      h += "</div>\n";
    }
    h += "</section>\n";
  }
  if (h.empty()) h = "<p>No trial failed.</p>\n";
  return h;
}

// The files that ran, as report.md's "Policies" section: a reader of the page alone can tell which
// checkpoint produced these numbers.
std::string identityTable(const IdentityTable& t) {
  if (t.rows.empty()) return "<p class=\"note\">" + esc(t.note) + "</p>\n";
  std::string h =
      "<table id=\"identity-table\">\n<thead><tr><th>policy</th><th>kind</th><th>policy file</th><th>its sha256</th>"
      "<th>checkpoint</th><th>bytes</th><th>checkpoint sha256</th><th>ONNX producer</th><th>metadata</th></tr></thead>\n"
      "<tbody>\n";
  for (const auto& r : t.rows) {
    h += fmt::format("<tr data-policy=\"{}\"><td>{}</td><td>{}</td><td><code>{}</code></td><td class=\"sha\"><code>{}</code></td>",
                     esc(r.role), esc(r.role), esc(r.kind), esc(r.policy_file), esc(r.policy_sha256));
    h += r.has_checkpoint
             ? fmt::format("<td><code>{}</code></td><td class=\"num\">{}</td><td class=\"sha\"><code>{}</code></td>"
                           "<td>{}</td><td>{}</td></tr>\n",
                           esc(r.checkpoint), esc(r.bytes), esc(r.checkpoint_sha256), esc(r.producer), esc(r.metadata))
             : std::string("<td colspan=\"5\">none (reference controller)</td></tr>\n");
  }
  h += "</tbody>\n</table>\n";
  if (!t.note.empty()) h += "<p class=\"note\">" + esc(t.note) + "</p>\n";
  return h;
}

}  // namespace

std::string base64(const std::string& in) {
  static const char* const abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (unsigned(static_cast<unsigned char>(in[i])) << 16) |
                       (unsigned(static_cast<unsigned char>(in[i + 1])) << 8) | static_cast<unsigned char>(in[i + 2]);
    out += abc[(v >> 18) & 63], out += abc[(v >> 12) & 63], out += abc[(v >> 6) & 63], out += abc[v & 63];
  }
  if (i < in.size()) {
    unsigned v = unsigned(static_cast<unsigned char>(in[i])) << 16;
    if (i + 1 < in.size()) v |= unsigned(static_cast<unsigned char>(in[i + 1])) << 8;
    out += abc[(v >> 18) & 63], out += abc[(v >> 12) & 63];
    out += i + 1 < in.size() ? abc[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string galleryStem(const eval::TrialResult& r) {
  std::string stem = fmt::format("{}_{}_s{}_t{}", r.terrain, r.policy, r.seed_index, r.trial_index);
  // Every level runs the same trial: the level tells the pictures apart ('=' and ',' kept out of file names).
  if (!r.level.empty()) {
    stem += "_";
    for (char c : r.level) stem += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
  }
  return stem;
}

std::string videoCommand(const std::string& source, const eval::TrialResult& r, const std::string& video) {
  return fmt::format("{} trace {} --terrain {} --policy {} --seed {} --trial {}{} --video {}", selfCommand(), source,
                     shellWord(r.terrain), shellWord(r.policy), r.seed_index, r.trial_index,
                     r.level.empty() ? std::string() : " --level " + shellWord(r.level), shellWord(video));
}

std::string defaultSuiteFile(const Summary& s) { return "bench/" + s.suite_name + ".yaml"; }

std::vector<eval::TrialResult> galleryTrials(const Summary& s, std::vector<eval::TrialResult> trials, int per_reason) {
  std::stable_sort(trials.begin(), trials.end(), [](const eval::TrialResult& a, const eval::TrialResult& b) {
    return std::tie(a.seed_index, a.trial_index) < std::tie(b.seed_index, b.trial_index);
  });
  std::vector<eval::TrialResult> out;
  for (const auto& c : s.cells) {
    std::map<eval::Outcome, int> taken;
    for (const auto& r : trials)
      if (!r.success && eval::cellTerrain(r.terrain, r.level) == c.terrain && r.policy == c.policy &&
          taken[r.outcome] < per_reason) {
        ++taken[r.outcome];
        out.push_back(r);
      }
  }
  return out;
}

namespace {

// The contact-stage table (plan-following cells; empty without).
std::string stagesSection(const std::vector<StageRow>& rows) {
  if (rows.empty()) return "";
  std::string h =
      "<h2 id=\"stages\">Contact stages reached (plan-following policies)</h2>\n<table id=\"stages-table\">\n"
      "<thead><tr><th>terrain</th><th>policy</th><th>n</th><th>mean stages reached</th><th>mean plan stages</th>"
      "<th>share of the plan (%)</th></tr></thead>\n<tbody>\n";
  for (const auto& r : rows)
    h += fmt::format("<tr data-terrain=\"{}\" data-policy=\"{}\"><td>{}</td><td>{}</td><td class=\"num\">{}</td>"
                     "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                     esc(r.terrain), esc(r.policy), esc(r.terrain), esc(r.policy), esc(r.n), esc(r.stages),
                     esc(r.plan_stages), esc(r.share));
  return h +
         "</tbody>\n</table>\n<p class=\"note\">The paper's ablation metric: the highest contact stage a trial "
         "reached, averaged over the cell's trials. Plans end 0.5 m past the goal, so a cell whose every trial "
         "succeeds has a share a little below 100 %.</p>\n";
}

// The physics-sensitivity section of a run of physics variants.
std::string sensitivitySection(const SensitivityTable& t, const HtmlOptions& o) {
  std::string h = "<h2 id=\"physics\">Physics sensitivity: outcome flips against <code>" + esc(t.reference) +
                  "</code></h2>\n<ul>\n";
  for (const auto& line : t.variants) h += "  <li><code>" + esc(line) + "</code></li>\n";
  h += "</ul>\n<table id=\"sensitivity-table\">\n<thead><tr><th>terrain</th><th>policy</th><th>variant</th>"
       "<th>success (%)</th><th>paired</th><th>lost</th><th>gained</th><th>McNemar p</th><th>flip rate (%)</th>"
       "</tr></thead>\n<tbody>\n";
  for (const auto& r : t.rows)
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}{}</td><td class=\"num\">{}</td><td class=\"num\">{}"
                     "</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                     "<td class=\"num\">{}</td></tr>\n",
                     esc(r.terrain), esc(r.policy), esc(r.variant), r.reference ? " (reference)" : "",
                     esc(r.success.text("")), esc(r.paired), esc(r.lost), esc(r.gained), esc(r.p), esc(r.flip_rate));
  h += "</tbody>\n</table>\n<p class=\"note\">Every trial ran under every variant on the same trial key; lost: the "
       "reference passed and the variant failed, gained: the reverse; flip rate = (lost + gained) / paired. The "
       "tables above are the reference variant's.</p>\n";
  if (!o.flips_png.empty() && isRegularFile(o.flips_png))
    h += "<p><img class=\"chart\" alt=\"outcome flips per cell and variant\" src=\"" + pngDataUri(o.flips_png) +
         "\"></p>\n";
  return h;
}

// The level search's section (a run folder with search.json): the passing level per policy and
// terrain, every level run, and the curves.
std::string levelSearchSection(const LevelSearchTable& t, const HtmlOptions& o) {
  std::string h = fmt::format(
      "<h2 id=\"level-search\">Level search: {}</h2>\n<p class=\"note\">The hardest level of <code>{}</code> "
      "(harder as it {}) whose success rate, pooled over seeds, is at least {} %, by bisection over the ordered "
      "levels; it assumes success falls monotonically with difficulty. {} of a full grid's {} trials ran.</p>\n"
      "<table id=\"level-search-table\">\n<thead><tr><th>policy</th><th>terrain</th><th>passing level</th>"
      "<th>its success (%)</th><th>next harder level</th><th>its success (%)</th><th>levels run: success (%)</th>"
      "</tr></thead>\n<tbody>\n",
      esc(t.axis), esc(t.axis), esc(t.harder), esc(t.threshold), esc(t.trials), esc(t.full_grid));
  for (const auto& r : t.rows)
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}"
                     "</td><td>{}</td></tr>\n",
                     esc(r.policy), esc(r.terrain), esc(r.passing), esc(r.passing_rate.text("")), esc(r.next),
                     esc(r.next_rate.text("")), esc(r.levels_run));
  h += "</tbody>\n</table>\n";
  if (!o.curves_png.empty() && isRegularFile(o.curves_png))
    h += "<p><img class=\"chart\" alt=\"success vs level per terrain and policy\" src=\"" + pngDataUri(o.curves_png) +
         "\"></p>\n";
  return h;
}

}  // namespace

std::string reportHtml(const Summary& s, const std::vector<eval::TrialResult>& trials, const HtmlOptions& o) {
  // What the gallery's commands re-run: the run folder's run.json, else the suite file.
  const std::string source =
      !o.run_dir.empty() ? "--run " + shellWord(o.run_dir)
                         : shellWord(o.suite_file.empty() ? defaultSuiteFile(s) : o.suite_file);
  const std::vector<eval::TrialResult> shown = galleryTrials(s, trials, o.per_reason);
  std::string chart;
  if (!o.chart_png.empty() && isRegularFile(o.chart_png))
    chart = "<p><img class=\"chart\" alt=\"success rates per terrain and policy\" src=\"" + pngDataUri(o.chart_png) +
            "\"></p>";
  std::string note = fmt::format(
      "For every cell with failures, its first {} of each reason (by seed, then trial). Each side view "
      "shows the terrain cut along the course, the base's and the feet's paths, touchdowns (dots), the targets (rings) "
      "and where a leg other than its foot touched (black dots). The command under each renders its video.",
      o.per_reason == 1 ? std::string("failed trial") : fmt::format("{} failed trials", o.per_reason));
  const ReportTables t = reportTables(s);
  return fill(templates::report_html,
              {{"suite", esc(s.suite_name)},
               {"digest", esc(s.suite_digest)},
               {"revision", esc(s.revision)},
               {"sim_params", esc(t.simulator)},
               {"robot", esc(t.robot.text())},
               {"counts", t.counts.text(" × ", "<span class=\"incomplete\">", "</span>")},
               {"success_table", successTable(t)},
               {"chart", chart},
               {"cell_table", cellTable(t)},
               {"stages", stagesSection(t.stages)},
               {"sensitivity", (t.sensitivity ? sensitivitySection(*t.sensitivity, o) : "") +
                                   (t.level_search ? levelSearchSection(*t.level_search, o) : "")},
               {"identity_table", identityTable(t.identities)},
               {"gallery_note", esc(note)},
               {"gallery", gallery(s, shown, o, source)}});
}

}  // namespace gecco::report
