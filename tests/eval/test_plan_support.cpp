// Can a trot's standing diagonal hold the robot? The statics against hand-worked equilibrium and
// finite differences of the forward kinematics, the stage classification, and the stairs finding
// the README quotes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "gecco/eval/episode.hpp"
#include "gecco/eval/plan_reach.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/robot/leg_kinematics.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/terrain.hpp"
#include "test_files.hpp"
#include "support/flat_world.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = GECCO_SOURCE_DIR;
constexpr int LF = 0, LH = 1, RF = 2, RH = 3;  // robot.yaml's feet order

using test::anymal;

terrain::SurfaceMap flatSurface() {
  terrain::Geometry g;
  terrain::Box floor;
  floor.center = Vec3(0, 0, -0.5);
  floor.half_extents = Vec3(3, 2, 0.5);
  g.boxes.push_back(floor);
  return terrain::SurfaceMap(g);
}

// ANYmal's default stance on flat ground (sphere centres 3 cm up), feet in robot.yaml order.
plan::Stage standingStage() {
  plan::Stage st;
  for (const Vec3& c : {Vec3(0.45, 0.1, 0.03), Vec3(-0.45, 0.1, 0.03), Vec3(0.45, -0.1, 0.03), Vec3(-0.45, -0.1, 0.03)}) {
    plan::FootTarget t;
    t.center_W = c;
    st.feet.push_back(t);
  }
  return st;
}

plan::Stage moved(plan::Stage st, std::initializer_list<int> feet, double dx) {
  for (int i : feet) st.feet[static_cast<std::size_t>(i)].center_W.x() += dx;
  return st;
}

// The legs solved for the stance's feet under a level base at T.
VecX legsUnder(const robot::QuadrupedKinematics& kin, const plan::Stage& stance, const Iso3& T) {
  VecX q = kin.defaultJointPos();
  for (int i = 0; i < 4; ++i) {
    const auto ik = kin.inverse(i, T.inverse() * stance.feet[static_cast<std::size_t>(i)].center_W);
    EXPECT_TRUE(ik.reachable) << i;
    kin.setLegJoints(i, ik.q, &q);
  }
  return q;
}

}  // namespace

TEST(PlanSupport, ATrotStepOnFlatGroundIsHeldByTheOtherDiagonalWellInsideTheTorqueLimit) {
  const PlanReachChecker checker(anymal());
  const plan::Stage before = standingStage();
  const StageSupport s = checker.checkSupport(before, moved(before, {LF, RH}, 0.15), flatSurface(), {});
  ASSERT_TRUE(s.applicable);
  EXPECT_EQ(s.stance[0], RF);  // front first
  EXPECT_EQ(s.stance[1], LH);
  ASSERT_TRUE(s.balanced);
  EXPECT_TRUE(s.feasible());
  // Standing on a level diagonal costs ANYmal a small part of its 80 N m: the legs stand nearly
  // plumb under the body, and the weight is shared about evenly.
  EXPECT_LT(s.torque_ratio, 0.5);
  EXPECT_GT(s.hind_share, 0.3);
  EXPECT_LT(s.hind_share, 0.7);
  EXPECT_NEAR(s.pitch, 0.0, 0.1);
  // The cheapest pose stands tall on nearly straight legs, out of the stepping pair's reach; among
  // the poses that also reach the new targets, one costs little more.
  EXPECT_LE(s.torque_ratio, s.torque_ratio_reaching);
  EXPECT_LT(s.torque_ratio_reaching, 0.5);
}

TEST(PlanSupport, OnlyStagesWhereExactlyOneDiagonalStepsAreChecked) {
  const PlanReachChecker checker(anymal());
  const plan::Stage before = standingStage();
  const terrain::SurfaceMap map = flatSurface();
  EXPECT_FALSE(checker.checkSupport(before, moved(before, {LF}, 0.15), map, {}).applicable);           // a crawl step
  EXPECT_FALSE(checker.checkSupport(before, moved(before, {LF, LH}, 0.15), map, {}).applicable);       // a pace step
  EXPECT_FALSE(checker.checkSupport(before, moved(before, {LF, RF}, 0.15), map, {}).applicable);       // a bound step
  EXPECT_FALSE(checker.checkSupport(before, moved(before, {LF, LH, RF, RH}, 0.15), map, {}).applicable);  // a pronk
  EXPECT_FALSE(checker.checkSupport(before, before, map, {}).applicable);                                // nothing moves
  EXPECT_TRUE(checker.checkSupport(before, moved(before, {RF, LH}, 0.15), map, {}).applicable);
}

