// The reach placement of contact-ref's stairs variant (policies/contact_ref_stairs.yaml): the
// search for a base pose whose legs reach their footholds (and its nose-up and nose-down bounds),
// the step-down swing that travels before it descends, the swing's outward bulge, the policy
// file's nose-up caps, the gate that leaves level plans to the usual placement, and a real trial on
// a 0.10 m flight that contact_ref does not climb.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "../eval/test_files.hpp"
#include "episode.hpp"
#include "standing_input.hpp"
#include "gecco/core/config.hpp"
#include "gecco/core/types.hpp"
#include "gecco/policy/reference/contact_ref.hpp"
#include "gecco/policy/reference/trot_core.hpp"

using namespace gecco;
using namespace gecco::policy::reference;
using namespace refctl_test;

namespace {

const QuadrupedKinematics& kin() { return anymalKinematics(); }

// The default pose's hips (HFE origins), leg lengths and foot points, base frame.
ReachQuery defaultQuery() { return defaultReachQuery(kin()); }

double hipToFoot(const ReachQuery& q, const ReachPose& p, int i) {
  const Mat3 Ry = Eigen::AngleAxisd(p.pitch, Vec3::UnitY()).toRotationMatrix();
  return (Ry * q.hips_B[i] + Vec3(p.shift, 0, p.height) - q.feet_H[i]).norm();
}

}  // namespace

TEST(ReachPlacement, TheDefaultFeetTiltedAndRaisedAsARigidBodyGiveBackTheTiltAndTheRise) {
  // Every foothold is where the default pose puts it under a base pitched -0.3 rad (nose up) and
  // raised 0.1 m: that pose fits every leg exactly, so it is the optimum whatever the weights.
  ReachQuery q = defaultQuery();
  const Mat3 Ry = Eigen::AngleAxisd(-0.3, Vec3::UnitY()).toRotationMatrix();
  for (auto& f : q.feet_H) f = Ry * f + Vec3(0, 0, 0.1);
  q.pitch_ref = -0.3;
  const ReachPose p = reachPlacement(q);
  EXPECT_NEAR(p.pitch, -0.3, 1e-9);
  EXPECT_NEAR(p.height, 0.1, 1e-6);
  EXPECT_NEAR(p.shift, 0.0, 1e-9);
  EXPECT_NEAR(p.cost, 0.0, 1e-9);
}

TEST(ReachPlacement, FrontFootholdsFarBelowPitchTheNoseDownAndBringEveryLegWithinReach) {
  // A step down for the front pair: 0.3 m below the hind feet. Level, no height puts both pairs
  // within 0.58 m (contact_ref_stairs' reach_leg_max) of their hips; the pose found is pitched nose
  // down and every leg reaches.
  constexpr double kLegMax = 0.58;
  ReachQuery q = defaultQuery();
  for (int i = 0; i < kin().numLegs(); ++i)
    if (kin().isFront(i)) q.feet_H[i].z() -= 0.3;
  ReachQuery level = q;
  level.max_pitch = 0.0;
  const ReachPose flat = reachPlacement(level);
  double worst_flat = 0.0;
  for (int i = 0; i < kin().numLegs(); ++i) worst_flat = std::max(worst_flat, hipToFoot(level, flat, i));
  EXPECT_GT(worst_flat, kLegMax);

  // The pitch is drawn towards the targets' slope, as the controller asks (fore to hind, 0.3 m down).
  double run = 0.0;
  for (int i = 0; i < kin().numLegs(); ++i) run += (kin().isFront(i) ? 0.5 : -0.5) * q.feet_H[i].x();
  q.pitch_ref = std::atan2(0.3, run);
  const ReachPose p = reachPlacement(q);
  EXPECT_GT(p.pitch, 0.2);
  for (int i = 0; i < kin().numLegs(); ++i) EXPECT_LE(hipToFoot(q, p, i), kLegMax) << kin().footName(i);
}

