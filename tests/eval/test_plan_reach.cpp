// Can the robot stand on a plan's stages? The checker's verdicts against geometry worked out by
// hand from the URDF, and the poses it finds against Bullet's own collision detection.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/plan_reach.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/terrain.hpp"
#include "test_files.hpp"
#include "support/flat_world.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = GECCO_SOURCE_DIR;

using test::anymal;

std::vector<std::string> footNames() {
  std::vector<std::string> n;
  for (const auto& f : anymal().config.feet) n.push_back(f.name);
  return n;
}

// The smoke suite's planner on one terrain: its trial (0, t) plan and terrain.
struct TrialPlan {
  terrain::Terrain terrain;
  plan::ContactPlan plan;
};
TrialPlan trialPlan(const std::string& terrain_name, int t) {
  const Suite suite = loadSuite(kSrc + "/bench/smoke.yaml");
  const TrialKey key{suite.seed, terrain_name, 0, static_cast<std::uint32_t>(t)};
  TrialPlan out{terrain::generate(terrain::loadTerrainSpec(terrain_name), key), {}};
  out.plan = plan::planForTrial(key, out.terrain.course, out.terrain.surface, suite.planner,
                                trialStart(suite, out.terrain.course, key), footNames());
  return out;
}

// A stage with every foot at ANYmal's default stance on flat ground at z = 0 (sphere centres 3 cm up).
plan::Stage standingStage() {
  plan::Stage st;
  for (const Vec3& c : {Vec3(0.45, 0.1, 0.03), Vec3(-0.45, 0.1, 0.03), Vec3(0.45, -0.1, 0.03), Vec3(-0.45, -0.1, 0.03)}) {
    plan::FootTarget t;
    t.center_W = c;
    t.radius = 0.1;
    st.feet.push_back(t);
  }
  return st;  // robot.yaml feet order: LF, LH, RF, RH
}

terrain::Geometry floorWithWall(double wall_height) {
  terrain::Geometry g;
  terrain::Box floor;
  floor.center = Vec3(0, 0, -0.5);
  floor.half_extents = Vec3(3, 2, 0.5);
  g.boxes.push_back(floor);
  if (wall_height > 0) {
    // Across the course between the fore and the hind feet, 10 cm thick.
    terrain::Box wall;
    wall.center = Vec3(0, 0, 0.5 * wall_height);
    wall.half_extents = Vec3(0.05, 2, 0.5 * wall_height);
    g.boxes.push_back(wall);
  }
  return g;
}

}  // namespace

