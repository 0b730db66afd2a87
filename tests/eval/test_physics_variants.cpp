// Physics variants (docs/physics_variants.md): the suite's physics_variants: parsed and validated,
// every variant on the same trial keys, records that pair, resume / shards / merge per variant, and
// the sensitivity numbers of the report against a count made here from trials.jsonl.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/eval/physics_variant.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/report/stats.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "physics_variants";
const std::string kSrc = GECCO_SOURCE_DIR;

std::string head(const std::string& name) { return test::velocityRefSuite(name, 1, 2); }

std::string loadError(const std::string& name, const std::string& text) { return test::suiteLoadError(kOut, name, text); }

}  // namespace

TEST(PhysicsVariants, AnUnknownEngineNamesFileLineAndKey) {
  const std::string e = loadError("bad_engine.yaml", head("x") + "physics_variants:\n  bullet: {engine: bullet}\n"
                                                                 "  mj:\n    engine: mujocco\n");
  EXPECT_NE(e.find("bad_engine.yaml:11"), std::string::npos) << e;
  EXPECT_NE(e.find("physics_variants.mj.engine"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'mujoco'"), std::string::npos) << e;
}

TEST(PhysicsVariants, AnOptionTheEngineDoesNotHaveIsRefusedNamingTheEngineItBelongsTo) {
  const std::string e = loadError("bad_erp.yaml", head("x") + "physics_variants:\n  bullet: {engine: bullet}\n"
                                                              "  mj:\n    engine: mujoco\n    contact_erp: 0.2\n");
  EXPECT_NE(e.find("bad_erp.yaml:12"), std::string::npos) << e;
  EXPECT_NE(e.find("physics_variants.mj.contact_erp"), std::string::npos) << e;
  EXPECT_NE(e.find("a bullet option; engine mujoco does not have it"), std::string::npos) << e;
  // And the other way round: a MuJoCo option on Bullet.
  const std::string f = loadError("bad_cone.yaml", head("x") + "physics_variants:\n  b:\n    engine: bullet\n"
                                                               "    cone: elliptic\n");
  EXPECT_NE(f.find("bad_cone.yaml:11"), std::string::npos) << f;
  EXPECT_NE(f.find("a mujoco option; engine bullet does not have it"), std::string::npos) << f;
}

TEST(PhysicsVariants, AnUnknownOptionGetsTheClosestNameOfItsEngine) {
  const std::string e = loadError("typo.yaml", head("x") + "physics_variants:\n  b:\n    engine: bullet\n"
                                                           "    solver_iteration: 50\n");
  EXPECT_NE(e.find("typo.yaml:11"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'solver_iterations'"), std::string::npos) << e;
}

TEST(PhysicsVariants, ValuesAreTypedAndRangeChecked) {
  EXPECT_NE(loadError("range.yaml", head("x") + "physics_variants:\n  b: {engine: bullet, contact_erp: 2.0}\n")
                .find("range.yaml:9"),
            std::string::npos);
  EXPECT_NE(loadError("type.yaml", head("x") + "physics_variants:\n  b: {engine: bullet, self_collision: maybe}\n")
                .find("physics_variants.b.self_collision"),
            std::string::npos);
  EXPECT_NE(loadError("cone.yaml", head("x") + "physics_variants:\n  m: {engine: mujoco, cone: round}\n")
                .find("known: pyramidal, elliptic"),
            std::string::npos);
  EXPECT_NE(loadError("solimp.yaml", head("x") + "physics_variants:\n  m: {engine: mujoco, solimp: [0.9, 0.95]}\n")
                .find("physics_variants.m.solimp"),
            std::string::npos);
  EXPECT_NE(loadError("noengine.yaml", head("x") + "physics_variants:\n  m: {cone: elliptic}\n").find("needs engine"),
            std::string::npos);
}

TEST(PhysicsVariants, AReferenceThatIsNotListedNamesItsLine) {
  const std::string e = loadError("noref.yaml", head("x") + "physics_variants:\n  bullet_50it: {engine: bullet, "
                                                            "solver_iterations: 50}\n  mujoco: {engine: mujoco}\n"
                                                            "physics_reference: bullet\n");
  EXPECT_NE(e.find("noref.yaml:11"), std::string::npos) << e;
  EXPECT_NE(e.find("physics_reference"), std::string::npos) << e;
  EXPECT_NE(e.find("'bullet' is not in physics_variants"), std::string::npos) << e;
  // A suite-wide engine beside the variants would be a second place to say the physics.
  EXPECT_NE(loadError("both.yaml", head("x") + "engine: mujoco\nphysics_variants:\n  b: {engine: bullet}\n")
                .find("both.yaml:8"),
            std::string::npos);
}

TEST(PhysicsVariants, AVariantSetsOnlyTheFieldsItNames) {
  const Suite s = loadSuite(test::writeFile(
      kOut, "apply.yaml",
      head("apply") + "physics_variants:\n  b50: {engine: bullet, solver_iterations: 50}\n"
                      "  soft: {engine: bullet, contact_stiffness: 9.0e4, contact_damping: 1643.17}\n"
                      "  me: {engine: mujoco, cone: elliptic, impratio: 100}\nphysics_reference: soft\n"));
  ASSERT_EQ(s.variants.size(), 3u);
  EXPECT_EQ(s.reference_variant, 1);
  sim::WorldOptions base;
  base.profile_physics = true;  // not a variant option: must survive
  sim::WorldOptions w = base;
  applyPhysicsVariant(s.variants[0], w);
  // The default line with only the iteration count changed (an independent edit of the text).
  std::string expected = sim::WorldOptions{}.describe();
  const auto at = expected.find("iterations=10 ");
  ASSERT_NE(at, std::string::npos);
  expected.replace(at, 14, "iterations=50 ");
  EXPECT_EQ(w.describe(), expected);
  EXPECT_TRUE(w.profile_physics);
  sim::WorldOptions m = base;
  applyPhysicsVariant(s.variants[2], m);
  EXPECT_EQ(m.engine, sim::Engine::Mujoco);
  EXPECT_EQ(m.mujoco.cone, sim::MujocoOptions::Cone::Elliptic);
  EXPECT_EQ(m.mujoco.impratio, 100.0);
  EXPECT_EQ(m.mujoco.iterations, sim::MujocoOptions{}.iterations);
}

TEST(PhysicsVariants, ASuiteWithoutVariantsKeepsTheDigestItsCommittedResultsCarry) {
  // results/smoke/summary.json was written before variants existed.
  const std::string committed = test::readFile(kSrc + "/results/smoke/summary.json");
  const Suite s = loadSuite(kSrc + "/bench/smoke.yaml");
  EXPECT_NE(committed.find("\"suite_digest\": \"" + s.digest() + "\""), std::string::npos);
  EXPECT_EQ(s.canonicalText().find("physics_variants"), std::string::npos);
  for (const auto& t : enumerateTrials(s)) EXPECT_EQ(t.variant_index, -1);
}

TEST(PhysicsVariants, EveryVariantMeetsTheSameTrialKeys) {
  const Suite s = loadSuite(test::writeFile(
      kOut, "keys.yaml", head("keys") + "physics_variants:\n  a: {engine: bullet}\n  b: {engine: mujoco}\n"
                                        "  c: {engine: bullet, friction_ground: 0.6}\n"));
  const auto all = enumerateTrials(s);
  ASSERT_EQ(all.size(), 1u * 1u * 3u * 1u * 2u);
  std::map<int, std::vector<std::uint64_t>> keys;  // variant -> key hashes in order
  for (const auto& t : all) keys[t.variant_index].push_back(t.key.hash());
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_EQ(keys[0], keys[1]);
  EXPECT_EQ(keys[0], keys[2]);
  // The digest sees the variants (a run with them never resumes or merges into one without).
  Suite plain = s;
  plain.variants.clear();
  EXPECT_NE(s.digest(), plain.digest());
}

// ---------------------------------------------------------------------------------------------
// The run: velocity_ref on two terrains, Bullet and MuJoCo, short trials. 0.8 m takes it 2.2-2.4 s,
// so a 2.3 s limit puts outcomes on the edge, where the engines disagree (flips both ways).

namespace {

const std::string kExe = GECCO_BENCH_EXE;

std::string runSuite(const std::string& name, bool variants) {
  std::string s = "name: " + name + "\nseed: 7\nseeds: 2\ntrials: 3\nrobot: " + kSrc +
                  "/robots/anymal_c/robot.yaml\nterrains: [flat, slope_up]\npolicies:\n  velocity_ref: " + kSrc +
                  "/policies/velocity_ref.yaml\ntime_limit: 2.3\nsuccess_distance: 0.8\nvelocity_command:\n"
                  "  speed: 0.5\n";
  if (variants) s += "physics_variants:\n  bullet: {engine: bullet}\n  mujoco: {engine: mujoco}\n";
  return s;
}

using test::trialLines;
int run(const std::string& args) { return test::runBench(args); }

struct VariantRun {
  fs::path dir, plain_dir, suite, plain_suite;
};

// One run with variants and one without, shared by the tests below (run once per process).
const VariantRun& theRun() {
  static const VariantRun r = [] {
    VariantRun v;
    // Per process: ctest runs each of these tests in a process of its own, in parallel, and
    // two processes writing one folder would race.
    const fs::path own = kOut / ("run_" + std::to_string(::getpid()));
    v.dir = own / "run_variants";
    v.plain_dir = own / "run_plain";
    fs::remove_all(v.dir);
    fs::remove_all(v.plain_dir);
    v.suite = test::writeFile(own, "run_variants.yaml", runSuite("pv", true));
    v.plain_suite = test::writeFile(own, "run_plain.yaml", runSuite("pv", false));
    EXPECT_EQ(run("run " + v.suite.string() + " --threads 2 --out " + v.dir.string()), 0);
    EXPECT_EQ(run("run " + v.plain_suite.string() + " --threads 2 --out " + v.plain_dir.string()), 0);
    return v;
  }();
  return r;
}

}  // namespace

TEST(PhysicsVariantsRun, EachVariantRunsEveryTrialKeyAndTheBulletLinesEqualARunWithoutVariants) {
  const VariantRun& r = theRun();
  const auto lines = trialLines(r.dir);
  ASSERT_EQ(lines.size(), 2u * 2u * 2u * 3u);
  std::map<std::string, std::set<std::string>> keys;  // variant -> "terrain key"
  std::vector<std::string> bullet;
  for (const auto& l : lines) {
    const auto j = nlohmann::json::parse(l);
    keys[j.at("variant").get<std::string>()].insert(j.at("terrain").get<std::string>() + " " +
                                                    j.at("key").get<std::string>());
    if (j.at("variant") == "bullet") {
      std::string stripped = l;
      const std::string field = "\"variant\":\"bullet\",";
      const auto at = stripped.find(field);
      ASSERT_NE(at, std::string::npos);
      stripped.erase(at, field.size());
      bullet.push_back(stripped);
    }
  }
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys["bullet"], keys["mujoco"]);
  EXPECT_EQ(keys["bullet"].size(), 12u);
  // Bit for bit the trials of the same suite without variants (whose lines carry no variant).
  EXPECT_EQ(bullet, trialLines(r.plain_dir));
  const std::string plain_header = test::readFile(r.plain_dir / "trials.jsonl");
  EXPECT_EQ(plain_header.substr(0, plain_header.find('\n')).find("variant"), std::string::npos);
  // The header states each variant's parameter line and engine version.
  const auto h = nlohmann::json::parse(test::readFile(r.dir / "trials.jsonl").substr(0, test::readFile(r.dir / "trials.jsonl").find('\n')));
  ASSERT_EQ(h.at("variant_params").size(), 2u);
  EXPECT_EQ(h.at("variant_params")[0].get<std::string>().rfind("bullet: bullet 3.", 0), 0u);
  EXPECT_EQ(h.at("variant_params")[1].get<std::string>().rfind("mujoco: mujoco 2.", 0), 0u);
  EXPECT_EQ(h.at("reference_variant"), "bullet");
}

TEST(PhysicsVariantsRun, SummaryFlipsEqualACountFromTrialsJsonl) {
  const VariantRun& r = theRun();
  // Independent count: pair bullet and mujoco lines by (terrain, policy, key).
  std::map<std::string, bool> ref, alt;
  for (const auto& l : trialLines(r.dir)) {
    const auto j = nlohmann::json::parse(l);
    const std::string id = j.at("terrain").get<std::string>() + "/" + j.at("policy").get<std::string>() + "/" +
                           j.at("key").get<std::string>();
    (j.at("variant") == "bullet" ? ref : alt)[id] = j.at("success").get<bool>();
  }
  std::map<std::string, std::pair<int, int>> flips;  // terrain -> (lost, gained)
  for (const auto& [id, ok] : ref) {
    const std::string terrain = id.substr(0, id.find('/'));
    auto& f = flips[terrain];
    f.first += ok && !alt.at(id);
    f.second += !ok && alt.at(id);
  }
  int total_flips = 0;
  for (const auto& [t, f] : flips) total_flips += f.first + f.second;
  ASSERT_GT(total_flips, 0) << "no outcome differs between the engines: the counts below would be vacuous";
  const auto s = nlohmann::json::parse(test::readFile(r.dir / "summary.json"));
  const auto& cells = s.at("physics_variants").at("cells");
  ASSERT_EQ(cells.size(), 2u);
  for (const auto& c : cells) {
    const auto& f = flips.at(c.at("terrain").get<std::string>());
    const auto& mj = c.at("variants")[1];
    ASSERT_EQ(mj.at("variant"), "mujoco");
    EXPECT_EQ(mj.at("paired").get<int>(), 6);
    EXPECT_EQ(mj.at("lost").get<int>(), f.first);
    EXPECT_EQ(mj.at("gained").get<int>(), f.second);
    EXPECT_DOUBLE_EQ(mj.at("flip_rate").get<double>(), (f.first + f.second) / 6.0);
    EXPECT_DOUBLE_EQ(mj.at("p").get<double>(), report::mcnemarExactP(f.first, f.second));
    const auto& bl = c.at("variants")[0];
    EXPECT_EQ(bl.at("lost").get<int>(), 0);
    EXPECT_EQ(bl.at("gained").get<int>(), 0);
  }
  // The cells of the main tables are the reference physics' only: 6 trials each.
  for (const auto& c : s.at("cells")) EXPECT_EQ(c.at("n").get<int>(), 6);
  // report.md, sensitivity.csv and report.html carry the table.
  EXPECT_NE(test::readFile(r.dir / "report.md").find("## Physics sensitivity"), std::string::npos);
  EXPECT_NE(test::readFile(r.dir / "report.html").find("id=\"sensitivity-table\""), std::string::npos);
  std::istringstream csv(test::readFile(r.dir / "sensitivity.csv"));
  int rows = 0;
  for (std::string l; std::getline(csv, l);) rows += !l.empty();
  EXPECT_EQ(rows, 1 + 2 * 2);
  EXPECT_TRUE(fs::exists(r.dir / "physics_flips.png"));
}

TEST(PhysicsVariantsRun, ShardsMergeAndResumeGiveTheWholeRunsLines) {
  const VariantRun& r = theRun();
  const auto whole = trialLines(r.dir);
  const fs::path a = kOut / "shard0", b = kOut / "shard1", m = kOut / "merged", res = kOut / "resumed";
  for (const auto& d : {a, b, m, res}) fs::remove_all(d);
  ASSERT_EQ(run("run " + r.suite.string() + " --shard 0/2 --out " + a.string()), 0);
  ASSERT_EQ(run("run " + r.suite.string() + " --shard 1/2 --out " + b.string()), 0);
  // Round-robin over the canonical order (variant inside policy): both shards hold both variants.
  for (const auto& d : {a, b}) {
    std::set<std::string> variants;
    for (const auto& l : trialLines(d)) variants.insert(nlohmann::json::parse(l).at("variant").get<std::string>());
    EXPECT_EQ(variants.size(), 2u);
  }
  ASSERT_EQ(run("merge " + a.string() + " " + b.string() + " --out " + m.string() + " --no-report"), 0);
  EXPECT_EQ(trialLines(m), whole);
  // Resume: keep the header and the first 5 trials (some of each variant is not guaranteed: the
  // file order is the finishing order), run again with --resume, sort happens at the end.
  fs::create_directories(res);
  std::istringstream in(test::readFile(r.dir / "trials.jsonl"));
  std::string kept, line;
  for (int i = 0; i < 6 && std::getline(in, line); ++i) kept += line + "\n";
  test::writeFile(res, "trials.jsonl", kept);
  ASSERT_EQ(run("run " + r.suite.string() + " --resume --out " + res.string()), 0);
  EXPECT_EQ(trialLines(res), whole);
  // A part of a run with other variants is refused.
  const fs::path other = kOut / "other_variants";
  fs::remove_all(other);
  const fs::path other_suite = test::writeFile(kOut, "other.yaml", runSuite("pv", true) + "  soft: {engine: bullet, "
                                                                                          "contact_stiffness: 9.0e4}\n");
  ASSERT_EQ(run("run " + other_suite.string() + " --shard 1/2 --trials 1 --terrain flat --out " + other.string()), 0);
  EXPECT_NE(run("merge " + a.string() + " " + other.string() + " --out " + (kOut / "never").string()), 0);
}

TEST(PhysicsVariantsRun, AnEngineOverrideRunsTheVariantsTrialsAndCompareReportsTheirFlips) {
  const VariantRun& r = theRun();
  const fs::path mj = kOut / "run_plain_mujoco";
  fs::remove_all(mj);
  ASSERT_EQ(run("run " + r.plain_suite.string() + " --engine mujoco --threads 2 --out " + mj.string()), 0);
  // The mujoco variant's lines are the --engine mujoco run's, apart from the variant field.
  std::vector<std::string> variant_mj;
  for (const auto& l : trialLines(r.dir)) {
    const std::string field = "\"variant\":\"mujoco\",";
    const auto at = l.find(field);
    if (at != std::string::npos) variant_mj.push_back(l.substr(0, at) + l.substr(at + field.size()));
  }
  EXPECT_EQ(variant_mj, trialLines(mj));
  // compare of the two single-engine runs prints the physics table with the variant run's counts.
  const fs::path out = kOut / "compare_engines.md";
  test::shell(kExe + " compare --reference " + r.plain_dir.string() + " --candidate " + mj.string() + " --markdown " +
              out.string() + " > /dev/null 2>&1");
  const std::string md = test::readFile(out);
  EXPECT_NE(md.find("Physics sensitivity: the two runs differ in simulator parameters"), std::string::npos) << md;
  const auto s = nlohmann::json::parse(test::readFile(r.dir / "summary.json"));
  for (const auto& c : s.at("physics_variants").at("cells")) {
    const auto& v = c.at("variants")[1];
    // "| terrain | policy | ref | cand | paired | lost | gained |"
    const std::string row_start = "| " + c.at("terrain").get<std::string>() + " | velocity_ref | ";
    std::size_t at = md.rfind(row_start);  // the physics table is the last one
    ASSERT_NE(at, std::string::npos) << md;
    std::vector<std::string> fields;
    std::istringstream row(md.substr(at, md.find('\n', at) - at));
    for (std::string f; std::getline(row, f, '|');) {
      f.erase(0, f.find_first_not_of(' '));
      f.erase(f.find_last_not_of(' ') + 1);
      if (!f.empty()) fields.push_back(f);
    }
    ASSERT_GE(fields.size(), 7u) << md;
    EXPECT_EQ(fields[4], std::to_string(v.at("paired").get<int>())) << md;
    EXPECT_EQ(fields[5], std::to_string(v.at("lost").get<int>())) << md;
    EXPECT_EQ(fields[6], std::to_string(v.at("gained").get<int>())) << md;
  }
}

// `trace --variant` replays a trial under that variant's physics: its record is the run's line of
// that variant (the run is the independent computation); without --variant, the reference's.
TEST(PhysicsVariantsRun, TraceOfAVariantReplaysThatVariantsRecord) {
  const VariantRun& r = theRun();
  std::map<std::string, std::string> run_line;  // variant -> line of slope_up seed 1 trial 2
  for (const auto& l : trialLines(r.dir)) {
    const auto j = nlohmann::json::parse(l);
    if (j.at("terrain") == "slope_up" && j.at("seed") == 1 && j.at("trial") == 2)
      run_line[j.at("variant").get<std::string>()] = l;
  }
  ASSERT_EQ(run_line.size(), 2u);
  auto traced = [&](const std::string& variant_flag) {
    const fs::path out = kOut / "trace_variant.out";
    EXPECT_EQ(test::shell(kExe + " trace --run " + r.dir.string() + " --terrain slope_up --policy velocity_ref --seed 1 "
                          "--trial 2 --out " + (kOut / "trace_variant.csv").string() + variant_flag + " > " +
                          out.string() + " 2>&1"),
              0)
        << test::readFile(out);
    std::istringstream in(test::readFile(out));
    std::string first;
    std::getline(in, first);
    return first;
  };
  EXPECT_EQ(traced(" --variant mujoco"), run_line["mujoco"]);
  EXPECT_EQ(traced(""), run_line["bullet"]);
  EXPECT_NE(run_line["mujoco"], run_line["bullet"]);
  // A variant the suite does not have is one error naming it and the closest one.
  const fs::path bad = kOut / "trace_bad_variant.out";
  EXPECT_NE(test::shell(kExe + " trace --run " + r.dir.string() + " --terrain slope_up --policy velocity_ref "
                        "--variant mujoko --out " + (kOut / "trace_bad.csv").string() + " > " + bad.string() + " 2>&1"),
            0);
  EXPECT_NE(test::readFile(bad).find("no physics variant 'mujoko' (did you mean 'mujoco'?)"), std::string::npos)
      << test::readFile(bad);
}
