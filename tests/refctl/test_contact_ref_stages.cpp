// contact_ref's step, stage by stage (contact_ref.hpp): planBody, filterBody, gait, swing,
// reachDown, push and the joint stage's friction limit and force split, each fed hand-made inputs
// of a robot standing in the default pose and checked against values worked out here (closed-form
// filters, geometry by hand, forces through a numeric Jacobian), not the controller's own output.
#include <gtest/gtest.h>

#include <cmath>

#include "episode.hpp"
#include "standing_input.hpp"
#include "gecco/core/types.hpp"
#include "gecco/policy/reference/contact_ref.hpp"
#include "gecco/policy/reference/trot_core.hpp"

using namespace gecco;
using namespace gecco::policy::reference;
using namespace refctl_test;

namespace {

const QuadrupedKinematics& kin() { return anymalKinematics(); }
constexpr double kDt = 0.02, kG = 9.81;
const ControlTiming kTiming{kDt, kG};

// Parameters with the feedforward off: joint targets are then the IK of the foot commands.
ContactRefParams ikOnly() {
  ContactRefParams p;
  p.feedforward_stiffness = 0.0;
  return p;
}

// Foot point by forward kinematics; its Jacobian by central differences (not footJacobian).
Mat3 numericJacobian(int leg, const Vec3& q) {
  Mat3 J;
  for (int j = 0; j < 3; ++j) {
    Vec3 a = q, b = q;
    a[j] += 1e-6;
    b[j] -= 1e-6;
    J.col(j) = (kin().footPosition(leg, a) - kin().footPosition(leg, b)) / 2e-6;
  }
  return J;
}

// The ground's force on the foot that a PD of stiffness kp pushing from q to q_des implies, with
// the leg's weight carried: kp (q_des - q) + gravity torque = -J^T f, solved exactly.
Vec3 impliedForce(int leg, const VecX& q, const VecX& q_des, double kp) {
  const Vec3 qm = kin().legJoints(leg, q);
  const Vec3 tau = kp * (kin().legJoints(leg, q_des) - qm) + kin().legGravityTorque(leg, qm, Vec3(0, 0, -1), kG);
  return -numericJacobian(leg, qm).transpose().inverse() * tau;
}

// The target for which a PD of stiffness kp at q makes the ground push the foot with f (the
// inverse of impliedForce, through the same numeric Jacobian).
VecX targetForForce(const VecX& q, int leg, const Vec3& f, double kp, VecX q_des) {
  const Vec3 qm = kin().legJoints(leg, q);
  const Vec3 tau = -numericJacobian(leg, qm).transpose() * f - kin().legGravityTorque(leg, qm, Vec3(0, 0, -1), kG);
  kin().setLegJoints(leg, qm + tau / kp, &q_des);
  return q_des;
}

ReferenceInput standing() { return standingInput(kin()); }
using C = ContactRefController;

Vec3 commandedFoot(const VecX& q_des, int leg) { return kin().footPosition(leg, kin().legJoints(leg, q_des)); }

}  // namespace

TEST(ContactRefJointStage, TheFrictionLimitKeepsEachStanceFootsForceInsideTheCone) {
  const double kp = 150.0, mu = 0.4;
  const VecX q = kin().defaultJointPos();
  VecX q_des = q;
  // Leg 0 pushes down and hard backwards (far outside the cone), leg 1 pushes down with a little
  // sideways force (inside it), leg 2 pulls the ground, leg 3 is outside the cone but not held.
  q_des = targetForForce(q, 0, Vec3(-120, 0, 100), kp, q_des);
  q_des = targetForForce(q, 1, Vec3(10, 5, 150), kp, q_des);
  q_des = targetForForce(q, 2, Vec3(0, 0, -60), kp, q_des);
  q_des = targetForForce(q, 3, Vec3(-120, 0, 100), kp, q_des);
  const Vec3 f0 = impliedForce(0, q, q_des, kp);
  ASSERT_NEAR((f0 - Vec3(-120, 0, 100)).norm(), 0.0, 1e-6);  // the two helpers are inverses

  VecX limited = q_des;
  limitToFriction(kin(), q, Vec3(0, 0, -1), kG, {true, true, true, false}, mu, kp, &limited);

  // Leg 0 ends on the cone (the damped solve inside makes it a few percent off the exact one),
  // with its vertical push kept.
  const Vec3 g0 = impliedForce(0, q, limited, kp);
  EXPECT_NEAR(g0.head<2>().norm() / g0.z(), mu, 0.05 * mu);
  EXPECT_NEAR(g0.z(), f0.z(), 0.1 * std::abs(f0.z()));
  // Leg 1 inside the cone and leg 3 (not held) are left exactly as they were.
  EXPECT_EQ(kin().legJoints(1, limited), kin().legJoints(1, q_des));
  EXPECT_EQ(kin().legJoints(3, limited), kin().legJoints(3, q_des));
  // Leg 2 no longer pulls: what is left of the 60 N is the damped solve's error along the leg
  // (its smallest singular value, ~0.12 m/rad, against the 0.05 m damping).
  EXPECT_LT(impliedForce(2, q, limited, kp).norm(), 0.15 * 60.0);
}

