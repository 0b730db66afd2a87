#include "gecco/plan/evaluation_planner.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"

namespace gecco::plan {

namespace {
Vec2 xy(const Vec3& p) { return Vec2(p.x(), p.y()); }
Vec2 dirOf(double yaw) { return Vec2(std::cos(yaw), std::sin(yaw)); }
}  // namespace

double courseProgress(const terrain::Course& course, const Vec3& p_W) {
  return (xy(p_W) - xy(course.start)).dot(dirOf(course.heading));
}

double courseOffset(const terrain::Course& course, const Vec3& p_W) {
  const Vec2 f = dirOf(course.heading);
  return (xy(p_W) - xy(course.start)).dot(Vec2(-f.y(), f.x()));
}

EvaluationPlannerParams robotPlannerDefaults(const robot::Robot& robot, EvaluationPlannerParams P) {
  const robot::RobotConfig& c = robot.config;
  const robot::PlannerNominal& n = c.planner;
  auto lineOf = [&](const std::string& key) {
    const auto it = c.key_lines.find(key);
    return it == c.key_lines.end() ? 0 : it->second;
  };
  // A missing key is named where it belongs: in the planner: block, or at the top when there is none.
  auto missing = [&](const char* key, const std::string& why) -> double {
    const int line = c.key_lines.count("planner") ? lineOf("planner") : lineOf("");
    throw ConfigError(c.file.string(), line, std::string("planner.") + key,
                      "required key is missing: " + why + " (a suite's planner: block can override it, not replace it)");
  };
  const char* no_rule = "the evaluation planner takes it from the robot, and no rule derives it";
  P.step_length_min = n.step_length_min ? *n.step_length_min : missing("step_length_min", no_rule);
  P.step_length_max = n.step_length_max ? *n.step_length_max : missing("step_length_max", no_rule);
  P.stance_width = n.stance_width ? *n.stance_width : missing("stance_width", no_rule);
  if (n.stance_length) {
    P.stance_length = *n.stance_length;
  } else {
    double fore = 0.0, hind = 0.0;
    int nfore = 0, nhind = 0;
    for (std::size_t i = 0; i < c.feet.size(); ++i) {
      const double x = robot::footPositionInBase(robot, i, c.default_joint_pos).x();
      if (footRole(c.feet[i].name).fore) fore += x, ++nfore;
      else hind += x, ++nhind;
    }
    if (nfore == 0 || nhind == 0) missing("stance_length", "the robot has no fore and hind feet to measure it between");
    P.stance_length = fore / nfore - hind / nhind;
  }
  if (n.base_height) {
    P.base_height = *n.base_height;
  } else {
    if (!c.key_lines.count("nominal_base_height"))
      missing("base_height", "it is nominal_base_height when robot.yaml gives that, and it does not");
    P.base_height = c.nominal_base_height;
  }
  if (n.contact_height) {
    P.contact_height = *n.contact_height;
  } else {
    if (c.feet.empty()) missing("contact_height", "it is the feet's radius, and robot.yaml lists no feet");
    for (std::size_t i = 1; i < c.feet.size(); ++i)
      if (c.feet[i].radius != c.feet[0].radius) {
        const std::string key = "feet[" + std::to_string(i) + "].radius";
        throw ConfigError(c.file.string(), lineOf(key), key,
                          fmt::format("radius {} differs from feet[0]'s {}: the planner's contact height is one "
                                      "value for every foot; give planner.contact_height",
                                      c.feet[i].radius, c.feet[0].radius));
      }
    P.contact_height = c.feet[0].radius;
  }
  return P;
}

double drawStepLength(const TrialKey& key, const EvaluationPlannerParams& p) {
  Rng rng = Rng::forKey(key, "plan");
  return rng.uniform(p.step_length_min, p.step_length_max);
}

ContactPlan planEvaluation(const terrain::Course& course, const FootholdProjector& footholds,
                           double step_length, const EvaluationPlannerParams& P,
                           std::optional<StartPose> start_opt, const std::vector<std::string>& foot_names) {
  if (!(step_length > 0.0)) throw Error(fmt::format("evaluation planner: step length must be > 0, got {}", step_length));
  const StartPose start = start_opt.value_or(StartPose{course.start, course.heading});
  const auto phases = gaitPhases(P.gait, foot_names);
  const auto stance = nominalStance(foot_names, P.stance_length, P.stance_width);
  const std::size_t nf = foot_names.size();

  const double h = course.heading;
  const Vec2 fwd = dirOf(h), left(-fwd.y(), fwd.x());
  const double s0 = courseProgress(course, start.p_W);
  const double d0 = courseOffset(course, start.p_W);
  const double yaw0 = wrapAngle(start.yaw - h);
  // The nominal base path: along the course from the start, its lateral offset and heading error
  // fading out linearly over merge_distance.
  auto fade = [&](double sigma) { return P.merge_distance > 0 ? std::max(0.0, 1.0 - sigma / P.merge_distance) : 0.0; };
  auto pathXY = [&](double sigma) -> Vec2 { return xy(course.start) + fwd * (s0 + sigma) + left * (d0 * fade(sigma)); };
  auto pathYaw = [&](double sigma) { return h + yaw0 * fade(sigma); };
  auto nominalFoot = [&](std::size_t i, double sigma) -> Vec2 {
    return Vec2(pathXY(sigma) + Eigen::Rotation2Dd(pathYaw(sigma)) * stance[i]);
  };

  // Travel (from the start) the base target must reach; the fore feet must stay on the course.
  double sigma_end = course.goal_distance + P.beyond_goal - s0;
  const double room = course.length - 0.5 * P.stance_length - step_length - 0.05 - s0;
  sigma_end = std::min(sigma_end, room);

  std::vector<Vec3> foothold(nf);  // on the surface
  std::vector<int> steps(nf, 0);
  for (std::size_t i = 0; i < nf; ++i) {
    const Vec2 n = nominalFoot(i, 0.0);
    const Vec3 guess(n.x(), n.y(), start.p_W.z());
    foothold[i] = footholds.project(guess, guess, P.search_radius, P.edge_margin).value_or(guess);
  }

  ContactPlan plan;
  plan.foot_names = foot_names;
  // On a slope or stairs the body pitches with the footholds; the base sits base_height above the
  // mean foothold along the body's normal, i.e. base_height * cos(pitch) vertically, which keeps the
  // low (hind, going up) feet within reach.
  std::vector<bool> fore(nf);
  for (std::size_t i = 0; i < nf; ++i) fore[i] = footRole(foot_names[i]).fore;
  auto baseOf = [&](const std::vector<Vec3>& f) {
    Vec3 m = Vec3::Zero(), mf = Vec3::Zero(), mh = Vec3::Zero();
    int nfore = 0, nhind = 0;
    for (std::size_t i = 0; i < nf; ++i) {
      m += f[i];
      if (fore[i]) mf += f[i], ++nfore;
      else mh += f[i], ++nhind;
    }
    m /= static_cast<double>(nf);
    double cos_pitch = 1.0;
    if (nfore > 0 && nhind > 0) {
      const Vec3 d = mf / nfore - mh / nhind;
      cos_pitch = std::cos(std::atan2(std::abs(d.z()), std::hypot(d.x(), d.y())));
    }
    const double sigma = courseProgress(course, m) - s0;
    return BaseTarget{Vec3(m.x(), m.y(), m.z() + P.base_height * cos_pitch), pathYaw(std::max(0.0, sigma))};
  };
  auto emit = [&](int duration) {
    Stage st;
    for (std::size_t i = 0; i < nf; ++i) {
      FootTarget t;
      t.center_W = foothold[i] + Vec3(0, 0, P.contact_height);
      t.radius = P.radius;
      t.duration = duration;
      st.feet.push_back(t);
    }
    st.base = baseOf(foothold);
    plan.stages.push_back(std::move(st));
  };
  emit(P.initial_duration);

  const int cycles = static_cast<int>(std::ceil(std::max(0.0, sigma_end) / step_length - 1e-9));
  // Dropped steps are made up by extra cycles, within bounds.
  const int max_cycles = cycles + 8;
  for (int c = 0; c < max_cycles; ++c) {
    if (c >= cycles && courseProgress(course, plan.stages.back().base->p_W) - s0 >= sigma_end - 1e-9) break;
    for (const auto& phase : phases) {
      std::vector<Vec3> next = foothold;
      bool changed = false;
      for (int ii : phase) {
        const auto i = static_cast<std::size_t>(ii);
        ++steps[i];
        const Vec2 n = nominalFoot(i, steps[i] * step_length);
        const Vec3 guess(n.x(), n.y(), foothold[i].z());
        auto cand = footholds.project(guess, foothold[i], P.search_radius, P.edge_margin);
        if (!cand) continue;
        if (std::abs(cand->z() - foothold[i].z()) > P.max_step_height) continue;
        if (courseProgress(course, *cand) < courseProgress(course, foothold[i]) - 1e-9) continue;
        next[i] = *cand;
      }
      // Drop contacts too far from the body, one at a time (the farthest first), since the base
      // target moves with the feet.
      for (;;) {
        const BaseTarget b = baseOf(next);
        double worst = -1.0;
        std::size_t wi = nf;
        for (int ii : phase) {
          const auto i = static_cast<std::size_t>(ii);
          if (next[i] == foothold[i]) continue;
          const Vec3 off = next[i] + Vec3(0, 0, P.contact_height) - b.p_W;
          const double d = P.body_distance_horizontal ? std::hypot(off.x(), off.y()) : off.norm();
          if (d >= P.max_body_distance && d > worst) worst = d, wi = i;
        }
        if (wi == nf) break;
        next[wi] = foothold[wi];
      }
      for (std::size_t i = 0; i < nf; ++i) changed = changed || next[i] != foothold[i];
      if (!changed) continue;  // nothing moves: merge the stage away
      foothold = next;
      emit(P.duration);
    }
  }
  return plan;
}

}  // namespace gecco::plan
