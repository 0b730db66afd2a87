// Perturbations (docs/robustness.md): the suite's perturbations: parsed and validated, draws that
// depend only on the trial key (recomputed here from the key's named streams), levels as cells on
// the same trial keys, records and header, and real runs of bench/robustness_smoke.yaml.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/perturbation.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/summary.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "perturbations";
const std::string kSrc = GECCO_SOURCE_DIR;

std::string head(const std::string& name) { return test::velocityRefSuite(name, 2, 3); }

std::string loadError(const std::string& name, const std::string& text) { return test::suiteLoadError(kOut, name, text); }

Suite load(const std::string& name, const std::string& text) { return loadSuite(test::writeFile(kOut, name, text)); }

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(Perturbations, EveryAxisIsReadAsAFixedValueARangeOrLevels) {
  const Suite s = load("all.yaml", head("all") +
                                       "perturbations:\n"
                                       "  friction_ground: {levels: [1.0, 0.7, 0.4]}\n"
                                       "  payload: {mass: {range: [0, 5]}, offset: [0.05, {range: [-0.02, 0.02]}, 0]}\n"
                                       "  push: {speed: {range: [0.3, 1.0]}, times: [2.0, 6.5]}\n"
                                       "  observation_noise: {joint_vel: {gaussian: [0, 0.5]}, default: true, scale: 2}\n"
                                       "  motor_strength: 0.9\n"
                                       "  actuation_latency: {range: [0, 4]}\n"
                                       "  observation_latency: {levels: [0, 2]}\n");
  const Perturbations& p = s.perturbations;
  ASSERT_TRUE(p.friction_ground && p.payload && p.push && p.observation_noise && p.motor_strength &&
              p.actuation_latency && p.observation_latency);
  EXPECT_EQ(p.friction_ground->levels, (std::vector<double>{1.0, 0.7, 0.4}));
  EXPECT_EQ(p.payload->mass.kind, AxisValue::Kind::Range);
  EXPECT_EQ(p.payload->mass.hi, 5.0);
  EXPECT_EQ(p.payload->offset[0].value, 0.05);
  EXPECT_EQ(p.payload->offset[1].lo, -0.02);
  EXPECT_EQ(p.push->times, (std::vector<double>{2.0, 6.5}));
  EXPECT_FALSE(p.push->vertical);
  EXPECT_EQ(p.motor_strength->value, 0.9);
  EXPECT_EQ(p.observation_noise->scale.value, 2.0);
  // joint_vel as written, then IsaacLab's defaults for the five other terms it has one for.
  ASSERT_EQ(p.observation_noise->terms.size(), 6u);
  EXPECT_EQ(p.observation_noise->terms[0].term, "joint_vel");
  EXPECT_EQ(p.observation_noise->terms[0].noise.kind, policy::NoiseSpec::Kind::Gaussian);
  std::map<std::string, double> defaults;
  for (const auto& t : p.observation_noise->terms)
    if (t.from_default) defaults[t.term] = t.noise.b;
  EXPECT_EQ(defaults, (std::map<std::string, double>{{"base_lin_vel", 0.1}, {"base_ang_vel", 0.2},
                                                     {"projected_gravity", 0.05}, {"joint_pos_rel", 0.01},
                                                     {"height_scan", 0.1}}));
  // Two axes of levels: 3 x 2 levels, the first axis slowest.
  EXPECT_EQ(s.levels, (std::vector<std::string>{
                          "friction_ground=1,observation_latency=0", "friction_ground=1,observation_latency=2",
                          "friction_ground=0.7,observation_latency=0", "friction_ground=0.7,observation_latency=2",
                          "friction_ground=0.4,observation_latency=0", "friction_ground=0.4,observation_latency=2"}));
  EXPECT_EQ(totalTrials(s), 1u * 1u * 6u * 2u * 3u);
}

