// Policy and robot identities in results headers: written, read, old headers still read, and a resume
// or merge of other bytes refused naming both identities. No ../shared needed (project files only).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <utility>

#include <unistd.h>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/eval/identity.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_merge.hpp"
#include "gecco/eval/results_writer.hpp"
#include "gecco/eval/robot_identity.hpp"
#include "gecco/eval/suite.hpp"
#include "test_files.hpp"
#include "support/errors.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(GECCO_TEST_OUTPUT_DIR) / "identities" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

policy::PolicyIdentity onnxId(const std::string& role, const std::string& ckpt_sha) {
  policy::PolicyIdentity id;
  id.role = role;
  id.kind = "onnx";
  id.policy_file = "policies/" + role + ".yaml";
  id.policy_sha256 = std::string(64, 'a');
  id.has_checkpoint = true;
  id.checkpoint = "${GECCO_SHARED_DIR}/checkpoints/" + role + "/policy.onnx";
  id.checkpoint_bytes = 164513;
  id.checkpoint_sha256 = ckpt_sha;
  id.producer = "pytorch";
  id.producer_version = "1.13.0";
  id.metadata = {{"joint_names", "LF_HAA,LH_HAA"}, {"action_scale", "0.5"}};
  return id;
}

policy::PolicyIdentity refId(const std::string& role) {
  policy::PolicyIdentity id;
  id.role = role;
  id.kind = "contact_trot";
  id.policy_file = "policies/" + role + ".yaml";
  id.policy_sha256 = std::string(64, 'b');
  return id;
}

RunHeader header() {
  RunHeader h;
  h.suite_name = "unit";
  h.suite_digest = "digest-A";
  h.revision = "rev-1";
  h.sim_params = "dt=0.005";
  h.terrains = {"flat"};
  h.policies = {"learned", "contact_ref"};
  h.seeds = 1;
  h.trials = 2;
  h.identities = {onnxId("learned", std::string(64, 'c')), refId("contact_ref")};
  return h;
}

TrialResult trial(const std::string& policy, std::uint32_t t) {
  TrialResult r;
  r.terrain = "flat";
  r.policy = policy;
  r.trial_index = t;
  r.key = TrialKey{7, "flat", 0, t}.hash();
  r.success = true;
  r.outcome = Outcome::Success;
  return r;
}

}  // namespace

TEST(PolicyIdentity, RoundTripsThroughTheResultsHeader) {
  const fs::path d = fresh("roundtrip");
  const RunHeader h = header();
  { ResultsWriter w(d, h, false); }
  const RunHeader back = readResults(d).header;
  ASSERT_EQ(back.identities.size(), 2u);
  const auto& a = back.identities[0];
  EXPECT_EQ(a.role, "learned");
  EXPECT_TRUE(a.has_checkpoint);
  EXPECT_EQ(a.checkpoint, "${GECCO_SHARED_DIR}/checkpoints/learned/policy.onnx");
  EXPECT_EQ(a.checkpoint_bytes, 164513u);
  EXPECT_EQ(a.checkpoint_sha256, std::string(64, 'c'));
  EXPECT_EQ(a.producer, "pytorch");
  EXPECT_EQ(a.producer_version, "1.13.0");
  ASSERT_EQ(a.metadata.size(), 2u);
  EXPECT_EQ(a.metadata[0].first, "joint_names");  // file order kept
  EXPECT_EQ(a.recorded, gecco::policy::IdentitySource::Run);
  const auto& b = back.identities[1];
  EXPECT_FALSE(b.has_checkpoint);
  EXPECT_EQ(b.kind, "contact_trot");
  EXPECT_NE(b.line().find("no checkpoint (reference controller)"), std::string::npos) << b.line();
  // The header line holds the reference controller's checkpoint as null, as the format says.
  const std::string first_line = test::readFile(d / kTrialsFileName);
  EXPECT_NE(first_line.find("\"checkpoint\":null"), std::string::npos) << first_line;
}

TEST(PolicyIdentity, AHeaderWithoutIdentitiesReadsAndResumesAsBefore) {
  const fs::path d = fresh("old");
  RunHeader old = header();
  old.identities.clear();
  { ResultsWriter w(d, old, false); }
  EXPECT_EQ(test::readFile(d / kTrialsFileName).find("identities"), std::string::npos);
  EXPECT_TRUE(readResults(d).header.identities.empty());
  ResultsWriter w(d, header(), true);  // a binary that records identities continues it
  w.append(trial("learned", 0));
  w.close();
  EXPECT_EQ(readResults(d).trials.size(), 1u);
}

TEST(PolicyIdentity, ResumeWithAnotherCheckpointIsRefusedNamingBoth) {
  const fs::path d = fresh("resume");
  { ResultsWriter w(d, header(), false); }
  RunHeader now = header();
  now.identities[0].checkpoint_sha256 = std::string(64, 'd');
  const std::string msg = test::errorOf([&] { ResultsWriter w(d, now, true); });
  EXPECT_NE(msg.find("sha256 " + std::string(64, 'c')), std::string::npos) << msg;
  EXPECT_NE(msg.find("sha256 " + std::string(64, 'd')), std::string::npos) << msg;
  EXPECT_NE(msg.find("new output folder"), std::string::npos) << msg;
  // The same bytes found under another path (another checkout) resume.
  RunHeader moved = header();
  moved.identities[0].checkpoint = "/elsewhere/policy.onnx";
  ResultsWriter w(d, moved, true);
}

