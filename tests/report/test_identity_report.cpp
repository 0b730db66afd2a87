// `report` of a run whose header predates policy identities: they are computed from the suite file
// only when its digest proves the policy files are the ones run, and marked as computed later.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/report/html.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/report.hpp"
#include "gecco/report/summary.hpp"
#include "report_fixture.hpp"

using namespace gecco;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = GECCO_SOURCE_DIR;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / "identity_report" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string sha256sum(const fs::path& f, const fs::path& dir) {
  const fs::path out = dir / "sum.txt";
  const int rc = std::system(("sha256sum '" + f.string() + "' > '" + out.string() + "'").c_str());
  return rc == 0 ? slurp(out).substr(0, 64) : "";
}

std::string suiteYaml(const std::string& policies) {
  return "name: idsuite\nseed: 3\nseeds: 1\ntrials: 9\nrobot: " + kSrc + "/robots/anymal_c/robot.yaml\n" +
         "terrains:\n  - flat\npolicies:\n" + policies;
}

// A run of `header` (no identities) with one successful trial per policy.
fs::path writeRun(const fs::path& dir, const eval::RunHeader& h) {
  fs::create_directories(dir);
  std::vector<eval::TrialResult> v;
  for (const auto& p : h.policies) {
    eval::TrialResult r;
    r.terrain = "flat";
    r.policy = p;
    r.key = TrialKey{3, "flat", 0, 0}.hash();
    r.success = true;
    r.outcome = eval::Outcome::Success;
    v.push_back(r);
  }
  eval::writeResultsFile(dir / eval::kTrialsFileName, h, v);
  return dir;
}

}  // namespace

TEST(ReportTimeIdentities, ComputedFromAMatchingSuiteAndMarkedAsSuch) {
  const fs::path d = fresh("match");
  const std::string contact = kSrc + "/policies/contact_ref.yaml";
  const std::string stairs = kSrc + "/policies/contact_ref_stairs.yaml";
  // The suite file lists contact_ref only; the run added contact_ref_stairs by name (--policy
  // contact_ref_stairs=policies/contact_ref_stairs.yaml) and ran 2 trials per seed (--trials 2).
  const fs::path suite = d / "idsuite.yaml";
  std::ofstream(suite) << suiteYaml("  contact_ref: " + contact + "\n");
  std::ofstream(d / "as_run.yaml") << suiteYaml("  contact_ref: " + contact + "\n  contact_ref_stairs: " + stairs + "\n");
  eval::Suite as_run = eval::loadSuite(d / "as_run.yaml");
  as_run.trials_per_seed = 2;
  eval::RunHeader h;
  h.suite_name = "idsuite";
  h.suite_digest = as_run.digest();
  h.revision = "old";
  h.terrains = {"flat"};
  h.policies = {"contact_ref", "contact_ref_stairs"};
  h.seeds = 1;
  h.trials = 2;
  const fs::path run = writeRun(d / "run", h);

  report::RunReportOptions o;
  o.suite_file = suite.string();
  const report::Summary s = report::writeRunReport(run, d / "out", o);
  ASSERT_EQ(s.identities.size(), 2u) << s.identities_note;
  EXPECT_EQ(s.identities[0].role, "contact_ref");
  EXPECT_EQ(s.identities[0].policy_file, "policies/contact_ref.yaml");
  EXPECT_EQ(s.identities[0].policy_sha256, sha256sum(contact, d));
  EXPECT_EQ(s.identities[1].policy_sha256, sha256sum(stairs, d));
  EXPECT_FALSE(s.identities[1].has_checkpoint);
  EXPECT_EQ(s.identities[0].recorded, policy::IdentitySource::Report);
  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("Computed at report time, not by the run"), std::string::npos) << md;
  EXPECT_NE(md.find("`" + sha256sum(stairs, d) + "`"), std::string::npos) << md;
  const std::string js = slurp(d / "out" / "summary.json");
  EXPECT_NE(js.find("\"recorded\": \"report\""), std::string::npos) << js;
  // ... and they survive reading the summary back (what compare and gate read).
  EXPECT_EQ(report::readSummaryJson(d / "out" / "summary.json").identities.size(), 2u);
  // The page says the same: a row per policy with its file's digest, and when it was computed.
  const std::string html = slurp(d / "out" / "report.html");
  for (const auto& [role, file] : {std::pair{std::string("contact_ref"), contact}, std::pair{std::string("contact_ref_stairs"), stairs}}) {
    const std::size_t row = html.find("<tr data-policy=\"" + role + "\">");
    ASSERT_NE(row, std::string::npos) << role << "\n" << html;
    const std::string tr = html.substr(row, html.find("</tr>", row) - row);
    EXPECT_NE(tr.find("<code>" + sha256sum(file, d) + "</code>"), std::string::npos) << tr;
    EXPECT_NE(tr.find("none (reference controller)"), std::string::npos) << tr;
  }
  EXPECT_NE(html.find("Computed at report time, not by the run"), std::string::npos);
}

