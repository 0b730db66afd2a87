// The grouped bar chart of success rates, drawn with OpenCV (kept out of the public header).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gecco/core/error.hpp"
#include "gecco/report/report.hpp"
#include "gecco/report/tables.hpp"

namespace gecco::report {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kBlack(0, 0, 0), kWhite(255, 255, 255), kGrid(225, 225, 225), kAxis(60, 60, 60),
    kText(40, 40, 40);

// Matplotlib's "tab10" colours (BGR), so the chart reads like the usual paper figures.
const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},   {40, 39, 214}, {189, 103, 148},
                               {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};

cv::Size textSize(const std::string& s, double scale, int thick) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base);
}

// Draws `s` with its centre at x and its baseline at y.
void textCentered(cv::Mat& img, const std::string& s, int x, int y, double scale, int thick, const cv::Scalar& c) {
  const cv::Size sz = textSize(s, scale, thick);
  cv::putText(img, s, {x - sz.width / 2, y}, kFont, scale, c, thick, cv::LINE_AA);
}

// Splits a display name at '-' into lines no wider than `width` (a single long word stays whole).
std::vector<std::string> wrap(const std::string& name, int width, double scale, int thick) {
  std::vector<std::string> words, lines;
  std::string w;
  for (char ch : name) {
    w += ch;
    if (ch == '-' || ch == '_') {
      words.push_back(w);
      w.clear();
    }
  }
  if (!w.empty()) words.push_back(w);
  std::string line;
  for (const auto& word : words) {
    if (!line.empty() && textSize(line + word, scale, thick).width > width) {
      lines.push_back(line);
      line.clear();
    }
    line += word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

cv::Scalar darker(const cv::Scalar& c) { return {c[0] * 0.6, c[1] * 0.6, c[2] * 0.6}; }

struct ChartText {
  std::string title;     ///< empty: the success-rate title
  std::string y_label = "Success rate [%]";
  std::string x_label = "Terrain";
};

cv::Mat drawBars(const Summary& s, const ChartText& text);

void writePng(const cv::Mat& img, const std::filesystem::path& png) {
  bool ok = false;
  try {
    ok = cv::imwrite(png.string(), img);
  } catch (const cv::Exception& e) {
    throw Error("cannot write chart '" + png.string() + "': " + e.what());
  }
  if (!ok) throw Error("cannot write chart '" + png.string() + "'");
}

}  // namespace

void writeBarChart(const Summary& s, const std::filesystem::path& png) { writePng(drawBars(s, {}), png); }

void writeFlipChart(const Summary& s, const std::filesystem::path& png) {
  // One panel per policy, stacked: the bar chart's own drawing fed a summary whose groups are the
  // terrains and whose bars are the non-reference variants, each bar a flip rate.
  std::vector<std::string> variants;
  for (const auto& v : s.variants)
    if (v != s.reference_variant) variants.push_back(v);
  if (variants.empty() || s.sensitivity.empty()) return;
  std::vector<cv::Mat> panels;
  for (const auto& policy : s.policies) {
    Summary f;
    f.suite_name = s.suite_name;
    f.revision = s.revision;
    f.policies = variants;
    for (const auto& c : s.sensitivity) {
      if (c.policy != policy) continue;
      f.terrains.push_back(c.terrain);
      for (const auto& v : c.variants) {
        if (v.variant == s.reference_variant) continue;
        CellSummary cs;
        cs.terrain = c.terrain;
        cs.policy = v.variant;
        cs.mean_rate = std::isfinite(v.flip_rate) ? v.flip_rate : 0.0;
        cs.std_rate = std::numeric_limits<double>::quiet_NaN();
        cs.n = v.paired;
        f.cells.push_back(cs);
      }
    }
    if (f.terrains.empty()) continue;
    panels.push_back(drawBars(f, {policy + ": outcome flips against " + s.reference_variant + " (lost + gained) / paired",
                                  "Flip rate [%]", "Terrain"}));
  }
  if (panels.empty()) return;
  int width = 0;
  for (const auto& p : panels) width = std::max(width, p.cols);
  for (auto& p : panels)
    if (p.cols < width) cv::copyMakeBorder(p, p, 0, 0, 0, width - p.cols, cv::BORDER_CONSTANT, kWhite);
  cv::Mat img;
  cv::vconcat(panels, img);
  writePng(img, png);
}

namespace {

cv::Mat drawBars(const Summary& s, const ChartText& text) {
  const int n_groups = std::max<int>(1, int(s.terrains.size()));
  const int n_bars = std::max<int>(1, int(s.policies.size()));
  const int bar_w = std::clamp(260 / n_bars, 26, 60);
  const int group_w = n_bars * bar_w + 2 * 28;
  const int left = 110, right = 40, top = 150, bottom = 110;
  const int plot_w = std::max(n_groups * group_w, 900);
  const int plot_h = 520;
  const int W = left + plot_w + right, H = top + plot_h + bottom;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const int x0 = left, y0 = top + plot_h;  // plot origin (bottom-left)
  auto yOf = [&](double rate) { return int(std::lround(y0 - std::clamp(rate, 0.0, 1.0) * plot_h)); };

  // Title.
  std::string title = text.title.empty() ? "Success rate per terrain" : text.title;
  if (!text.title.empty()) {
  } else if (s.seeds > 0 && s.trials_per_seed > 0)
    title += fmt::format(" ({} x {} trials, mean +/- std over seeds)", s.seeds, s.trials_per_seed);
  else
    title += " (mean +/- std over seeds)";
  double title_scale = 0.9;
  while (title_scale > 0.5 && textSize(title, title_scale, 2).width > W - 40) title_scale -= 0.05;
  textCentered(img, title, W / 2, 42, title_scale, 2, kText);
  const std::string sub = fmt::format("suite {}   revision {}", s.suite_name, s.revision);
  textCentered(img, sub, W / 2, 68, 0.5, 1, cv::Scalar(110, 110, 110));

  // Legend: one row above the plot, centred.
  {
    const double ls = 0.6;
    const int box = 18, gap = 10, spacing = 34;
    int total = 0;
    for (const auto& p : s.policies) total += box + gap + textSize(p, ls, 1).width + spacing;
    total -= spacing;
    int x = x0 + (plot_w - total) / 2;
    const int y = 108;
    for (std::size_t i = 0; i < s.policies.size(); ++i) {
      const cv::Scalar col = kPalette[i % std::size(kPalette)];
      cv::rectangle(img, {x, y - box + 3}, {x + box, y + 3}, col, cv::FILLED);
      cv::rectangle(img, {x, y - box + 3}, {x + box, y + 3}, darker(col), 1);
      x += box + gap;
      cv::putText(img, s.policies[i], {x, y}, kFont, ls, kText, 1, cv::LINE_AA);
      x += textSize(s.policies[i], ls, 1).width + spacing;
    }
  }

  // Grid, y ticks and axes.
  for (int pctv = 0; pctv <= 100; pctv += 20) {
    const int y = yOf(pctv / 100.0);
    if (pctv > 0) cv::line(img, {x0, y}, {x0 + plot_w, y}, kGrid, 1, cv::LINE_AA);
    cv::line(img, {x0 - 6, y}, {x0, y}, kAxis, 1, cv::LINE_AA);
    const std::string lab = std::to_string(pctv);
    const cv::Size sz = textSize(lab, 0.55, 1);
    cv::putText(img, lab, {x0 - 12 - sz.width, y + sz.height / 2}, kFont, 0.55, kText, 1, cv::LINE_AA);
  }
  cv::line(img, {x0, yOf(1.0) - 8}, {x0, y0}, kAxis, 2, cv::LINE_AA);
  cv::line(img, {x0, y0}, {x0 + plot_w, y0}, kAxis, 2, cv::LINE_AA);

  // Y label, rotated: drawn on its own canvas and turned a quarter.
  {
    const std::string lab = text.y_label;
    const cv::Size sz = textSize(lab, 0.7, 2);
    cv::Mat t(sz.height + 14, sz.width + 8, CV_8UC3, kWhite);
    cv::putText(t, lab, {4, sz.height + 5}, kFont, 0.7, kText, 2, cv::LINE_AA);
    cv::Mat r;
    cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int ry = std::max(0, top + plot_h / 2 - r.rows / 2);
    r.copyTo(img(cv::Rect(22, ry, r.cols, std::min(r.rows, H - ry))));
  }

  // Bars, error bars and values.
  const int slot_w = plot_w / n_groups;
  for (int g = 0; g < int(s.terrains.size()); ++g) {
    const int gx = x0 + g * slot_w + (slot_w - n_bars * bar_w) / 2;
    for (int b = 0; b < int(s.policies.size()); ++b) {
      const int bx = gx + b * bar_w;
      const int cx = bx + bar_w / 2;
      const CellSummary* c = s.find(s.terrains[g], s.policies[b]);
      if (!c) {
        textCentered(img, "n/a", cx, y0 - 6, 0.4, 1, cv::Scalar(130, 130, 130));
        continue;
      }
      const cv::Scalar col = kPalette[b % std::size(kPalette)];
      const int yt = yOf(c->mean_rate);
      if (yt < y0) {
        cv::rectangle(img, {bx + 3, yt}, {bx + bar_w - 3, y0 - 1}, col, cv::FILLED);
        cv::rectangle(img, {bx + 3, yt}, {bx + bar_w - 3, y0 - 1}, darker(col), 1, cv::LINE_AA);
      }
      int label_y = yt;
      if (std::isfinite(c->std_rate) && c->std_rate > 0.0) {
        const int ylo = yOf(c->mean_rate - c->std_rate), yhi = yOf(c->mean_rate + c->std_rate);
        const int cap = std::max(4, bar_w / 5);
        cv::line(img, {cx, ylo}, {cx, yhi}, kBlack, 2, cv::LINE_AA);
        cv::line(img, {cx - cap, ylo}, {cx + cap, ylo}, kBlack, 2, cv::LINE_AA);
        cv::line(img, {cx - cap, yhi}, {cx + cap, yhi}, kBlack, 2, cv::LINE_AA);
        label_y = std::min(label_y, yhi);
      }
      const std::string val = percentText(c->mean_rate);
      double vs = 0.45;
      while (vs > 0.3 && textSize(val, vs, 1).width > bar_w + 4) vs -= 0.03;
      textCentered(img, val, cx, label_y - 7, vs, 1, kText);
    }
    // The terrain's name as the suite writes it (the name a user types after --terrain), wrapped after
    // '_' or '-' to fit its slot.
    const auto lines = wrap(s.terrains[g], slot_w - 10, 0.6, 1);
    int ly = y0 + 30;
    for (const auto& l : lines) {
      textCentered(img, l, x0 + g * slot_w + slot_w / 2, ly, 0.6, 1, kText);
      ly += 24;
    }
  }
  textCentered(img, text.x_label, x0 + plot_w / 2, H - 22, 0.7, 2, kText);
  return img;
}

}  // namespace
}  // namespace gecco::report