TEST(PolicyIdentity, MergeOfPartsWithOtherPolicyFilesIsRefused) {
  RunHeader h = header();
  h.shard = {0, 2};
  const fs::path p0 = fresh("m0"), p1 = fresh("m1");
  writeResultsFile(p0 / kTrialsFileName, h, {trial("learned", 0), trial("contact_ref", 0)});
  h.shard = {1, 2};
  h.identities[1].policy_sha256 = std::string(64, 'e');
  writeResultsFile(p1 / kTrialsFileName, h, {trial("learned", 1), trial("contact_ref", 1)});
  const std::string msg = test::errorOf([&] { merge({p0, p1}, fresh("m_out")); });
  EXPECT_NE(msg.find("different policy identity"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string(64, 'b')), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string(64, 'e')), std::string::npos) << msg;
}

TEST(PolicyIdentity, HeaderWithAnIdentityOfAnotherPolicyIsRefusedNamingTheKey) {
  const fs::path d = fresh("badrole");
  RunHeader h = header();
  std::swap(h.identities[0], h.identities[1]);
  writeResultsFile(d / kTrialsFileName, h, {});
  const std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find("trials.jsonl:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("identities"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'contact_ref'"), std::string::npos) << msg;
}

TEST(PolicyIdentity, IdentifyHashesThePolicyFileAsSha256sumDoes) {
  // A reference controller's policy file copied with known bytes: its digest is a literal
  // (sha256sum of this exact text), its path absolute (outside the project).
  const fs::path dir = fs::temp_directory_path() / ("gecco_identify_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string text = fmt::format("name: contact_ref\nkind: contact_ref\nlayout: {}/policies/layouts/gecco_actor_77.yaml\n"
                                       "command: contact_plan\n",
                                       GECCO_SOURCE_DIR);
  const fs::path f = test::writeFile(dir, "p.yaml", text);
  const policy::PolicyIdentity id = policy::identify("contact_ref", policy::loadPolicySpec(f));
  ASSERT_EQ(test::shell("sha256sum '" + f.string() + "' > '" + (dir / "sum.txt").string() + "'"), 0);
  EXPECT_EQ(id.policy_sha256, test::readFile(dir / "sum.txt").substr(0, 64));
  EXPECT_FALSE(id.has_checkpoint);
  EXPECT_EQ(id.policy_file, fs::weakly_canonical(f).generic_string());
}

// ---- the robot ------------------------------------------------------------------------------------
namespace {

RobotIdentity go2Identity() {
  RobotIdentity r;
  r.name = "go2";
  r.mass_kg = 16.087;
  r.robot_yaml = "robots/go2/robot.yaml";
  r.robot_yaml_sha256 = std::string(64, '1');
  r.urdf = "robots/go2/go2.urdf";
  r.urdf_sha256 = std::string(64, '2');
  return r;
}

}  // namespace

TEST(RobotIdentity, RoundTripsThroughTheResultsHeaderAndAnOldHeaderReadsWithoutOne) {
  const fs::path d = fresh("robot_roundtrip");
  RunHeader h = header();
  h.robot = go2Identity();
  { ResultsWriter w(d, h, false); }
  const RunHeader back = readResults(d).header;
  EXPECT_EQ(back.robot.name, "go2");
  EXPECT_EQ(back.robot.mass_kg, 16.087);
  EXPECT_EQ(back.robot.robot_yaml, "robots/go2/robot.yaml");
  EXPECT_EQ(back.robot.robot_yaml_sha256, std::string(64, '1'));
  EXPECT_EQ(back.robot.urdf_sha256, std::string(64, '2'));
  EXPECT_EQ(back.robot.recorded, RobotSource::Run);
  // A header from before robot identities: no key written, read as an unknown robot, and resumed by
  // a binary that records one (the file keeps its header).
  const fs::path o = fresh("robot_old");
  { ResultsWriter w(o, header(), false); }
  EXPECT_EQ(test::readFile(o / kTrialsFileName).find("\"robot\""), std::string::npos);
  EXPECT_TRUE(readResults(o).header.robot.name.empty());
  ResultsWriter w(o, h, true);
  w.append(trial("learned", 0));
}