TEST(ReportTimeIdentities, RefusedWhenThePolicyFilesNoLongerMatchTheRun) {
  const fs::path d = fresh("changed");
  const fs::path suite = d / "idsuite.yaml";
  std::ofstream(suite) << suiteYaml("  contact_ref: " + kSrc + "/policies/contact_ref.yaml\n");
  eval::RunHeader h;
  h.suite_name = "idsuite";
  h.suite_digest = "0123456789abcdef";  // what the run had: not what the files give now
  h.revision = "old";
  h.terrains = {"flat"};
  h.policies = {"contact_ref"};
  h.seeds = 1;
  h.trials = 9;
  const fs::path run = writeRun(d / "run", h);
  report::RunReportOptions o;
  o.suite_file = suite.string();
  const report::Summary s = report::writeRunReport(run, d / "out", o);
  EXPECT_TRUE(s.identities.empty());
  EXPECT_NE(s.identities_note.find("the run has 0123456789abcdef"), std::string::npos) << s.identities_note;
  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("Not recorded: the run's header predates policy identities, and they cannot be computed now"),
            std::string::npos)
      << md;
  const std::string html = slurp(d / "out" / "report.html");
  EXPECT_EQ(html.find("id=\"identity-table\""), std::string::npos);
  EXPECT_NE(html.find("Not recorded: the run&#39;s header predates policy identities, and they cannot be computed now"),
            std::string::npos);
}

// A checkpoint policy's row in report.html: path, size, digest, producer and the metadata keys, all
// escaped (metadata comes from whoever exported the network).
TEST(ReportHtmlIdentities, ACheckpointRowCarriesItsPathSizeDigestProducerAndEscapedMetadataKeys) {
  report::Summary s;
  s.suite_name = "ids";
  s.policies = {"mine"};
  policy::PolicyIdentity id;
  id.role = "mine";
  id.kind = "onnx";
  id.policy_file = "policies/mine.yaml";
  id.policy_sha256 = std::string(64, 'a');
  id.has_checkpoint = true;
  id.checkpoint = "${GECCO_SHARED_DIR}/checkpoints/x/policy.onnx";
  id.checkpoint_bytes = 163840;
  id.checkpoint_sha256 = std::string(64, 'b');
  id.producer = "pytorch";
  id.producer_version = "2.1.0";
  id.metadata = {{"run_path", "a/b"}, {"<script>", "x"}};
  s.identities = {id};
  const std::string html = report::reportHtml(s, {}, report::HtmlOptions{});
  const std::size_t row = html.find("<tr data-policy=\"mine\">");
  ASSERT_NE(row, std::string::npos) << html;
  const std::string tr = html.substr(row, html.find("</tr>", row) - row);
  EXPECT_NE(tr.find("<code>${GECCO_SHARED_DIR}/checkpoints/x/policy.onnx</code>"), std::string::npos) << tr;
  EXPECT_NE(tr.find(">163840<"), std::string::npos) << tr;
  EXPECT_NE(tr.find("<code>" + std::string(64, 'b') + "</code>"), std::string::npos) << tr;
  EXPECT_NE(tr.find("pytorch 2.1.0"), std::string::npos) << tr;
  EXPECT_NE(tr.find("run_path, &lt;script&gt;"), std::string::npos) << tr;
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_EQ(html.find("Computed at report time"), std::string::npos);
}