TEST(PlanSupport, ATorqueLimitBelowWhatTheLegsNeedMakesTheStageNotHoldable) {
  const PlanReachChecker checker(anymal());
  const plan::Stage before = standingStage(), after = moved(before, {LF, RH}, 0.15);
  SupportLimits weak;
  weak.effort_limit = 5.0;
  const StageSupport strong = checker.checkSupport(before, after, flatSurface(), {});
  const StageSupport s = checker.checkSupport(before, after, flatSurface(), weak);
  EXPECT_TRUE(s.balanced);
  EXPECT_FALSE(s.feasible());
  EXPECT_GT(s.torque_ratio, 1.0);
  // The torques do not depend on the limit: the same best pose, the ratio 80 / 5 times larger.
  EXPECT_NEAR(s.torque_ratio, strong.torque_ratio * 16.0, 1e-9);
  EXPECT_EQ(s.pitch, strong.pitch);
  EXPECT_EQ(s.height, strong.height);
}

// The forces against equilibrium worked out by hand, the torques against the virtual work of the
// forces through finite differences of the forward kinematics (not the Jacobian).
TEST(DiagonalStatics, TheForcesBalanceTheWeightAndTheTorquesDoTheirVirtualWork) {
  const PlanReachChecker checker(anymal());
  const robot::QuadrupedKinematics kin(anymal());
  // Feet at a level 0.9 m x 0.2 m stance; the base level at 0.5 m, moved sideways (the legs
  // re-solved under it) until the centre of mass is over the RF-LH line.
  const plan::Stage stand = standingStage();
  VecX q = kin.defaultJointPos();
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(0.03, 0, 0.5);
  const Vec2 pa = stand.feet[RF].center_W.head<2>(), pb = stand.feet[LH].center_W.head<2>();
  const Vec2 normal = Vec2(-(pa - pb).y(), (pa - pb).x()).normalized();
  for (int it = 0; it < 6; ++it) {
    q = legsUnder(kin, stand, T);
    const Vec3 com = T * kin.centerOfMass(q);
    T.translation().head<2>() -= normal * normal.dot(com.head<2>() - pb);
  }
  q = legsUnder(kin, stand, T);
  SupportLimits lim;
  const DiagonalStatics st = checker.diagonalStatics(T, q, RF, LH, lim);
  ASSERT_TRUE(st.balanced);
  const double W = kin.totalMass() * 9.81;
  const Vec3 com = T * kin.centerOfMass(q);
  const Vec3 p[2] = {T * kin.footPosition(RF, kin.legJoints(RF, q)), T * kin.footPosition(LH, kin.legJoints(LH, q))};
  const Vec3 net = st.force_W[0] + st.force_W[1];
  EXPECT_NEAR(net.x(), 0.0, 1e-9);
  EXPECT_NEAR(net.y(), 0.0, 1e-9);
  EXPECT_NEAR(net.z(), W, 1e-6);
  const Vec3 moment = (p[0] - com).cross(st.force_W[0]) + (p[1] - com).cross(st.force_W[1]);
  EXPECT_LT(moment.norm(), 1e-3 * W) << moment.transpose();
  // The base 3 cm ahead of the stance's centre, its COM near its origin: RF carries a little more
  // than half (the moment balance above fixes the share exactly).
  EXPECT_GT(st.share_a, 0.5);
  EXPECT_LT(st.share_a, 0.6);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(st.force_W[k].z(), 0.0);
    EXPECT_LE(st.force_W[k].head<2>().norm(), lim.friction * st.force_W[k].z() + 1e-9);
  }
  // tau_j = -G_j - f . dp/dq_j: the work the joint does against the ground's push.
  const Vec3 g_B = T.linear().transpose() * Vec3(0, 0, -1);
  const int legs[2] = {RF, LH};
  double largest = 0.0;
  for (int k = 0; k < 2; ++k) {
    const Vec3 ql = kin.legJoints(legs[k], q);
    const Vec3 grav = kin.legGravityTorque(legs[k], ql, g_B, 9.81);
    const Vec3 f_B = T.linear().transpose() * st.force_W[k];
    for (int j = 0; j < 3; ++j) {
      constexpr double h = 1e-6;
      Vec3 a = ql, b = ql;
      a[j] += h;
      b[j] -= h;
      const Vec3 dp = (kin.footPosition(legs[k], a) - kin.footPosition(legs[k], b)) / (2 * h);
      EXPECT_NEAR(st.torque[k][j], -grav[j] - f_B.dot(dp), 1e-5) << "leg " << legs[k] << " joint " << j;
      largest = std::max(largest, std::abs(st.torque[k][j]));
    }
  }
  EXPECT_NEAR(st.torque_ratio, largest / lim.effort_limit, 1e-12);
}