TEST(ReachPlacement, TheNoseUpAndNoseDownEndsOfThePitchRangeAreCappedEachByItsOwnBound) {
  // Front footholds 0.3 m above (below) the default ones want the nose well up (down). With the
  // nose-up end at 0.2 rad and the nose-down end at 0.7, the climb stops at -0.2 and the descent
  // goes past 0.2; the other way round, the reverse. Without max_pitch_up the range is symmetric.
  auto pitchFor = [](double front_dz, double up, double down) {
    ReachQuery q = defaultQuery();
    for (int i = 0; i < kin().numLegs(); ++i)
      if (kin().isFront(i)) q.feet_H[i].z() += front_dz;
    q.pitch_weight = 0.0;
    q.max_pitch = down;
    q.max_pitch_up = up;
    return reachPlacement(q).pitch;
  };
  EXPECT_NEAR(pitchFor(0.3, 0.2, 0.7), -0.2, 1e-9);
  EXPECT_GT(pitchFor(-0.3, 0.2, 0.7), 0.25);
  EXPECT_NEAR(pitchFor(-0.3, 0.7, 0.2), 0.2, 1e-9);
  EXPECT_LT(pitchFor(0.3, 0.7, 0.2), -0.25);
  EXPECT_NEAR(pitchFor(0.3, -1.0, 0.2), -0.2, 1e-9);
  EXPECT_NEAR(pitchFor(-0.3, -1.0, 0.2), 0.2, 1e-9);
}