TEST(Perturbations, BadInputIsOneErrorNamingFileLineAndKey) {
  struct Case {
    std::string block, line_key, says;
  };
  // head() is 7 lines; "perturbations:" is line 8, its first axis line 9.
  const std::vector<Case> cases = {
      {"  friction_ground: -0.2\n", ":9: key 'perturbations.friction_ground'", "must be >= 0"},
      {"  payload: {mass: {range: [-1, 5]}}\n", ":9: key 'perturbations.payload.mass.range[0]'", "must be >= 0"},
      {"  fricton_ground: 0.5\n", ":9: key 'perturbations.fricton_ground'", "did you mean 'friction_ground'"},
      {"  observation_noise: {base_lin_vl: {uniform: [-0.1, 0.1]}}\n", ":9: key 'perturbations.observation_noise.base_lin_vl'",
       "did you mean 'base_lin_vel'"},
      {"  friction_ground: {levels: [0.4, 1.0]}\n", ":9: key 'perturbations.friction_ground.levels[1]'",
       "friction_ground gets harder as it decreases"},
      {"  payload:\n    mass: {levels: [5, 2]}\n", ":10: key 'perturbations.payload.mass.levels[1]'",
       "payload.mass gets harder as it increases"},
      {"  motor_strength: {range: [1.0, 0.8]}\n", ":9: key 'perturbations.motor_strength.range'", "lo > hi"},
      {"  motor_strength: 0\n", ":9: key 'perturbations.motor_strength'", "must be > 0"},
      {"  actuation_latency: 1.5\n", ":9: key 'perturbations.actuation_latency'", "expected an integer"},
      {"  push: {speed: 0.5, times: [3, 2]}\n", ":9: key 'perturbations.push.times[1]'", "strictly increasing"},
  };
  for (const auto& c : cases) {
    const std::string e = loadError("bad.yaml", head("bad") + "perturbations:\n" + c.block);
    EXPECT_TRUE(has(e, "bad.yaml" + c.line_key)) << c.block << " -> " << e;
    EXPECT_TRUE(has(e, c.says)) << c.block << " -> " << e;
  }
}

TEST(Perturbations, ALatencyBeyondTheDelayLimitOrANoiseTermNoPolicyObservesIsRefusedBeforeARun) {
  // velocity_ref has no delay of its own; 10 policy steps of 4 physics steps is the limit.
  const Suite ok = load("lat_ok.yaml", head("lat") + "perturbations:\n  actuation_latency: {range: [0, 40]}\n");
  EXPECT_NO_THROW(SuiteEnvironmentFactory{ok});
  const Suite over = load("lat_over.yaml", head("lat") + "perturbations:\n  observation_latency: {levels: [0, 41]}\n");
  try {
    SuiteEnvironmentFactory f(over);
    ADD_FAILURE() << "a 41-step latency was accepted";
  } catch (const Error& e) {
    EXPECT_TRUE(has(e.what(), "lat_over.yaml")) << e.what();
    EXPECT_TRUE(has(e.what(), "perturbations.observation_latency")) << e.what();
    EXPECT_TRUE(has(e.what(), "41 is longer than 10 policy steps")) << e.what();
  }
  // velocity_ref's flat layout has no height scan: a hand-written height_scan noise would do nothing.
  const Suite scan = load("scan.yaml", head("scan") + "perturbations:\n  observation_noise:\n"
                                                        "    height_scan: {uniform: [-0.1, 0.1]}\n");
  try {
    SuiteEnvironmentFactory f(scan);
    ADD_FAILURE() << "a noise term no policy observes was accepted";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(has(e.what(), "scan.yaml:10: key 'perturbations.observation_noise.height_scan'")) << e.what();
    EXPECT_TRUE(has(e.what(), "no policy of the suite observes 'height_scan'")) << e.what();
  }
  // The default set is for the terms a layout has: height_scan's default is simply not used.
  const Suite def = load("def.yaml", head("def") + "perturbations:\n  observation_noise: default\n");
  EXPECT_NO_THROW(SuiteEnvironmentFactory{def});
}

TEST(Perturbations, ASuiteWithoutThemKeepsItsDigestTrialsAndRecordLines) {
  // results/smoke/summary.json was written before perturbations existed.
  const std::string committed = test::readFile(kSrc + "/results/smoke/summary.json");
  const Suite s = loadSuite(kSrc + "/bench/smoke.yaml");
  EXPECT_TRUE(has(committed, "\"suite_digest\": \"" + s.digest() + "\""));
  EXPECT_FALSE(has(s.canonicalText(), "perturbations"));
  EXPECT_TRUE(s.levels.empty());
  for (const auto& t : enumerateTrials(s)) EXPECT_EQ(t.level_index, -1);
  // A record and a header without them: the fields of the format before them, in their order.
  TrialResult r;
  r.terrain = "flat";
  r.policy = "p";
  r.key = 0x0123456789abcdefULL;
  EXPECT_EQ(trialToJson(r), "{\"terrain\":\"flat\",\"policy\":\"p\",\"seed\":0,\"trial\":0,\"key\":\"0123456789abcdef\","
                            "\"success\":false,\"outcome\":\"time_limit\",\"distance\":0.0,\"time\":0.0,\"stages\":0,"
                            "\"tracking_error\":0.0,\"step_length\":0.0,\"leg_contact\":0.0}");
  RunHeader h;
  h.terrains = {"flat"};
  h.policies = {"p"};
  EXPECT_FALSE(has(headerToJson(h), "perturbation"));
  EXPECT_FALSE(has(headerToJson(h), "levels"));
}