TEST(PlanReach, TheDefaultStanceOnFlatGroundIsReachableWithTheFeetInTheirRegions) {
  const PlanReachChecker checker(anymal());
  const terrain::SurfaceMap map(floorWithWall(0.0));
  const plan::Stage st = standingStage();
  const StageReach r = checker.checkStage(st, map);
  ASSERT_TRUE(r.reachable);
  EXPECT_TRUE(r.legs_out_of_reach.empty());
  ASSERT_EQ(r.feet_W.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_LE((r.feet_W[i] - st.feet[i].center_W).norm(), 0.1 + 1e-9) << i;
  EXPECT_EQ(r.q.size(), 12);
}

// ANYmal C's legs reach at most thigh 0.285 m + shank-to-foot 0.35 m = 0.64 m from the HFE axis
// (URDF: KFE 0.285 m below HFE, the foot 0.338 m below KFE with 0.088 m sideways), and the HFE
// axes of a fore and a hind leg are 0.72 m apart: no pose spans 2.2 m between LF and LH.
TEST(PlanReach, AFootTargetBeyondTheLegsSpanMakesTheStageUnreachableAndNamesTheLeg) {
  const PlanReachChecker checker(anymal());
  const terrain::SurfaceMap map(floorWithWall(0.0));
  plan::Stage st = standingStage();
  st.feet[0].center_W.x() = 1.75;  // LF: 2.2 m ahead of LH
  const StageReach r = checker.checkStage(st, map);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(std::find(r.legs_out_of_reach.begin(), r.legs_out_of_reach.end(), 0), r.legs_out_of_reach.end());
  // Where the feet are is reachable again (the checker is not simply refusing long stances).
  st.feet[0].center_W.x() = 0.6;
  EXPECT_TRUE(checker.checkStage(st, map).reachable);
}

// A wall between the fore and the hind feet: the base (0.18 m tall, its origin in the middle) has to
// pass over it. Over 0.2 m it stands at 0.29 m or more with its hips 0.3-0.6 m above the feet: fine.
// Over 0.6 m the hips are at least 0.69 m up, beyond the legs' 0.64 m: no pose.
TEST(PlanReach, TheBodyMustClearTheTerrainUnderIt) {
  const PlanReachChecker checker(anymal());
  const plan::Stage st = standingStage();
  const StageReach low = checker.checkStage(st, terrain::SurfaceMap(floorWithWall(0.2)));
  ASSERT_TRUE(low.reachable);
  EXPECT_GE(low.p_WB.z(), 0.2 + 0.09);
  EXPECT_FALSE(checker.checkStage(st, terrain::SurfaceMap(floorWithWall(0.6))).reachable);
}

TEST(PlanReach, EveryStageOfTheFlatAndStairsEvaluationPlansCanBeStoodOn) {
  // The finding the README quotes: the planner's stairs plans are not what stops the reference
  // controller; a pose pitched with the flight stands on every stage.
  Suite suite = loadSuite(kSrc + "/bench/smoke.yaml");
  SuiteOverrides o;
  o.terrains = {"flat", "stairs_up", "stairs_down"};
  o.num_seeds = 1;
  o.trials_per_seed = 2;
  applyOverrides(suite, o);
  const auto all = checkSuitePlans(suite, anymal(), 2);
  ASSERT_EQ(all.size(), 6u);
  for (const auto& r : all) {
    EXPECT_GT(r.reach.stages.size(), 40u);
    EXPECT_EQ(r.reach.unreachable(), 0) << suite.terrains[r.terrain_index].name << " trial " << r.trial;
    EXPECT_EQ(r.progress.size(), r.reach.stages.size());
  }
  // On the flight the poses found pitch with it (nose up on the way up, down on the way down).
  const auto pitchOnFlight = [&](int terrain_index) {
    double s = 0;
    int k = 0;
    for (const auto& r : all)
      if (r.terrain_index == terrain_index)
        for (std::size_t i = 0; i < r.reach.stages.size(); ++i)
          if (r.progress[i] > 1.5) s += r.reach.stages[i].pitch, ++k;
    return s / std::max(k, 1);
  };
  EXPECT_LT(pitchOnFlight(1), -0.3);
  EXPECT_GT(pitchOnFlight(2), 0.3);
}

TEST(PlanReach, TheResultDoesNotDependOnTheThreadCount) {
  Suite suite = loadSuite(kSrc + "/bench/smoke.yaml");
  SuiteOverrides o;
  o.terrains = {"stairs_down", "stepping_stones"};
  o.num_seeds = 1;
  o.trials_per_seed = 2;
  applyOverrides(suite, o);
  const auto one = checkSuitePlans(suite, anymal(), 1), two = checkSuitePlans(suite, anymal(), 2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].terrain_index, two[k].terrain_index);
    EXPECT_EQ(one[k].trial, two[k].trial);
    ASSERT_EQ(one[k].reach.stages.size(), two[k].reach.stages.size());
    for (std::size_t i = 0; i < one[k].reach.stages.size(); ++i) {
      EXPECT_EQ(one[k].reach.stages[i].p_WB, two[k].reach.stages[i].p_WB);
      EXPECT_EQ(one[k].reach.stages[i].q, two[k].reach.stages[i].q);
    }
  }
}

