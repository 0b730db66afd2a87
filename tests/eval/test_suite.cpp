#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "gecco/core/error.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/terrain/terrain.hpp"
#include "support/errors.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {
fs::path writeSuite(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "suites";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string policyFile() {
  const fs::path p = fs::path(GECCO_TEST_OUTPUT_DIR) / "suites" / "dummy_policy.yaml";
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "kind: onnx\n";
  return p.string();
}

std::string expectConfigError(const fs::path& p) {
  try {
    loadSuite(p);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p.string());
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for " << p;
  return "";
}
}  // namespace

TEST(Suite, ReadsCountsTerrainsAndPolicies) {
  const auto p = writeSuite("ok.yaml", "name: t\nseed: 7\nseeds: 2\ntrials: 3\nterrains: [flat, stairs_up]\n"
                                       "policies:\n  a: " + policyFile() + "\nplanner:\n  step_length_min: 0.16\n");
  const Suite s = loadSuite(p);
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.num_seeds, 2);
  EXPECT_EQ(s.trials_per_seed, 3);
  ASSERT_EQ(s.terrains.size(), 2u);
  EXPECT_EQ(s.terrains[1].name, "stairs_up");
  ASSERT_EQ(s.policies.size(), 1u);
  EXPECT_DOUBLE_EQ(s.planner.step_length_min, 0.16);
  EXPECT_EQ(enumerateTrials(s).size(), 2u * 1u * 2u * 3u);
}

TEST(Suite, UnknownTerrainIsAnErrorNamingIt) {
  const auto p = writeSuite("bad_terrain.yaml", "name: t\nterrains: [flat, stairs_sideways]\npolicies:\n  a: " + policyFile() + "\n");
  const std::string msg = expectConfigError(p);
  EXPECT_NE(msg.find("stairs_sideways"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":2:"), std::string::npos) << msg;
}

