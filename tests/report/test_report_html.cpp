// report.html in a real browser: headless Chromium (Debian's, installed by scripts/setup) opens the
// page of a small run from the file system, logs no console message, paints a page that is not
// blank, and its DOM carries summary.json's numbers and a gallery of the run's first failures.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "gecco/report/html.hpp"
#include "gecco/report/summary.hpp"

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// One folder per process: ctest runs each test in a process of its own, two at a time.
const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "report_html" / ("p" + std::to_string(getpid()));

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path chromium() {
  if (const char* env = std::getenv("GECCO_CHROMIUM")) return env;
  return "/usr/bin/chromium";
}

struct Browser {
  int exit_code = -1;
  std::string out, err;
};

/// Chromium headless on a file: URL with `mode` (--dump-dom, --screenshot=...), console messages on
/// stderr. A fresh profile each time, no network services.
Browser openInChromium(const fs::path& page, const std::string& mode, const std::string& name) {
  Browser b;
  if (!fs::exists(chromium())) {
    ADD_FAILURE() << "chromium not found at " << chromium()
                  << ": the report.html tests need Debian's chromium (scripts/setup installs it; "
                     "GECCO_CHROMIUM names another binary)";
    return b;
  }
  const fs::path profile = kOut / ("profile_" + name);
  fs::remove_all(profile);
  fs::create_directories(profile);
  const fs::path out = kOut / (name + ".stdout"), err = kOut / (name + ".stderr");
  const std::string cmd = "timeout 120 " + quote(chromium()) +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                          " --disable-background-networking --disable-component-update --disable-sync"
                          " --user-data-dir=" + quote(profile) + " --enable-logging=stderr --v=0 " + mode +
                          " 'file://" + fs::absolute(page).string() + "' > " + quote(out) + " 2> " + quote(err);
  b.exit_code = shell(cmd);
  b.out = slurp(out);
  b.err = slurp(err);
  return b;
}

/// The page's console messages in Chromium's log: "...:INFO:CONSOLE(12)] "message", source: ...".
std::vector<std::string> consoleLines(const std::string& log) {
  std::vector<std::string> v;
  std::stringstream ss(log);
  std::string line;
  while (std::getline(ss, line))
    if (line.find(":CONSOLE") != std::string::npos) v.push_back(line);
  return v;
}

std::string pct(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100.0 * v);
  return buf;
}

class ReportHtml : public ::testing::Test {
 protected:
  static fs::path run_dir_, suite_;

  // One small run for every test: the shipped reference controllers (no ../shared needed) on flat
  // ground and stepping stones in 3 s trials. The contact reference's slow trot never makes the 1 m
  // (time_limit); the velocity reference walks it on flat ground and falls between the stones in 3
  // of 4 trials (body_contact): rates of 0, 25 +- 35.4 and 100 %, and two failure reasons.
  static void SetUpTestSuite() {
    fs::remove_all(kOut);
    fs::create_directories(kOut);
    const std::string src = GECCO_SOURCE_DIR;
    suite_ = kOut / "html.yaml";
    std::ofstream(suite_) << "name: html\nseed: 11\nseeds: 2\ntrials: 2\nrobot: " << src
                          << "/robots/anymal_c/robot.yaml\nterrains: [flat, stepping_stones]\n"
                             "policies:\n  contact: "
                          << src << "/policies/contact_ref.yaml\n  velocity: " << src
                          << "/policies/velocity_ref.yaml\nplanner:\n  gait: trot\n  duration: 2\n"
                             "  initial_duration: 10\ntime_limit: 3.0\nsuccess_distance: 1.0\n";
    run_dir_ = kOut / "run";
    const std::string exe = std::string("'") + GECCO_BENCH_EXE + "'";
    ASSERT_EQ(shell(exe + " -q run " + quote(suite_) + " --out " + quote(run_dir_) + " -j2 > " +
                    quote(kOut / "run.out") + " 2>&1"),
              0)
        << slurp(kOut / "run.out");
    // `run` writes the page itself; `report --gallery` below rewrites it with the side views.
    ASSERT_TRUE(fs::is_regular_file(run_dir_ / "report.html"));
    ASSERT_NE(slurp(run_dir_ / "report.html").find("side view not drawn yet"), std::string::npos);
    ASSERT_EQ(shell(exe + " -q report " + quote(run_dir_) + " --gallery 1 --suite " + quote(suite_) + " > " +
                    quote(kOut / "report.out") + " 2>&1"),
              0)
        << slurp(kOut / "report.out");
  }

