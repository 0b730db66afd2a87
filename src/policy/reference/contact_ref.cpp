#include "gecco/policy/reference/contact_ref.hpp"

#include <algorithm>
#include <cmath>

namespace gecco::policy::reference {

const std::vector<Param<ContactRefParams>>& contactRefParamTable() {
  using P = ContactRefParams;
  // length 1: a size (m), 2: an area (m^2); both scale with the robot's legs (legScale).
  static const std::vector<Param<P>> table = {
      {"capture_tolerance", &P::capture_tolerance, 0.0, 0.5, "m", 1},
      {"shift_timeout", &P::shift_timeout, 0.0, 10.0, "s"},
      {"max_pitch_up", &P::max_pitch_up, 0.0, 1.2, "rad"},
      {"push_gain", &P::push_gain, 0.0, 50.0, "1/s"},
      {"max_push", &P::max_push, 0.0, 1.0, "share of the weight"},
      {"swing_time", &P::swing_time, 0.05, 2.0, "s"},
      {"clearance", &P::clearance, 0.0, 0.5, "m", 1},
      {"position_gain", &P::position_gain, 0.0, 50.0, "1/s"},
      {"max_speed", &P::max_speed, 0.0, 5.0, "m/s"},
      {"yaw_gain", &P::yaw_gain, 0.0, 50.0, "1/s"},
      {"max_yaw_rate", &P::max_yaw_rate, 0.0, 5.0, "rad/s"},
      {"raibert_gain", &P::raibert_gain, 0.0, 2.0, "s"},
      {"max_correction", &P::max_correction, 0.0, 0.5, "m", 1},
      {"step_tolerance", &P::step_tolerance, 0.0, 0.5, "m", 1},
      {"max_reach", &P::max_reach, 0.0, 2.0, "m", 1},
      {"min_stand_time", &P::min_stand_time, 0.0, 2.0, "s"},
      {"land_speed", &P::land_speed, 0.0, 5.0, "m/s"},
      {"max_land_depth", &P::max_land_depth, 0.0, 1.0, "m", 1},
      {"velocity_gain", &P::velocity_gain, 0.0, 20.0, ""},
      {"velocity_integral", &P::velocity_integral, 0.0, 50.0, "1/s"},
      {"max_integral", &P::max_integral, 0.0, 5.0, "m/s"},
      {"max_pitch", &P::max_pitch, 0.0, 1.2, "rad"},
      {"settle_time", &P::settle_time, 0.0, 10.0, "s"},
      {"shift_gain", &P::shift_gain, 0.0, 200.0, "1/s"},
      {"max_shift_speed", &P::max_shift_speed, 0.0, 5.0, "m/s"},
      {"aim_gain", &P::aim_gain, 0.0, 1.0, ""},
      {"max_aim", &P::max_aim, 0.0, 0.5, "m", 1},
      {"speed_filter", &P::speed_filter, 0.0, 10.0, "s"},
      {"target_filter", &P::target_filter, 0.0, 10.0, "s"},
      {"slip_guard", &P::slip_guard, 0.0, 2.0, "friction coefficient"},
      {"reach_down", &P::reach_down, 0.0, 0.1, "m per step", 1},
      {"long_step", &P::long_step, 0.0, 2.0, "m", 1},
      {"long_step_speed", &P::long_step_speed, 0.01, 10.0, "m/s"},
      {"max_swing_time", &P::max_swing_time, 0.05, 5.0, "s"},
      {"landing_damping", &P::landing_damping, 0.0, 1.0, "s"},
      {"lift_reach", &P::lift_reach, 0.0, 2.0, "m", 1},
      {"touchdown_share", &P::touchdown_share, 0.0, 1.0, "share of the swing"},
      {"drive_max_translation", &P::drive_max_translation, 0.001, 0.5, "m per step", 1},
      {"stairs_spread", &P::stairs_spread, 0.0, 2.0, "m", 1},
      {"stairs_leg_max", &P::stairs_leg_max, 0.0, 3.0, "m", 1},
      {"stairs_placement_gain", &P::stairs_placement_gain, 0.0, 50.0, "1/s"},
      {"stairs_step_down_travel_end", &P::stairs_step_down_travel_end, 0.1, 1.0, "share of the swing"},
      {"stairs_step_down", &P::stairs_step_down, 0.0, 1.0, "m", 1},
      {"stairs_outward", &P::stairs_outward, 0.0, 0.5, "m", 1},
      {"stairs_outward_rise", &P::stairs_outward_rise, 0.0, 1.0, "m", 1},
      {"stairs_max_pitch", &P::stairs_max_pitch, 0.0, 1.2, "rad"},
      {"stairs_max_pitch_up", &P::stairs_max_pitch_up, 0.0, 1.2, "rad"},
      {"stairs_max_shift", &P::stairs_max_shift, 0.0, 1.0, "m", 1},
      {"stairs_pitch_weight", &P::stairs_pitch_weight, 0.0, 100.0, "m^2/rad^2", 2},
      {"stairs_shift_weight", &P::stairs_shift_weight, 0.0, 100.0, ""},
  };
  return table;
}

ContactRefController::ContactRefController(const QuadrupedKinematics& kin, ContactRefParams params,
                                           ControlTiming timing)
    : TrotCore(kin, timing), p_(params), legs_(kin.numLegs()) {
  for (const Vec3& f : nominal_B_) nominal_xy_ += f.head<2>();
  nominal_xy_ /= static_cast<int>(nominal_B_.size());
}

void ContactRefController::reset() {
  resetCore();
  legs_.assign(kin_->numLegs(), LegState{});
  stand_time_ = 0.0;
  v_filt_.setZero();
  z_base_ = ground_filt_ = pitch_filt_ = 0.0;
  filt_init_ = false;
}

std::vector<Vec3> ContactRefController::targets(const ReferenceInput& in, const Sensed& s) const {
  std::vector<Vec3> target(s.p.size());
  for (std::size_t i = 0; i < target.size(); ++i) target[i] = s.R_HB * (in.foot_B[i] + in.error_B[i]);
  return target;
}

ContactRefController::BodyGoal ContactRefController::planBody(const Sensed&, const std::vector<Vec3>& target) const {
  const int n = static_cast<int>(target.size());
  BodyGoal g;
  Vec3 fore = Vec3::Zero(), hind = Vec3::Zero();
  int nfore = 0, nhind = 0;
  for (int i = 0; i < n; ++i) {
    g.centre += target[i];
    if (kin_->isFront(i)) fore += target[i], ++nfore;
    else hind += target[i], ++nhind;
  }
  g.centre /= n;
  g.v = clampNorm(Vec2(p_.position_gain * (g.centre.head<2>() - nominal_xy_)), p_.max_speed);
  if (nfore > 0 && nhind > 0) {
    g.has_axis = true;
    const Vec3 axis = fore / nfore - hind / nhind;
    g.w = std::clamp(p_.yaw_gain * std::atan2(axis.y(), axis.x()), -p_.max_yaw_rate, p_.max_yaw_rate);
    // Nose down is positive; a climb may want more nose-up pitch than a descent nose-down.
    g.pitch = std::clamp(std::atan2(-axis.z(), axis.head<2>().norm()), -p_.max_pitch_up, p_.max_pitch);
  }
  return g;
}

ContactRefController::BodyPose ContactRefController::filterBody(const Sensed& s, const BodyGoal& goal) {
  const double dt = timing_.dt;
  BodyPose out;
  // Filtered in a frame that does not move with the base (its dead-reckoned height): a riser or a
  // slope's first target then raises and pitches the body smoothly instead of kicking it.
  z_base_ += s.v_H.z() * dt;
  const double ground_w = z_base_ + goal.centre.z();
  if (!filt_init_) ground_filt_ = ground_w, pitch_filt_ = goal.pitch, filt_init_ = true;
  const double a = std::min(1.0, dt / p_.target_filter);
  ground_filt_ += a * (ground_w - ground_filt_);
  pitch_filt_ += a * (goal.pitch - pitch_filt_);
  out.ground = ground_filt_ - z_base_;
  out.pitch = pitch_filt_;
  // The targets' centre jumps half a step at every stage: filtered, the body walks at the plan's
  // mean pace instead of lurching (a lurch on a diagonal support tips it about the diagonal).
  const double alpha = std::min(1.0, dt / p_.speed_filter);
  v_filt_ += alpha * (goal.v - v_filt_);
  out.v_plan = v_filt_;
  return out;
}

Vec2 ContactRefController::gait(const ReferenceInput& in, const Sensed& s, const std::vector<Vec3>& target,
                                const Vec2& v_plan, bool settling) {
  const int n = kin_->numLegs();
  const double dt = timing_.dt;
  Vec2 v_des = v_plan;
  bool any_swing = false;
  for (const auto& L : legs_) any_swing = any_swing || L.swing;
  if (!any_swing) stand_time_ += dt;
  const Vec2 com = (s.R_HB * kin_->centerOfMass(in.q)).head<2>();
  const double omega_inv = std::sqrt(std::max(p_.base_height, 0.1) / timing_.gravity);
  // Line of the support pair `q`: unit direction and signed distance of the capture point (two
  // point feet exert no moment about their line, so an offset left at lift-off grows in the swing).
  auto supportLine = [&](int q, Vec2* dir, Vec2* normal, double* dist) {
    Vec2 a = Vec2::Zero(), b = Vec2::Zero();
    for (int i = 0; i < n; ++i)
      if (pairOf(i) == q) (kin_->isFront(i) ? a : b) = s.p[i].head<2>();
    *dir = (a - b).norm() > 1e-6 ? Vec2((a - b).normalized()) : Vec2(1, 0);
    *normal = Vec2(-dir->y(), dir->x());
    const Vec2 cp = com + omega_inv * s.v_H.head<2>();
    *dist = normal->dot(cp - b);
  };
  if (any_swing) {
    int swing_pair = 0;
    for (int i = 0; i < n; ++i)
      if (legs_[i].swing) swing_pair = pairOf(i);
    Vec2 dir, nrm;
    double dist;
    supportLine(1 - swing_pair, &dir, &nrm, &dist);
    return dir * dir.dot(v_plan);
  }
  if (settling || stand_time_ < p_.min_stand_time - 1e-9) return v_des;
  std::vector<bool> need(n, false);
  double score[2] = {0.0, 0.0};
  for (int i = 0; i < n; ++i) {
    need[i] = !in.satisfied[i] && in.error_B[i].norm() > p_.step_tolerance;
    if (need[i]) score[pairOf(i)] += in.error_B[i].norm();
  }
  if (!(score[0] > 0.0 || score[1] > 0.0)) return v_des;
  const int pair = score[0] >= score[1] ? 0 : 1;
  Vec2 dir, nrm;
  double dist;
  supportLine(1 - pair, &dir, &nrm, &dist);
  const Vec2 shift = clampNorm(-p_.shift_gain * dist * nrm, p_.max_shift_speed);
  v_des = dir * dir.dot(v_plan) + shift;
  // A goal far fore or aft of its foot's place is a body lagging the plan: stepping then lands the
  // foot at full reach, unloaded. The place has the legs plumb under the pitched body; sideways
  // offsets do not count (the plan's stance is narrower than the default pose's).
  bool in_reach = true;
  for (int i = 0; i < n; ++i) {
    if (!need[i] || pairOf(i) != pair) continue;
    const Vec3 place = s.R_HB * Vec3(nominal_B_[i].x(), nominal_B_[i].y(), 0.0);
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
      L.apex = -1.0;  // set at the swing's first step, once the foothold is known
    }
    stand_time_ = 0.0;
    v_des = dir * dir.dot(v_plan);
  }
  return v_des;
}

