#include "gecco/policy/reference/contact_trot.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "gecco/core/error.hpp"
#include "gecco/policy/action_map.hpp"
#include "gecco/policy/reference/common.hpp"
#include "gecco/robot/model.hpp"

#include "policy_base.hpp"

namespace gecco::policy::reference {

ContactTrotParams parseContactTrotParams(const ConfigNode& node, ContactTrotParams d) {
  node.allowKeys({"dt", "base_height", "swing_time", "clearance", "position_gain", "max_speed", "yaw_gain",
                  "max_yaw_rate", "raibert_gain", "max_correction", "step_tolerance", "max_reach",
                  "min_stand_time", "land_speed", "max_land_depth", "velocity_gain", "velocity_integral",
                  "max_integral", "drive_time", "pose_gain", "max_translation", "max_rotation", "max_pitch",
                  "max_pitch_up", "feedforward_stiffness", "settle_time", "speed_filter", "shift_gain",
                  "max_shift_speed", "capture_tolerance", "shift_timeout", "aim_gain", "max_aim",
                  "target_filter", "slip_guard", "reach_down", "reach_delay", "long_step",
                  "long_step_speed", "max_swing_time", "landing_damping", "lift_reach", "reach_placement",
                  "reach_spread", "reach_leg_max", "reach_max_pitch", "reach_max_pitch_up", "reach_shift",
                  "reach_shift_gain", "reach_pitch_weight", "reach_shift_weight", "step_down_travel_end",
                  "push_gain", "max_push", "swing_outward", "outward_rise"});
  d.dt = node.getDouble("dt", d.dt, 1e-4, 1.0);
  d.base_height = node.getDouble("base_height", d.base_height, 0.2, 1.0);
  d.swing_time = node.getDouble("swing_time", d.swing_time, 0.1, 2.0);
  d.clearance = node.getDouble("clearance", d.clearance, 0.0, 0.4);
  d.position_gain = node.getDouble("position_gain", d.position_gain, 0.0, 20.0);
  d.max_speed = node.getDouble("max_speed", d.max_speed, 0.0, 2.0);
  d.yaw_gain = node.getDouble("yaw_gain", d.yaw_gain, 0.0, 20.0);
  d.max_yaw_rate = node.getDouble("max_yaw_rate", d.max_yaw_rate, 0.0, 3.0);
  d.raibert_gain = node.getDouble("raibert_gain", d.raibert_gain, 0.0, 2.0);
  d.max_correction = node.getDouble("max_correction", d.max_correction, 0.0, 0.5);
  d.step_tolerance = node.getDouble("step_tolerance", d.step_tolerance, 0.0, 1.0);
  d.max_reach = node.getDouble("max_reach", d.max_reach, 0.05, 1.0);
  d.min_stand_time = node.getDouble("min_stand_time", d.min_stand_time, 0.0, 5.0);
  d.land_speed = node.getDouble("land_speed", d.land_speed, 0.0, 5.0);
  d.max_land_depth = node.getDouble("max_land_depth", d.max_land_depth, 0.0, 0.5);
  d.velocity_gain = node.getDouble("velocity_gain", d.velocity_gain, 0.0, 10.0);
  d.velocity_integral = node.getDouble("velocity_integral", d.velocity_integral, 0.0, 100.0);
  d.max_integral = node.getDouble("max_integral", d.max_integral, 0.0, 5.0);
  d.drive_time = node.getDouble("drive_time", d.drive_time, 0.0, 1.0);
  d.pose_gain = node.getDouble("pose_gain", d.pose_gain, 0.0, 10.0);
  d.max_translation = node.getDouble("max_translation", d.max_translation, 0.0, 0.5);
  d.max_rotation = node.getDouble("max_rotation", d.max_rotation, 0.0, 1.0);
  d.max_pitch = node.getDouble("max_pitch", d.max_pitch, 0.0, 1.2);
  if (node.has("max_pitch_up")) d.max_pitch_up = node.getDouble("max_pitch_up", 0.0, 0.0, 1.2);
  d.feedforward_stiffness = node.getDouble("feedforward_stiffness", d.feedforward_stiffness, 0.0);
  d.settle_time = node.getDouble("settle_time", d.settle_time, 0.0, 10.0);
  d.speed_filter = node.getDouble("speed_filter", d.speed_filter, 0.0, 10.0);
  d.shift_gain = node.getDouble("shift_gain", d.shift_gain, 0.0, 50.0);
  d.max_shift_speed = node.getDouble("max_shift_speed", d.max_shift_speed, 0.0, 2.0);
  d.capture_tolerance = node.getDouble("capture_tolerance", d.capture_tolerance, 0.0, 0.5);
  d.shift_timeout = node.getDouble("shift_timeout", d.shift_timeout, 0.0, 10.0);
  d.aim_gain = node.getDouble("aim_gain", d.aim_gain, 0.0, 1.0);
  d.max_aim = node.getDouble("max_aim", d.max_aim, 0.0, 0.3);
  d.target_filter = node.getDouble("target_filter", d.target_filter, 0.0, 5.0);
  d.slip_guard = node.getDouble("slip_guard", d.slip_guard, 0.0, 2.0);
  d.reach_down = node.getDouble("reach_down", d.reach_down, 0.0, 0.1);
  d.reach_delay = static_cast<int>(node.getInt("reach_delay", d.reach_delay, 1, 100));
  d.long_step = node.getDouble("long_step", d.long_step, 0.0, 2.0);
  d.long_step_speed = node.getDouble("long_step_speed", d.long_step_speed, 0.05, 10.0);
  d.max_swing_time = node.getDouble("max_swing_time", d.max_swing_time, 0.0, 2.0);
  d.swing_outward = node.getDouble("swing_outward", d.swing_outward, 0.0, 0.3);
  d.outward_rise = node.getDouble("outward_rise", d.outward_rise, 0.0, 1.0);
  d.landing_damping = node.getDouble("landing_damping", d.landing_damping, 0.0, 0.5);
  d.lift_reach = node.getDouble("lift_reach", d.lift_reach, 0.0, 1.0);
  d.reach_placement = node.getBool("reach_placement", d.reach_placement);
  d.reach_spread = node.getDouble("reach_spread", d.reach_spread, 0.0, 2.0);
  d.reach_leg_max = node.getDouble("reach_leg_max", d.reach_leg_max, 0.1, 2.0);
  d.reach_max_pitch = node.getDouble("reach_max_pitch", d.reach_max_pitch, 0.0, 1.2);
  if (node.has("reach_max_pitch_up"))
    d.reach_max_pitch_up = node.getDouble("reach_max_pitch_up", 0.0, 0.0, 1.2);
  d.reach_shift = node.getDouble("reach_shift", d.reach_shift, 0.0, 0.5);
  d.reach_shift_gain = node.getDouble("reach_shift_gain", d.reach_shift_gain, 0.0, 20.0);
  d.reach_pitch_weight = node.getDouble("reach_pitch_weight", d.reach_pitch_weight, 0.0, 100.0);
  d.reach_shift_weight = node.getDouble("reach_shift_weight", d.reach_shift_weight, 0.0, 100.0);
  d.step_down_travel_end = node.getDouble("step_down_travel_end", d.step_down_travel_end, 0.2, kSwingTravelEnd);
  d.push_gain = node.getDouble("push_gain", d.push_gain, 0.0, 50.0);
  d.max_push = node.getDouble("max_push", d.max_push, 0.0, 1.0);
  return d;
}

ContactTrotController::ContactTrotController(const QuadrupedKinematics& kin, ContactTrotParams params)
    : kin_(&kin), p_(params), legs_(kin.numLegs()), reach_(defaultReachQuery(kin)) {
  nominal_B_ = reach_.feet_H;
  // A nose-up cap left unset is the symmetric one.
  if (p_.max_pitch_up < 0) p_.max_pitch_up = p_.max_pitch;
  if (p_.reach_max_pitch_up < 0) p_.reach_max_pitch_up = p_.reach_max_pitch;
  reach_.max_pitch = p_.reach_max_pitch;
  reach_.max_pitch_up = p_.reach_max_pitch_up;
  reach_.max_shift = p_.reach_shift;
  reach_.pitch_weight = p_.reach_pitch_weight;
  reach_.shift_weight = p_.reach_shift_weight;
}

void ContactTrotController::reset() {
  legs_.assign(kin_->numLegs(), LegState{});
  steps_ = 0;
  stand_time_ = 0.0;
  integral_.setZero();
  v_filt_.setZero();
  z_base_ = ground_filt_ = pitch_filt_ = 0.0;
  filt_init_ = false;
}

VecX ContactTrotController::step(const ContactTrotInput& in) {
  const int n = kin_->numLegs();
  const double t_now = steps_ * p_.dt;
  ++steps_;
  const bool settling = t_now < p_.settle_time;

  const Mat3 R_HB = horizontalFromBase(in.g_B);
  std::vector<Vec3> pB(n), p(n), target(n);
  for (int i = 0; i < n; ++i) {
    pB[i] = kin_->footPosition(i, kin_->legJoints(i, in.q));
    p[i] = R_HB * pB[i];
    target[i] = R_HB * (in.foot_B[i] + in.error_B[i]);
  }

  // --- what the plan asks of the body: centre, heading, height and slope of the targets ------
  Vec3 centre = Vec3::Zero(), fore = Vec3::Zero(), hind = Vec3::Zero();
  Vec2 nominal = Vec2::Zero();
  int nfore = 0, nhind = 0;
  for (int i = 0; i < n; ++i) {
    centre += target[i];
    nominal += nominal_B_[i].head<2>();
    if (kin_->isFront(i)) fore += target[i], ++nfore;
    else hind += target[i], ++nhind;
  }
  centre /= n;
  nominal /= n;
  Vec2 v_des = p_.position_gain * (centre.head<2>() - nominal);
  v_des = clampNorm(v_des, p_.max_speed);
  double w_des = 0.0, pitch = 0.0;
  if (nfore > 0 && nhind > 0) {
    const Vec3 axis = fore / nfore - hind / nhind;
    w_des = std::clamp(p_.yaw_gain * std::atan2(axis.y(), axis.x()), -p_.max_yaw_rate, p_.max_yaw_rate);
    // Nose down is positive; a climb may want more nose-up pitch than a descent nose-down.
    pitch = std::clamp(std::atan2(-axis.z(), axis.head<2>().norm()), -p_.max_pitch_up, p_.max_pitch);
  }
  bool reach_active = false;
  if (p_.reach_placement && nfore > 0 && nhind > 0) {
    // Does the usual placement leave a leg out of reach of its target on steeply spread targets?
    const Mat3 Ry = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
    double longest = 0.0, zlo = 1e9, zhi = -1e9;
    for (int i = 0; i < n; ++i) {
      const Vec3 hip = Ry * reach_.hips_B[i] + Vec3(0, 0, centre.z() + p_.base_height);
      longest = std::max(longest, (hip - target[i]).norm());
      zlo = std::min(zlo, target[i].z());
      zhi = std::max(zhi, target[i].z());
    }
    if (longest > p_.reach_leg_max && zhi - zlo > p_.reach_spread) {
      reach_.feet_H = target;
      reach_.pitch_ref = pitch;
      const ReachPose rp = reachPlacement(reach_);
      pitch = rp.pitch;
      centre.z() = rp.height - p_.base_height;
      v_des.x() += p_.reach_shift_gain * rp.shift;
      reach_active = true;
      // The heading from where the feet stand (and the swinging ones' targets): on a flight the
      // targets' axis turns with every stage's new pair, the feet's only with a landing.
      Vec3 sfore = Vec3::Zero(), shind = Vec3::Zero();
      for (int i = 0; i < n; ++i) (kin_->isFront(i) ? sfore : shind) += legs_[i].swing ? target[i] : p[i];
      const Vec3 saxis = sfore / nfore - shind / nhind;
      w_des = std::clamp(p_.yaw_gain * std::atan2(saxis.y(), saxis.x()), -p_.max_yaw_rate, p_.max_yaw_rate);
    }
  }
  if (settling) v_des.setZero(), w_des = 0.0;
  // The targets' mean height and slope jump when a target moves onto a riser or a slope: filtered
  // in a frame that does not move with the base (its dead-reckoned height), the body rises and
  // pitches smoothly instead of being kicked by the stance drive's full correction.
  const Vec3 v_H = R_HB * in.v_B;
  double ground = centre.z();
  if (p_.target_filter > 0) {
    z_base_ += v_H.z() * p_.dt;
    const double ground_w = z_base_ + centre.z();
    if (!filt_init_) ground_filt_ = ground_w, pitch_filt_ = pitch, filt_init_ = true;
    const double a = std::min(1.0, p_.dt / p_.target_filter);
    ground_filt_ += a * (ground_w - ground_filt_);
    pitch_filt_ += a * (pitch - pitch_filt_);
    ground = ground_filt_ - z_base_;
    pitch = pitch_filt_;
  }
  // The targets' centre jumps half a step at every stage: filtered, the body walks at the plan's
  // mean pace instead of lurching at each stage (a lurch on a diagonal support tips it about the diagonal).
  const double alpha = p_.speed_filter > 0 ? std::min(1.0, p_.dt / p_.speed_filter) : 1.0;
  v_filt_ += alpha * (v_des - v_filt_);
  v_des = v_filt_;

  const Vec3 w_H = R_HB * in.w_B;
  const Vec2 v_plan = v_des;

  // --- gait: a diagonal pair holding unsatisfied targets lifts off once the body's capture point
  // lies on the line of the pair that stays (two point feet exert no moment about their line, so
  // whatever offset is left at lift-off grows during the swing) ---------------------------------
  bool any_swing = false;
  for (const auto& L : legs_) any_swing = any_swing || L.swing;
  if (!any_swing) stand_time_ += p_.dt;
  auto pairOf = [&](int i) { return kin_->isFront(i) == kin_->isLeft(i) ? 0 : 1; };
  const Vec2 com = (R_HB * kin_->centerOfMass(in.q)).head<2>();
  const double omega_inv = std::sqrt(std::max(p_.base_height, 0.1) / 9.81);
  // Line of the support pair `q`: unit direction and signed distance of the capture point.
  auto supportLine = [&](int q, Vec2* dir, Vec2* normal, double* dist) {
    Vec2 a = Vec2::Zero(), b = Vec2::Zero();
    for (int i = 0; i < n; ++i)
      if (pairOf(i) == q) (kin_->isFront(i) ? a : b) = p[i].head<2>();
    *dir = (a - b).norm() > 1e-6 ? Vec2((a - b).normalized()) : Vec2(1, 0);
    *normal = Vec2(-dir->y(), dir->x());
    const Vec2 cp = com + omega_inv * v_H.head<2>();
    *dist = normal->dot(cp - b);
  };
  if (any_swing) {
    int swing_pair = 0;
    for (int i = 0; i < n; ++i)
      if (legs_[i].swing) swing_pair = pairOf(i);
    Vec2 dir, nrm;
    double dist;
    supportLine(1 - swing_pair, &dir, &nrm, &dist);
    v_des = dir * dir.dot(v_plan);
  } else if (!settling && stand_time_ >= p_.min_stand_time - 1e-9) {
    std::vector<bool> need(n, false);
    double score[2] = {0.0, 0.0};
    for (int i = 0; i < n; ++i) {
      need[i] = !in.satisfied[i] && in.error_B[i].norm() > p_.step_tolerance;
      if (need[i]) score[pairOf(i)] += in.error_B[i].norm();
    }
    if (score[0] > 0.0 || score[1] > 0.0) {
      const int pair = score[0] >= score[1] ? 0 : 1;
      Vec2 dir, nrm;
      double dist;
      supportLine(1 - pair, &dir, &nrm, &dist);
      const Vec2 shift = clampNorm(-p_.shift_gain * dist * nrm, p_.max_shift_speed);
      v_des = dir * dir.dot(v_plan) + shift;
      // A goal far ahead of (or behind) its foot's place is a body that lags the plan (a gap
      // crossing on the stones from a body still behind): stepping then lands the foot at full
      // reach, without load, and the feet that stay lose the ground and leave their stones. The
      // pair waits while the body comes on (or until shift_timeout). The place is the default one
      // with the legs hanging plumb under the pitched body: the default pose itself leans 0.13 m
      // back under a 15 degree pitch, and measured from it slope_down's steps waited (48 s a trial
      // instead of 27 s). Sideways offsets do not count: the plan's stance is 0.2 m narrower.
      bool in_reach = true;
      if (p_.lift_reach > 0)
        for (int i = 0; i < n; ++i) {
          if (!need[i] || pairOf(i) != pair) continue;
          const Vec3 place = R_HB * Vec3(nominal_B_[i].x(), nominal_B_[i].y(), 0.0);
          in_reach = in_reach && std::abs(target[i].x() - place.x()) <= p_.lift_reach;
        }
      if ((std::abs(dist) <= p_.capture_tolerance && in_reach) || stand_time_ >= p_.shift_timeout) {
        for (int i = 0; i < n; ++i) {
          if (!need[i] || pairOf(i) != pair) continue;
          LegState& L = legs_[i];
          L.swing = true;
          L.landing = false;
          L.t = 0.0;
          L.depth = 0.0;
          L.apex = -1.0;  // set below, once the foothold is known
        }
        stand_time_ = 0.0;
        v_des = dir * dir.dot(v_plan);
      }
    }
  }

  const Vec2 e_v = v_des - v_H.head<2>();
  const double e_w = w_des - w_H.z();
  if (!settling) {
    integral_.head<2>() += p_.velocity_integral * p_.dt * e_v;
    integral_.z() += p_.velocity_integral * p_.dt * e_w;
    for (int k = 0; k < 3; ++k) integral_[k] = std::clamp(integral_[k], -p_.max_integral, p_.max_integral);
  }

  // --- swings: onto the target (plus a bounded Raibert correction), within reach --------------
  std::vector<Vec3> cmd(n);
  std::vector<bool> stance(n, true);
  const Vec2 corr = clampNorm(p_.raibert_gain * (v_H.head<2>() - v_des), p_.max_correction);
  for (int i = 0; i < n; ++i) {
    LegState& L = legs_[i];
    if (!L.swing) continue;
    Vec3 goal = target[i];
    goal.head<2>() += corr;
    // The reach is measured from where the default pose puts the foot under the body as it is
    // pitched: on a slope the body-frame place lies tens of centimetres off (0.2 m at 20 degrees)
    // and the cap pulled downhill feet's goals back uphill (most of slope_down's falls).
    const Vec2 hip = (R_HB * nominal_B_[i]).head<2>();
    Vec2 off = goal.head<2>() - hip;
    if (off.norm() > p_.max_reach) goal.head<2>() = hip + off * (p_.max_reach / off.norm());
    Vec3 aimed = goal;
    // The aim is learnt on level steps, where the foot overshoots; on a flight it puts a
    // step-down onto the nosing of the tread it leaves.
    if (!reach_active) aimed.x() += L.aim;
    if (L.apex < 0.0) {
      L.d0 = p[i] - aimed;
      L.apex = swingApex(L.d0.z(), p_.clearance);
      // A long step (a gap crossing on the stones) at the normal swing time arrives fast and the PD
      // joints carry the foot several centimetres past its goal: it gets extra time.
      const double extra = std::max(0.0, L.d0.head<2>().norm() - p_.long_step) / p_.long_step_speed;
      L.duration = std::min(p_.swing_time + extra, std::max(p_.swing_time, p_.max_swing_time));
    }
    L.t += p_.dt;
    const double s = L.t / L.duration;
    // Over the swing's last part and the landing the command leans back against the foot's own
    // velocity over the ground (task-space damping on top of the joints' PD): on the stones feet
    // otherwise came down 5-7 cm past their goal, at a stone's front edge.
    Vec3 lean = Vec3::Zero();
    if (p_.landing_damping > 0 && (L.landing || s > kSwingTravelEnd)) {
      const Vec3 q_leg = kin_->legJoints(i, in.q), qd_leg = kin_->legJoints(i, in.qd);
      const Vec3 v_foot = v_H + w_H.cross(p[i]) + R_HB * (kin_->footJacobian(i, q_leg) * qd_leg);
      lean.head<2>() = -p_.landing_damping * v_foot.head<2>();
    }
    const bool touched = in.contact[i] && s > 0.7;
    // Where the foot came down, fore-aft, against where it was sent: the PD joints' lag and the
    // landing impact overshoot by a few centimetres the same way at every step (front feet ~5 cm,
    // enough to put a foot over a stone's edge), so each leg learns to aim short. The sideways miss
    // is left alone: it is mostly the balance correction, and learning it away narrows the support.
    auto land = [&] {
      L.swing = L.landing = false;
      L.aim = std::clamp(L.aim + p_.aim_gain * (goal.x() - p[i].x()), -p_.max_aim, p_.max_aim);
    };
    if (L.landing || s >= 1.0) {
      if (touched || L.depth >= p_.max_land_depth) {
        land();
        continue;
      }
      L.landing = true;
      L.depth = std::min(L.depth + p_.land_speed * p_.dt, p_.max_land_depth);
      stance[i] = false;
      cmd[i] = R_HB.transpose() * (aimed - Vec3(0, 0, L.depth) + lean);
      continue;
    }
    if (touched) {
      land();
      continue;
    }
    stance[i] = false;
    SwingProfile prof{L.d0, L.apex, L.duration};
    if (p_.reach_placement && L.d0.z() > 0.05) prof.travel_end = p_.step_down_travel_end;
    // A foot lifted onto a higher foothold under a pitched body comes close to its hip in the
    // body's z, and the plan's narrow stance keeps it near under the abduction axis: the leg's
    // plane, 0.16 m outside that axis, then needs more abduction than the joint has (0.72 rad). On
    // the 0.15-0.20 m climbs every leg's target sat at that limit 100-200 steps a trial (none on
    // flat ground), the swing stalling against the riser. Bulging the path outwards keeps the joint
    // inside it. Not on the way down: a step-down touches the lower tread early, still bulged, and
    // lands outside its target (0.10 m down: 23 of 30 trials without the bulge, 4 with it).
    if (p_.swing_outward > 0 && -L.d0.z() > p_.outward_rise)
      prof.bulge_y = (kin_->isLeft(i) ? 1.0 : -1.0) * p_.swing_outward;
    cmd[i] = R_HB.transpose() * (aimed + swingOffset(prof, s) + lean);
  }

  // --- stance: carry the body along the plan, at height above the targets, pitched with them --
  Vec2 v_ref = Vec2::Zero();
  double w_ref = 0.0;
  if (!settling) {
    v_ref = v_des + p_.velocity_gain * e_v + integral_.head<2>();
    w_ref = w_des + p_.velocity_gain * e_w + integral_.z();
  }
  StanceDrive drive{p_.base_height, p_.drive_time, p_.pose_gain, p_.max_translation, p_.max_rotation};
  stanceCommands(drive, R_HB, pB, v_ref, w_ref, ground, pitch, stance, &cmd);
  if (settling)
    for (int i = 0; i < n; ++i)
      if (stance[i]) cmd[i] = nominal_B_[i];
  // A stance foot that has lost the ground (the body rolled away from it, or it slid off an edge)
  // feels for it straight down from where it is; the stance drive would fold it up while levelling
  // the body, and the body then tips towards it. One step without contact is a flicker of a lightly
  // loaded foot, so it waits reach_delay steps.
  for (int i = 0; i < n; ++i) {
    legs_[i].air = (stance[i] && !in.contact[i]) ? legs_[i].air + 1 : 0;
    if (p_.reach_down > 0 && !settling && legs_[i].air >= p_.reach_delay)
      cmd[i] = R_HB.transpose() * (p[i] - Vec3(0, 0, p_.reach_down));
  }
  // The stance drive moves the feet against the body through the PD joints, which sideways is a
  // soft spring (~600 N/m a foot): a body that drifted in four-foot stance was not brought back
  // (rough ground's falls). A small horizontal force on the stance feet for the velocity error
  // pushes it; capped low, since a larger one slid feet off the stepping stones.
  Vec2 push = Vec2::Zero();
  if (p_.push_gain > 0 && !settling && p_.feedforward_stiffness > 0)
    push = clampNorm(kin_->totalMass() * p_.push_gain * e_v, p_.max_push * kin_->totalMass() * 9.81);
  VecX q_des = jointTargets(*kin_, in.q, in.g_B, cmd, stance, p_.feedforward_stiffness, push);
  if (p_.slip_guard > 0 && !settling && p_.feedforward_stiffness > 0) {
    std::vector<bool> held(n);
    for (int i = 0; i < n; ++i) held[i] = stance[i] && in.contact[i];
    limitToFriction(*kin_, in.q, in.g_B, held, p_.slip_guard, p_.feedforward_stiffness, &q_des);
  }
  return q_des;
}

// ---------------------------------------------------------------------------------------------
// The Policy wrapper (shared with the other reference controllers: policy_base.hpp).
namespace {

class ContactTrotPolicy final : public ReferencePolicyBase<ContactTrotController, ContactTrotParams> {
 public:
  using ReferencePolicyBase::ReferencePolicyBase;
  void act(const MatX& obs, MatX& actions) override {
    const int nj = common_->num_joints, nf = common_->num_feet;
    actions.resize(obs.rows(), nj);
    ContactTrotInput in;
    for (Eigen::Index r = 0; r < obs.rows(); ++r) {
      in.v_B = decoder_.read(obs, r, "base_lin_vel", 3);
      in.w_B = decoder_.read(obs, r, "base_ang_vel", 3);
      in.g_B = decoder_.read(obs, r, "projected_gravity", 3);
      in.contact = flags(decoder_.read(obs, r, "foot_contact", nf));
      in.satisfied = flags(decoder_.read(obs, r, "contact_satisfied", nf));
      in.foot_B = vec3s(decoder_.read(obs, r, "foot_pos_base", 3 * nf));
      in.error_B = vec3s(decoder_.read(obs, r, "contact_command_error_base", 3 * nf));
      in.q = common_->robotJoints(decoder_.read(obs, r, "joint_pos_rel", nj), true);
      in.qd = common_->robotJoints(decoder_.read(obs, r, "joint_vel", nj), false);
      common_->toActions(env(r).step(in), r, actions);
    }
  }
  std::unique_ptr<Policy> clone() const override {
    return std::make_unique<ContactTrotPolicy>(common_, decoder_, params_, input_size_);
  }
  std::string describe() const override {
    return "contact_trot (model-based trot steered by the contact plan), swing " + std::to_string(params_.swing_time) + " s";
  }
};

}  // namespace

std::unique_ptr<Policy> makeContactTrotPolicy(const PolicySpec& spec, const robot::RobotConfig& robot) {
  const std::string who = "contact_trot (" + spec.file.string() + ")";
  auto common = std::make_shared<const Common>(spec, robot, who);
  ObservationDecoder dec(spec.layout);
  for (const char* t : {"projected_gravity", "base_lin_vel", "foot_contact", "foot_pos_base",
                        "contact_command_error_base", "contact_satisfied", "joint_pos_rel"})
    dec.require(t, who);
  ContactTrotParams p;
  // The feedforward divides torques by the actuator's stiffness (0 for a non-PD actuator).
  p.feedforward_stiffness = common->actuator_kp;
  p.base_height = robot.nominal_base_height - robot.feet.front().radius;
  if (spec.params) p = parseContactTrotParams(*spec.params, p);
  return std::make_unique<ContactTrotPolicy>(common, dec, p, spec.layout.size());
}

}  // namespace gecco::policy::reference