TEST(ContactRefJointStage, APushIsSharedOverTheStanceFeetWithItsMomentTakenByTheirLoads) {
  // Each foot where it stands, all four in stance, level: the joint targets' implied forces
  // (through a numeric Jacobian) must carry the weight, add up to the push, and leave no moment
  // about the COM around the horizontal axes, the push's own moment at the feet included.
  const double kp = 150.0;
  const VecX q = kin().defaultJointPos();
  std::vector<Vec3> cmd;
  for (int i = 0; i < kin().numLegs(); ++i) cmd.push_back(kin().footPosition(i, kin().legJoints(i, q)));
  const Vec2 push(30.0, -20.0);
  const VecX q_des = jointTargets(kin(), q, Vec3(0, 0, -1), kG, cmd, {true, true, true, true}, kp, push);
  const Vec3 com = kin().centerOfMass(q);
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  for (int i = 0; i < kin().numLegs(); ++i) {
    const Vec3 f = impliedForce(i, q, q_des, kp);
    EXPECT_GT(f.z(), 0.0) << "leg " << i;
    force += f;
    moment += (cmd[i] - com).cross(f);
  }
  EXPECT_NEAR(force.x(), push.x(), 1e-3);
  EXPECT_NEAR(force.y(), push.y(), 1e-3);
  EXPECT_NEAR(force.z(), kin().totalMass() * 9.81, 1e-3);
  EXPECT_NEAR(moment.x(), 0.0, 1e-3);
  EXPECT_NEAR(moment.y(), 0.0, 1e-3);
}


TEST(ContactRefPush, AVelocityErrorIsPushedAgainstAtPushGainUpToItsCapOfTheWeight) {
  // m push_gain |e| against e below the cap; above it the cap, max_push of the weight, along e.
  ContactRefParams p;
  const C c(kin(), p, kTiming);
  const double m = kin().totalMass();
  const Vec2 small = c.push(Vec2(0.01, 0.0));
  EXPECT_NEAR(small.x(), m * 5.0 * 0.01, 1e-9);
  EXPECT_NEAR(small.y(), 0.0, 1e-12);
  const Vec2 big = c.push(Vec2(0.0, -0.3));
  EXPECT_NEAR(big.y(), -0.05 * m * 9.81, 1e-9);
  EXPECT_NEAR(big.x(), 0.0, 1e-12);
}