// The independent check: the pose found for a stage on the stairs, put into Bullet, touches the
// terrain with the four feet only, each inside its target region.
TEST(PlanReach, APoseFoundOnTheStairsTouchesTheTerrainInBulletWithTheFeetOnly) {
  const TrialPlan tp = trialPlan("stairs_up", 0);
  const PlanReachChecker checker(anymal());
  sim::World world(anymal());
  world.addTerrain(tp.terrain.geometry);
  int checked = 0;
  for (std::size_t s = 0; s < tp.plan.stages.size() && checked < 6; s += 4) {
    const auto& st = tp.plan.stages[s];
    if (!st.base || plan::courseProgress(tp.terrain.course, st.base->p_W) < 1.2) continue;
    const StageReach r = checker.checkStage(st, tp.terrain.surface);
    ASSERT_TRUE(r.reachable) << "stage " << s;
    world.reset(r.p_WB, r.q_WB, r.q);
    for (int k = 0; k < 2; ++k) world.step();
    const robot::RobotState state = world.state();
    std::vector<double> foot_force(state.body_contact_force.size(), 0.0);
    for (std::size_t f = 0; f < state.feet.size(); ++f) {
      EXPECT_TRUE(state.feet[f].contact) << "stage " << s << " foot " << f;
      EXPECT_LE((state.feet[f].p_W - st.feet[f].center_W).norm(), st.feet[f].radius) << "stage " << s << " foot " << f;
      foot_force[static_cast<std::size_t>(anymal().model.frame(anymal().config.feet[f].frame).body)] +=
          state.feet[f].normal_force;
    }
    for (std::size_t b = 0; b < foot_force.size(); ++b)
      EXPECT_LE(state.body_contact_force[b] - foot_force[b], 1.0) << "stage " << s << " body " << b;
    EXPECT_FALSE(state.terminating_contact) << "stage " << s;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(PlanReach, APlanWhoseFeetAreNotTheRobotsIsRefused) {
  const TrialPlan tp = trialPlan("flat", 0);
  plan::ContactPlan p = tp.plan;
  std::swap(p.foot_names[0], p.foot_names[1]);
  const PlanReachChecker checker(anymal());
  try {
    checker.check(p, tp.terrain.surface);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("LF_FOOT"), std::string::npos) << e.what();
  }
}

TEST(PlanReachCommand, SummarisesEachTerrainWritesOneRowPerStageAndRefusesBadInputWithoutAFile) {
  const fs::path out = fs::path(GECCO_TEST_OUTPUT_DIR) / "plan_reach";
  fs::create_directories(out);
  const std::string exe = GECCO_BENCH_EXE;
  const fs::path csv = out / "reach.csv", log = out / "reach.txt";
  fs::remove(csv);
  ASSERT_EQ(test::shell(exe + " plan reach " + kSrc + "/bench/smoke.yaml --terrain flat --terrain stairs_down --seeds 1 --trials 1 --csv " +
               csv.string() + " > " + log.string()),
            0);
  const std::string text = test::readFile(log);
  EXPECT_NE(text.find("planner stance 0.9054 x 0.200 m"), std::string::npos) << text;
  EXPECT_NE(text.find("stairs_down"), std::string::npos) << text;
  EXPECT_NE(text.find("0 unreachable"), std::string::npos) << text;
  // One row per stage of the two plans, after the header.
  std::size_t stages = trialPlan("flat", 0).plan.stages.size() + trialPlan("stairs_down", 0).plan.stages.size();
  const std::string rows = test::readFile(csv);
  EXPECT_EQ(static_cast<std::size_t>(std::count(rows.begin(), rows.end(), '\n')), stages + 1);
  EXPECT_EQ(rows.rfind("terrain,seed,trial,stage,progress,reachable,pitch,height,fore_aft,legs_out_of_reach\n", 0), 0u);

  const fs::path never = out / "never.csv";
  EXPECT_NE(test::shell(exe + " plan reach " + kSrc + "/bench/smoke.yaml --terrain no_such_terrain --csv " + never.string() +
               " 2> " + log.string()),
            0);
  EXPECT_NE(test::readFile(log).find("no_such_terrain"), std::string::npos) << test::readFile(log);
  EXPECT_FALSE(fs::exists(never));
}

// The stage metric's plan lengths: each trial's entry is the stage count of the plan that trial's
// episode gets (its terrain from the key, its start and step length), found under its own terrain
// name and key hash whatever the thread count; the velocity policy follows no plan.
TEST(PlanLengths, EachTrialsEntryIsTheLengthOfThePlanItsEpisodeGets) {
  Suite suite = loadSuite(kSrc + "/bench/smoke.yaml");
  suite.terrains = {suite.terrains[0], suite.terrains[4]};  // flat, stairs_up
  suite.num_seeds = 2;
  suite.trials_per_seed = 3;
  const PlanLengths one = planLengths(suite, anymal(), 1);
  const PlanLengths two = planLengths(suite, anymal(), 2);
  EXPECT_EQ(one.plan_policies, (std::vector<std::string>{"contact_ref"}));
  EXPECT_FALSE(one.followsPlan("velocity_ref"));
  ASSERT_EQ(one.stages.size(), 12u);
  EXPECT_EQ(one.stages, two.stages);
  std::set<int> lengths;
  for (const auto& t : suite.terrains) {
    const terrain::TerrainSpec spec = terrain::loadTerrainSpec(t.spec);
    for (std::uint32_t s = 0; s < 2; ++s)
      for (std::uint32_t i = 0; i < 3; ++i) {
        const TrialKey key{suite.seed, t.name, s, i};
        const terrain::Terrain tr = terrain::generate(spec, key);
        const int n = static_cast<int>(trialPlan(suite, key, tr, footNames()).stages.size());
        EXPECT_EQ(one.of(t.name, key.hash()), n) << t.name << " " << s << " " << i;
        lengths.insert(n);
      }
  }
  EXPECT_GT(lengths.size(), 1u);  // the step length (and the stairs) make plans of different lengths
  EXPECT_EQ(one.of("flat", 12345), -1);
}
