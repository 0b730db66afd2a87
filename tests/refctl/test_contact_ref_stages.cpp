// contact-ref's legs (kind contact_trot): the friction limit on each stance foot's force, the
// low-pass on the body's height target, the reach for lost ground, and the swing's reach cap. The
// controller is fed hand-made observations of a robot standing in the default pose; what it asks
// of the legs is read back from its joint targets by forward kinematics.
#include <gtest/gtest.h>

#include <cmath>

#include "episode.hpp"
#include "standing_input.hpp"
#include "gecco/core/types.hpp"
#include "gecco/policy/reference/common.hpp"
#include "gecco/policy/reference/contact_trot.hpp"
#include "gecco/policy/reference/leg_kinematics.hpp"

using namespace gecco;
using namespace gecco::policy::reference;
using namespace refctl_test;

namespace {

const QuadrupedKinematics& kin() { return anymalKinematics(); }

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
  const Vec3 tau = kp * (kin().legJoints(leg, q_des) - qm) + kin().legGravityTorque(leg, qm, Vec3(0, 0, -1));
  return -numericJacobian(leg, qm).transpose().inverse() * tau;
}

// The target for which a PD of stiffness kp at q makes the ground push the foot with f (the
// inverse of impliedForce, through the same numeric Jacobian).
VecX targetForForce(const VecX& q, int leg, const Vec3& f, double kp, VecX q_des) {
  const Vec3 qm = kin().legJoints(leg, q);
  const Vec3 tau = -numericJacobian(leg, qm).transpose() * f - kin().legGravityTorque(leg, qm, Vec3(0, 0, -1));
  kin().setLegJoints(leg, qm + tau / kp, &q_des);
  return q_des;
}

ContactTrotInput standing() { return standingInput(kin()); }

Vec3 commandedFoot(const VecX& q_des, int leg) { return kin().footPosition(leg, kin().legJoints(leg, q_des)); }

}  // namespace