TEST(RobotIdentity, AHeaderWithAnIncompleteRobotIsRefusedNamingTheKey) {
  const fs::path d = fresh("robot_bad");
  RunHeader h = header();
  h.robot = go2Identity();
  writeResultsFile(d / kTrialsFileName, h, {});
  std::string text = test::readFile(d / kTrialsFileName);
  const std::string from = ",\"urdf_sha256\":\"" + std::string(64, '2') + "\"";
  ASSERT_NE(text.find(from), std::string::npos) << text;
  text.replace(text.find(from), from.size(), "");
  test::writeFile(d, kTrialsFileName, text);
  const std::string msg = test::errorOf([&] { readResults(d); });
  EXPECT_NE(msg.find("trials.jsonl:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("robot.urdf_sha256"), std::string::npos) << msg;
}

// Who computed a robot's identity is data (RobotSource), written as the words committed results
// carry; any other word is refused naming the key.
TEST(RobotIdentity, WhoComputedItIsWrittenAsRunReportOrSimParamsAndAnyOtherWordIsRefused) {
  RobotIdentity id = go2Identity();
  for (const auto& [source, word] : {std::pair{RobotSource::Run, "run"}, std::pair{RobotSource::Report, "report"},
                                     std::pair{RobotSource::SimParams, "sim_params"}}) {
    id.recorded = source;
    const std::string text = robotIdentityToJson(id);
    EXPECT_NE(text.find(std::string("\"recorded\":\"") + word + "\""), std::string::npos) << text;
    EXPECT_EQ(robotIdentityFromJson(JsonValue::parse(text, "robot.json")).recorded, source) << word;
  }
  std::string later = robotIdentityToJson(id);
  later.replace(later.find("\"sim_params\""), 12, "\"later\"");
  const std::string msg = test::errorOf([&] { robotIdentityFromJson(JsonValue::parse(later, "robot.json")); });
  EXPECT_NE(msg.find("robot.json:1: key 'recorded': expected \"run\", \"report\" or \"sim_params\", got 'later'"),
            std::string::npos)
      << msg;
}

TEST(RobotIdentity, IdentifyHashesBothFilesAsSha256sumDoesAndWeighsTheUrdf) {
  const robot::Robot go2 = robot::loadRobot(fs::path(GECCO_SOURCE_DIR) / "robots/go2/robot.yaml");
  const RobotIdentity id = identifyRobot(go2);
  const fs::path dir = fresh("robot_sum");
  auto sum = [&](const std::string& rel) {
    const fs::path out = dir / "sum.txt";
    EXPECT_EQ(test::shell("sha256sum '" + std::string(GECCO_SOURCE_DIR) + "/" + rel + "' > '" + out.string() + "'"), 0);
    return test::readFile(out).substr(0, 64);
  };
  EXPECT_EQ(id.name, "go2");
  EXPECT_EQ(id.robot_yaml, "robots/go2/robot.yaml");
  EXPECT_EQ(id.robot_yaml_sha256, sum("robots/go2/robot.yaml"));
  EXPECT_EQ(id.urdf, "robots/go2/go2.urdf");
  EXPECT_EQ(id.urdf_sha256, sum("robots/go2/go2.urdf"));
  EXPECT_NEAR(id.mass_kg, 16.087, 1e-9);  // Unitree's description: inertial masses summing to 16.087 kg
}

TEST(RobotIdentity, AnOldHeadersRobotIsTheNameItsSimulatorLineGives) {
  const RobotIdentity r = robotFromSimParams(
      "bullet 324 double; dt=0.005 no joint motors decimation=4 robot=anymal_c (robot.yaml) foot_contact=sphere | "
      "contact_ref: actuator=pd kp=150",
      "old");
  EXPECT_EQ(r.name, "anymal_c");
  EXPECT_EQ(r.recorded, RobotSource::SimParams);
  EXPECT_FALSE(r.known());
  EXPECT_EQ(r.note, "old");
  EXPECT_TRUE(robotFromSimParams("dt=0.005", "old").name.empty());
}

// Who computed an identity is data (policy::IdentitySource); its text in headers and summaries is
// "run" or "report", as committed results carry it, and any other word is refused naming the key.
TEST(PolicyIdentity, WhoComputedAnIdentityIsWrittenAsRunOrReportAndAnyOtherWordIsRefused) {
  policy::PolicyIdentity id;
  id.role = "p";
  id.kind = "onnx";
  id.policy_file = "policies/p.yaml";
  id.policy_sha256 = std::string(64, 'a');
  id.has_checkpoint = true;
  id.checkpoint = "${GECCO_SHARED_DIR}/p.onnx";
  id.checkpoint_sha256 = std::string(64, 'b');
  id.recorded = policy::IdentitySource::Report;
  const std::string text = policy::identitiesToJson({id});
  EXPECT_NE(text.find("\"recorded\":\"report\""), std::string::npos) << text;
  EXPECT_EQ(policy::identitiesFromJson(JsonValue::parse(text, "ids.json"))[0].recorded, policy::IdentitySource::Report);
  EXPECT_NE(id.line().find(" | computed at report time"), std::string::npos) << id.line();
  id.recorded = policy::IdentitySource::Run;
  EXPECT_EQ(id.line().find("computed at"), std::string::npos) << id.line();
  std::string later = text;
  later.replace(later.find("\"report\""), 8, "\"later\"");
  try {
    policy::identitiesFromJson(JsonValue::parse(later, "ids.json"));
    ADD_FAILURE() << "accepted recorded: later";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ids.json:1: key '[0].recorded': expected \"run\" or \"report\", got 'later'"),
              std::string::npos)
        << e.what();
  }
}
