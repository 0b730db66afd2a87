#include "gecco/policy/reference/velocity_ref.hpp"

#include <algorithm>
#include <cmath>

namespace gecco::policy::reference {

const std::vector<Param<VelocityRefParams>>& velocityRefParamTable() {
  using P = VelocityRefParams;
  static const std::vector<Param<P>> table = {
      {"swing_time", &P::swing_time, 0.1, 2.0, "s"},
      {"clearance", &P::clearance, 0.0, 0.5, "m", 1},
      {"raibert_gain", &P::raibert_gain, 0.0, 2.0, "s"},
      {"velocity_gain", &P::velocity_gain, 0.0, 20.0, ""},
      {"velocity_integral", &P::velocity_integral, 0.0, 50.0, "1/s"},
      {"max_integral", &P::max_integral, 0.0, 5.0, "m/s"},
      {"max_step", &P::max_step, 0.0, 2.0, "m", 1},
      {"settle_time", &P::settle_time, 0.0, 10.0, "s"},
      {"stand_speed", &P::stand_speed, 0.0, 2.0, "m/s"},
      {"drive_max_translation", &P::drive_max_translation, 0.001, 0.5, "m per step", 1},
  };
  return table;
}

VelocityRefController::VelocityRefController(const QuadrupedKinematics& kin, VelocityRefParams params,
                                             ControlTiming timing)
    : TrotCore(kin, timing), p_(params), legs_(kin.numLegs()) {}

void VelocityRefController::reset() {
  resetCore();
  legs_.assign(kin_->numLegs(), LegState{});
  clock_ = 0.0;
  walking_ = false;
}

VecX VelocityRefController::step(const ReferenceInput& in) {
  const int n = kin_->numLegs();
  const double dt = timing_.dt;
  const bool settling = tick(p_.settle_time);
  const Sensed s = sense(in);
  const Vec2 v_cmd(in.command.vx, in.command.vy);
  const double wz_cmd = in.command.wz;
  const Vec2 e_v = v_cmd - s.v_H.head<2>();
  const double e_w = wz_cmd - s.w_H.z();

  const bool commanded = v_cmd.norm() > p_.stand_speed || std::abs(wz_cmd) > p_.stand_speed;
  bool any_swing = false;
  for (const auto& L : legs_) any_swing = any_swing || L.swing;
  // Start walking on a command; stop only between swings, so no foot is left in the air.
  if (!settling && commanded) walking_ = true;
  if (!commanded && !any_swing) walking_ = false;
  if (walking_) integrate(e_v, e_w, p_.velocity_integral, p_.max_integral);

  // Ground estimate: the stance feet's mean height (no terrain knowledge).
  double ground = 0.0;
  int n_stance = 0;
  for (int i = 0; i < n; ++i)
    if (!legs_[i].swing) {
      ground += s.p[i].z();
      ++n_stance;
    }
  ground = n_stance > 0 ? ground / n_stance : -p_.base_height;

  // Clock: pair 0 and pair 1 swing in turn.
  const double T = p_.swing_time;
  if (walking_) {
    const bool pair_a = std::fmod(clock_, 2.0 * T) < T;
    for (int i = 0; i < n; ++i) {
      const bool should_swing = (pairOf(i) == 0) == pair_a;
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
    clock_ += dt;
  } else {
    for (auto& L : legs_) L.swing = false;
  }

  // Swing targets (Raibert).
  std::vector<Vec3> cmd(n);
  std::vector<bool> stance(n, true);
  const Vec2 v_meas = s.v_H.head<2>();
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
      L.d0 = s.p[i] - target;
      L.apex = swingApex(L.d0.z(), p_.clearance);
    }
    SwingProfile prof{L.d0, L.apex, T};
    L.t += dt;
    cmd[i] = s.R_HB.transpose() * (target + swingOffset(prof, L.t / T));
  }

  // Stance: drive the base along the reference motion, hold height and level attitude.
  Vec2 v_ref = Vec2::Zero();
  double w_ref = 0.0;
  if (walking_) {
    v_ref = v_cmd + p_.velocity_gain * e_v + integral_.head<2>();
    w_ref = wz_cmd + p_.velocity_gain * e_w + integral_.z();
  }
  carry(drive(p_.base_height, p_.drive_max_translation), s, v_ref, w_ref, ground, 0.0, stance, settling, &cmd);
  return jointTargets(*kin_, in.q, in.g_B, timing_.gravity, cmd, stance, p_.feedforward_stiffness);
}

}  // namespace gecco::policy::reference