  static void TearDownTestSuite() {
    if (::testing::UnitTest::GetInstance()->current_test_suite()->Passed()) fs::remove_all(kOut);
  }

  static json summary() { return json::parse(slurp(run_dir_ / "summary.json")); }

  /// The page's DOM after Chromium loaded it, and its log; read once for the tests that need it.
  static const Browser& dom() {
    static const Browser b = openInChromium(run_dir_ / "report.html", "--dump-dom", "dom");
    return b;
  }
};

fs::path ReportHtml::run_dir_, ReportHtml::suite_;

}  // namespace

TEST_F(ReportHtml, TheSuccessTableInChromiumsDomHasSummaryJsonsMeanStdAndWilsonNumbers) {
  const Browser& b = dom();
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string& page = b.out;
  ASSERT_NE(page.find("id=\"success-table\""), std::string::npos) << page.substr(0, 2000);

  std::map<std::pair<std::string, std::string>, std::string> shown, wilson;
  const std::regex rate_re(R"re(<td class="rate" data-terrain="([^"]+)" data-policy="([^"]+)"[^>]*>([^<]*)</td>)re");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), rate_re); it != std::sregex_iterator(); ++it)
    shown[{(*it)[1], (*it)[2]}] = (*it)[3];
  const std::regex row_re(
      R"re(<tr data-terrain="([^"]+)" data-policy="([^"]+)">.*?<td class="num wilson">([^<]*)</td>)re");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), row_re); it != std::sregex_iterator(); ++it)
    wilson[{(*it)[1], (*it)[2]}] = (*it)[3];

  const json s = summary();
  ASSERT_EQ(s["cells"].size(), 4u);
  EXPECT_EQ(shown.size(), s["cells"].size());
  EXPECT_EQ(wilson.size(), s["cells"].size());
  int with_std = 0;
  for (const auto& c : s["cells"]) {
    const std::pair<std::string, std::string> key{c["terrain"], c["policy"]};
    std::string expected = pct(c["mean_rate"].get<double>());
    if (!c["std_rate"].is_null()) {
      expected += " ± " + pct(c["std_rate"].get<double>());
      ++with_std;
    }
    EXPECT_EQ(shown[key], expected) << key.first << " / " << key.second;
    EXPECT_EQ(wilson[key], "[" + pct(c["wilson95"][0].get<double>()) + ", " + pct(c["wilson95"][1].get<double>()) + "]")
        << key.first << " / " << key.second;
  }
  EXPECT_EQ(with_std, 4);  // two seeds: every cell has a std
  // The files that ran: one row per policy, its file's digest as summary.json records it.
  ASSERT_EQ(s["identities"].size(), 2u);
  for (const auto& id : s["identities"]) {
    const std::size_t row = page.find("<tr data-policy=\"" + id["role"].get<std::string>() + "\">");
    ASSERT_NE(row, std::string::npos) << id["role"];
    EXPECT_NE(page.substr(row, page.find("</tr>", row) - row).find(id["policy_sha256"].get<std::string>()),
              std::string::npos);
  }
}