SwingProfile ContactRefController::swingProfile(int, const LegState& L) const {
  return SwingProfile{L.d0, L.apex, L.duration};
}

void ContactRefController::swing(const ReferenceInput& in, const Sensed& s, const std::vector<Vec3>& target,
                                 const Vec2& v_des, const BodyGoal& goal_body, std::vector<Vec3>* cmd,
                                 std::vector<bool>* stance) {
  const double dt = timing_.dt;
  const Mat3& R_HB = s.R_HB;
  const Vec2 corr = clampNorm(Vec2(p_.raibert_gain * (s.v_H.head<2>() - v_des)), p_.max_correction);
  for (int i = 0; i < kin_->numLegs(); ++i) {
    LegState& L = legs_[i];
    if (!L.swing) continue;
    Vec3 goal = target[i];
    goal.head<2>() += corr;
    // The reach is measured from the default foot place under the body as it is pitched.
    const Vec2 hip = (R_HB * nominal_B_[i]).head<2>();
    Vec2 off = goal.head<2>() - hip;
    if (off.norm() > p_.max_reach) goal.head<2>() = hip + off * (p_.max_reach / off.norm());
    Vec3 aimed = goal;
    if (goal_body.apply_aim) aimed.x() += L.aim;
    if (L.apex < 0.0) {
      L.d0 = s.p[i] - aimed;
      L.apex = swingApex(L.d0.z(), p_.clearance);
      // A long step at the normal swing time arrives fast and overshoots: it gets extra time.
      const double extra = std::max(0.0, L.d0.head<2>().norm() - p_.long_step) / p_.long_step_speed;
      L.duration = std::min(p_.swing_time + extra, std::max(p_.swing_time, p_.max_swing_time));
    }
    L.t += dt;
    const double sw = L.t / L.duration;
    // Late in the swing and while landing the command leans back against the foot's velocity over
    // the ground (task-space damping on top of the joints' PD).
    Vec3 lean = Vec3::Zero();
    if (L.landing || sw > kSwingTravelEnd) {
      const Vec3 q_leg = kin_->legJoints(i, in.q), qd_leg = kin_->legJoints(i, in.qd);
      const Vec3 v_foot = s.v_H + s.w_H.cross(s.p[i]) + R_HB * (kin_->footJacobian(i, q_leg) * qd_leg);
      lean.head<2>() = -p_.landing_damping * v_foot.head<2>();
    }
    const bool touched = in.contact[i] && sw > p_.touchdown_share;
    // Each leg learns its systematic fore-aft landing miss (PD lag and impact overshoot) and aims
    // short by it; the sideways miss is mostly the balance correction and is left alone.
    auto land = [&] {
      L.swing = L.landing = false;
      L.aim = std::clamp(L.aim + p_.aim_gain * (goal.x() - s.p[i].x()), -p_.max_aim, p_.max_aim);
    };
    if (L.landing || sw >= 1.0) {
      if (touched || L.depth >= p_.max_land_depth) {
        land();
        continue;
      }
      L.landing = true;
      L.depth = std::min(L.depth + p_.land_speed * dt, p_.max_land_depth);
      (*stance)[i] = false;
      (*cmd)[i] = R_HB.transpose() * (aimed - Vec3(0, 0, L.depth) + lean);
      continue;
    }
    if (touched) {
      land();
      continue;
    }
    (*stance)[i] = false;
    (*cmd)[i] = R_HB.transpose() * (aimed + swingOffset(swingProfile(i, L), sw) + lean);
  }
}

