// Plan files: round trips bit for bit, and bad files give errors that name file, line and key.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/plan/gait.hpp"
#include "gecco/plan/plan_io.hpp"
#include "gecco/plan/sampler.hpp"

using namespace gecco;
using namespace gecco::plan;

namespace {

// A plan whose numbers have no short decimal form, so a lossy writer would show.
ContactPlan awkwardPlan() {
  Rng rng(12345);
  ContactPlan p;
  p.foot_names = defaultFootNames();
  for (int s = 0; s < 7; ++s) {
    Stage st;
    st.independent = s % 3 == 1;
    for (int i = 0; i < 4; ++i) {
      FootTarget t;
      t.center_W = Vec3(rng.normal(0, 3), rng.uniform(-1, 1) / 3.0, 1e-7 * rng.uniform());
      t.radius = 0.1 + rng.uniform() * 1e-3;
      t.duration = 1 + static_cast<int>(rng.uniformInt(0, 60));
      t.mode = (s + i) % 5 == 0 ? ContactMode::Manipulation : ContactMode::Ground;
      st.feet.push_back(t);
    }
    if (s % 2 == 0) st.base = BaseTarget{Vec3(M_PI * s, -1.0 / 3.0, 0.55 + 1e-15), -2.0 / 7.0};
    p.stages.push_back(st);
  }
  p.stages[2].feet[1].center_W.x() = -0.0;
  p.stages[3].feet[0].center_W.y() = 1e300;
  p.stages[3].feet[2].center_W.y() = 5e-300;
  return p;
}

bool bitEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectBitEqual(const ContactPlan& a, const ContactPlan& b) {
  ASSERT_EQ(a.foot_names, b.foot_names);
  ASSERT_EQ(a.stages.size(), b.stages.size());
  for (std::size_t s = 0; s < a.stages.size(); ++s) {
    const Stage &x = a.stages[s], &y = b.stages[s];
    EXPECT_EQ(x.independent, y.independent);
    ASSERT_EQ(x.base.has_value(), y.base.has_value());
    if (x.base) {
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(bitEqual(x.base->p_W[k], y.base->p_W[k]));
      EXPECT_TRUE(bitEqual(x.base->yaw, y.base->yaw));
    }
    for (std::size_t i = 0; i < x.feet.size(); ++i) {
      for (int k = 0; k < 3; ++k)
        EXPECT_TRUE(bitEqual(x.feet[i].center_W[k], y.feet[i].center_W[k])) << "stage " << s << " foot " << i;
      EXPECT_TRUE(bitEqual(x.feet[i].radius, y.feet[i].radius));
      EXPECT_EQ(x.feet[i].duration, y.feet[i].duration);
      EXPECT_EQ(x.feet[i].mode, y.feet[i].mode);
    }
  }
}

std::filesystem::path outDir() {
  const std::filesystem::path d = std::filesystem::path(GECCO_TEST_OUTPUT_DIR) / "plan";
  std::filesystem::create_directories(d);
  return d;
}

// Parses `text` as a plan named `name` and returns the ConfigError it raises.
ConfigError parseError(const std::string& text, const std::string& name = "bad.yaml") {
  try {
    parsePlan(text, name);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ConfigError("", 0, "", "");
}

const char* kGood = R"(foot_names: [A, B]
stages:
  - feet:
      A: {center: [0, 0, 0]}
      B: {center: [1, 0, 0], radius: 0.2, duration: 4, mode: manipulation}
)";

}  // namespace

TEST(PlanIo, JsonRoundTripIsBitExact) {
  const ContactPlan p = awkwardPlan();
  const ContactPlan q = parsePlan(planToJson(p), "mem.json");
  expectBitEqual(p, q);
  EXPECT_EQ(p, q);
  EXPECT_EQ(planToJson(q), planToJson(p));  // and the text is stable
}

TEST(PlanIo, YamlRoundTripIsBitExact) {
  const ContactPlan p = awkwardPlan();
  const ContactPlan q = parsePlan(planToYaml(p), "mem.yaml");
  expectBitEqual(p, q);
  EXPECT_EQ(planToYaml(q), planToYaml(p));
}