// The run has run.json, so the report rebuilt its plans: the contact policy's cells carry the stage
// metric (page and summary.json agree), the velocity policy's do not.
TEST_F(ReportHtml, TheStagesTableShowsSummaryJsonsStageMetricForThePlanFollowingCellsOnly) {
  const Browser& b = dom();
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string& page = b.out;
  ASSERT_NE(page.find("id=\"stages-table\""), std::string::npos);
  const std::string table = page.substr(page.find("id=\"stages-table\""));
  const std::regex row_re(
      R"re(<tr data-terrain="([^"]+)" data-policy="([^"]+)"><td>[^<]*</td><td>[^<]*</td><td class="num">(\d+)</td><td class="num">([^<]*)</td><td class="num">([^<]*)</td><td class="num">([^<]*)</td></tr>)re");
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> shown;
  for (auto it = std::sregex_iterator(table.begin(), table.begin() + static_cast<long>(table.find("</table>")), row_re);
       it != std::sregex_iterator(); ++it)
    shown[{(*it)[1], (*it)[2]}] = {(*it)[4], (*it)[5], (*it)[6]};
  int with_stages = 0;
  const json s = summary();
  for (const auto& c : s["cells"]) {
    const std::pair<std::string, std::string> key{c["terrain"], c["policy"]};
    ASSERT_EQ(c.contains("stages"), c["policy"] == "contact") << key.first << " / " << key.second;
    if (!c.contains("stages")) {
      EXPECT_EQ(shown.count(key), 0u);
      continue;
    }
    ++with_stages;
    const auto& st = c["stages"];
    EXPECT_GE(st["mean_plan"].get<double>(), st["mean_reached"].get<double>());
    EXPECT_EQ(shown[key], (std::vector<std::string>{fmt::format("{:.1f}", st["mean_reached"].get<double>()),
                                                     fmt::format("{:.1f}", st["mean_plan"].get<double>()),
                                                     pct(st["share"].get<double>())}))
        << key.first;
  }
  EXPECT_EQ(with_stages, 2);
}

