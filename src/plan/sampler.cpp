#include "gecco/plan/sampler.hpp"

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"

namespace gecco::plan {

ContactPlan samplePlan(Rng& rng, const StartPose& start, const SamplerParams& P, const FootholdProjector* footholds,
                       SampledPlanInfo* info_out, const std::vector<std::string>& foot_names) {
  if (P.duration_min < 1 || P.duration_max < P.duration_min) throw Error("plan sampler: bad duration range");
  SampledPlanInfo info;
  // Gait by the table's probabilities (normalised, so the weights need not sum to 1).
  {
    const auto gaits = allGaits();
    double total = 0.0;
    for (double p : P.gait_p) total += p;
    if (!(total > 0.0)) throw Error("plan sampler: gait probabilities sum to 0");
    double u = rng.uniform() * total;
    info.gait = gaits.back();
    for (std::size_t g = 0; g < gaits.size(); ++g) {
      if (u < P.gait_p[g]) {
        info.gait = gaits[g];
        break;
      }
      u -= P.gait_p[g];
    }
  }
  info.independent = rng.bernoulli(P.p_independent);
  info.backward = rng.bernoulli(P.p_backward);
  info.width = std::clamp(rng.normal(P.width_mean, P.width_std), P.min_width, P.max_width);
  info.manipulation = rng.bernoulli(P.p_manipulation);
  info.walk_and_manipulate = info.manipulation && rng.bernoulli(P.p_walk_and_manipulate);
  const std::size_t nf = foot_names.size();
  if (info.manipulation) info.manip_foot = static_cast<int>(rng.uniformInt(0, static_cast<std::int64_t>(nf) - 1));
  const bool walking = !info.manipulation || info.walk_and_manipulate;

  const auto phases = gaitPhases(info.gait, foot_names);
  const auto stance = nominalStance(foot_names, P.stance_length, info.width);
  const double sign = info.backward ? -1.0 : 1.0;

  auto groundAt = [&](const Vec3& nominal, const Vec3& previous) -> std::optional<Vec3> {
    if (!footholds) return Vec3(nominal.x(), nominal.y(), start.p_W.z());
    return footholds->project(nominal, previous, P.search_radius, P.edge_margin);
  };
  auto footAt = [&](std::size_t i, const Vec2& base, double yaw) {
    return Vec2(base + Eigen::Rotation2Dd(yaw) * stance[i]);
  };

  ContactPlan plan;
  plan.foot_names = foot_names;
  Vec2 base(start.p_W.x(), start.p_W.y());
  double yaw = start.yaw;
  std::vector<FootTarget> feet(nf);
  std::vector<Vec3> ground(nf);  // each foot's last foothold on the surface (manipulation: its stance)
  for (std::size_t i = 0; i < nf; ++i) {
    const Vec2 f = footAt(i, base, yaw);
    const Vec3 guess(f.x(), f.y(), start.p_W.z());
    ground[i] = groundAt(guess, guess).value_or(guess);
    feet[i].center_W = ground[i] + Vec3(0, 0, P.contact_height);
    feet[i].radius = P.radius;
    feet[i].duration = P.initial_duration;
  }
  auto meanGroundZ = [&] {
    double z = 0.0;
    for (const auto& g : ground) z += g.z();
    return z / static_cast<double>(nf);
  };
  {
    Stage s0;
    s0.feet = feet;
    s0.independent = info.independent;
    s0.base = BaseTarget{Vec3(base.x(), base.y(), meanGroundZ() + P.base_height), yaw};
    plan.stages.push_back(std::move(s0));
  }

  for (int k = 0; k < P.num_stages; ++k) {
    const auto& moving = phases[static_cast<std::size_t>(k) % phases.size()];
    if (walking) {
      yaw = wrapAngle(yaw + rng.uniform(-P.heading_dev, P.heading_dev));
      base += sign * rng.uniform(P.base_dev_min, P.base_dev_max) * Vec2(std::cos(yaw), std::sin(yaw));
    }
    const int shared_duration = static_cast<int>(rng.uniformInt(P.duration_min, P.duration_max));
    std::vector<FootTarget> next = feet;
    std::vector<Vec3> next_ground = ground;
    for (std::size_t i = 0; i < nf; ++i) {
      const int dur = info.independent ? static_cast<int>(rng.uniformInt(P.duration_min, P.duration_max))
                                       : shared_duration;
      next[i].duration = dur;
      if (static_cast<int>(i) == info.manip_foot) {
        const Vec2 off(rng.uniform(-P.manip_x, P.manip_x), rng.uniform(-P.manip_y, P.manip_y));
        const double z = rng.uniform(P.manip_z_min, P.manip_z_max);
        const Vec2 p = base + Eigen::Rotation2Dd(yaw) * off;
        next[i].center_W = Vec3(p.x(), p.y(), meanGroundZ() + z);
        next[i].mode = ContactMode::Manipulation;
        continue;
      }
      if (!walking || std::find(moving.begin(), moving.end(), static_cast<int>(i)) == moving.end()) continue;
      const Vec2 f = footAt(i, base, yaw);
      const Vec3 nominal(f.x() + rng.normal(0.0, P.footstep_noise), f.y() + rng.normal(0.0, P.footstep_noise),
                         ground[i].z());
      if (auto g = groundAt(nominal, ground[i])) {
        next_ground[i] = *g;
        next[i].center_W = *g + Vec3(0, 0, P.contact_height);
        next[i].mode = ContactMode::Ground;
      }
    }
    Stage st;
    st.independent = info.independent;
    double zsum = 0.0;
    for (const auto& g : next_ground) zsum += g.z();
    st.base = BaseTarget{Vec3(base.x(), base.y(), zsum / static_cast<double>(nf) + P.base_height), yaw};
    // The paper's feasibility filter: new contacts >= 1 m from the body are dropped (a foot that
    // stays where it stands is not a new contact, however far the base has moved on).
    for (std::size_t i = 0; i < nf; ++i) {
      if (next[i].center_W != feet[i].center_W && (next[i].center_W - st.base->p_W).norm() >= P.max_body_distance) {
        const int dur = next[i].duration;
        next[i] = feet[i];
        next[i].duration = dur;
        next_ground[i] = ground[i];
        ++info.dropped_contacts;
      }
    }
    st.feet = next;
    feet = next;
    ground = next_ground;
    plan.stages.push_back(std::move(st));
  }
  if (info_out) *info_out = info;
  return plan;
}

}  // namespace gecco::plan