TEST(ContactRefPlanBody, TheGoalPointsAtTheTargetsCentreAlongTheirAxisAndSlope) {
  // Every target 0.1 m ahead of its default foot, the fore ones 0.05 m up: the body is asked for
  // position_gain x 0.1 m/s forward, no yaw, and a nose-up pitch of atan(0.05 / fore-hind distance).
  C c(kin(), ikOnly(), kTiming);
  const ReferenceInput in = standing();
  const TrotCore::Sensed s = c.sense(in);
  std::vector<Vec3> target;
  Vec3 fore = Vec3::Zero(), hind = Vec3::Zero();
  for (int i = 0; i < kin().numLegs(); ++i) {
    target.push_back(in.foot_B[i] + Vec3(0.1, 0, kin().isFront(i) ? 0.05 : 0.0));
    (kin().isFront(i) ? fore : hind) += in.foot_B[i] / 2.0;
  }
  const double length = (fore - hind).head<2>().norm();  // ~0.9 m for ANYmal C's default pose
  const double rise = fore.z() - hind.z() + 0.05;          // the default feet's own difference plus the step
  const double mean_z = (fore.z() + hind.z()) / 2.0 + 0.025;
  const C::BodyGoal g = c.planBody(s, target);
  EXPECT_NEAR(g.v.x(), 2.0 * 0.1, 1e-9);
  EXPECT_NEAR(g.v.y(), 0.0, 1e-9);
  EXPECT_NEAR(g.w, 0.0, 1e-9);
  EXPECT_NEAR(g.pitch, -std::atan2(rise, length), 1e-9);
  EXPECT_NEAR(g.centre.z(), mean_z, 1e-9);
  EXPECT_TRUE(g.apply_aim);
  // Far ahead the speed saturates at max_speed; a 0.4 m climb over the body length caps the
  // nose-up pitch at max_pitch_up.
  for (auto& t : target) t.x() += 1.0;
  for (int i = 0; i < kin().numLegs(); ++i)
    if (kin().isFront(i)) target[i].z() += 0.35;
  const C::BodyGoal far = c.planBody(s, target);
  EXPECT_NEAR(far.v.norm(), 0.4, 1e-9);
  EXPECT_NEAR(far.pitch, -0.35, 1e-12);
}

TEST(ContactRefPlanBody, TargetsTurnedAboutTheBodyAskForYawAtYawGainUpToItsCap) {
  C c(kin(), ikOnly(), kTiming);
  const ReferenceInput in = standing();
  const TrotCore::Sensed s = c.sense(in);
  for (double yaw : {0.1, 0.5}) {
    const Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    std::vector<Vec3> target;
    for (const Vec3& f : in.foot_B) target.push_back(R * f);
    EXPECT_NEAR(c.planBody(s, target).w, std::min(2.0 * yaw, 0.5), 1e-9) << yaw;
  }
}

TEST(ContactRefFilterBody, HeightPitchAndSpeedFollowAStepAsFirstOrderLags) {
  // A step of the goal (centre 0.04 m up, pitch 0.1 rad, speed 0.3 m/s) after a first, level
  // step: after k more steps each has covered 1 - (1 - a)^k of it, a = dt / time constant
  // (0.5 s for height and pitch, 0.6 s for the speed); the base does not move (v_H = 0).
  C c(kin(), ikOnly(), kTiming);
  const TrotCore::Sensed s = c.sense(standing());
  C::BodyGoal g;
  g.centre = Vec3(0, 0, -0.5);
  const C::BodyPose first = c.filterBody(s, g);
  EXPECT_NEAR(first.ground, -0.5, 1e-12);  // the first step initialises the filter
  g.centre.z() = -0.46;
  g.pitch = 0.1;
  g.v = Vec2(0.3, 0.0);
  const double a = kDt / 0.5, b = kDt / 0.6;
  C::BodyPose pose;
  for (int k = 1; k <= 50; ++k) {
    pose = c.filterBody(s, g);
    const double done = 1.0 - std::pow(1.0 - a, k);
    EXPECT_NEAR(pose.ground, -0.5 + 0.04 * done, 1e-12) << k;
    EXPECT_NEAR(pose.pitch, 0.1 * done, 1e-12) << k;
    EXPECT_NEAR(pose.v_plan.x(), 0.3 * (1.0 - std::pow(1.0 - b, k)), 1e-12) << k;
  }
}

TEST(ContactRefFilterBody, TheHeightFilterHoldsItsTargetInTheWorldWhileTheBaseRises) {
  // The goal's centre relative to the base drops as fast as the base rises (a fixed world
  // target): the filtered ground relative to the base then drops with it, exactly.
  C c(kin(), ikOnly(), kTiming);
  ReferenceInput in = standing();
  in.v_B = Vec3(0, 0, 0.1);
  const TrotCore::Sensed s = c.sense(in);
  C::BodyGoal g;
  g.centre = Vec3(0, 0, -0.5);
  for (int k = 0; k < 20; ++k) {
    const C::BodyPose pose = c.filterBody(s, g);
    EXPECT_NEAR(pose.ground, g.centre.z(), 1e-12) << k;
    g.centre.z() -= 0.1 * kDt;
  }
}