TEST_F(ReportHtml, TheGalleryShowsEachCellsFirstFailureOfEachReasonWithItsSideViewAndVideoCommand) {
  const Browser& b = dom();
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // The first failure of each reason per cell, in seed and trial order, read from trials.jsonl.
  std::map<std::string, json> first;
  std::ifstream in(run_dir_ / "trials.jsonl");
  std::string line;
  std::vector<json> trials;
  while (std::getline(in, line)) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("success")) trials.push_back(j);
  }
  std::sort(trials.begin(), trials.end(), [](const json& a, const json& b) {
    return std::make_pair(a["seed"].get<int>(), a["trial"].get<int>()) <
           std::make_pair(b["seed"].get<int>(), b["trial"].get<int>());
  });
  for (const auto& t : trials)
    if (!t["success"].get<bool>()) {
      const std::string k = t["terrain"].get<std::string>() + "/" + t["policy"].get<std::string>() + "/" +
                            t["outcome"].get<std::string>();
      if (!first.count(k)) first[k] = t;
    }
  ASSERT_FALSE(first.empty()) << "the run has no failure to show";
  std::set<std::string> figures;
  const std::regex fig_re(R"re(<figure id="([^"]+)">)re");
  for (auto it = std::sregex_iterator(b.out.begin(), b.out.end(), fig_re); it != std::sregex_iterator(); ++it)
    figures.insert((*it)[1]);
  EXPECT_EQ(figures.size(), first.size());
  for (const auto& [k, t] : first) {
    const std::string stem = t["terrain"].get<std::string>() + "_" + t["policy"].get<std::string>() + "_s" +
                             std::to_string(t["seed"].get<int>()) + "_t" + std::to_string(t["trial"].get<int>());
    EXPECT_TRUE(figures.count(stem)) << k;
    const std::size_t at = b.out.find("<figure id=\"" + stem + "\">");
    ASSERT_NE(at, std::string::npos) << stem;
    const std::string fig = b.out.substr(at, b.out.find("</figure>", at) - at);
    EXPECT_NE(fig.find("<img src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos) << stem;
    EXPECT_NE(fig.find("gecco-bench trace --run " + run_dir_.string() + " --terrain " + t["terrain"].get<std::string>() +
                       " --policy " + t["policy"].get<std::string>() + " --seed " + std::to_string(t["seed"].get<int>()) +
                       " --trial " + std::to_string(t["trial"].get<int>()) + " --video " + stem + ".mp4"),
              std::string::npos)
        << fig;
  }
  // Self-contained: nothing is fetched from anywhere.
  EXPECT_EQ(b.out.find("src=\"http"), std::string::npos);
  EXPECT_EQ(b.out.find("href=\"http"), std::string::npos);
  EXPECT_EQ(slurp(run_dir_ / "report.html").find("<link"), std::string::npos);
}

TEST_F(ReportHtml, ThePageRunsNoScriptLoadsNothingAndChromiumLogsNoConsoleMessageForIt) {
  // The page is static and self-contained: no script (so none can fail), every image embedded as a
  // data: URI (so none can be missing when the folder is copied or opened offline).
  const std::string page = slurp(run_dir_ / "report.html");
  EXPECT_EQ(page.find("<script"), std::string::npos);
  // (std::string searches: std::regex recurses per character, and a data: URI is 100 kB long.)
  for (const char* handler : {" onload=", " onclick=", " onerror=", " onmouseover=", "javascript:"})
    EXPECT_EQ(page.find(handler), std::string::npos) << handler;
  int images = 0;
  for (auto at = page.find(" src=\""); at != std::string::npos; at = page.find(" src=\"", at + 1), ++images)
    EXPECT_EQ(page.compare(at + 6, 5, "data:"), 0) << page.substr(at, 80);
  EXPECT_GE(images, 2) << "the chart and at least one side view";
  const Browser& b = dom();
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto lines = consoleLines(b.err);
  EXPECT_TRUE(lines.empty()) << lines.front();
  // The check itself: a page with a script error shows up in the same log.
  const fs::path bad = kOut / "broken.html";
  std::ofstream(bad) << "<!DOCTYPE html><html><body><p>x</p><script>notDefinedAnywhere();</script></body></html>";
  const Browser c = openInChromium(bad, "--dump-dom", "broken");
  const auto bad_lines = consoleLines(c.err);
  ASSERT_EQ(bad_lines.size(), 1u) << c.err;
  EXPECT_NE(bad_lines[0].find("notDefinedAnywhere is not defined"), std::string::npos) << bad_lines[0];
}

TEST_F(ReportHtml, AScreenshotOfThePageIsNotBlank) {
  const fs::path shot = kOut / "report.png";
  fs::remove(shot);
  const Browser b = openInChromium(run_dir_ / "report.html", "--window-size=1280,1600 --screenshot=" + quote(shot),
                                   "screenshot");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const cv::Mat img = cv::imread(shot.string());
  ASSERT_FALSE(img.empty()) << shot << "\n" << b.err;
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 1600);
  // Text, tables and the chart: far from a page of one colour.
  long ink = 0;
  std::set<int> colours;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] < 200 || p[1] < 200 || p[2] < 200) ++ink;
      colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
    }
  EXPECT_GT(double(ink) / (img.cols * img.rows), 0.02);
  EXPECT_GT(colours.size(), 50u);
}

/// How a page lays out in Chromium's 1400 x 900 window, measured by a script added to a copy of it
/// (the page itself runs none): the document's scrollWidth and clientWidth (it scrolls sideways when
/// the first is larger) and every table, pre, figure or image that ends right of the window, named by
/// the heading before it.
struct Layout {
  int scroll = -1, client = -1;
  std::string wide, raw;
};

Layout layoutAt1400(std::string page, const std::string& name) {
  const std::string measure =
      "<script>(function(){const w=document.documentElement.clientWidth;const wide=[];"
      "document.querySelectorAll('table,pre,figure,img').forEach(function(e){const r=e.getBoundingClientRect();"
      "if(r.right>w+0.5){let h=e.previousElementSibling;while(h&&!/^H[1-4]$/.test(h.tagName))h=h.previousElementSibling;"
      "wide.push(e.tagName+' after \"'+(h?h.textContent:'')+'\" ends at '+Math.round(r.right));}});"
      "const p=document.createElement('pre');p.id='measured';p.textContent='scroll '+document.documentElement.scrollWidth+"
      "' client '+w+' wide ['+wide.join('; ')+']';document.body.appendChild(p);})();</script>";
  Layout l;
  const auto at = page.rfind("</body>");
  if (at == std::string::npos) return l;
  page.insert(at, measure);
  const fs::path copy = kOut / (name + ".html");
  std::ofstream(copy) << page;
  const Browser b = openInChromium(copy, "--window-size=1400,900 --dump-dom", name);
  const auto from = b.out.find("<pre id=\"measured\">");
  if (from == std::string::npos) {
    l.raw = b.err;
    return l;
  }
  l.raw = b.out.substr(from, 4000);
  std::smatch m;
  if (std::regex_search(l.raw, m, std::regex(R"(scroll (\d+) client (\d+) wide \[([^\]]*)\])"))) {
    l.scroll = std::stoi(m[1].str());
    l.client = std::stoi(m[2].str());
    l.wide = m[3].str();
  }
  return l;
}