TEST(Suite, UnknownPolicyFileIsAnError) {
  const auto p = writeSuite("bad_policy.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: no_such_policy.yaml\n");
  const std::string msg = expectConfigError(p);
  EXPECT_NE(msg.find("no_such_policy.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("policies.a"), std::string::npos) << msg;
}

TEST(Suite, UnknownKeyAndBadRangeAreErrors) {
  const std::string pol = policyFile();
  EXPECT_NE(expectConfigError(writeSuite("k.yaml", "name: t\ntrails: 3\nterrains: [flat]\npolicies:\n  a: " + pol + "\n"))
                .find("trails"),
            std::string::npos);
  EXPECT_NE(expectConfigError(writeSuite("r.yaml", "name: t\ntrials: 0\nterrains: [flat]\npolicies:\n  a: " + pol + "\n"))
                .find("trials"),
            std::string::npos);
  EXPECT_NE(expectConfigError(writeSuite("g.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol +
                                                       "\nplanner:\n  gait: moonwalk\n"))
                .find("planner.gait"),
            std::string::npos);
}

TEST(Suite, DigestChangesWithWhatChangesResultsOnly) {
  const std::string pol = policyFile();
  const Suite a = loadSuite(writeSuite("d1.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\nbatch_size: 4\n"));
  const Suite b = loadSuite(writeSuite("d2.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\nbatch_size: 32\n"));
  const Suite c = loadSuite(writeSuite("d3.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\ntrials: 9\n"));
  EXPECT_EQ(a.digest(), b.digest());  // batch size never changes results
  EXPECT_NE(a.digest(), c.digest());
}

TEST(Suite, PlannerStanceLengthIsReadRangeCheckedAndChangesTheDigest) {
  const std::string pol = policyFile();
  const std::string head = "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\nplanner:\n";
  const Suite def = loadSuite(writeSuite("sl0.yaml", head + "  gait: trot\n"));
  const Suite other = loadSuite(writeSuite("sl1.yaml", head + "  gait: trot\n  stance_length: 0.7\n"));
  EXPECT_DOUBLE_EQ(def.planner.stance_length, plan::EvaluationPlannerParams{}.stance_length);
  EXPECT_DOUBLE_EQ(other.planner.stance_length, 0.7);
  EXPECT_NE(def.digest(), other.digest());
  EXPECT_NE(expectConfigError(writeSuite("sl2.yaml", head + "  stance_length: 0.0\n")).find("planner.stance_length"),
            std::string::npos);
}

TEST(Suite, PlannerSizesComeFromTheRobotUnderTheSuitesKeys) {
  const std::string pol = policyFile();
  const std::string go2 = std::string(GECCO_SOURCE_DIR) + "/robots/go2/robot.yaml";
  const std::string body = "terrains: [flat]\npolicies:\n  a: " + pol + "\n";
  // Without planner: keys, the Go2's robot.yaml values and rules (0.104-0.139 m steps, 0.139 m wide,
  // its default pose's 0.4486 m stance, nominal_base_height 0.319, feet of radius 0.022).
  const Suite g = loadSuite(writeSuite("go2_plain.yaml", "name: t\nrobot: " + go2 + "\n" + body));
  EXPECT_EQ(g.planner.step_length_min, 0.104);
  EXPECT_EQ(g.planner.step_length_max, 0.139);
  EXPECT_EQ(g.planner.stance_width, 0.139);
  EXPECT_NEAR(g.planner.stance_length, 0.4486, 1e-4);
  EXPECT_EQ(g.planner.base_height, 0.319);
  EXPECT_EQ(g.planner.contact_height, 0.022);
  // A suite key wins over the robot's value; the others stay the robot's.
  const Suite w = loadSuite(writeSuite("go2_wide.yaml", "name: t\nrobot: " + go2 + "\n" + body +
                                                            "planner:\n  gait: trot\n  stance_width: 0.2\n"));
  EXPECT_EQ(w.planner.stance_width, 0.2);
  EXPECT_EQ(w.planner.step_length_min, 0.104);
  EXPECT_NE(g.digest(), w.digest());
  // The suite's step_length_max is bounded below by the robot's step_length_min.
  EXPECT_NE(expectConfigError(writeSuite("go2_short.yaml", "name: t\nrobot: " + go2 + "\n" + body +
                                                               "planner:\n  step_length_max: 0.1\n"))
                .find("planner.step_length_max"),
            std::string::npos);
  // --robot replaces the robot's values, never the suite's keys.
  Suite a = loadSuite(writeSuite("anymal_wide.yaml", "name: t\n" + body + "planner:\n  stance_width: 0.25\n"));
  EXPECT_EQ(a.planner.step_length_min, 0.15);
  SuiteOverrides o;
  o.robot = go2;
  applyOverrides(a, o);
  EXPECT_EQ(a.planner.stance_width, 0.25);
  EXPECT_EQ(a.planner.step_length_min, 0.104);
  EXPECT_EQ(a.planner.step_length_max, 0.139);
  EXPECT_EQ(a.planner.base_height, 0.319);
  EXPECT_EQ(a.planner.contact_height, 0.022);
  // A suite step_length_min above the new robot's step_length_max is refused naming --robot.
  Suite b = loadSuite(writeSuite("anymal_long.yaml", "name: t\n" + body + "planner:\n  step_length_min: 0.18\n"));
  try {
    applyOverrides(b, o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--robot"), std::string::npos) << e.what();
  }
}

TEST(Suite, TheGo2SuitesAreThePapersScaledByTheLegLengthRatio) {
  // k by hand from the two URDFs: thigh + shank in the sagittal plane (docs/go2.md).
  const double k = (0.213 + std::hypot(0.002, 0.213)) / (0.285 + std::hypot(0.08795, 0.33797 - 0.0225));
  auto scaled = [&](double go2, double anymal, const char* what) {
    EXPECT_NEAR(go2, anymal * k, 0.0005 + 1e-12) << what << ": " << go2 << " against " << anymal << " x " << k;
  };
  const fs::path src(GECCO_SOURCE_DIR);
  const Suite paper = loadSuite(src / "bench/paper.yaml");
  const Suite go2 = loadSuite(src / "bench/go2_paper.yaml");
  EXPECT_EQ(go2.robot.filename(), "robot.yaml");
  EXPECT_EQ(go2.robot.parent_path().filename(), "go2");
  ASSERT_EQ(go2.terrains.size(), paper.terrains.size());
  for (std::size_t i = 0; i < go2.terrains.size(); ++i) {
    SCOPED_TRACE(go2.terrains[i].name);
    EXPECT_EQ(go2.terrains[i].name, paper.terrains[i].name);  // the tables line up row by row
    const terrain::TerrainSpec a = terrain::loadTerrainSpec(paper.terrains[i].spec);
    const terrain::TerrainSpec g = terrain::loadTerrainSpec(go2.terrains[i].spec);
    ASSERT_EQ(g.generator, a.generator);
    EXPECT_EQ(g.course.goal_distance, a.course.goal_distance);
    switch (g.generator) {
      case terrain::Generator::Flat:
      case terrain::Generator::Slope:
        // Angles are kept: the shipped file itself.
        EXPECT_EQ(fs::weakly_canonical(go2.terrains[i].spec), fs::weakly_canonical(paper.terrains[i].spec));
        break;
      case terrain::Generator::Stairs:
        EXPECT_EQ(g.stairs.direction, a.stairs.direction);
        scaled(g.stairs.tread, a.stairs.tread, "tread");
        scaled(g.stairs.riser, a.stairs.riser, "riser");
        break;
      case terrain::Generator::SteppingStones:
        scaled(g.stones.stone_length, a.stones.stone_length, "stone_length");
        scaled(g.stones.stone_width, a.stones.stone_width, "stone_width");
        scaled(g.stones.gap, a.stones.gap, "gap");
        scaled(g.stones.gap_y, a.stones.gap_y, "gap_y");
        EXPECT_EQ(g.stones.columns, a.stones.columns);
        scaled(g.stones.height_range, a.stones.height_range, "height_range");
        scaled(g.stones.jitter, a.stones.jitter, "jitter");
        break;
      case terrain::Generator::Beam:
        scaled(g.beam.width, a.beam.width, "beam width");
        EXPECT_EQ(g.beam.height, a.beam.height);
        break;
      case terrain::Generator::Rough:
        scaled(g.rough.spacing, a.rough.spacing, "rough spacing");
        scaled(g.rough.noise_min, a.rough.noise_min, "noise_min");
        scaled(g.rough.noise_max, a.rough.noise_max, "noise_max");
        scaled(g.rough.noise_step, a.rough.noise_step, "noise_step");
        EXPECT_EQ(g.rough.border_samples, a.rough.border_samples);
        break;
      default:
        ADD_FAILURE() << "a generator the paper's suite does not use";
    }
  }
  // The planner: the robot's gait sizes, the paper's lengths x k; the rest the paper's.
  scaled(go2.planner.step_length_min, paper.planner.step_length_min, "step_length_min");
  scaled(go2.planner.step_length_max, paper.planner.step_length_max, "step_length_max");
  scaled(go2.planner.stance_width, paper.planner.stance_width, "stance_width");
  scaled(go2.planner.edge_margin, paper.planner.edge_margin, "edge_margin");
  scaled(go2.planner.radius, paper.planner.radius, "radius");
  scaled(go2.start_xy_jitter, paper.start_xy_jitter, "start_xy_jitter");
  EXPECT_EQ(go2.planner.gait, paper.planner.gait);
  EXPECT_EQ(go2.planner.duration, paper.planner.duration);
  EXPECT_EQ(go2.planner.initial_duration, paper.planner.initial_duration);
  EXPECT_EQ(go2.command.speed, paper.command.speed);
  EXPECT_EQ(go2.success_distance, paper.success_distance);
  EXPECT_EQ(go2.time_limit, paper.time_limit);
  EXPECT_EQ(go2.stall_time, paper.stall_time);
  EXPECT_EQ(go2.start_yaw_jitter, paper.start_yaw_jitter);
  EXPECT_EQ(go2.num_seeds, paper.num_seeds);
  EXPECT_EQ(go2.trials_per_seed, paper.trials_per_seed);
  // The validation suite: its terrains are the go2_paper ones of the same names.
  const Suite val = loadSuite(src / "bench/go2_validation.yaml");
  EXPECT_EQ(val.robot, go2.robot);
  for (const auto& t : val.terrains) {
    const auto it = std::find_if(go2.terrains.begin(), go2.terrains.end(), [&](const SuiteTerrain& x) { return x.name == t.name; });
    ASSERT_NE(it, go2.terrains.end()) << t.name;
    EXPECT_EQ(fs::weakly_canonical(it->spec), fs::weakly_canonical(t.spec)) << t.name;
  }
  scaled(val.start_xy_jitter, loadSuite(src / "bench/validation.yaml").start_xy_jitter, "validation start_xy_jitter");
}

TEST(Suite, CommandLineOverrides) {
  const std::string pol = policyFile();
  Suite s = loadSuite(writeSuite("o.yaml", "name: t\nterrains: [flat, stairs_up]\npolicies:\n  a: " + pol + "\n  b: " + pol + "\n"));
  SuiteOverrides o;
  o.only = {"b"};
  o.terrains = {"narrow_beam"};
  o.trials_per_seed = 2;
  o.num_seeds = 1;
  applyOverrides(s, o);
  ASSERT_EQ(s.policies.size(), 1u);
  EXPECT_EQ(s.policies[0].name, "b");
  ASSERT_EQ(s.terrains.size(), 1u);
  EXPECT_EQ(s.terrains[0].name, "narrow_beam");
  EXPECT_EQ(enumerateTrials(s).size(), 2u);
  SuiteOverrides bad;
  bad.only = {"zzz"};
  EXPECT_THROW(applyOverrides(s, bad), Error);
  SuiteOverrides bad_t;
  bad_t.terrains = {"lava"};
  EXPECT_THROW(applyOverrides(s, bad_t), Error);
}

// --policy NAME=FILE adds one policy or replaces one in place; the others stay. --only filters last.
TEST(Suite, PolicyOverrideAddsOrReplacesOneAndKeepsTheOthers) {
  const std::string pol = policyFile();
  const fs::path other = fs::path(GECCO_SOURCE_DIR) / "policies" / "contact_ref.yaml";
  const Suite base = loadSuite(writeSuite("add.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\n  b: " + pol + "\n"));
  Suite s = base;
  SuiteOverrides o;
  o.policies = {"c=" + other.string(), "a=" + other.string()};
  applyOverrides(s, o);
  ASSERT_EQ(s.policies.size(), 3u);
  EXPECT_EQ(s.policies[0].name, "a");
  EXPECT_EQ(s.policies[0].file, other);
  EXPECT_EQ(s.policies[1].name, "b");
  EXPECT_EQ(s.policies[1].file, base.policies[1].file);
  EXPECT_EQ(s.policies[2].name, "c");
  Suite only = base;
  SuiteOverrides oo;
  oo.policies = {"c=" + other.string()};
  oo.only = {"c", "a"};
  applyOverrides(only, oo);
  ASSERT_EQ(only.policies.size(), 2u);
  EXPECT_EQ(only.policies[0].name, "a");
  EXPECT_EQ(only.policies[1].name, "c");
  auto message = [&](const SuiteOverrides& bad) {
    Suite copy = base;
    try {
      applyOverrides(copy, bad);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SuiteOverrides bare;
  bare.policies = {"a"};
  EXPECT_NE(message(bare).find("use --only a"), std::string::npos) << message(bare);
  SuiteOverrides typo;
  typo.only = {"bb"};
  EXPECT_NE(message(typo).find("did you mean 'b'?"), std::string::npos) << message(typo);
  SuiteOverrides zero;
  zero.trials_per_seed = 0;
  EXPECT_NE(message(zero).find("--trials 0"), std::string::npos) << message(zero);
  SuiteOverrides negative;
  negative.num_seeds = -1;
  EXPECT_NE(message(negative).find("--seeds -1"), std::string::npos) << message(negative);
  SuiteOverrides no_time;
  no_time.time_limit = 0.0;
  EXPECT_NE(message(no_time).find("--time-limit 0"), std::string::npos) << message(no_time);
}

// --checkpoint keeps the policy file and enters the digest; a run without one keeps its digest.
TEST(Suite, CheckpointOverrideEntersTheDigestOnlyWhenGiven) {
  const std::string pol = policyFile();
  const Suite base = loadSuite(writeSuite("ck.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\n"));
  const fs::path ck = fs::path(GECCO_TEST_OUTPUT_DIR) / "suites" / "ck.onnx";
  std::ofstream(ck) << "bytes";
  Suite s = base;
  SuiteOverrides o;
  o.checkpoints = {"a=" + ck.string()};
  applyOverrides(s, o);
  EXPECT_EQ(s.policies[0].file, base.policies[0].file);
  EXPECT_EQ(s.policies[0].checkpoint, ck);
  EXPECT_NE(s.digest(), base.digest());
  EXPECT_EQ(base.canonicalText().find("checkpoint"), std::string::npos);
  Suite missing = base;
  SuiteOverrides m;
  m.checkpoints = {"a=" + (ck.parent_path() / "nowhere.onnx").string()};
  EXPECT_THROW(applyOverrides(missing, m), Error);
}

// Another robot file (the same robot with foot_contact: link, say) is another suite: its trials
// keep their keys, but the digest changes, so a run is never resumed or merged across the two.
TEST(Suite, ARobotOverrideReplacesTheRobotFileAndChangesTheDigest) {
  const std::string pol = policyFile();
  Suite s = loadSuite(writeSuite("rob.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\n"));
  const std::string before = s.digest();
  const auto keys_before = enumerateTrials(s);
  const fs::path copy = fs::path(GECCO_TEST_OUTPUT_DIR) / "suites" / "robot_copy.yaml";
  std::string text;
  {
    std::ifstream in(s.robot);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text = std::regex_replace(text, std::regex("urdf: anymal_c.urdf"), "urdf: " + (fs::absolute(s.robot).parent_path() / "anymal_c.urdf").string());
  {
    std::ofstream out(copy);
    out << text << "foot_contact: link\n";
  }
  SuiteOverrides o;
  o.robot = copy.string();
  applyOverrides(s, o);
  EXPECT_EQ(s.robot, copy);
  EXPECT_NE(s.digest(), before);
  const auto keys_after = enumerateTrials(s);
  ASSERT_EQ(keys_after.size(), keys_before.size());
  for (std::size_t i = 0; i < keys_after.size(); ++i) EXPECT_EQ(keys_after[i].key.hash(), keys_before[i].key.hash());
  SuiteOverrides missing;
  missing.robot = "robots/no_such_robot.yaml";
  try {
    applyOverrides(s, missing);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--robot robots/no_such_robot.yaml"), std::string::npos) << e.what();
  }
}

// The riser sweep is the paper suite on other staircases: same planner, terminations, robot and
// policies (a difference there would make its 0.20 m rows disagree with the paper run's), and its
// flights climb and descend 0.05, 0.10, 0.15 and 0.20 m per tread.
TEST(Suite, StairsSweepIsThePaperSuiteOnARiserLadder) {
  const fs::path src(GECCO_SOURCE_DIR);
  const Suite paper = loadSuite(src / "bench/paper.yaml");
  const Suite sweep = loadSuite(src / "bench/stairs_sweep.yaml");
  Suite expect = paper;
  expect.name = sweep.name;
  expect.trials_per_seed = sweep.trials_per_seed;
  expect.terrains = sweep.terrains;
  EXPECT_EQ(sweep.canonicalText(), expect.canonicalText());

  const double ladder[] = {0.05, 0.10, 0.15, 0.20, -0.05, -0.10, -0.15, -0.20};
  ASSERT_EQ(sweep.terrains.size(), std::size(ladder));
  for (std::size_t k = 0; k < sweep.terrains.size(); ++k) {
    const auto& name = sweep.terrains[k].spec;
    const auto t = terrain::generate(terrain::loadTerrainSpec(name), TrialKey{sweep.seed, name, 0, 0});
    double first = 1e9, top = 0.0;
    for (const auto& b : t.geometry.boxes)
      if (b.kind == terrain::SurfaceKind::Stair && b.center.x() < first) first = b.center.x(), top = b.top();
    EXPECT_NEAR(top, ladder[k], 1e-12) << name;
  }
}

// Limits that protect the machine: a run's size is refused when the suite is read, naming the key.
TEST(SuiteLimits, ARunOfMoreTrialsThanTheLimitIsRefusedAtTheTrialsKey) {
  // 2 x 1 x 1000 x 1000 = 2,000,000 trials: each count is in its own range, their product is not.
  const auto p = writeSuite("huge.yaml", "name: t\nseeds: 1000\ntrials: 1000\nterrains: [flat, rough]\n"
                                         "policies:\n  a: " + policyFile() + "\n");
  const std::string msg = expectConfigError(p);
  EXPECT_NE(msg.find("huge.yaml:3: key 'trials': the suite asks for 2 terrains x 1 policies x 1000 seeds x 1000 "
                     "trials = 2000000 trials; the limit is 1000000 per run"),
            std::string::npos)
      << msg;
  // Exactly at the limit it loads (and nothing is enumerated yet).
  const auto at = writeSuite("at_limit.yaml", "name: t\nseeds: 1000\ntrials: 1000\nterrains: [flat]\n"
                                              "policies:\n  a: " + policyFile() + "\n");
  EXPECT_EQ(totalTrials(loadSuite(at)), 1000000u);
}

TEST(SuiteLimits, CommandLineCountsKeepTheFileRangesAndTheRunLimit) {
  const auto p = writeSuite("small.yaml", "name: t\nseeds: 1\ntrials: 2\nterrains: [flat, rough]\n"
                                          "policies:\n  a: " + policyFile() + "\n");
  auto messageOf = [&](SuiteOverrides o) {
    Suite s = loadSuite(p);
    try {
      applyOverrides(s, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  SuiteOverrides o;
  o.trials_per_seed = 2000000;
  EXPECT_EQ(messageOf(o), "--trials 2000000: must be between 1 and 1000000");
  o = {};
  o.num_seeds = 1001;
  EXPECT_EQ(messageOf(o), "--seeds 1001: must be between 1 and 1000");
  o = {};
  o.trials_per_seed = 1000;
  o.num_seeds = 501;  // 2 x 1 x 501 x 1000 = 1,002,000
  EXPECT_NE(messageOf(o).find("= 1002000 trials; the limit is 1000000 per run"), std::string::npos) << messageOf(o);
  o.num_seeds = 500;  // 1,000,000: allowed
  EXPECT_EQ(messageOf(o), "(no error)");
}

// A name the system refuses (a component longer than NAME_MAX, 255 bytes) is "not found" at its
// key, like any missing file: std::filesystem's status call threw filesystem_error for it, which
// reached the user without the suite file or the key (found by fuzz_suite).
TEST(Suite, AFileNameTooLongForTheSystemIsNotFoundAtItsKey) {
  const std::string huge(300, 'x');
  const std::string pol = policyFile();
  const auto robot = writeSuite("long_robot.yaml", "name: t\nrobot: ../" + huge + ".yaml\nterrains: [flat]\npolicies:\n  a: " +
                                                       pol + "\n");
  std::string msg = expectConfigError(robot);
  EXPECT_NE(msg.find(":2: key 'robot': file '../" + huge + ".yaml' not found"), std::string::npos) << msg;
  const auto policy = writeSuite("long_policy.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + huge + "/p.yaml\n");
  msg = expectConfigError(policy);
  EXPECT_NE(msg.find(":4: key 'policies.a': file '" + huge + "/p.yaml' not found"), std::string::npos) << msg;
  const auto terrain = writeSuite("long_terrain.yaml", "name: t\nterrains: [" + huge + "]\npolicies:\n  a: " + pol + "\n");
  msg = expectConfigError(terrain);
  EXPECT_NE(msg.find("unknown terrain '" + huge + "'"), std::string::npos) << msg;
  // The same name given as a flag: a plain error naming the flag, not filesystem_error.
  Suite s = loadSuite(writeSuite("short.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\n"));
  SuiteOverrides o;
  o.robot = huge + ".yaml";
  try {
    applyOverrides(s, o);
    ADD_FAILURE() << "a robot named by 300 x's was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--robot " + huge + ".yaml: robot file not found"), std::string::npos) << e.what();
  }
}

// ---- engine ---------------------------------------------------------------------------------------
TEST(SuiteEngine, EngineIsReadAndDefaultsToBullet) {
  const std::string pol = policyFile();
  EXPECT_EQ(loadSuite(writeSuite("e0.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\n")).engine,
            sim::Engine::Bullet);
  EXPECT_EQ(
      loadSuite(writeSuite("e1.yaml", "name: t\nterrains: [flat]\nengine: mujoco\npolicies:\n  a: " + pol + "\n")).engine,
      sim::Engine::Mujoco);
}

TEST(SuiteEngine, AMisspelledEngineNamesFileLineAndKeyAndSuggestsTheEngine) {
  const auto p = writeSuite("e_typo.yaml", "name: t\nterrains: [flat]\nengine: mujocoo\npolicies:\n  a: " + policyFile() + "\n");
  const std::string msg = expectConfigError(p);
  EXPECT_NE(msg.find("e_typo.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("engine"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'mujocoo'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mujoco"), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 0) << "one line: " << msg;
}

TEST(SuiteEngine, ABulletOptionWithMujocoNamesTheOptionsLine) {
  const auto p = writeSuite("e_iters.yaml", "name: t\nterrains: [flat]\nengine: mujoco\npolicies:\n  a: " + policyFile() +
                                                "\nsolver_iterations: 50\n");
  const std::string msg = expectConfigError(p);
  EXPECT_NE(msg.find("e_iters.yaml:6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("solver_iterations"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mujoco"), std::string::npos) << msg;
}

TEST(SuiteEngine, AnUnknownEngineFlagOrOneWithoutTheSuitesBulletOptionIsRefused) {
  const std::string pol = policyFile();
  Suite s = loadSuite(writeSuite("e_flag.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\n"));
  SuiteOverrides o;
  o.engine = "x";
  try {
    applyOverrides(s, o);
    ADD_FAILURE() << "--engine x accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("--engine x"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bullet"), std::string::npos) << msg;
    EXPECT_NE(msg.find("mujoco"), std::string::npos) << msg;
  }
  EXPECT_EQ(s.engine, sim::Engine::Bullet);
  Suite it = loadSuite(writeSuite("e_flag50.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\nsolver_iterations: 50\n"));
  SuiteOverrides m;
  m.engine = "mujoco";
  try {
    applyOverrides(it, m);
    ADD_FAILURE() << "--engine mujoco accepted with solver_iterations";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("solver_iterations"), std::string::npos) << e.what();
  }
  SuiteOverrides ok;
  ok.engine = "mujoco";
  applyOverrides(s, ok);
  EXPECT_EQ(s.engine, sim::Engine::Mujoco);
}

// ---- terrain name or file: one rule ---------------------------------------------------------------
namespace {
// From "unknown terrain" to the end: the part of the message every place that takes a terrain shares.
std::string problem(const std::string& msg) {
  const auto at = msg.find("unknown terrain");
  return at == std::string::npos ? msg : msg.substr(at);
}
}  // namespace

TEST(SuiteTerrains, AnUnknownTerrainReadsTheSameInASuiteAFlagAndTheTerrainCommands) {
  const std::string pol = policyFile();
  const std::string in_suite =
      test::errorOf([&] { loadSuite(writeSuite("lava.yaml", "name: t\nterrains: [flat, lava_field]\npolicies:\n  a: " + pol + "\n")); });
  Suite s = loadSuite(writeSuite("short.yaml", "name: t\nterrains: [flat]\npolicies:\n  a: " + pol + "\n"));
  SuiteOverrides o;
  o.terrains = {"lava_field"};
  const std::string as_flag = test::errorOf([&] { applyOverrides(s, o); });
  const std::string as_command = test::errorOf([&] { terrain::loadTerrainSpec("lava_field"); });
  EXPECT_NE(in_suite.find(":2: key 'terrains[1]': unknown terrain 'lava_field'"), std::string::npos) << in_suite;
  EXPECT_EQ(as_flag.rfind("--terrain lava_field: unknown terrain 'lava_field'", 0), 0u) << as_flag;
  EXPECT_NE(problem(in_suite).find("(no terrains/lava_field.yaml; known: flat, "), std::string::npos) << in_suite;
  EXPECT_EQ(problem(as_flag), problem(in_suite));
  EXPECT_EQ(problem(as_command), problem(in_suite));
}

TEST(SuiteTerrains, ATerrainWithAnExtensionIsAFileBesideTheSuiteWhateverItsExtension) {
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "suites";
  fs::create_directories(dir);
  fs::copy_file(std::string(GECCO_SOURCE_DIR) + "/terrains/flat.yaml", dir / "beside.yml",
                fs::copy_options::overwrite_existing);
  const Suite s = loadSuite(writeSuite("beside.yaml", "name: t\nterrains: [beside.yml]\npolicies:\n  a: " + policyFile() + "\n"));
  ASSERT_EQ(s.terrains.size(), 1u);
  EXPECT_EQ(fs::path(s.terrains[0].spec), dir / "beside.yml");
  EXPECT_EQ(s.terrains[0].name, "beside");  // a file's terrain is named by its stem, as with --terrain
  // A file that is not there is named as a file, not as an unknown shipped terrain.
  const std::string missing =
      test::errorOf([&] { loadSuite(writeSuite("gone.yaml", "name: t\nterrains: [gone.yml]\npolicies:\n  a: " + policyFile() + "\n")); });
  EXPECT_NE(missing.find(":2: key 'terrains[0]': terrain file 'gone.yml' not found"), std::string::npos) << missing;
}