namespace {
// Steps `c` on `in` until LF lifts off (at most 400 steps), then clears LF's contact so that its
// swing runs its full time. Returns the policy step (1-based) that lifted it, -1 if none did.
int liftOffLf(C& c, ReferenceInput& in) {
  int lifted = -1;
  for (int k = 1; k <= 400 && lifted < 0; ++k) {
    c.step(in);
    if (c.swinging(0)) lifted = k;
  }
  in.contact[0] = false;
  return lifted;
}
const int kSettleSteps = static_cast<int>(std::ceil(ContactRefParams{}.settle_time / kDt)) + 1;
}  // namespace

TEST(ContactRefReachDown, AStanceFootWithoutContactIsSentStraightDownFromWhereItIs) {
  // After the settle time, LF loses contact: from that step its command is 5 mm below where it
  // stands (the body is level); the other legs' commands are those of a controller whose LF kept
  // its contact.
  ContactRefController lost(kin(), ikOnly(), kTiming), held(kin(), ikOnly(), kTiming);
  ReferenceInput in = standing();
  for (int k = 0; k < kSettleSteps; ++k) lost.step(in), held.step(in);
  ReferenceInput off = in;
  off.contact[0] = false;
  for (int k = 1; k <= 3; ++k) {
    const VecX a = lost.step(off), b = held.step(in);
    const Vec3 d = commandedFoot(a, 0) - in.foot_B[0];
    EXPECT_NEAR(d.z(), -0.005, 1e-6) << "step " << k;
    EXPECT_LT(d.head<2>().norm(), 1e-6) << "step " << k;
    for (int i = 1; i < kin().numLegs(); ++i)
      EXPECT_LT((commandedFoot(a, i) - commandedFoot(b, i)).norm(), 1e-9) << "leg " << i;
  }
}

TEST(ContactRefSwing, TheReachCapIsMeasuredFromTheFootsDefaultPlaceUnderThePitchedBody) {
  // The body pitched 0.5 rad nose down (as on slope_down) and LF's target 0.15 m behind where the
  // default pose puts that foot in the gravity-aligned frame: well within max_reach of it, but
  // 0.45 m from the body-frame place, which a cap measured there pulls 0.13 m forward.
  C c(kin(), ikOnly(), kTiming);
  ReferenceInput in = standing();
  const double pitch = 0.5;
  const Mat3 R_WB = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
  in.g_B = R_WB.transpose() * Vec3(0, 0, -1);
  const Mat3 R_HB = horizontalFromBase(in.g_B);
  ASSERT_LT((R_HB - R_WB).norm(), 1e-9);  // no yaw: the gravity-aligned frame is the world's
  const int leg = 0;
  ASSERT_TRUE(kin().isFront(leg) && kin().isLeft(leg));
  const Vec3 nominal_H = R_HB * in.foot_B[leg];
  const Vec3 target_H = nominal_H - Vec3(0.15, 0, 0);
  ASSERT_GT((target_H.head<2>() - in.foot_B[leg].head<2>()).norm(), ContactRefParams{}.max_reach + 0.1);
  in.error_B[leg] = R_HB.transpose() * target_H - in.foot_B[leg];
  in.satisfied[leg] = false;

  liftOffLf(c, in);
  ASSERT_TRUE(c.swinging(leg)) << "LF never lifted off";
  const int steps = static_cast<int>(std::lround(ContactRefParams{}.swing_time / kDt));
  VecX q_des;
  for (int s = 1; s < steps; ++s) q_des = c.step(in);
  const Vec3 goal_H = R_HB * commandedFoot(q_des, leg);
  // Only the Raibert correction (capped at max_correction) separates goal and target.
  EXPECT_LT((goal_H.head<2>() - target_H.head<2>()).norm(), ContactRefParams{}.max_correction + 1e-6);
  EXPECT_NEAR(goal_H.z(), target_H.z(), ContactRefParams{}.land_speed * kDt + 1e-3);
}

namespace {
ReferenceInput lfStepsAhead(C& c, double step) {
  ReferenceInput in = standing();
  in.error_B[0] = Vec3(step, 0, 0);
  in.satisfied[0] = false;
  liftOffLf(c, in);
  return in;
}
}  // namespace