TEST_F(ReportHtml, NothingOnThePageIsWiderThanA1400PixelWindow) {
  // This run's page (reference controllers, gallery) and the page of a run with checkpoints: the
  // committed paper_learned summary, whose policies table has checkpoint paths, two digests and
  // the ONNX metadata keys per row.
  const std::string learned = std::string(GECCO_SOURCE_DIR) + "/results/paper_learned/summary.json";
  const gecco::report::Summary with_checkpoints = gecco::report::readSummaryJson(learned);
  int checkpoints = 0;
  for (const auto& id : with_checkpoints.identities) checkpoints += id.has_checkpoint;
  ASSERT_GE(checkpoints, 1) << learned;
  const std::vector<std::pair<std::string, std::string>> pages = {
      {"run", slurp(run_dir_ / "report.html")},
      {"learned", gecco::report::reportHtml(with_checkpoints, {}, gecco::report::HtmlOptions{})}};
  for (const auto& [name, page] : pages) {
    SCOPED_TRACE(name);
    const Layout l = layoutAt1400(page, "layout_" + name);
    ASSERT_GT(l.client, 0) << l.raw;
    EXPECT_GE(l.client, 1380);  // the window's width, less a scrollbar at most
    EXPECT_LE(l.scroll, l.client) << l.wide;
    EXPECT_EQ(l.wide, "");
  }
}

TEST_F(ReportHtml, AGalleryReRunWithAnotherSuiteIsOneErrorAndLeavesTheReportAsItWas) {
  const std::string before = slurp(run_dir_ / "report.html");
  // Another suite seed: other terrains and starts, so the re-run trials are not the run's.
  const fs::path other = kOut / "other.yaml";
  std::string text = slurp(suite_);
  text.replace(text.find("seed: 11"), 8, "seed: 12");
  std::ofstream(other) << text;
  const std::string out = (kOut / "other.out").string();
  const int rc = shell(std::string("'") + GECCO_BENCH_EXE + "' report " + quote(run_dir_) + " --gallery 1 --suite " +
                       quote(other) + " > '" + out + "' 2>&1");
  EXPECT_EQ(rc, 2);
  const std::string msg = slurp(out);
  EXPECT_NE(msg.find("the run's suite, " + other.string() + ", has digest "),
            std::string::npos)
      << msg;
  EXPECT_EQ(slurp(run_dir_ / "report.html"), before);
}