TEST(Perturbations, ATrialsDrawsComeFromItsKeysNamedStreamsOnly) {
  const Suite s = load("draws.yaml", head("draws") +
                                         "perturbations:\n"
                                         "  friction_ground: {range: [0.3, 1.2]}\n"
                                         "  payload: {mass: {range: [0, 5]}, offset: [{range: [-0.05, 0.05]}, 0.01, 0]}\n"
                                         "  push: {speed: {range: [0.2, 1.0]}, interval: [2, 3]}\n"
                                         "  motor_strength: {range: [0.7, 1.0]}\n"
                                         "  actuation_latency: {range: [0, 3]}\n"
                                         "  observation_latency: 2\n");
  std::set<int> latencies;
  for (std::uint32_t i = 0; i < 50; ++i) {
    const TrialKey key{11, "flat", 0, i};
    const TrialPerturbation t = drawPerturbation(s.perturbations, key, -1, 10.0);
    // Recomputed from the documented streams: one per axis, draws in the documented order.
    Rng f = Rng::forKey(key, "perturb/friction_ground");
    EXPECT_EQ(*t.friction_ground, f.uniform(0.3, 1.2));
    Rng pl = Rng::forKey(key, "perturb/payload");
    EXPECT_EQ(*t.payload_mass, pl.uniform(0.0, 5.0));
    EXPECT_EQ(t.payload_offset_B.x(), pl.uniform(-0.05, 0.05));
    EXPECT_EQ(t.payload_offset_B.y(), 0.01);
    Rng m = Rng::forKey(key, "perturb/motor_strength");
    EXPECT_EQ(*t.motor_strength, m.uniform(0.7, 1.0));
    Rng a = Rng::forKey(key, "perturb/actuation_latency");
    EXPECT_EQ(t.actuation_latency, a.uniformInt(0, 3));
    latencies.insert(t.actuation_latency);
    EXPECT_EQ(t.observation_latency, 2);
    // Pushes: every interval in [2, 3] s, all before the 10 s limit, each of the trial's speed, horizontal.
    Rng p = Rng::forKey(key, "perturb/push");
    const double speed = p.uniform(0.2, 1.0);
    EXPECT_EQ(*t.push_speed, speed);
    double time = 0.0;
    std::size_t n = 0;
    for (;;) {
      time += p.uniform(2.0, 3.0);
      if (time >= 10.0) break;
      const double phi = p.uniform(0.0, 2.0 * M_PI);
      ASSERT_LT(n, t.pushes.size());
      EXPECT_EQ(t.pushes[n].time, time);
      EXPECT_NEAR(t.pushes[n].dv_W.x(), speed * std::cos(phi), 1e-15);
      EXPECT_NEAR(t.pushes[n].dv_W.y(), speed * std::sin(phi), 1e-15);
      EXPECT_EQ(t.pushes[n].dv_W.z(), 0.0);
      ++n;
    }
    EXPECT_EQ(t.pushes.size(), n);
    EXPECT_GE(n, 3u);  // 10 s / at most 3 s
  }
  EXPECT_EQ(latencies, (std::set<int>{0, 1, 2, 3}));  // every integer of [0, 3] drawn
}

