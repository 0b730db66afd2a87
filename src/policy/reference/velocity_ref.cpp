#include "gecco/policy/reference/velocity_ref.hpp"

#include <algorithm>
#include <cmath>

#include "gecco/policy/reference/common.hpp"

namespace gecco::policy::reference {

VelocityRefParams parseVelocityRefParams(const ConfigNode& node, VelocityRefParams d) {
  node.allowKeys({"dt", "base_height", "swing_time", "clearance", "raibert_gain", "velocity_gain",
                  "drive_time", "velocity_integral", "max_integral", "pose_gain",
                  "max_translation", "max_rotation", "max_step", "feedforward_stiffness",
                  "settle_time", "stand_speed"});
  d.base_height = node.getDouble("base_height", d.base_height, 0.2, 1.0);
  d.swing_time = node.getDouble("swing_time", d.swing_time, 0.1, 2.0);
  d.clearance = node.getDouble("clearance", d.clearance, 0.0, 0.4);
  d.raibert_gain = node.getDouble("raibert_gain", d.raibert_gain, 0.0, 2.0);
  d.velocity_gain = node.getDouble("velocity_gain", d.velocity_gain, 0.0, 10.0);
  d.drive_time = node.getDouble("drive_time", d.drive_time, 0.0, 1.0);
  d.velocity_integral = node.getDouble("velocity_integral", d.velocity_integral, 0.0, 100.0);
  d.max_integral = node.getDouble("max_integral", d.max_integral, 0.0, 5.0);
  d.pose_gain = node.getDouble("pose_gain", d.pose_gain, 0.0, 10.0);
  d.max_translation = node.getDouble("max_translation", d.max_translation, 0.0, 0.5);
  d.max_rotation = node.getDouble("max_rotation", d.max_rotation, 0.0, 1.0);
  d.max_step = node.getDouble("max_step", d.max_step, 0.0, 1.0);
  d.feedforward_stiffness = node.getDouble("feedforward_stiffness", d.feedforward_stiffness, 0.0);
  d.settle_time = node.getDouble("settle_time", d.settle_time, 0.0, 10.0);
  d.stand_speed = node.getDouble("stand_speed", d.stand_speed, 0.0, 1.0);
  return d;
}

VelocityRefController::VelocityRefController(const QuadrupedKinematics& kin, VelocityRefParams params)
    : kin_(&kin), p_(params), legs_(kin.numLegs()) {
  for (int i = 0; i < kin.numLegs(); ++i)
    nominal_B_.push_back(kin.footPosition(i, kin.legJoints(i, kin.defaultJointPos())));
}

void VelocityRefController::reset() {
  legs_.assign(kin_->numLegs(), LegState{});
  steps_ = 0;
  clock_ = 0.0;
  walking_ = false;
  integral_.setZero();
}

VecX VelocityRefController::step(const VelocityRefInput& in) {
  const int n = kin_->numLegs();
  const double t_now = steps_ * p_.dt;
  ++steps_;
  const bool settling = t_now < p_.settle_time;

  const Mat3 R_HB = horizontalFromBase(in.g_B);
  std::vector<Vec3> pB(n), p(n);
  for (int i = 0; i < n; ++i) {
    pB[i] = kin_->footPosition(i, kin_->legJoints(i, in.q));
    p[i] = R_HB * pB[i];
  }
  const Vec2 v_cmd(in.command.vx, in.command.vy);
  const double wz_cmd = in.command.wz;
  const Vec3 v_H = R_HB * in.v_B;
  const Vec3 w_H = R_HB * in.w_B;
  const Vec2 e_v = v_cmd - v_H.head<2>();
  const double e_w = wz_cmd - w_H.z();

  const bool commanded = v_cmd.norm() > p_.stand_speed || std::abs(wz_cmd) > p_.stand_speed;
  bool any_swing = false;
  for (const auto& L : legs_) any_swing = any_swing || L.swing;
  // Start walking on a command; stop only between swings, so no foot is left in the air.
  if (!settling && commanded) walking_ = true;
  if (!commanded && !any_swing) walking_ = false;

  if (walking_) {
    integral_.head<2>() += p_.velocity_integral * p_.dt * e_v;
    integral_.z() += p_.velocity_integral * p_.dt * e_w;
    for (int k = 0; k < 3; ++k) integral_[k] = std::clamp(integral_[k], -p_.max_integral, p_.max_integral);
  }

  // Ground estimate: the stance feet's mean height (no terrain knowledge).
  double ground = 0.0;
  int n_stance = 0;
  for (int i = 0; i < n; ++i)
    if (!legs_[i].swing) {
      ground += p[i].z();
      ++n_stance;
    }
  ground = n_stance > 0 ? ground / n_stance : -p_.base_height;

  // --- clock: pair A = (front-left, hind-right), pair B = the other diagonal -----------------
  const double T = p_.swing_time;
  if (walking_) {
    const bool pair_a = std::fmod(clock_, 2.0 * T) < T;
    for (int i = 0; i < n; ++i) {
      const bool in_a = kin_->isFront(i) == kin_->isLeft(i);
      const bool should_swing = in_a == pair_a;
      LegState& L = legs_[i];
      if (should_swing && !L.swing) {
        L.swing = true;
        L.t = 0.0;
        L.d0 = Vec3::Zero();  // set below once the target is known
        L.apex = -1.0;
      } else if (!should_swing && L.swing) {
        L.swing = false;
      }
    }
    clock_ += p_.dt;
  } else {
    for (auto& L : legs_) L.swing = false;
  }

  // --- swing targets (Raibert) ---------------------------------------------------------------
  std::vector<Vec3> cmd(n);
  std::vector<bool> stance(n, true);
  const Vec2 v_meas = v_H.head<2>();
  for (int i = 0; i < n; ++i) {
    LegState& L = legs_[i];
    if (!L.swing) continue;
    stance[i] = false;
    const Vec2 hip = nominal_B_[i].head<2>();
    const double remaining = std::max(T - L.t, 0.0);
    Vec2 shift = v_cmd * (T / 2.0) + p_.raibert_gain * (v_meas - v_cmd);
    shift += (T / 2.0) * wz_cmd * Vec2(-hip.y(), hip.x());
    shift = clampNorm(shift, p_.max_step);
    const Vec2 xy = hip + shift + v_meas * remaining;
    const Vec3 target(xy.x(), xy.y(), ground);
    if (L.apex < 0.0) {
      L.d0 = p[i] - target;
      L.apex = swingApex(L.d0.z(), p_.clearance);
    }
    SwingProfile prof{L.d0, L.apex, T};
    L.t += p_.dt;
    cmd[i] = R_HB.transpose() * (target + swingOffset(prof, L.t / T));
  }

  // --- stance: drive the base along the reference motion, hold height and level attitude ----
  Vec2 v_ref = Vec2::Zero();
  double w_ref = 0.0;
  if (walking_) {
    v_ref = v_cmd + p_.velocity_gain * e_v + integral_.head<2>();
    w_ref = wz_cmd + p_.velocity_gain * e_w + integral_.z();
  }
  StanceDrive drive{p_.base_height, p_.drive_time, p_.pose_gain, p_.max_translation, p_.max_rotation};
  stanceCommands(drive, R_HB, pB, v_ref, w_ref, ground, 0.0, stance, &cmd);
  if (settling)
    for (int i = 0; i < n; ++i)
      if (stance[i]) cmd[i] = nominal_B_[i];
  return jointTargets(*kin_, in.q, in.g_B, cmd, stance, p_.feedforward_stiffness);
}

}  // namespace gecco::policy::reference