void ContactRefController::reachDown(const ReferenceInput& in, const Sensed& s, const std::vector<bool>& stance,
                                     bool settling, std::vector<Vec3>* cmd) {
  // A stance foot that lost the ground feels for it straight down; the stance drive would fold it
  // up while levelling the body, which then tips towards it.
  for (int i = 0; i < kin_->numLegs(); ++i) {
    legs_[i].air = (stance[i] && !in.contact[i]) ? legs_[i].air + 1 : 0;
    if (!settling && legs_[i].air >= kReachDelay)
      (*cmd)[i] = s.R_HB.transpose() * (s.p[i] - Vec3(0, 0, p_.reach_down));
  }
}

Vec2 ContactRefController::push(const Vec2& e_v) const {
  // The stance drive's foot moves are a soft spring sideways through the PD joints; a small force
  // pushes a drifting body back (capped low: a larger one slid feet off the stones).
  return clampNorm(Vec2(kin_->totalMass() * p_.push_gain * e_v), p_.max_push * kin_->totalMass() * timing_.gravity);
}

VecX ContactRefController::step(const ReferenceInput& in) {
  const int n = kin_->numLegs();
  const bool settling = tick(p_.settle_time);
  const Sensed s = sense(in);
  const std::vector<Vec3> target = targets(in, s);
  BodyGoal goal = planBody(s, target);
  if (settling) goal.v.setZero(), goal.w = 0.0;
  const BodyPose pose = filterBody(s, goal);
  const Vec2 v_des = gait(in, s, target, pose.v_plan, settling);

  const Vec2 e_v = v_des - s.v_H.head<2>();
  const double e_w = goal.w - s.w_H.z();
  if (!settling) integrate(e_v, e_w, p_.velocity_integral, p_.max_integral);

  std::vector<Vec3> cmd(n);
  std::vector<bool> stance(n, true);
  swing(in, s, target, v_des, goal, &cmd, &stance);

  Vec2 v_ref = Vec2::Zero();
  double w_ref = 0.0;
  if (!settling) {
    v_ref = v_des + p_.velocity_gain * e_v + integral_.head<2>();
    w_ref = goal.w + p_.velocity_gain * e_w + integral_.z();
  }
  carry(drive(p_.base_height, p_.drive_max_translation), s, v_ref, w_ref, pose.ground, pose.pitch, stance, settling, &cmd);
  reachDown(in, s, stance, settling, &cmd);

  const bool forces = !settling && p_.feedforward_stiffness > 0;
  const Vec2 push_H = forces ? push(e_v) : Vec2::Zero();
  VecX q_des = jointTargets(*kin_, in.q, in.g_B, timing_.gravity, cmd, stance, p_.feedforward_stiffness, push_H);
  if (forces) {
    std::vector<bool> held(n);
    for (int i = 0; i < n; ++i) held[i] = stance[i] && in.contact[i];
    limitToFriction(*kin_, in.q, in.g_B, timing_.gravity, held, p_.slip_guard, p_.feedforward_stiffness, &q_des);
  }
  return q_des;
}