TEST(Perturbations, EveryLevelRunsTheSameTrialKeysInTheCanonicalOrder) {
  const Suite s = load("levels.yaml", head("levels") + "  contact_ref: " + kSrc + "/policies/contact_ref.yaml\n" +
                                          "perturbations:\n  friction_ground: {levels: [1.0, 0.5]}\n"
                                          "  payload: {mass: {levels: [0, 5]}}\n");
  ASSERT_EQ(s.levels, (std::vector<std::string>{"friction_ground=1,payload=0", "friction_ground=1,payload=5",
                                                "friction_ground=0.5,payload=0", "friction_ground=0.5,payload=5"}));
  const auto all = enumerateTrials(s);
  ASSERT_EQ(all.size(), 2u * 4u * 2u * 3u);
  std::map<int, std::vector<std::uint64_t>> keys;  // level -> key hashes in order (first policy)
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& t = all[i];
    // terrain, policy, level, seed, trial: 24 trials per policy, 6 per level, 3 per seed.
    EXPECT_EQ(t.policy_index, static_cast<int>(i / 24));
    EXPECT_EQ(t.level_index, static_cast<int>(i / 6 % 4));
    EXPECT_EQ(t.key.seed_index, i / 3 % 2);
    if (t.policy_index == 0) keys[t.level_index].push_back(t.key.hash());
  }
  for (int l = 1; l < 4; ++l) EXPECT_EQ(keys[l], keys[0]);
  // Each level's values are the level's, whatever the key.
  const TrialPerturbation d = drawPerturbation(s.perturbations, all[6].key, all[6].level_index, 60.0);
  EXPECT_EQ(*d.friction_ground, 1.0);
  EXPECT_EQ(*d.payload_mass, 5.0);
  EXPECT_EQ(drawPerturbation(s.perturbations, all[37].key, all[37].level_index, 60.0).friction_ground, 0.5);
  // The digest sees the block; the trial key does not.
  Suite plain = s;
  plain.perturbations = Perturbations{};
  plain.levels.clear();
  EXPECT_NE(s.digest(), plain.digest());
  EXPECT_EQ(enumerateTrials(plain)[0].key.hash(), all[0].key.hash());
}

TEST(Perturbations, RecordsAndHeaderRoundTripAndLevelsAreCellsOfTheSummary) {
  RunHeader h;
  h.suite_name = "rt";
  h.terrains = {"flat", "rough"};
  h.policies = {"p"};
  h.seeds = 1;
  h.trials = 2;
  h.perturbations = {"friction_ground: levels [1, 0.4] (harder: lower)", "actuation_latency: range [0, 2] physics steps"};
  h.levels = {"friction_ground=1", "friction_ground=0.4"};
  std::vector<TrialResult> trials;
  for (const auto& terrain : h.terrains)
    for (const auto& level : h.levels)
      for (std::uint32_t i = 0; i < 2; ++i) {
        TrialResult r;
        r.terrain = terrain;
        r.policy = "p";
        r.level = level;
        r.trial_index = i;
        r.key = 100 + i + (terrain == "rough" ? 10 : 0);
        r.success = level == "friction_ground=1" || i == 0;
        r.outcome = r.success ? Outcome::Success : Outcome::BodyContact;
        r.perturbation = {{"friction_ground", {level == "friction_ground=1" ? 1.0 : 0.4}, false},
                          {"payload_offset", {0.1, -0.2, 0.0}, false},
                          {"actuation_latency", {double(i)}, true}};
        trials.push_back(r);
      }
  std::string text = headerToJson(h) + "\n";
  for (const auto& r : trials) text += trialToJson(r) + "\n";
  EXPECT_TRUE(has(trialToJson(trials[1]), "\"level\":\"friction_ground=1\",\"seed\""));
  EXPECT_TRUE(has(trialToJson(trials[1]), "\"perturbation\":{\"friction_ground\":1.0,\"payload_offset\":[0.1,-0.2,0.0],"
                                          "\"actuation_latency\":1}"));
  const ResultsFile rf = parseResults(text, "rt.jsonl");
  ASSERT_EQ(rf.trials.size(), trials.size());
  EXPECT_EQ(rf.header.levels, h.levels);
  EXPECT_EQ(rf.header.perturbations, h.perturbations);
  EXPECT_EQ(rf.header.expectedTrials(), 8u);
  for (std::size_t i = 0; i < trials.size(); ++i) EXPECT_EQ(trialToJson(rf.trials[i]), trialToJson(trials[i]));
  // A trial of a level the header does not list, or without a level, names its line.
  const std::string bad = headerToJson(h) + "\n" + trialToJson(trials[0]) + "\n" +
                          trialToJson([&] {
                            TrialResult r = trials[1];
                            r.level = "friction_ground=0.2";
                            return r;
                          }()) +
                          "\n";
  try {
    parseResults(bad, "bad.jsonl");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_TRUE(has(e.what(), "bad.jsonl:3")) << e.what();
    EXPECT_TRUE(has(e.what(), "not one of the header's levels")) << e.what();
  }
  // Each level is a cell: "<terrain> @ <level>", in terrain then level order.
  const report::Summary s = report::summarize(rf);
  EXPECT_EQ(s.terrains, (std::vector<std::string>{"flat @ friction_ground=1", "flat @ friction_ground=0.4",
                                                  "rough @ friction_ground=1", "rough @ friction_ground=0.4"}));
  ASSERT_EQ(s.cells.size(), 4u);
  const report::CellSummary* hard = s.find("rough @ friction_ground=0.4", "p");
  ASSERT_NE(hard, nullptr);
  EXPECT_EQ(hard->n, 2);
  EXPECT_EQ(hard->successes, 1);
  EXPECT_EQ(s.find("flat @ friction_ground=1", "p")->successes, 2);
  EXPECT_EQ(s.expected_trials, 8);
}

