#include "gecco/sim/stand.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gecco::sim {

StandReport runStand(World& world, const StandOptions& opt, const std::function<void(const StandSample&)>& on_sample) {
  const auto& cfg = world.robot().config;
  const VecX q0 = cfg.default_joint_pos.size() == world.numJoints() ? cfg.default_joint_pos
                                                                    : VecX::Zero(world.numJoints());
  world.reset(Vec3(0, 0, cfg.spawn_height), Quat::Identity(), q0);
  world.setJointTargets(q0);

  const double dt = world.options().dt;
  const int steps = static_cast<int>(std::lround(opt.seconds / dt));
  const int sample_every = std::max(1, static_cast<int>(std::lround(1.0 / (opt.sample_rate * dt))));
  const int settle_step = static_cast<int>(std::lround(opt.settle_seconds / dt));
  const int steady_from = steps - static_cast<int>(std::lround(opt.steady_seconds / dt));

  // Bodies that carry a foot sphere also carry other shapes (the shank tube): their non-foot share
  // is the body's terrain force minus its feet's forces.
  StandReport rep;
  rep.steps = steps;
  rep.min_body_height = std::numeric_limits<double>::infinity();
  std::vector<double> z(steps), tilt(steps);
  robot::RobotState s;
  std::vector<char> is_foot_body;
  std::vector<Vec3> feet_at_settle;
  for (int k = 0; k < steps; ++k) {
    world.step();
    world.readState(s);
    if (is_foot_body.empty()) {
      is_foot_body.assign(s.body_contact_force.size(), 0);
      for (const auto& f : cfg.feet) is_foot_body[world.robot().model.frame(f.frame).body] = 1;
    }
    StandSample smp;
    smp.time = s.time;
    smp.base_height = s.p_WB.z();
    const Vec3 rpy = rpyOf(s.q_WB);
    smp.roll = rpy.x();
    smp.pitch = rpy.y();
    smp.tilt = std::acos(std::clamp(-s.gravity_B.z(), -1.0, 1.0));
    double total = 0.0;
    for (double f : s.body_contact_force) total += f;
    for (const auto& f : s.feet) {
      smp.foot_force += f.normal_force;
      smp.feet_in_contact += f.contact ? 1 : 0;
    }
    smp.other_force = std::max(0.0, total - smp.foot_force);
    for (std::size_t b = 0; b < s.body_min_z.size(); ++b)
      if (!is_foot_body[b]) rep.min_body_height = std::min(rep.min_body_height, s.body_min_z[b]);
    rep.max_other_force = std::max(rep.max_other_force, smp.other_force);
    if (k == settle_step) for (const auto& f : s.feet) feet_at_settle.push_back(f.p_W);
    if (k >= settle_step && !feet_at_settle.empty())
      for (std::size_t f = 0; f < s.feet.size(); ++f)
        rep.foot_slide = std::max(rep.foot_slide, (s.feet[f].p_W - feet_at_settle[f]).head<2>().norm());
    z[k] = smp.base_height;
    tilt[k] = smp.tilt;
    if ((k + 1) % sample_every == 0) {
      rep.samples.push_back(smp);
      if (on_sample) on_sample(smp);
    }
    if (k == steps - 1) rep.final_foot_force = smp.foot_force;
  }
  double sum = 0.0;
  for (int k = std::max(0, steady_from); k < steps; ++k) sum += z[k];
  rep.steady_height = sum / std::max(1, steps - std::max(0, steady_from));
  for (int k = std::min(settle_step, steps); k < steps; ++k) {
    rep.height_band = std::max(rep.height_band, std::abs(z[k] - rep.steady_height));
    rep.max_tilt = std::max(rep.max_tilt, tilt[k]);
  }
  return rep;
}

}  // namespace gecco::sim