// ---------------------------------------------------------------------------------------------

ContactRefStairsController::ContactRefStairsController(const QuadrupedKinematics& kin, ContactRefParams params,
                                                       ControlTiming timing)
    : ContactRefController(kin, params, timing), reach_(defaultReachQuery(kin)) {
  reach_.max_pitch = p_.stairs_max_pitch;
  reach_.max_pitch_up = p_.stairs_max_pitch_up;
  reach_.max_shift = p_.stairs_max_shift;
  reach_.pitch_weight = p_.stairs_pitch_weight;
  reach_.shift_weight = p_.stairs_shift_weight;
}

ContactRefController::BodyGoal ContactRefStairsController::planBody(const Sensed& s,
                                                                    const std::vector<Vec3>& target) const {
  BodyGoal g = ContactRefController::planBody(s, target);
  if (!g.has_axis) return g;
  const int n = static_cast<int>(target.size());
  // Does the usual placement leave a leg out of reach of its target on steeply spread targets?
  const Mat3 Ry = Eigen::AngleAxisd(g.pitch, Vec3::UnitY()).toRotationMatrix();
  double longest = 0.0, zlo = 1e9, zhi = -1e9;
  for (int i = 0; i < n; ++i) {
    const Vec3 hip = Ry * reach_.hips_B[i] + Vec3(0, 0, g.centre.z() + p_.base_height);
    longest = std::max(longest, (hip - target[i]).norm());
    zlo = std::min(zlo, target[i].z());
    zhi = std::max(zhi, target[i].z());
  }
  if (!(longest > p_.stairs_leg_max && zhi - zlo > p_.stairs_spread)) return g;
  ReachQuery q = reach_;
  q.feet_H = target;
  q.pitch_ref = g.pitch;
  const ReachPose rp = reachPlacement(q);
  g.pitch = rp.pitch;
  g.centre.z() = rp.height - p_.base_height;
  g.v.x() += p_.stairs_placement_gain * rp.shift;
  // The learnt aim is learnt on level steps; on a flight it puts a step-down onto the nosing.
  g.apply_aim = false;
  // The heading from where the feet stand (and the swinging ones' targets): on a flight the
  // targets' axis turns with every stage's new pair, the feet's only with a landing.
  Vec3 sfore = Vec3::Zero(), shind = Vec3::Zero();
  int nfore = 0, nhind = 0;
  for (int i = 0; i < n; ++i) {
    (kin_->isFront(i) ? sfore : shind) += legs_[i].swing ? target[i] : s.p[i];
    (kin_->isFront(i) ? nfore : nhind) += 1;
  }
  const Vec3 saxis = sfore / nfore - shind / nhind;
  g.w = std::clamp(p_.yaw_gain * std::atan2(saxis.y(), saxis.x()), -p_.max_yaw_rate, p_.max_yaw_rate);
  return g;
}

SwingProfile ContactRefStairsController::swingProfile(int leg, const LegState& L) const {
  SwingProfile prof = ContactRefController::swingProfile(leg, L);
  if (L.d0.z() > p_.stairs_step_down) prof.travel_end = p_.stairs_step_down_travel_end;
  // Onto a higher foothold under a pitched body the leg's plane needs more abduction than the joint
  // has; bulging the path outwards keeps it inside. Not on the way down (it lands outside).
  if (-L.d0.z() > p_.stairs_outward_rise) prof.bulge_y = (kin_->isLeft(leg) ? 1.0 : -1.0) * p_.stairs_outward;
  return prof;
}

}  // namespace gecco::policy::reference