// ---------------------------------------------------------------------------------------------
// Real runs of bench/robustness_smoke.yaml (8 trials of at most 20 s).

namespace {

using test::trialLines;
int run(const std::string& args) { return test::runBench(args); }

const fs::path& smokeRun() {
  static const fs::path dir = [] {
    // Per process: ctest runs each test that uses it in a process of its own, in parallel.
    const fs::path d = kOut / ("robustness_smoke_" + std::to_string(::getpid()));
    fs::remove_all(d);
    EXPECT_EQ(run("run " + kSrc + "/bench/robustness_smoke.yaml --threads 2 --out " + d.string()), 0);
    return d;
  }();
  return dir;
}

}  // namespace

TEST(PerturbationsRun, RecordsCarryTheValuesDrawnFromTheirKeyAndLevelsAreCellsOfTheReport) {
  const fs::path& dir = smokeRun();
  const auto lines = trialLines(dir);
  ASSERT_EQ(lines.size(), 2u * 2u * 2u);
  const std::string text = test::readFile(dir / "trials.jsonl");
  const auto header = nlohmann::json::parse(text.substr(0, text.find('\n')));
  EXPECT_EQ(header.at("levels"), nlohmann::json::array({"friction_ground=1", "friction_ground=0.4"}));
  EXPECT_EQ(header.at("perturbations").size(), 7u);
  std::map<std::string, std::map<std::string, std::string>> by_key;  // key -> policy -> perturbation (no push counts)
  int pushed = 0;
  for (const auto& l : lines) {
    const auto j = nlohmann::json::parse(l);
    const TrialKey key{37, "flat", j.at("seed").get<std::uint32_t>(), j.at("trial").get<std::uint32_t>()};
    ASSERT_EQ(j.at("key").get<std::string>(), fmt::format("{:016x}", key.hash()));
    const auto& p = j.at("perturbation");
    const std::string level = j.at("level");
    EXPECT_EQ(p.at("friction_ground").get<double>(), level == "friction_ground=1" ? 1.0 : 0.4);
    Rng pl = Rng::forKey(key, "perturb/payload");
    EXPECT_EQ(p.at("payload_mass").get<double>(), pl.uniform(0.0, 5.0));
    EXPECT_EQ(p.at("payload_offset"), nlohmann::json::array({pl.uniform(-0.05, 0.05), 0.0, 0.0}));
    EXPECT_EQ(p.at("push_speed").get<double>(), 0.5);
    EXPECT_EQ(p.at("observation_noise").get<double>(), 1.0);
    EXPECT_EQ(p.at("motor_strength").get<double>(), Rng::forKey(key, "perturb/motor_strength").uniform(0.8, 1.0));
    EXPECT_EQ(p.at("actuation_latency").get<int>(), Rng::forKey(key, "perturb/actuation_latency").uniformInt(0, 2));
    EXPECT_EQ(p.at("observation_latency").get<int>(), 1);
    // The first push is due after one interval of [3, 5] s and acts at the next 20 ms policy step.
    const int pushes = p.at("pushes").get<int>();
    if (pushes > 0) {
      const double due = Rng::forKey(key, "perturb/push").uniform(3.0, 5.0);
      EXPECT_GE(p.at("first_push").get<double>(), due - 1e-9);
      EXPECT_LT(p.at("first_push").get<double>(), due + 0.02 + 1e-9);
      ++pushed;
    }
    auto same = p;
    same.erase("pushes");
    same.erase("first_push");
    by_key[j.at("key").get<std::string>() + level][j.at("policy").get<std::string>()] = same.dump();
  }
  EXPECT_GT(pushed, 0) << "no trial lasted to its first push: the push fields were not checked";
  // Both policies met the same perturbation in the same trial.
  for (const auto& [k, per_policy] : by_key) {
    ASSERT_EQ(per_policy.size(), 2u) << k;
    EXPECT_EQ(per_policy.at("contact_ref"), per_policy.at("velocity_ref")) << k;
  }
  // The summary's cells: one per level and policy, 2 trials each.
  const auto s = nlohmann::json::parse(test::readFile(dir / "summary.json"));
  EXPECT_EQ(s.at("terrains"), nlohmann::json::array({"flat @ friction_ground=1", "flat @ friction_ground=0.4"}));
  ASSERT_EQ(s.at("cells").size(), 4u);
  for (const auto& c : s.at("cells")) EXPECT_EQ(c.at("n").get<int>(), 2);
  EXPECT_EQ(s.at("perturbations"), header.at("perturbations"));
  const std::string md = test::readFile(dir / "report.md");
  EXPECT_TRUE(has(md, "| flat @ friction_ground=0.4 |"));
  EXPECT_TRUE(has(md, "  - `friction_ground: levels [1, 0.4] (harder: lower)`\n"));
}