namespace gecco::report {

namespace {

// One terrain's panel: levels on x (categorical, easiest first), success on y, a line per policy
// through the levels it ran, Wilson bars at each, the threshold dashed, the passing level ringed.
cv::Mat drawLevelPanel(const LevelSearchSummary& s, const std::string& terrain, const std::vector<std::string>& policies) {
  const int left = 110, right = 40, top = 120, bottom = 90, plot_w = 900, plot_h = 380;
  const int W = left + plot_w + right, H = top + plot_h + bottom;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const int x0 = left, y0 = top + plot_h;
  auto yOf = [&](double rate) { return int(std::lround(y0 - std::clamp(rate, 0.0, 1.0) * plot_h)); };
  const PairSearch* any = nullptr;
  for (const auto& p : s.pairs)
    if (p.terrain == terrain) any = &p;
  const int n = any ? int(any->levels.size()) : 1;
  auto xOf = [&](int i) { return x0 + int(std::lround((i + 0.5) * plot_w / double(std::max(1, n)))); };

  const std::string title = fmt::format("{}: success vs {} (pass: >= {:.0f} %, 95 % Wilson bars)", terrain, s.axis,
                                        100.0 * s.threshold);
  double ts = 0.8;
  while (ts > 0.5 && textSize(title, ts, 2).width > W - 40) ts -= 0.05;
  textCentered(img, title, W / 2, 40, ts, 2, kText);

  // Legend.
  {
    int x = x0;
    const int y = 84;
    for (std::size_t i = 0; i < policies.size(); ++i) {
      const cv::Scalar col = kPalette[i % std::size(kPalette)];
      cv::line(img, {x, y - 6}, {x + 26, y - 6}, col, 3, cv::LINE_AA);
      x += 34;
      cv::putText(img, policies[i], {x, y}, kFont, 0.55, kText, 1, cv::LINE_AA);
      x += textSize(policies[i], 0.55, 1).width + 30;
    }
  }
  for (int pctv = 0; pctv <= 100; pctv += 20) {
    const int y = yOf(pctv / 100.0);
    if (pctv > 0) cv::line(img, {x0, y}, {x0 + plot_w, y}, kGrid, 1, cv::LINE_AA);
    const std::string lab = std::to_string(pctv);
    const cv::Size sz = textSize(lab, 0.55, 1);
    cv::putText(img, lab, {x0 - 12 - sz.width, y + sz.height / 2}, kFont, 0.55, kText, 1, cv::LINE_AA);
  }
  // The threshold, dashed.
  for (int x = x0; x < x0 + plot_w; x += 16)
    cv::line(img, {x, yOf(s.threshold)}, {std::min(x + 8, x0 + plot_w), yOf(s.threshold)}, kAxis, 1, cv::LINE_AA);
  cv::line(img, {x0, yOf(1.0) - 8}, {x0, y0}, kAxis, 2, cv::LINE_AA);
  cv::line(img, {x0, y0}, {x0 + plot_w, y0}, kAxis, 2, cv::LINE_AA);
  cv::putText(img, "Success rate [%]", {10, top - 14}, kFont, 0.55, kText, 1, cv::LINE_AA);
  if (any)
    for (int i = 0; i < n; ++i) textCentered(img, fmt::format("{}", any->levels[std::size_t(i)].value), xOf(i), y0 + 28, 0.6, 1, kText);
  textCentered(img, s.axis + (s.harder_up ? " (harder to the right: higher)" : " (harder to the right: lower)"),
               x0 + plot_w / 2, H - 24, 0.65, 2, kText);

  for (std::size_t pi = 0; pi < policies.size(); ++pi) {
    const PairSearch* p = nullptr;
    for (const auto& q : s.pairs)
      if (q.terrain == terrain && q.policy == policies[pi]) p = &q;
    if (!p) continue;
    const cv::Scalar col = kPalette[pi % std::size(kPalette)];
    const int dx = int(pi) * 6 - int(policies.size() - 1) * 3;  // policies side by side, bars apart
    cv::Point prev(-1, -1);
    for (int i = 0; i < int(p->levels.size()); ++i) {
      const SearchLevel& l = p->levels[std::size_t(i)];
      if (l.n == 0) continue;
      const cv::Point pt(xOf(i) + dx, yOf(l.rate));
      if (prev.x >= 0) cv::line(img, prev, pt, col, 2, cv::LINE_AA);
      prev = pt;
      const int ylo = yOf(l.wilson95.lo), yhi = yOf(l.wilson95.hi);
      cv::line(img, {pt.x, ylo}, {pt.x, yhi}, col, 1, cv::LINE_AA);
      cv::line(img, {pt.x - 4, ylo}, {pt.x + 4, ylo}, col, 1, cv::LINE_AA);
      cv::line(img, {pt.x - 4, yhi}, {pt.x + 4, yhi}, col, 1, cv::LINE_AA);
      cv::circle(img, pt, 5, col, cv::FILLED, cv::LINE_AA);
      if (i == p->passing) cv::circle(img, pt, 10, darker(col), 2, cv::LINE_AA);
    }
  }
  return img;
}

}  // namespace

void writeLevelCurves(const LevelSearchSummary& s, const std::filesystem::path& png) {
  std::vector<std::string> terrains, policies;
  for (const auto& p : s.pairs) {
    if (std::find(terrains.begin(), terrains.end(), p.terrain) == terrains.end()) terrains.push_back(p.terrain);
    if (std::find(policies.begin(), policies.end(), p.policy) == policies.end()) policies.push_back(p.policy);
  }
  if (terrains.empty()) return;
  std::vector<cv::Mat> panels;
  for (const auto& t : terrains) panels.push_back(drawLevelPanel(s, t, policies));
  cv::Mat img;
  cv::vconcat(panels, img);
  writePng(img, png);
}

}  // namespace gecco::report
