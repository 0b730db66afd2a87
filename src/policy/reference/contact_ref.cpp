#include "gecco/policy/reference/contact_ref.hpp"

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/policy/reference/common.hpp"

namespace gecco::policy::reference {

ContactRefParams parseContactRefParams(const ConfigNode& node, ContactRefParams d) {
  node.allowKeys({"dt", "base_height", "swing_time", "pair_swing_time", "clearance", "land_speed",
                  "max_land_depth", "press_tolerance", "shift_tolerance", "shift_timeout", "com_margin",
                  "body_speed", "body_turn_rate", "max_lead", "slip_tolerance", "max_pitch",
                  "feedforward_stiffness", "settle_time", "pairs", "touchdown_phase"});
  d.dt = node.getDouble("dt", d.dt, 1e-4, 1.0);
  d.base_height = node.getDouble("base_height", d.base_height, 0.2, 1.0);
  d.swing_time = node.getDouble("swing_time", d.swing_time, 0.1, 3.0);
  d.pair_swing_time = node.getDouble("pair_swing_time", d.pair_swing_time, 0.1, 3.0);
  d.clearance = node.getDouble("clearance", d.clearance, 0.0, 0.4);
  d.land_speed = node.getDouble("land_speed", d.land_speed, 0.0, 2.0);
  d.max_land_depth = node.getDouble("max_land_depth", d.max_land_depth, 0.0, 0.5);
  d.press_tolerance = node.getDouble("press_tolerance", d.press_tolerance, 0.0, 0.5);
  d.shift_tolerance = node.getDouble("shift_tolerance", d.shift_tolerance, 0.0, 0.5);
  d.com_margin = node.getDouble("com_margin", d.com_margin, 0.0, 0.5);
  d.shift_timeout = node.getDouble("shift_timeout", d.shift_timeout, 0.0, 10.0);
  d.body_speed = node.getDouble("body_speed", d.body_speed, 0.01, 3.0);
  d.body_turn_rate = node.getDouble("body_turn_rate", d.body_turn_rate, 0.01, 5.0);
  d.max_lead = node.getDouble("max_lead", d.max_lead, 0.0, 0.5);
  d.slip_tolerance = node.getDouble("slip_tolerance", d.slip_tolerance, 0.0, 1.0);
  d.max_pitch = node.getDouble("max_pitch", d.max_pitch, 0.0, 1.2);
  d.feedforward_stiffness = node.getDouble("feedforward_stiffness", d.feedforward_stiffness, 0.0);
  d.settle_time = node.getDouble("settle_time", d.settle_time, 0.0, 10.0);
  d.pairs = node.getBool("pairs", d.pairs);
  d.touchdown_phase = node.getDouble("touchdown_phase", d.touchdown_phase, 0.0, 1.0);
  return d;
}

ContactRefController::ContactRefController(const QuadrupedKinematics& kin, ContactRefParams params)
    : kin_(&kin), p_(params), legs_(kin.numLegs()) {}

void ContactRefController::reset() {
  legs_.assign(kin_->numLegs(), LegState{});
  steps_ = 0;
  pending_ = -1;
  pending_time_ = 0.0;
  started_ = false;
  last_com_target_.setZero();
  balance_target_.setZero();
  balance_leg_ = -1;
  yaw_B_ = yaw_D_ = pitch_D_ = 0.0;
  t_B_ = t_D_ = Vec3::Zero();
}

namespace {

double horizontalDistance(const Vec3& a, const Vec3& b) { return (a - b).head<2>().norm(); }

Mat3 rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

}  // namespace

VecX ContactRefController::step(const ContactRefInput& in) {
  const int n = kin_->numLegs();
  if (static_cast<int>(in.foot_B.size()) != n || static_cast<int>(in.error_B.size()) != n ||
      static_cast<int>(in.contact.size()) != n || static_cast<int>(in.satisfied.size()) != n)
    throw Error("contact-ref: observation has the wrong number of feet");
  return stepCrawl(in);
}

VecX ContactRefController::stepCrawl(const ContactRefInput& in) {
  const int n = kin_->numLegs();
  const double t_now = steps_ * p_.dt;
  ++steps_;
  const bool settling = t_now < p_.settle_time;
  const Mat3 R_HB = horizontalFromBase(in.g_B);

  // --- 0. base estimate in the odometry frame from the anchored stance feet -------------------
  // Tilt comes from gravity; heading and position from a 2D Procrustes fit of the stance feet's
  // measured positions onto their anchors (with fewer than two, the heading is integrated).
  std::vector<Vec3> pH(n);
  for (int i = 0; i < n; ++i) pH[i] = R_HB * in.foot_B[i];
  if (!started_) {
    started_ = true;
    yaw_B_ = 0.0;
    t_B_ = Vec3::Zero();
    for (int i = 0; i < n; ++i) legs_[i].anchor_O = pH[i];
  } else {
    std::vector<int> fit;
    for (int i = 0; i < n; ++i)
      if (legs_[i].phase == Phase::Stance && in.contact[i]) fit.push_back(i);
    const Vec3 w_H = R_HB * in.w_B;
    if (fit.size() >= 2) {
      Vec2 ca = Vec2::Zero(), cb = Vec2::Zero();
      double za = 0, zb = 0;
      for (int i : fit) {
        ca += pH[i].head<2>();
        cb += legs_[i].anchor_O.head<2>();
        za += pH[i].z();
        zb += legs_[i].anchor_O.z();
      }
      ca /= fit.size();
      cb /= fit.size();
      double sc = 0, ss = 0;
      for (int i : fit) {
        const Vec2 a = pH[i].head<2>() - ca, b = legs_[i].anchor_O.head<2>() - cb;
        sc += a.dot(b);
        ss += a.x() * b.y() - a.y() * b.x();
      }
      yaw_B_ = std::atan2(ss, sc);
      const Vec2 txy = cb - Eigen::Rotation2Dd(yaw_B_).toRotationMatrix() * ca;
      t_B_ = Vec3(txy.x(), txy.y(), (zb - za) / fit.size());
    } else {
      yaw_B_ += w_H.z() * p_.dt;
      t_B_ += rotZ(yaw_B_) * (R_HB * in.v_B) * p_.dt;
    }
  }
  const Mat3 R_OB = rotZ(yaw_B_) * R_HB;
  auto toO = [&](const Vec3& v_B) { return Vec3(R_OB * v_B + t_B_); };
  std::vector<Vec3> p(n), tgt(n);
  for (int i = 0; i < n; ++i) {
    p[i] = toO(in.foot_B[i]);
    tgt[i] = toO(in.foot_B[i] + in.error_B[i]);
  }

  // --- 1. swings and landings advance; contacts end them -------------------------------------
  auto touchDown = [&](int i) {
    legs_[i].phase = Phase::Stance;
    legs_[i].anchor_O = p[i];
  };
  for (int i = 0; i < n; ++i) {
    LegState& L = legs_[i];
    if (L.phase == Phase::Swing) {
      L.t += p_.dt;
      if (in.contact[i] && L.t >= p_.touchdown_phase * L.duration) {
        touchDown(i);
      } else if (L.t >= L.duration) {
        L.phase = Phase::Land;
        L.land_depth = 0.0;
      }
    } else if (L.phase == Phase::Land) {
      if (in.contact[i]) {
        touchDown(i);
      } else {
        L.land_depth = std::min(L.land_depth + p_.land_speed * p_.dt, p_.max_land_depth);
      }
    } else if (in.contact[i]) {
      // Stance: a foot that slid far from its anchor is re-anchored where it is; an anchor below a
      // foot that stands on the ground only presses it harder, so it comes up to the foot.
      if ((p[i] - L.anchor_O).norm() > p_.slip_tolerance) L.anchor_O = p[i];
      L.anchor_O.z() = std::max(L.anchor_O.z(), p[i].z() - 0.01);
    } else {
      // Stance without ground (a bounce, an unloaded foot): reach down for it, a little.
      L.anchor_O.z() = std::max(L.anchor_O.z() - p_.land_speed * p_.dt, p[i].z() - 0.03);
    }
  }

  // --- 2. which stance feet must move, and lift-offs -----------------------------------------
  std::vector<bool> need(n, false);
  int airborne = 0;
  for (int i = 0; i < n; ++i) {
    LegState& L = legs_[i];
    if (L.phase != Phase::Stance) {
      ++airborne;
      continue;
    }
    if (settling || in.satisfied[i]) continue;
    const double dxy = horizontalDistance(tgt[i], p[i]);
    // Close to its target but not satisfied: it stays in stance and reaches down (above).
    if (dxy > p_.press_tolerance || (in.contact[i] && std::abs(tgt[i].z() - p[i].z()) > 0.05))
      need[i] = true;
  }
  if (pending_ >= 0 && !need[pending_]) pending_ = -1;

  auto liftOff = [&](int i, double duration) {
    LegState& L = legs_[i];
    L.phase = Phase::Swing;
    L.t = 0.0;
    L.duration = duration;
    L.d0 = p[i] - tgt[i];
    L.apex = swingApex(L.d0.z(), p_.clearance);
    ++airborne;
  };

  if (!settling && airborne == 0) {
    bool lifted = false;
    if (p_.pairs && pending_ < 0) {
      for (int i = 0; i < n && !lifted; ++i) {
        for (int j = i + 1; j < n && !lifted; ++j) {
          const bool diagonal =
              kin_->isFront(i) != kin_->isFront(j) && kin_->isLeft(i) != kin_->isLeft(j);
          if (!diagonal || !need[i] || !need[j]) continue;
          bool others_down = true;
          for (int k = 0; k < n; ++k)
            if (k != i && k != j && !in.contact[k]) others_down = false;
          if (!others_down) continue;
          liftOff(i, p_.pair_swing_time);
          liftOff(j, p_.pair_swing_time);
          lifted = true;
        }
      }
    }
    if (!lifted && pending_ < 0) {
      double best = -1.0;
      for (int i = 0; i < n; ++i) {
        if (!need[i]) continue;
        const double e = horizontalDistance(tgt[i], p[i]) + std::abs(tgt[i].z() - p[i].z());
        if (e > best + 1e-12) {
          best = e;
          pending_ = i;
        }
      }
      pending_time_ = 0.0;
    }
  }

  // --- 3. body placement ---------------------------------------------------------------------
  // Reference footholds: where a stance foot stands, where a moving foot is going.
  std::vector<Vec3> ref(n);
  for (int i = 0; i < n; ++i)
    ref[i] = (legs_[i].phase == Phase::Stance && !need[i]) ? legs_[i].anchor_O : tgt[i];

  const Vec3 com_B = kin_->centerOfMass(in.q);
  const Vec3 com_O = toO(com_B);
  std::vector<int> support;
  for (int i = 0; i < n; ++i)
    if (legs_[i].phase == Phase::Stance && in.contact[i] && i != pending_) support.push_back(i);

  Vec2 com_target = Vec2::Zero();
  int single_swing = pending_;
  if (single_swing < 0 && airborne == 1)
    for (int i = 0; i < n; ++i)
      if (legs_[i].phase != Phase::Stance) single_swing = i;
  if (single_swing >= 0 && support.size() == 3 && single_swing != balance_leg_) {
    // Chosen once per step (from the desired COM), then held until the foot is down again: a
    // target that followed the measured COM would let the body drift.
    std::vector<Vec2> tri;
    for (int i : support) tri.push_back(legs_[i].anchor_O.head<2>());
    const Vec3 com_D = rotZ(yaw_D_) * Eigen::AngleAxisd(pitch_D_, Vec3::UnitY()) * com_B + t_D_;
    balance_target_ = balancePoint(tri, com_D.head<2>(), p_.com_margin);
    balance_leg_ = single_swing;
  }
  if (single_swing < 0) balance_leg_ = -1;
  if (single_swing >= 0 && balance_leg_ == single_swing) {
    com_target = balance_target_;
  } else if (single_swing >= 0) {
    com_target = last_com_target_;  // a support foot is bouncing: keep the balance point
  } else {
    for (int i = 0; i < n; ++i) com_target += ref[i].head<2>();
    com_target /= n;
  }

  last_com_target_ = com_target;
  if (pending_ >= 0) {
    pending_time_ += p_.dt;
    const bool shifted = (com_target - com_O.head<2>()).norm() < p_.shift_tolerance;
    if (support.size() == 3 && (shifted || pending_time_ >= p_.shift_timeout)) {
      liftOff(pending_, p_.swing_time);
      pending_ = -1;
    }
  }

  // Heading, slope and height from the reference footholds.
  double mean_z = 0.0;
  Vec3 fore = Vec3::Zero(), hind = Vec3::Zero();
  int nf = 0, nh = 0;
  for (int i = 0; i < n; ++i) {
    mean_z += ref[i].z();
    if (kin_->isFront(i)) {
      fore += ref[i];
      ++nf;
    } else {
      hind += ref[i];
      ++nh;
    }
  }
  mean_z /= n;
  double yaw_star = yaw_D_, pitch_star = 0.0;
  if (nf > 0 && nh > 0) {
    const Vec3 axis = fore / nf - hind / nh;
    yaw_star = std::atan2(axis.y(), axis.x());
    const double run = axis.head<2>().norm();
    if (run > 1e-3) pitch_star = std::clamp(-std::atan2(axis.z(), run), -p_.max_pitch, p_.max_pitch);
  }

  // The desired base moves towards its target at bounded rates, and never far ahead of the base.
  if (settling || steps_ == 1) {
    yaw_D_ = yaw_B_;
    pitch_D_ = 0.0;
    t_D_ = t_B_;
  } else {
    const double turn = p_.body_turn_rate * p_.dt;
    yaw_D_ += std::clamp(wrapAngle(yaw_star - yaw_D_), -turn, turn);
    pitch_D_ += std::clamp(pitch_star - pitch_D_, -turn, turn);
    const Mat3 R_OD = rotZ(yaw_D_) * Eigen::AngleAxisd(pitch_D_, Vec3::UnitY()).toRotationMatrix();
    // Where the base origin must be for the COM (same joint configuration) to sit on its target.
    const Vec3 com_off = R_OD * com_B;
    const Vec3 goal(com_target.x() - com_off.x(), com_target.y() - com_off.y(), mean_z + p_.base_height);
    t_D_ += clampNorm(goal - t_D_, p_.body_speed * p_.dt);
    t_D_ = t_B_ + clampNorm(t_D_ - t_B_, p_.max_lead);
  }
  const Mat3 R_OD = rotZ(yaw_D_) * Eigen::AngleAxisd(pitch_D_, Vec3::UnitY()).toRotationMatrix();

  // --- 4. foot commands (base frame) ---------------------------------------------------------
  std::vector<Vec3> cmd(n);
  const Mat3 R_BO = R_OB.transpose();
  for (int i = 0; i < n; ++i) {
    const LegState& L = legs_[i];
    if (settling) {
      cmd[i] = kin_->footPosition(i, kin_->legJoints(i, kin_->defaultJointPos()));
    } else if (L.phase == Phase::Swing) {
      SwingProfile prof{L.d0, L.apex, L.duration};
      const Vec3 c_O = tgt[i] + swingOffset(prof, (L.t + p_.dt) / L.duration);
      cmd[i] = R_BO * (c_O - t_B_);
    } else if (L.phase == Phase::Land) {
      const Vec3 c_O = tgt[i] - Vec3(0, 0, L.land_depth + p_.land_speed * p_.dt);
      cmd[i] = R_BO * (c_O - t_B_);
    } else {
      // Stance: the anchor seen from the desired base, so the joints carry the body there.
      cmd[i] = R_OD.transpose() * (L.anchor_O - t_D_);
    }
  }

  // --- 5. joint targets: IK plus the feedforward the PD needs to hold the load ----------------
  const Vec3 up_B = -in.g_B.normalized();
  std::vector<Vec3> support_p;
  for (int i : support) support_p.push_back(p[i]);
  const std::vector<double> f = distributeWeight(support_p, com_O, kin_->totalMass() * 9.81);
  std::vector<double> force(n, 0.0);
  for (std::size_t k = 0; k < support.size(); ++k) force[support[k]] = f[k];

  VecX q_des = in.q;
  for (int i = 0; i < n; ++i) {
    const Vec3 q_meas = kin_->legJoints(i, in.q);
    Vec3 q_leg = kin_->inverse(i, cmd[i]).q;
    if (p_.feedforward_stiffness > 0) {
      Vec3 tau = -kin_->legGravityTorque(i, q_meas, in.g_B);
      if (force[i] > 0) tau -= kin_->footJacobian(i, q_meas).transpose() * (force[i] * up_B);
      q_leg += tau / p_.feedforward_stiffness;
    }
    kin_->setLegJoints(i, q_leg, &q_des);
  }
  for (int j = 0; j < q_des.size(); ++j)
    q_des[j] = std::clamp(q_des[j], kin_->lowerLimits()[j], kin_->upperLimits()[j]);
  return q_des;
}

}  // namespace gecco::policy::reference