TEST(PerturbationsRun, ShardsMergeAndResumeGiveTheWholeRunsLinesPerLevel) {
  const fs::path& whole_dir = smokeRun();
  const auto whole = trialLines(whole_dir);
  const std::string suite = kSrc + "/bench/robustness_smoke.yaml";
  const fs::path a = kOut / "shard0", b = kOut / "shard1", m = kOut / "merged", res = kOut / "resumed";
  for (const auto& d : {a, b, m, res}) fs::remove_all(d);
  ASSERT_EQ(run("run " + suite + " --shard 0/2 --out " + a.string()), 0);
  ASSERT_EQ(run("run " + suite + " --shard 1/2 --threads 2 --out " + b.string()), 0);
  ASSERT_EQ(run("merge " + a.string() + " " + b.string() + " --out " + m.string() + " --no-report"), 0);
  EXPECT_EQ(trialLines(m), whole);
  // Resume after the header and three trials (the finishing order: levels mixed).
  fs::create_directories(res);
  std::istringstream in(test::readFile(whole_dir / "trials.jsonl"));
  std::string kept, line;
  for (int i = 0; i < 4 && std::getline(in, line); ++i) kept += line + "\n";
  test::writeFile(res, "trials.jsonl", kept);
  ASSERT_EQ(run("run " + suite + " --resume --out " + res.string()), 0);
  EXPECT_EQ(trialLines(res), whole);
}

TEST(PerturbationsRun, ATrialsRecordIsTheSameForAnyThreadsBatchAndSetOfPolicies) {
  // In process, the suite cut to 4 s trials (the draws do not depend on the limit's length beyond
  // the pushes it holds: a push every 3-5 s, so one or none).
  Suite s = loadSuite(kSrc + "/bench/robustness_smoke.yaml");
  s.time_limit = 4.0;
  auto linesOf = [](const Suite& suite, int threads, int batch) {
    Suite copy = suite;
    copy.batch_size = batch;
    SuiteEnvironmentFactory f(copy);
    RunnerOptions o;
    o.threads = threads;
    o.batch_size = batch;
    auto r = runTrials(enumerateTrials(copy), f, o);
    std::vector<std::string> t{"flat"}, p;
    for (const auto& x : copy.policies) p.push_back(x.name);
    sortCanonical(r, t, p, {}, copy.levels);
    std::vector<std::string> out;
    for (const auto& x : r) out.push_back(trialToJson(x));
    return out;
  };
  const auto ref = linesOf(s, 1, 1);
  ASSERT_EQ(ref.size(), 8u);
  EXPECT_EQ(std::set<std::string>(ref.begin(), ref.end()).size(), ref.size());
  EXPECT_EQ(linesOf(s, 2, 4), ref);
  // velocity_ref alone: its lines are the last 4 of the run of both.
  Suite alone = s;
  alone.policies.erase(alone.policies.begin());
  EXPECT_EQ(linesOf(alone, 2, 3), std::vector<std::string>(ref.begin() + 4, ref.end()));
}