TEST(PlanIo, FilesRoundTripInBothFormatsAndAcrossThem) {
  GaitLayout g;
  g.gait = Gait::Trot;
  g.step_length = 0.17123456789;
  g.distance = 1.0;
  const ContactPlan p = layoutGait(g);
  for (const char* ext : {".json", ".yaml", ".yml"}) {
    const auto f = outDir() / (std::string("roundtrip") + ext);
    savePlan(p, f);
    expectBitEqual(p, loadPlan(f));
  }
  // JSON -> YAML -> JSON gives the same JSON text.
  const auto via = parsePlan(planToYaml(parsePlan(planToJson(p), "a.json")), "b.yaml");
  EXPECT_EQ(planToJson(via), planToJson(p));
}

TEST(PlanIo, DefaultsForOptionalFields) {
  const ContactPlan p = parsePlan(kGood, "good.yaml");
  ASSERT_EQ(p.stages.size(), 1u);
  EXPECT_EQ(p.stages[0].feet[0].radius, 0.1);
  EXPECT_EQ(p.stages[0].feet[0].duration, 1);
  EXPECT_EQ(p.stages[0].feet[0].mode, ContactMode::Ground);
  EXPECT_FALSE(p.stages[0].independent);
  EXPECT_FALSE(p.stages[0].base.has_value());
  EXPECT_EQ(p.stages[0].feet[1].radius, 0.2);
  EXPECT_EQ(p.stages[0].feet[1].duration, 4);
  EXPECT_EQ(p.stages[0].feet[1].mode, ContactMode::Manipulation);
}

TEST(PlanIo, MissingFootNamesFileLineAndKey) {
  const ConfigError e = parseError(R"(foot_names: [A, B]
stages:
  - feet:
      A: {center: [0, 0, 0]}
  - feet:
      A: {center: [0, 0, 0]}
      B: {center: [0, 0, 0]}
)", "plans/mine.yaml");
  EXPECT_EQ(e.file(), "plans/mine.yaml");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "stages[0].feet");
  EXPECT_NE(std::string(e.what()).find("foot 'B' is missing"), std::string::npos) << e.what();
}

TEST(PlanIo, NegativeDurationAndRadiusAreErrors) {
  {
    const ConfigError e = parseError(R"(foot_names: [A]
stages:
  - feet:
      A: {center: [0, 0, 0], duration: -3}
)");
    EXPECT_EQ(e.key(), "stages[0].feet.A.duration");
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("-3"), std::string::npos) << e.what();
  }
  {
    const ConfigError e = parseError(R"(foot_names: [A]
stages:
  - feet:
      A:
        center: [0, 0, 0]
        radius: -0.1
)");
    EXPECT_EQ(e.key(), "stages[0].feet.A.radius");
    EXPECT_EQ(e.line(), 6);
  }
  EXPECT_EQ(parseError("foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0, 0], duration: 0}}\n").key(),
            "stages[0].feet.A.duration");
  EXPECT_EQ(parseError("foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0, 0], radius: 0}}\n").key(),
            "stages[0].feet.A.radius");
}

TEST(PlanIo, UnknownKeysAreErrors) {
  struct Row {
    const char* text;
    const char* key;
  };
  const std::vector<Row> rows = {
      {"foot_names: [A]\nstages: []\ncolour: red\n", "colour"},
      {"foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0, 0]}}\n    speed: 2\n", "stages[0].speed"},
      {"foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0, 0], radus: 0.1}}\n", "stages[0].feet.A.radus"},
      // A foot the plan does not declare is an unknown key too.
      {"foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0, 0]}, Z: {center: [0, 0, 0]}}\n",
       "stages[0].feet.Z"},
      {"foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0, 0]}}\n    base: {position: [0, 0, 0], roll: 1}\n",
       "stages[0].base.roll"},
  };
  for (const Row& r : rows) {
    const ConfigError e = parseError(r.text);
    EXPECT_EQ(e.key(), r.key) << e.what();
  }
}