TEST(ContactRefSwing, ALongStepGetsALongerSwingAndAShortOneTheNormalTime) {
  // Steps in the air after lift-off until the swing's time is up (the landing phase begins).
  auto swingSteps = [&](double step) {
    C c(kin(), ikOnly(), kTiming);
    ReferenceInput in = lfStepsAhead(c, step);
    EXPECT_TRUE(c.swinging(0));
    VecX prev = c.step(in);
    // In the landing phase the command descends at land_speed: count steps until it does.
    for (int k = 2; k < 200; ++k) {
      const VecX q = c.step(in);
      const Vec3 d = commandedFoot(q, 0) - commandedFoot(prev, 0);
      prev = q;
      if (std::abs(d.z() + ContactRefParams{}.land_speed * kDt) < 1e-6) return k;
    }
    return -1;
  };
  const int n_short = swingSteps(-0.15), n_long = swingSteps(-0.31);
  ASSERT_GT(n_short, 0);
  ASSERT_GT(n_long, 0);
  // 0.15 m: 0.2 s, ten calls after lift-off; 0.31 m: (0.31 - 0.22) / 0.9 = 0.1 s more, five steps.
  EXPECT_EQ(n_short, 10);
  EXPECT_NEAR(n_long - n_short, 5, 1.0);
}

TEST(ContactRefSwing, TheSwingsEndLeansBackAgainstTheFootsOwnVelocity) {
  // Two controllers fed the same LF swing, one told LF's joints move its foot forward at 0.5 m/s
  // (joint velocities through a numeric Jacobian; nothing else reads them): from the swing's last
  // 15 % on, its command lies landing_damping x 0.5 m/s further back; before, they agree.
  C a(kin(), ikOnly(), kTiming), b(kin(), ikOnly(), kTiming);
  ReferenceInput ia = lfStepsAhead(a, 0.15), ib = lfStepsAhead(b, 0.15);
  ASSERT_TRUE(a.swinging(0) && b.swinging(0));
  const int steps = static_cast<int>(std::lround(ContactRefParams{}.swing_time / kDt));
  for (int s = 2; s <= steps; ++s) {  // the lift-off step was s = 1 (0.1 of the swing)
    const Vec3 qd_leg = numericJacobian(0, kin().legJoints(0, ia.q)).inverse() * Vec3(0.5, 0, 0);
    kin().setLegJoints(0, qd_leg, &ia.qd);
    const Vec3 d = commandedFoot(a.step(ia), 0) - commandedFoot(b.step(ib), 0);
    if (s / 10.0 <= kSwingTravelEnd + 1e-9) {
      EXPECT_LT(d.norm(), 1e-9) << "step " << s;
    } else {
      EXPECT_NEAR(d.x(), -0.05 * 0.5, 1e-4) << "step " << s;
      EXPECT_NEAR(d.y(), 0.0, 1e-4) << "step " << s;
    }
  }
}

TEST(ContactRefStairsSwing, StepUpsBulgeOutwardsStepDownsTravelFirstAndLevelStepsAreLeftAlone) {
  // The stairs variant's profile: lift-off 0.15 m below the goal (d0.z < -0.05) bulges 0.1 m
  // outwards (left legs +y, right legs -y); 0.10 m above it (d0.z > 0.05) travels by 0.65 of the
  // swing; level, neither. contact_ref's own profile never does either.
  ContactRefStairsController st(kin(), ikOnly(), kTiming);
  C plain(kin(), ikOnly(), kTiming);
  C::LegState L;
  L.d0 = Vec3(-0.2, 0, -0.15);
  L.apex = 0.23;
  for (int leg = 0; leg < kin().numLegs(); ++leg) {
    const SwingProfile up = st.swingProfile(leg, L);
    EXPECT_DOUBLE_EQ(up.bulge_y, kin().isLeft(leg) ? 0.1 : -0.1) << leg;
    EXPECT_DOUBLE_EQ(up.travel_end, kSwingTravelEnd);
    EXPECT_DOUBLE_EQ(plain.swingProfile(leg, L).bulge_y, 0.0);
  }
  L.d0 = Vec3(-0.2, 0, 0.1);
  EXPECT_DOUBLE_EQ(st.swingProfile(0, L).travel_end, 0.65);
  EXPECT_DOUBLE_EQ(st.swingProfile(0, L).bulge_y, 0.0);
  EXPECT_DOUBLE_EQ(plain.swingProfile(0, L).travel_end, kSwingTravelEnd);
  L.d0 = Vec3(-0.2, 0, 0.02);
  EXPECT_DOUBLE_EQ(st.swingProfile(0, L).travel_end, kSwingTravelEnd);
  EXPECT_DOUBLE_EQ(st.swingProfile(0, L).bulge_y, 0.0);
  EXPECT_EQ(st.swingProfile(0, L).d0, L.d0);
  EXPECT_DOUBLE_EQ(st.swingProfile(0, L).apex, 0.23);
}