TEST(PerturbationsEpisode, TheDrawnGroundFrictionIsTheTrialWorldsAndDecidesWhetherItCanWalk) {
  // velocity_ref for 2 s at 0.5 m/s: on ground of friction 0 (robot x ground = 0) no foot can push,
  // so the base cannot progress; at 1 it walks. Same key, same start, same policy: only the level differs.
  const Suite s = load("mu.yaml", "name: mu\nseed: 3\nseeds: 1\ntrials: 1\nterrains: [flat]\npolicies:\n"
                                  "  velocity_ref: " + kSrc + "/policies/velocity_ref.yaml\ntime_limit: 2.0\n"
                                  "success_distance: 5.0\nvelocity_command:\n  speed: 0.5\n"
                                  "perturbations:\n  friction_ground: {levels: [1.0, 0.0]}\n");
  SuiteEnvironmentFactory f(s);
  const auto all = enumerateTrials(s);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(f.trialWorldOptions(all[0], drawPerturbation(s.perturbations, all[0].key, 0, 2.0)).friction_ground, 1.0);
  EXPECT_EQ(f.trialWorldOptions(all[1], drawPerturbation(s.perturbations, all[1].key, 1, 2.0)).friction_ground, 0.0);
  // The robot's own coefficient stays.
  EXPECT_EQ(f.trialWorldOptions(all[1], drawPerturbation(s.perturbations, all[1].key, 1, 2.0)).friction_robot_static,
            sim::WorldOptions{}.friction_robot_static);
  const TrialTrace grip = traceTrial(f, all[0]), ice = traceTrial(f, all[1]);
  EXPECT_EQ(grip.result.level, "friction_ground=1");
  EXPECT_EQ(ice.result.level, "friction_ground=0");
  EXPECT_GT(grip.result.distance, 0.5);
  EXPECT_LT(std::abs(ice.result.distance), 0.1);
  std::printf("2 s of velocity_ref: %.3f m at friction 1, %.3f m at friction 0 (%s)\n", grip.result.distance,
              ice.result.distance, outcomeName(ice.result.outcome));
}

TEST(PerturbationsEpisode, ThePayloadAndMotorStrengthDrawnAreTheTrialWorlds) {
  const Suite s = load("pm.yaml", head("pm") + "perturbations:\n  payload: {mass: {levels: [0, 5]}, offset: [0.1, 0, 0.05]}\n"
                                               "  motor_strength: {range: [0.6, 0.9]}\n");
  SuiteEnvironmentFactory f(s);
  const auto all = enumerateTrials(s);
  // The model's total mass, by hand: the robot file's bodies, plus the payload.
  const robot::Robot plain = robot::loadRobot(kSrc + "/robots/anymal_c/robot.yaml");
  double m0 = 0.0;
  for (const auto& b : plain.model.bodies) m0 += b.inertial.mass;
  for (const TrialSpec& t : {all[0], all[6]}) {  // level 0 (0 kg) and level 1 (5 kg), seed 0 trial 0
    const TrialPerturbation d = drawPerturbation(s.perturbations, t.key, t.level_index, s.time_limit);
    const sim::WorldOptions o = f.trialWorldOptions(t, d);
    EXPECT_EQ(o.motor_strength, Rng::forKey(t.key, "perturb/motor_strength").uniform(0.6, 0.9));
    EXPECT_EQ(o.payload.p_B, Vec3(0.1, 0.0, 0.05));
    sim::World w(f.policyRobot(0), o);
    EXPECT_NEAR(w.robot().model.totalMass(), m0 + (t.level_index == 1 ? 5.0 : 0.0), 1e-9);
  }
}