TEST(PlanIo, OtherBadInput) {
  // Wrong centre size, unknown mode, duplicate foot, wrong format tag, JSON syntax.
  EXPECT_EQ(parseError("foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0]}}\n").key(),
            "stages[0].feet.A.center");
  EXPECT_EQ(parseError("foot_names: [A]\nstages:\n  - feet: {A: {center: [0, 0, 0], mode: hover}}\n").key(),
            "stages[0].feet.A.mode");
  EXPECT_EQ(parseError("foot_names: [A, A]\nstages: []\n").key(), "foot_names");
  EXPECT_EQ(parseError("format: something-else\nfoot_names: [A]\nstages: []\n").key(), "format");
  EXPECT_EQ(parseError("foot_names: [A]\n").key(), "stages");
  const ConfigError syn = parseError("{\"foot_names\": [\"A\"],\n \"stages\": [\n", "x.json");
  EXPECT_EQ(syn.file(), "x.json");
  EXPECT_THROW(loadPlan(outDir() / "does_not_exist.json"), ConfigError);
  EXPECT_THROW(savePlan(parsePlan(kGood, "g"), outDir() / "plan.txt"), Error);
}

TEST(PlanIo, JsonFilesReportLinesToo) {
  const ConfigError e = parseError(R"({
  "foot_names": ["A"],
  "stages": [
    {"feet": {"A": {"center": [0, 0, 0], "duration": -1}}}
  ]
})", "p.json");
  EXPECT_EQ(e.file(), "p.json");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "stages[0].feet.A.duration");
}

TEST(PlanIo, SampledPlansRoundTrip) {
  for (std::uint32_t t = 0; t < 20; ++t) {
    Rng rng = Rng::forKey(TrialKey{1, "flat", 0, t}, "plan_sample");
    const ContactPlan p = samplePlan(rng, StartPose{});
    expectBitEqual(p, parsePlan(planToJson(p), "s.json"));
    expectBitEqual(p, parsePlan(planToYaml(p), "s.yaml"));
  }
}

// Limits that protect the machine: too many stages are refused at the 'stages' key, and a file too
// large to parse safely before a byte of it is parsed.
namespace {
std::string stagesText(std::size_t n) {
  std::string t = "foot_names: [A]\nstages:\n";
  for (std::size_t i = 0; i < n; ++i) t += "  - feet: {A: {center: [0, 0, 0]}}\n";
  return t;
}
}  // namespace

TEST(PlanLimits, MoreStagesThanTheLimitAreRefusedAtTheStagesKey) {
  const ConfigError e = parseError(stagesText(kMaxPlanStages + 1), "plans/long.yaml");
  EXPECT_EQ(e.line(), 3);  // the list begins on the line after "stages:"
  EXPECT_EQ(e.key(), "stages");
  EXPECT_NE(std::string(e.what()).find("10001 stages; the limit is 10000"), std::string::npos) << e.what();
  EXPECT_EQ(parsePlan(stagesText(kMaxPlanStages), "plans/long.yaml").stages.size(), 10000u);
}

TEST(PlanLimits, AFileOfTenToTheSevenStagesIsRefusedBeforeItIsRead) {
  // 10^7 stages are about 5 GB of text; a sparse file of that size costs no disk, and the refusal
  // must come from its size alone (reading it would take minutes, parsing it hundreds of GB).
  const auto f = outDir() / "ten_million_stages.json";
  std::ofstream(f).close();
  std::filesystem::resize_file(f, 5'000'000'000ull);
  try {
    loadPlan(f);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), f.string());
    EXPECT_NE(std::string(e.what()).find("a plan file of 5000000000 bytes; the limit is 8388608 bytes (8 MiB"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(f);
  // One byte over the limit in memory: refused by size, not by its (invalid) content.
  const ConfigError e = parseError(std::string(kMaxPlanFileBytes + 1, '['), "mem.json");
  EXPECT_NE(std::string(e.what()).find("a plan file of 8388609 bytes"), std::string::npos) << e.what();
}