TEST(ContactRefParamsFile, TheTableSetsTheKeysGivenKeepsTheRestAndNamesABadKey) {
  // The stairs variant's nose-up cap alone: the other fields keep the struct's defaults; a cap
  // outside [0, 1.2] rad and a key not in the table are refused naming the key.
  const ContactRefParams d;
  const ContactRefParams with =
      readParams(ConfigNode::loadString("max_pitch_up: 0.7\n", "p.yaml"), contactRefParamTable(), d);
  EXPECT_DOUBLE_EQ(with.max_pitch_up, 0.7);
  EXPECT_DOUBLE_EQ(with.shift_timeout, 1.0);
  EXPECT_DOUBLE_EQ(with.push_gain, 5.0);
  EXPECT_DOUBLE_EQ(with.max_push, 0.05);
  EXPECT_DOUBLE_EQ(with.capture_tolerance, 0.006);
  for (const char* bad : {"max_pitch_up: 1.5\n", "max_pitch_down: 0.4\n"}) {
    try {
      readParams(ConfigNode::loadString(bad, "p.yaml"), contactRefParamTable(), d);
      FAIL() << "taken: " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(bad).substr(0, std::string(bad).find(':'))), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("p.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(SwingProfile, AStepDownTravelsBeforeItDescends) {
  // Lift-off 0.2 m behind and 0.1 m above the target. With travel_end 0.65 the foot is over the
  // target at its apex at 65 % of the swing; the default profile is still 8 % of the way short.
  SwingProfile early{Vec3(-0.2, 0, 0.1), 0.18, 0.2};
  early.travel_end = 0.65;
  const Vec3 a = swingOffset(early, 0.65), b = swingOffset(early, 0.55);
  EXPECT_NEAR(a.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(a.z(), 0.18, 1e-12);
  EXPECT_NEAR(b.z(), 0.18, 1e-12);
  EXPECT_NEAR(swingOffset(early, 1.0).norm(), 0.0, 1e-12);
  const SwingProfile usual{Vec3(-0.2, 0, 0.1), 0.18, 0.2};
  const Vec3 c = swingOffset(usual, 0.65);
  EXPECT_NEAR(c.x(), -0.2 * (1.0 - smoothstep(0.5 / 0.7)), 1e-12);
  EXPECT_LT(c.x(), -0.01);
}

TEST(SwingProfile, ABulgeMovesThePathSidewaysUntilTheTravelEndsAndLeavesTheRestAlone) {
  SwingProfile plain{Vec3(-0.15, 0.02, -0.15), 0.23, 0.2};
  SwingProfile bulged = plain;
  bulged.bulge_y = 0.1;
  const double te = plain.travel_end;
  for (double s : {0.0, 0.1, 0.25, 0.5, 0.75, 0.85, 0.9, 1.0}) {
    const Vec3 d = swingOffset(bulged, s) - swingOffset(plain, s);
    EXPECT_NEAR(d.x(), 0.0, 1e-12) << s;
    EXPECT_NEAR(d.z(), 0.0, 1e-12) << s;
    EXPECT_NEAR(d.y(), s < te ? 0.1 * std::sin(M_PI * s / te) : 0.0, 1e-12) << s;
  }
  EXPECT_NEAR(swingOffset(bulged, te / 2).y() - swingOffset(plain, te / 2).y(), 0.1, 1e-12);
  EXPECT_NEAR(swingOffset(bulged, 1.0).norm(), 0.0, 1e-12);
  EXPECT_LT((swingOffset(bulged, 0.0) - plain.d0).norm(), 1e-12);
}

namespace {
// Joint targets of 60 steps of a standing robot whose targets are offset by `front` (front feet)
// and `hind`, by contact_ref_stairs (placement) or contact_ref.
std::vector<VecX> stand(bool placement, const Vec3& front, const Vec3& hind) {
  const ControlTiming timing{0.02, 9.81};
  std::unique_ptr<ContactRefController> c =
      placement ? std::make_unique<ContactRefStairsController>(kin(), ContactRefParams{}, timing)
                : std::make_unique<ContactRefController>(kin(), ContactRefParams{}, timing);
  ReferenceInput in = standingInput(kin());
  for (int i = 0; i < kin().numLegs(); ++i) in.error_B[i] = kin().isFront(i) ? front : hind;
  std::vector<VecX> out;
  for (int k = 0; k < 60; ++k) out.push_back(c->step(in));
  return out;
}
}  // namespace

TEST(ContactRefStairsReach, LevelTargetsAreLeftToTheUsualPlacementAndSpreadOnesOutOfReachAreNot) {
  // Targets a step ahead, level: every leg within reach, the placement stays out (same targets to
  // the last bit). The front targets 0.35 m down as well: out of reach, the placement moves the body.
  EXPECT_EQ(stand(true, Vec3(0.1, 0, 0), Vec3(0.1, 0, 0)), stand(false, Vec3(0.1, 0, 0), Vec3(0.1, 0, 0)));
  const auto with = stand(true, Vec3(0.1, 0, -0.35), Vec3(0.1, 0, 0));
  const auto without = stand(false, Vec3(0.1, 0, -0.35), Vec3(0.1, 0, 0));
  EXPECT_GT((with.back() - without.back()).norm(), 0.05);
}

TEST(ContactRefStairsReach, TheStairsVariantClimbsATenCentimetreFlightThatContactRefDoesNot) {
  // One trial of bench/stairs_sweep.yaml's 0.10 m flight for each policy, through the runner: the
  // variant walks the 5 m (in about 42 s), contact_ref falls on the flight (about 2.7 m).
  const std::string dir = GECCO_TEST_OUTPUT_DIR "/refctl/reach_stairs";
  std::filesystem::remove_all(dir);
  const std::string cmd = std::string(GECCO_BENCH_EXE) + " -q run " GECCO_SOURCE_DIR "/bench/stairs_sweep.yaml" +
                          " --terrain stairs_up_10 --seeds 1 --trials 1 -j 2 --out " + dir +
                          " --policy contact_ref_stairs=" GECCO_SOURCE_DIR "/policies/contact_ref_stairs.yaml" +
                          " --only contact_ref_stairs,contact_ref > /dev/null";
  ASSERT_EQ(test::shell(cmd), 0) << cmd;
  std::ifstream in(dir + "/trials.jsonl");
  std::string line;
  std::getline(in, line);  // header
  std::map<std::string, nlohmann::json> by_policy;
  while (std::getline(in, line)) {
    const auto r = nlohmann::json::parse(line);
    by_policy[r["policy"].get<std::string>()] = r;
  }
  ASSERT_EQ(by_policy.size(), 2u);
  EXPECT_TRUE(by_policy["contact_ref_stairs"]["success"].get<bool>()) << by_policy["contact_ref_stairs"].dump();
  EXPECT_FALSE(by_policy["contact_ref"]["success"].get<bool>()) << by_policy["contact_ref"].dump();
  EXPECT_LT(by_policy["contact_ref"]["distance"].get<double>(), 4.0);
}