namespace {
// Policy steps until LF lifts off, its target `ahead_H` m ahead of where it stands (gravity-aligned
// frame), the body pitched `pitch` rad nose down; -1 if it does not within 400 steps. The capture
// point counts as on the support line wherever it is, so only the reach gate holds the pair back.
int stepsToLiftOff(const Vec3& ahead_H, double pitch) {
  ContactRefParams p = ikOnly();
  p.capture_tolerance = 0.5;
  p.shift_timeout = 5.0;
  C c(kin(), p, kTiming);
  ReferenceInput in = standing();
  in.g_B = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix().transpose() * Vec3(0, 0, -1);
  const Mat3 R_HB = horizontalFromBase(in.g_B);
  in.error_B[0] = R_HB.transpose() * ahead_H;
  in.satisfied[0] = false;
  return liftOffLf(c, in);
}

// The first step a pair may lift off at: the one after the start's settling time (0.4 s).
constexpr int kFirstLiftOff = 21;
}  // namespace

TEST(ContactRefGait, APairWaitsInDoubleSupportWhileAGoalLiesBeyondLiftReachOfItsFootsPlace) {
  const double reach = 0.2;
  EXPECT_EQ(stepsToLiftOff(Vec3(reach - 0.03, 0, 0), 0.0), kFirstLiftOff);
  // Beyond it the body is still in these observations, so the goal never comes within reach: the
  // pair goes when the double support times out (5 s here). Behind the foot as well as ahead.
  // (The double support's clock is a sum of dt: it may pass 5 s a step late.)
  for (double x : {reach + 0.03, -reach - 0.03}) {
    const int k = stepsToLiftOff(Vec3(x, 0, 0), 0.0);
    EXPECT_TRUE(k == 250 || k == 251) << x << ": " << k;
  }
  // Sideways offsets do not count (the planner's stance is 0.2 m narrower than the default pose's).
  EXPECT_EQ(stepsToLiftOff(Vec3(0.1, -0.2, 0), 0.0), kFirstLiftOff);
}

TEST(ContactRefGait, LiftReachIsMeasuredFromTheFootsPlaceWithTheLegsPlumbUnderThePitchedBody) {
  // Pitched 0.26 rad nose down (slope_down's 15 degrees), the default pose leans the front legs
  // back: the foot stands ~0.13 m behind the place its hip's plumb line gives. A goal at that place
  // plus 0.1 m is within lift reach of it (not of the foot's default-pose place); one at the plumb
  // place plus lift reach + 0.03 m waits.
  const double pitch = 0.26, reach = 0.2;
  const Mat3 R_HB = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
  const Vec3 foot_B = kin().footPosition(0, kin().legJoints(0, kin().defaultJointPos()));
  const double lean = (R_HB * Vec3(foot_B.x(), foot_B.y(), 0.0)).x() - (R_HB * foot_B).x();
  ASSERT_GT(lean, 0.1);
  ASSERT_GT(lean + 0.1, reach);
  EXPECT_EQ(stepsToLiftOff(Vec3(lean + 0.1, 0, 0), pitch), kFirstLiftOff);
  EXPECT_GE(stepsToLiftOff(Vec3(lean + reach + 0.03, 0, 0), pitch), 250);
}

TEST(ContactRefGait, APairLiftsOffOnlyOnceTheCapturePointReachesTheOtherPairsLine) {
  // The body drifting sideways at 0.3 m/s puts the capture point sqrt(h / g) x 0.3 m off every
  // diagonal's line (~7 cm, far beyond the 6 mm tolerance): the pair waits for the shift_timeout
  // (1 s of double support), and the gait asks the body to move towards the line meanwhile.
  C c(kin(), ikOnly(), kTiming);
  ReferenceInput in = standing();
  in.error_B[0] = Vec3(0.1, 0, 0);
  in.satisfied[0] = false;
  in.v_B = Vec3(0, 0.3, 0);
  const int k = liftOffLf(c, in);
  EXPECT_TRUE(k == 50 || k == 51) << k;  // 1 s of double support counted from the first step
}