TEST(DiagonalStatics, ACentreOfMassOffTheDiagonalHasNoBalance) {
  const PlanReachChecker checker(anymal());
  const robot::QuadrupedKinematics kin(anymal());
  const plan::Stage stand = standingStage();
  // Both diagonals of the 0.9 m x 0.2 m stance cross at its centre: a base 8 cm to the left of it
  // puts the centre of mass about 8 cm off each (the COM lies within a few mm of the base origin).
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(0, 0.08, 0.5);
  const VecX q = legsUnder(kin, stand, T);
  EXPECT_FALSE(checker.diagonalStatics(T, q, RF, LH, {}).balanced);
  EXPECT_FALSE(checker.diagonalStatics(T, q, LF, RH, {}).balanced);
}

// The finding the README quotes: on the paper's 0.20 m flights a pose exists for every trot stage
// whose standing diagonal holds the robot well inside 80 N m, but only pitched beyond the flight;
// with the pitch held to the contact reference's 0.35 rad, many stages have no balanced pose.
TEST(PlanSupport, TheStairsTrotStagesAreHoldableOnlyWithThePitchOfTheFlight) {
  Suite suite = loadSuite(kSrc + "/bench/smoke.yaml");
  SuiteOverrides o;
  o.terrains = {"stairs_up"};
  o.num_seeds = 1;
  o.trials_per_seed = 1;
  applyOverrides(suite, o);
  SupportLimits free_pitch, capped;
  capped.max_pitch = 0.35;
  const auto a = checkSuiteSupport(suite, anymal(), 2, free_pitch), b = checkSuiteSupport(suite, anymal(), 2, capped);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  int applicable = 0, held = 0, held_capped = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < a[0].stages.size(); ++k) {
    if (!a[0].stages[k].applicable || a[0].progress[k] < 1.5) continue;  // on the flight
    ++applicable;
    held += a[0].stages[k].feasible();
    held_capped += b[0].stages[k].feasible();
    worst = std::max(worst, a[0].stages[k].torque_ratio);
  }
  ASSERT_GT(applicable, 20);
  EXPECT_EQ(held, applicable);
  EXPECT_LT(worst, 0.6);
  EXPECT_LT(held_capped, 0.8 * applicable);
}

TEST(PlanSupportCommand, SummarisesEachTerrainWritesOneRowPerStageAndRefusesBadInputWithoutAFile) {
  const fs::path out = fs::path(GECCO_TEST_OUTPUT_DIR) / "plan_support";
  fs::create_directories(out);
  const std::string exe = GECCO_BENCH_EXE;
  const fs::path csv = out / "support.csv", log = out / "support.txt";
  fs::remove(csv);
  ASSERT_EQ(test::shell(exe + " plan support " + kSrc + "/bench/smoke.yaml --terrain flat --seeds 1 --trials 1 --csv " +
                        csv.string() + " > " + log.string()),
            0);
  const std::string text = test::readFile(log);
  EXPECT_NE(text.find("effort limit 80.0 N m"), std::string::npos) << text;
  EXPECT_NE(text.find(" 0 not holdable"), std::string::npos) << text;
  const std::string rows = test::readFile(csv);
  EXPECT_EQ(rows.rfind("terrain,seed,trial,stage,progress,applicable,balanced,feasible,torque_ratio,", 0), 0u);
  const Suite suite = loadSuite(kSrc + "/bench/smoke.yaml");
  std::vector<std::string> feet;
  for (const auto& f : anymal().config.feet) feet.push_back(f.name);
  const TrialKey key{suite.seed, "flat", 0, 0};
  const terrain::Terrain tr = terrain::generate(terrain::loadTerrainSpec("flat"), key);
  const auto plan = plan::planForTrial(key, tr.course, tr.surface, suite.planner, trialStart(suite, tr.course, key), feet);
  EXPECT_EQ(static_cast<std::size_t>(std::count(rows.begin(), rows.end(), '\n')), plan.stages.size() + 1);

  const fs::path never = out / "never.csv";
  EXPECT_NE(test::shell(exe + " plan support " + kSrc + "/bench/smoke.yaml --terrain flat --friction -1 --csv " +
                        never.string() + " 2> " + log.string()),
            0);
  EXPECT_NE(test::readFile(log).find("friction"), std::string::npos) << test::readFile(log);
  EXPECT_FALSE(fs::exists(never));
}