TEST(PerturbationsEpisode, APushChangesTheBaseVelocityByItsDrawnDvAtItsTimeAndNothingBefore) {
  // velocity_ref walking on flat; one push of 1 m/s at t = 1 s, direction drawn from the push stream.
  // The same suite without it runs the same trial key (perturbations never enter the key).
  const std::string base = "name: push\nseed: 9\nseeds: 1\ntrials: 1\nterrains: [flat]\npolicies:\n  velocity_ref: " +
                           kSrc + "/policies/velocity_ref.yaml\ntime_limit: 1.5\nvelocity_command:\n  speed: 0.5\n";
  const Suite pushed = load("push.yaml", base + "perturbations:\n  push: {speed: 1.0, times: [1.0]}\n");
  const Suite calm = load("calm.yaml", base);
  SuiteEnvironmentFactory fp(pushed), fc(calm);
  const TrialSpec trial = enumerateTrials(pushed)[0];
  ASSERT_EQ(trial.key.hash(), enumerateTrials(calm)[0].key.hash());
  const TrialTrace a = traceTrial(fp, trial), b = traceTrial(fc, trial);
  Rng r = Rng::forKey(trial.key, "perturb/push");
  const double phi = r.uniform(0.0, 2.0 * M_PI);
  const Vec3 dv(std::cos(phi), std::sin(phi), 0.0);
  std::size_t after = 0;
  for (std::size_t i = 0; i < std::min(a.steps.size(), b.steps.size()); ++i) {
    if (a.steps[i].time <= 1.0 + 1e-9) {
      EXPECT_EQ(a.steps[i].p_WB, b.steps[i].p_WB) << a.steps[i].time;  // bit for bit until the push
      EXPECT_EQ(a.steps[i].v_B, b.steps[i].v_B) << a.steps[i].time;
    } else if (after == 0) {
      after = i;
    }
  }
  ASSERT_GT(after, 0u);
  // One policy step (20 ms) after it: the difference of the two COM velocities in the world is the
  // push's dv, less what the contacts took back in those 20 ms (measured: 0.02 m/s of 1 m/s); 0.1
  // leaves room for that, not for a push of another size, direction or time.
  const auto vW = [](const TraceStep& s) -> Vec3 { return s.q_WB * s.v_B; };
  const Vec3 diff = vW(a.steps[after]) - vW(b.steps[after]);
  std::printf("push dv (%.3f, %.3f, 0) m/s; 20 ms later the COM velocity differs by (%.3f, %.3f, %.3f) m/s\n", dv.x(),
              dv.y(), diff.x(), diff.y(), diff.z());
  EXPECT_LT((diff - dv).norm(), 0.1);
  EXPECT_EQ(a.result.perturbation.at(1).name, "pushes");
  EXPECT_EQ(a.result.perturbation.at(1).values, std::vector<double>{1.0});
  EXPECT_EQ(a.result.perturbation.at(2).name, "first_push");
  EXPECT_NEAR(a.result.perturbation.at(2).values.at(0), 1.0, 1e-9);
}

TEST(PerturbationsGate, TheGatePairsALevelCellWithTheReferencesCellOfTheSameLevel) {
  // 20 paired trials per level; the candidate loses every trial at friction 0.4 and none at 1.
  RunHeader h;
  h.suite_name = "gate";
  h.terrains = {"flat"};
  h.policies = {"p"};
  h.seeds = 1;
  h.trials = 20;
  h.perturbations = {"friction_ground: levels [1, 0.4] (harder: lower)"};
  h.levels = {"friction_ground=1", "friction_ground=0.4"};
  auto trials = [&](bool weak) {
    std::vector<TrialResult> out;
    for (const auto& level : h.levels)
      for (std::uint32_t i = 0; i < 20; ++i) {
        TrialResult r;
        r.terrain = "flat";
        r.policy = "p";
        r.level = level;
        r.trial_index = i;
        r.key = TrialKey{1, "flat", 0, i}.hash();
        r.success = !(weak && level == "friction_ground=0.4");
        r.outcome = r.success ? Outcome::Success : Outcome::BodyContact;
        out.push_back(r);
      }
    return out;
  };
  const report::GateResult g =
      report::compareSummaries(report::summarize(h, trials(false)), report::summarize(h, trials(true)), {});
  ASSERT_EQ(g.cells.size(), 2u);
  for (const auto& c : g.cells) {
    EXPECT_EQ(c.shared, 20) << c.terrain;
    const bool hard = c.terrain == "flat @ friction_ground=0.4";
    EXPECT_EQ(c.verdict, hard ? report::Verdict::Regression : report::Verdict::Ok) << c.terrain;
    EXPECT_EQ(c.b, hard ? 20 : 0) << c.terrain;
  }
}