// The robot in report.md, report.html and summary.json: the run's own, or for a header from before
// robot identities the suite's (when its digest is the run's), else the name its simulator line gives.
TEST(ReportRobot, AnOldHeadersRobotIsComputedFromAMatchingSuiteOrNamedFromItsSimulatorLine) {
  const fs::path d = fresh("robot");
  const std::string contact = kSrc + "/policies/contact_ref.yaml";
  const fs::path suite = d / "idsuite.yaml";
  std::ofstream(suite) << suiteYaml("  contact_ref: " + contact + "\n");
  eval::RunHeader h;
  h.suite_name = "idsuite";
  h.suite_digest = eval::loadSuite(suite).digest();
  h.revision = "old";
  h.sim_params = "dt=0.005 decimation=4 robot=anymal_c (robot.yaml) foot_contact=sphere";
  h.terrains = {"flat"};
  h.policies = {"contact_ref"};
  h.seeds = 1;
  h.trials = 9;
  report::RunReportOptions o;
  o.suite_file = suite.string();
  const report::Summary s = report::writeRunReport(writeRun(d / "run", h), d / "out", o);
  EXPECT_EQ(s.robot.name, "anymal_c");
  EXPECT_EQ(s.robot.recorded, eval::RobotSource::Report);
  EXPECT_EQ(s.robot.robot_yaml_sha256, sha256sum(kSrc + "/robots/anymal_c/robot.yaml", d));
  EXPECT_EQ(s.robot.urdf_sha256, sha256sum(kSrc + "/robots/anymal_c/anymal_c.urdf", d));
  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("- robot: anymal_c, 52.135 kg \\| robots/anymal_c/robot.yaml sha256 " + s.robot.robot_yaml_sha256),
            std::string::npos)
      << md;
  EXPECT_NE(slurp(d / "out" / "report.html").find("<li>robot: anymal_c, 52.135 kg | robots/anymal_c/robot.yaml"),
            std::string::npos);
  const report::Summary back = report::readSummaryJson(d / "out" / "summary.json");
  EXPECT_EQ(back.robot.urdf_sha256, s.robot.urdf_sha256);
  EXPECT_EQ(back.robot.recorded, eval::RobotSource::Report);

  // The suite no longer has the run's digest: only the name, and why.
  h.suite_digest = "0123456789abcdef";
  const report::Summary old = report::writeRunReport(writeRun(d / "run_old", h), d / "out_old", o);
  EXPECT_EQ(old.robot.name, "anymal_c");
  EXPECT_FALSE(old.robot.known());
  EXPECT_NE(slurp(d / "out_old" / "report.md")
                .find("- robot: anymal_c (robot.yaml and URDF digests unknown: the run's header predates robot identities"),
            std::string::npos);
  EXPECT_EQ(report::readSummaryJson(d / "out_old" / "summary.json").robot.recorded, eval::RobotSource::SimParams);
}

TEST(ReportRobot, TheGateNotesTwoRobotsAndNotOneRobotRecordedTwoWays) {
  report::Summary a = report::summarize(test::fixtureHeader(), test::fixtureTrials());
  report::Summary b = a;
  a.robot = eval::robotFromSimParams("decimation=4 robot=anymal_c (robot.yaml)", "old");
  ASSERT_EQ(a.robot.name, "anymal_c");
  b.robot.name = "anymal_c";
  b.robot.robot_yaml_sha256 = std::string(64, 'a');
  b.robot.urdf_sha256 = std::string(64, 'b');
  auto robotNotes = [](const report::GateResult& r) {
    int n = 0;
    for (const auto& note : r.notes) n += note.find("The runs differ in their robot (reference `anymal_c") != std::string::npos;
    return n;
  };
  EXPECT_EQ(robotNotes(report::compareSummaries(a, b, {})), 0);  // an old reference: the same name
  b.robot.name = "go2";
  EXPECT_EQ(robotNotes(report::compareSummaries(a, b, {})), 1);
}