// A run with overrides (--only, --trials) is not its suite file: the gallery re-runs the suite as
// run.json recorded it, with no --suite needed; without run.json it cannot know, and says so.
TEST_F(ReportHtml, TheGalleryOfAnOverriddenRunReRunsTheSuiteAsRunJsonRecordedIt) {
  const std::string exe = std::string("'") + GECCO_BENCH_EXE + "'";
  const fs::path dir = kOut / "overridden";
  ASSERT_EQ(shell(exe + " -q run " + quote(suite_) + " --only velocity --trials 1 --terrain stepping_stones --out " +
                  quote(dir) + " -j2 > " + quote(kOut / "overridden.out") + " 2>&1"),
            0)
      << slurp(kOut / "overridden.out");
  std::vector<std::string> failed;
  std::ifstream in(dir / "trials.jsonl");
  for (std::string line; std::getline(in, line);) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("success") && !j["success"].get<bool>())
      failed.push_back("stepping_stones_velocity_s" + std::to_string(j["seed"].get<int>()) + "_t" +
                       std::to_string(j["trial"].get<int>()));
  }
  ASSERT_FALSE(failed.empty()) << "the overridden run has no failure to draw";
  const fs::path out = kOut / "overridden_report.out";
  ASSERT_EQ(shell(exe + " report " + quote(dir) + " --gallery 2 > " + quote(out) + " 2>&1"), 0) << slurp(out);
  for (const auto& stem : failed) EXPECT_TRUE(fs::is_regular_file(dir / "gallery" / (stem + ".png"))) << stem;

  // The page's command for the first figure, run as printed (from kOut, where its video lands),
  // re-runs that very trial: its record is the run's.
  const std::string page = slurp(dir / "report.html");
  std::smatch m;
  // The command starts with the binary as it was run (an absolute path here: no gecco-bench on PATH).
  ASSERT_TRUE(std::regex_search(page, m, std::regex("<pre>([^<\\s]*gecco-bench) (trace --run [^<]*)</pre>"))) << page;
  EXPECT_EQ(m[1].str(), std::string(GECCO_BENCH_EXE));
  const std::string cmd = m[2].str();
  EXPECT_NE(cmd.find("--run " + dir.string() + " --terrain stepping_stones --policy velocity --seed "), std::string::npos)
      << cmd;
  const fs::path traced = kOut / "traced.out";
  ASSERT_EQ(shell("cd " + quote(kOut) + " && " + exe + " -q " + cmd + " > " + quote(traced) + " 2>&1"), 0) << slurp(traced);
  const json record = json::parse(slurp(traced).substr(0, slurp(traced).find('\n')));
  bool found = false;
  std::ifstream again(dir / "trials.jsonl");
  for (std::string line; std::getline(again, line);) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("seed") && j["seed"] == record["seed"] && j["trial"] == record["trial"]) {
      EXPECT_EQ(j, record);
      found = true;
    }
  }
  EXPECT_TRUE(found) << record;

  fs::remove(dir / "run.json");
  ASSERT_EQ(shell(exe + " report " + quote(dir) + " --gallery 2 > " + quote(out) + " 2>&1"), 2);
  EXPECT_NE(slurp(out).find("no file 'bench/html.yaml' (name it with --suite)"), std::string::npos) << slurp(out);
  // The suite file itself is not what ran (one policy, one terrain, one trial): refused by digest.
  ASSERT_EQ(shell(exe + " report " + quote(dir) + " --gallery 2 --suite " + quote(suite_) + " > " + quote(out) + " 2>&1"), 2);
  EXPECT_NE(slurp(out).find("or the run had overrides: name its suite with --suite"), std::string::npos) << slurp(out);
}

TEST_F(ReportHtml, GalleryVideosAreRenderedBesideTheSideViewsAndLinkedFromThePage) {
  const fs::path out = kOut / "with_videos";
  fs::remove_all(out);
  const std::string log = (kOut / "videos.out").string();
  ASSERT_EQ(shell(std::string("'") + GECCO_BENCH_EXE + "' -q report " + quote(run_dir_) + " --out " + quote(out) +
                  " --gallery 1 --gallery-videos --suite " + quote(suite_) + " > '" + log + "' 2>&1"),
            0)
      << slurp(log);
  const std::string html = slurp(out / "report.html");
  int videos = 0;
  for (const auto& e : fs::directory_iterator(out / "gallery"))
    if (e.path().extension() == ".mp4") {
      ++videos;
      EXPECT_GT(fs::file_size(e.path()), 1000u) << e.path();
      EXPECT_NE(html.find("href=\"gallery/" + e.path().filename().string() + "\""), std::string::npos) << e.path();
      EXPECT_TRUE(fs::exists(out / "gallery" / (e.path().stem().string() + ".png"))) << e.path();
    }
  EXPECT_EQ(videos, 3);  // the contact reference's time limit on each terrain, the velocity one's fall
}