TEST(ContactTrotStance, TheFrictionLimitKeepsEachStanceFootsForceInsideTheCone) {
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
  limitToFriction(kin(), q, Vec3(0, 0, -1), {true, true, true, false}, mu, kp, &limited);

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

TEST(ContactTrotStance, APushIsSharedOverTheStanceFeetWithItsMomentTakenByTheirLoads) {
  // Each foot where it stands, all four in stance, level: the joint targets' implied forces
  // (through a numeric Jacobian) must carry the weight, add up to the push, and leave no moment
  // about the COM around the horizontal axes, the push's own moment at the feet included.
  const double kp = 150.0;
  const VecX q = kin().defaultJointPos();
  std::vector<Vec3> cmd;
  for (int i = 0; i < kin().numLegs(); ++i) cmd.push_back(kin().footPosition(i, kin().legJoints(i, q)));
  const Vec2 push(30.0, -20.0);
  const VecX q_des = jointTargets(kin(), q, Vec3(0, 0, -1), cmd, {true, true, true, true}, kp, push);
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

TEST(ContactTrotStance, ABodyDriftingSidewaysInFourFootStanceIsPushedBackByTheCappedForce) {
  // Two controllers alike but for the push, fed the same standing robot drifting sideways at
  // 0.3 m/s: their joint targets differ by exactly the push, against the drift, at its cap
  // (m x push_gain x 0.3 m/s is three times max_push x the weight).
  ContactTrotParams p;
  p.feedforward_stiffness = 150.0;
  p.slip_guard = 0.0;  // the cone limit would act on both
  ContactTrotParams off = p;
  off.push_gain = 0.0;
  ASSERT_GT(p.push_gain * 0.3, 2.0 * p.max_push * 9.81);
  ContactTrotController pushed(kin(), p), plain(kin(), off);
  ContactTrotInput in = standing();
  const int settle = static_cast<int>(std::ceil(p.settle_time / p.dt)) + 1;
  for (int k = 0; k < settle; ++k) pushed.step(in), plain.step(in);
  in.v_B = Vec3(0.0, 0.3, 0.0);
  const VecX a = pushed.step(in), b = plain.step(in);
  Vec3 diff = Vec3::Zero();
  for (int i = 0; i < kin().numLegs(); ++i) {
    EXPECT_FALSE(pushed.swinging(i));
    diff += impliedForce(i, in.q, a, p.feedforward_stiffness) - impliedForce(i, in.q, b, p.feedforward_stiffness);
  }
  EXPECT_NEAR(diff.y(), -p.max_push * kin().totalMass() * 9.81, 1e-3);
  EXPECT_NEAR(diff.x(), 0.0, 1e-3);
  EXPECT_NEAR(diff.z(), 0.0, 1e-3);
}

TEST(ContactTrotStance, ARiserRaisesTheBodyTargetGraduallyAndThenFully) {
  // All four targets 4 cm up at once (a step smaller than the stance drive's per-step cap,
  // max_translation): without the filter the whole correction goes into the first step.
  auto run = [](double filter) {
    ContactTrotParams p;
    p.target_filter = filter;
    p.slip_guard = 0.0;
    p.feedforward_stiffness = 0.0;  // joint targets = IK of the foot commands, nothing added
    ContactTrotController c(kin(), p);
    ContactTrotInput in = standing();
    const int settle = static_cast<int>(std::ceil(p.settle_time / p.dt)) + 1;
    VecX before;
    for (int k = 0; k < settle + 5; ++k) before = c.step(in);
    for (auto& e : in.error_B) e = Vec3(0, 0, 0.04);
    std::vector<double> drop;  // how far the stance feet are sent down relative to the body, per step
    for (int k = 0; k < 150; ++k) drop.push_back(commandedFoot(before, 0).z() - commandedFoot(c.step(in), 0).z());
    return drop;
  };
  const auto filtered = run(0.5), raw = run(0.0);
  EXPECT_NEAR(raw[0], 1.5 * 0.04, 1e-6);  // kicked: pose_gain x the whole rise
  EXPECT_LT(filtered[0], 0.3 * raw[0]);  // eased
  EXPECT_GT(filtered[0], 0.0);
  // The filtered target reaches the same height: after 3 s (six time constants) the command is
  // the unfiltered one.
  EXPECT_NEAR(filtered.back(), raw.back(), 1e-3);
}

TEST(ContactTrotStance, AStanceFootThatLostTheGroundReachesDownAfterTheDelay) {
  ContactTrotParams p;
  p.slip_guard = 0.0;  // only the reach differs between the two controllers below
  p.feedforward_stiffness = 0.0;  // joint targets = IK of the foot commands, nothing added
  p.reach_delay = 2;
  p.reach_down = 0.01;
  ContactTrotController lost(kin(), p), held(kin(), p);
  ContactTrotInput in = standing();
  const int settle = static_cast<int>(std::ceil(p.settle_time / p.dt)) + 1;
  for (int k = 0; k < settle; ++k) lost.step(in), held.step(in);
  ContactTrotInput off = in;
  off.contact[0] = false;
  for (int k = 1; k <= p.reach_delay + 1; ++k) {
    const VecX a = lost.step(off), b = held.step(in);
    const Vec3 d = commandedFoot(a, 0) - in.foot_B[0];
    if (k < p.reach_delay) {
      // a one-step flicker changes nothing
      EXPECT_LT((commandedFoot(a, 0) - commandedFoot(b, 0)).norm(), 1e-9) << "step " << k;
    } else {
      // Straight down (the body is level here) by reach_down from where the foot is.
      EXPECT_NEAR(d.z(), -p.reach_down, 1e-6) << "step " << k;
      EXPECT_LT(d.head<2>().norm(), 1e-6) << "step " << k;
    }
    for (int i = 1; i < kin().numLegs(); ++i)
      EXPECT_LT((commandedFoot(a, i) - commandedFoot(b, i)).norm(), 1e-9) << "leg " << i;
  }
}

namespace {
// Steps `c` on `in` until LF lifts off (at most 400 steps), then clears LF's contact so that its
// swing runs its full time. Returns the policy step (1-based) that lifted it, -1 if none did.
int liftOffLf(ContactTrotController& c, ContactTrotInput& in) {
  int lifted = -1;
  for (int k = 1; k <= 400 && lifted < 0; ++k) {
    c.step(in);
    if (c.swinging(0)) lifted = k;
  }
  in.contact[0] = false;
  return lifted;
}
}  // namespace

TEST(ContactTrotSwing, TheReachCapIsMeasuredFromTheFootsDefaultPlaceUnderThePitchedBody) {
  // The body pitched 0.5 rad nose down (as on slope_down) and LF's target 0.15 m behind where the
  // default pose puts that foot in the gravity-aligned frame: well within max_reach of it, but
  // 0.45 m from the body-frame place, which a cap measured there pulls 0.13 m forward.
  ContactTrotParams p;
  p.slip_guard = 0.0;
  p.feedforward_stiffness = 0.0;  // joint targets = IK of the foot commands, nothing added
  ContactTrotController c(kin(), p);
  ContactTrotInput in = standing();
  const double pitch = 0.5;
  const Mat3 R_WB = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
  in.g_B = R_WB.transpose() * Vec3(0, 0, -1);
  const Mat3 R_HB = horizontalFromBase(in.g_B);
  ASSERT_LT((R_HB - R_WB).norm(), 1e-9);  // no yaw: the gravity-aligned frame is the world's
  const int leg = 0;
  ASSERT_TRUE(kin().isFront(leg) && kin().isLeft(leg));
  const Vec3 nominal_H = R_HB * in.foot_B[leg];
  const Vec3 target_H = nominal_H - Vec3(0.15, 0, 0);
  ASSERT_GT((target_H.head<2>() - in.foot_B[leg].head<2>()).norm(), p.max_reach + 0.1);
  in.error_B[leg] = R_HB.transpose() * target_H - in.foot_B[leg];
  in.satisfied[leg] = false;

  liftOffLf(c, in);
  ASSERT_TRUE(c.swinging(leg)) << "LF never lifted off";
  // The swing started in the step that set it (s = 0.1); the foot is kept off the ground so the
  // swing runs its full time; at its end the command is the swing goal (or, if the clock's sum
  // reached s = 1 exactly, the goal less the landing's first step down).
  const int steps = static_cast<int>(std::lround(p.swing_time / p.dt));
  VecX q_des;
  for (int s = 1; s < steps; ++s) q_des = c.step(in);
  const Vec3 goal_H = R_HB * commandedFoot(q_des, leg);
  // Only the Raibert correction (capped at max_correction) separates goal and target.
  EXPECT_LT((goal_H.head<2>() - target_H.head<2>()).norm(), p.max_correction + 1e-6);
  EXPECT_NEAR(goal_H.z(), target_H.z(), p.land_speed * p.dt + 1e-3);
}

namespace {
// A standing controller whose LF target lies `step` m ahead of the foot (LF alone needs to step);
// it is stepped until LF lifts off. Returns the controller and the input, LF's contact cleared so
// that its swing runs its full time.
ContactTrotInput lfStepsAhead(ContactTrotController& c, double step) {
  ContactTrotInput in = standing();
  in.error_B[0] = Vec3(step, 0, 0);
  in.satisfied[0] = false;
  liftOffLf(c, in);
  return in;
}
}  // namespace

TEST(ContactTrotSwing, ALongStepGetsALongerSwingAndAShortOneTheNormalTime) {
  ContactTrotParams p;
  p.slip_guard = 0.0;
  p.landing_damping = 0.0;
  p.feedforward_stiffness = 0.0;  // joint targets = IK of the foot commands, nothing added
  // Steps in the air after lift-off until the swing's time is up (the landing phase begins).
  auto swingSteps = [&](double step) {
    ContactTrotController c(kin(), p);
    ContactTrotInput in = lfStepsAhead(c, step);
    EXPECT_TRUE(c.swinging(0));
    VecX prev = c.step(in);
    // In the landing phase the command descends at land_speed (its sideways part still moves with
    // the Raibert correction): count steps until it does.
    for (int k = 2; k < 200; ++k) {
      const VecX q = c.step(in);
      const Vec3 d = commandedFoot(q, 0) - commandedFoot(prev, 0);
      prev = q;
      if (std::abs(d.z() + p.land_speed * p.dt) < 1e-6) return k;
    }
    return -1;
  };
  // Backwards steps, so that both targets are within the leg's reach and max_reach.
  const int n_short = swingSteps(-0.15), n_long = swingSteps(-0.31);
  ASSERT_GT(n_short, 0);
  ASSERT_GT(n_long, 0);
  // 0.15 m: swing_time, 0.2 s (the count ends a step into the landing: 10 calls after lift-off);
  // 0.31 m: (0.31 - 0.22) / 0.9 = 0.1 s more, five more steps.
  EXPECT_EQ(n_short, static_cast<int>(std::lround(p.swing_time / p.dt)));
  EXPECT_NEAR(n_long - n_short, (0.31 - p.long_step) / p.long_step_speed / p.dt, 1.0);
}

TEST(ContactTrotSwing, TheSwingsEndLeansBackAgainstTheFootsVelocityOverTheGround) {
  // Two controllers, one with the landing damping, fed the same swing while the base moves forward
  // at 0.5 m/s (the swinging foot with it, its joints still): late in the swing the damped one's
  // command lies landing_damping x 0.5 m/s further back; early in the swing they agree.
  ContactTrotParams damped, plain;
  damped.slip_guard = plain.slip_guard = 0.0;
  damped.feedforward_stiffness = plain.feedforward_stiffness = 0.0;
  plain.landing_damping = 0.0;
  ContactTrotController a(kin(), damped), b(kin(), plain);
  ContactTrotInput ia = lfStepsAhead(a, 0.15), ib = lfStepsAhead(b, 0.15);
  ASSERT_TRUE(a.swinging(0) && b.swinging(0));
  ia.v_B = ib.v_B = Vec3(0.5, 0, 0);
  const int steps = static_cast<int>(std::lround(damped.swing_time / damped.dt));
  for (int s = 2; s <= steps; ++s) {  // the lift-off step was s = 1 (0.1 of the swing)
    const Vec3 d = commandedFoot(a.step(ia), 0) - commandedFoot(b.step(ib), 0);
    if (s <= 8) {
      EXPECT_LT(d.norm(), 1e-9) << "step " << s;
    } else {
      EXPECT_NEAR(d.x(), -damped.landing_damping * 0.5, 1e-6) << "step " << s;
      EXPECT_NEAR(d.y(), 0.0, 1e-9) << "step " << s;
    }
  }
}

TEST(ContactTrotSwing, ASwingOntoAHigherFootholdBulgesOutwardsAndLevelAndDownwardOnesDoNot) {
  // Two controllers alike but for swing_outward, fed the same LF swing: onto a foothold 0.15 m
  // ahead and 0.15 m up, the one with it commands the foot 0.1 sin(pi s / travel_end) further left
  // (LF is a left leg; the body is level, so base and gravity-aligned frames agree) and nothing
  // else differs; on a level step and a step 0.15 m down the two commands are the same.
  auto difference = [](const Vec3& target, int step) {
    ContactTrotParams with, without;
    with.slip_guard = without.slip_guard = 0.0;
    with.feedforward_stiffness = without.feedforward_stiffness = 0.0;  // joint targets = IK of the commands
    with.swing_outward = 0.1;
    ContactTrotController a(kin(), with), b(kin(), without);
    ContactTrotInput in_a = standing(), in_b = standing();
    for (ContactTrotInput* in : {&in_a, &in_b}) {
      in->error_B[0] = target;
      in->satisfied[0] = false;
    }
    liftOffLf(a, in_a);
    liftOffLf(b, in_b);
    EXPECT_TRUE(a.swinging(0) && b.swinging(0));
    Vec3 d = Vec3::Zero();
    for (int s = 2; s <= step; ++s) d = commandedFoot(a.step(in_a), 0) - commandedFoot(b.step(in_b), 0);
    return d;
  };
  ASSERT_TRUE(kin().isLeft(0));
  const ContactTrotParams p;
  ASSERT_GT(0.15, p.outward_rise);
  // The lift-off step is 0.1 of the 0.2 s swing; step k is at s = k / 10.
  for (int k : {3, 5, 8}) {
    const double s = k / 10.0;
    const Vec3 up = difference(Vec3(0.15, 0, 0.15), k);
    EXPECT_NEAR(up.y(), 0.1 * std::sin(M_PI * s / kSwingTravelEnd), 1e-6) << "step " << k;
    EXPECT_NEAR(up.x(), 0.0, 1e-6) << "step " << k;
    EXPECT_NEAR(up.z(), 0.0, 1e-6) << "step " << k;
    EXPECT_LT(difference(Vec3(0.15, 0, 0), k).norm(), 1e-9) << "step " << k;
    EXPECT_LT(difference(Vec3(0.15, 0, -0.15), k).norm(), 1e-9) << "step " << k;
  }
}

namespace {
// Policy steps until LF lifts off, its target `ahead_H` m ahead of where it stands (gravity-aligned
// frame), the body pitched `pitch` rad nose down; -1 if it does not within 400 steps. The capture
// point counts as on the support line wherever it is, so only the reach gate holds the pair back.
int stepsToLiftOff(ContactTrotParams p, const Vec3& ahead_H, double pitch) {
  p.slip_guard = 0.0;
  p.capture_tolerance = 0.5;
  p.shift_timeout = 5.0;
  ContactTrotController c(kin(), p);
  ContactTrotInput in = standing();
  in.g_B = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix().transpose() * Vec3(0, 0, -1);
  const Mat3 R_HB = horizontalFromBase(in.g_B);
  in.error_B[0] = R_HB.transpose() * ahead_H;
  in.satisfied[0] = false;
  return liftOffLf(c, in);
}

// The first step a pair may lift off at: the one after the start's settling time.
int firstLiftOffStep(const ContactTrotParams& p) { return static_cast<int>(std::lround(p.settle_time / p.dt)) + 1; }
}  // namespace

TEST(ContactTrotGait, APairWaitsInDoubleSupportWhileAGoalLiesBeyondLiftReachOfItsFootsPlace) {
  const ContactTrotParams p;
  ASSERT_GT(p.lift_reach, 0.0);
  ContactTrotParams off = p;
  off.lift_reach = 0.0;
  // Right after the start's settling time: the goal within reach, or any goal without the gate.
  const int first = firstLiftOffStep(p);
  EXPECT_EQ(stepsToLiftOff(p, Vec3(p.lift_reach - 0.03, 0, 0), 0.0), first);
  EXPECT_EQ(stepsToLiftOff(off, Vec3(p.lift_reach + 0.03, 0, 0), 0.0), first);
  // Beyond it the body is still in these observations, so the goal never comes within reach: the
  // pair goes when the double support times out (5 s here). Behind the foot as well as ahead.
  // (The double support's clock is a sum of dt: it may pass 5 s a step late.)
  const int timeout = static_cast<int>(std::lround(5.0 / p.dt));
  for (double x : {p.lift_reach + 0.03, -p.lift_reach - 0.03}) {
    const int k = stepsToLiftOff(p, Vec3(x, 0, 0), 0.0);
    EXPECT_TRUE(k == timeout || k == timeout + 1) << x << ": " << k;
  }
  // Sideways offsets do not count (the planner's stance is 0.2 m narrower than the default pose's).
  EXPECT_EQ(stepsToLiftOff(p, Vec3(0.1, -0.2, 0), 0.0), first);
}

TEST(ContactTrotGait, LiftReachIsMeasuredFromTheFootsPlaceWithTheLegsPlumbUnderThePitchedBody) {
  // Pitched 0.26 rad nose down (slope_down's 15 degrees), the default pose leans the front legs
  // back: the foot stands ~0.13 m behind the place its hip's plumb line gives. A goal at that place
  // plus 0.1 m is within lift_reach of it (not of the foot's default-pose place); one at the plumb
  // place plus lift_reach + 0.03 m waits.
  const ContactTrotParams p;
  const double pitch = 0.26;
  const Mat3 R_HB = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
  const Vec3 foot_B = kin().footPosition(0, kin().legJoints(0, kin().defaultJointPos()));
  const double lean = (R_HB * Vec3(foot_B.x(), foot_B.y(), 0.0)).x() - (R_HB * foot_B).x();
  ASSERT_GT(lean, 0.1);
  ASSERT_GT(lean + 0.1, p.lift_reach);
  EXPECT_EQ(stepsToLiftOff(p, Vec3(lean + 0.1, 0, 0), pitch), firstLiftOffStep(p));
  EXPECT_GE(stepsToLiftOff(p, Vec3(lean + p.lift_reach + 0.03, 0, 0), pitch), static_cast<int>(std::lround(5.0 / p.dt)));
}
