#include "gecco/plan/gait.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"

namespace gecco::plan {

const char* gaitName(Gait g) {
  switch (g) {
    case Gait::Trot: return "trot";
    case Gait::Pace: return "pace";
    case Gait::Bound: return "bound";
    case Gait::Pronk: return "pronk";
    case Gait::SingleStep: return "single_step";
  }
  return "?";
}

Gait gaitFromName(const std::string& name) {
  for (Gait g : allGaits())
    if (name == gaitName(g)) return g;
  if (name == "crawl" || name == "single-step") return Gait::SingleStep;
  throw Error("unknown gait '" + name + "' (expected trot, pace, bound, pronk or single_step)");
}

std::vector<Gait> allGaits() { return {Gait::Trot, Gait::Pace, Gait::Bound, Gait::Pronk, Gait::SingleStep}; }

FootRole footRole(const std::string& name) {
  if (name.size() >= 2 && (name[0] == 'L' || name[0] == 'R') && (name[1] == 'F' || name[1] == 'H'))
    return FootRole{name[0] == 'L', name[1] == 'F'};
  // Unitree's order of the letters (front/rear, then left/right): no name is read both ways, since
  // ANYbotics' second letter is F or H and Unitree's L or R.
  if (name.size() >= 2 && (name[0] == 'F' || name[0] == 'R') && (name[1] == 'L' || name[1] == 'R'))
    return FootRole{name[1] == 'L', name[0] == 'F'};
  throw Error("foot '" + name + "': cannot tell its leg (gaits need names starting LF, LH, RF or RH, or FL, FR, "
              "RL or RR)");
}

namespace {
int findFoot(const std::vector<std::string>& names, bool left, bool fore) {
  int found = -1;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const FootRole r = footRole(names[i]);
    if (r.left == left && r.fore == fore) {
      if (found >= 0) throw Error("two feet for leg " + std::string(left ? "L" : "R") + (fore ? "F" : "H"));
      found = static_cast<int>(i);
    }
  }
  if (found < 0) throw Error(std::string("no foot for leg ") + (left ? "L" : "R") + (fore ? "F" : "H"));
  return found;
}
}  // namespace

std::vector<std::vector<int>> gaitPhases(Gait gait, const std::vector<std::string>& foot_names) {
  if (foot_names.size() != 4) throw Error(fmt::format("gait skeletons are for 4 feet, got {}", foot_names.size()));
  const int lf = findFoot(foot_names, true, true), lh = findFoot(foot_names, true, false);
  const int rf = findFoot(foot_names, false, true), rh = findFoot(foot_names, false, false);
  switch (gait) {
    case Gait::Trot: return {{lf, rh}, {rf, lh}};
    case Gait::Pace: return {{lf, lh}, {rf, rh}};
    case Gait::Bound: return {{lf, rf}, {lh, rh}};
    case Gait::Pronk: return {{lf, lh, rf, rh}};
    case Gait::SingleStep: return {{lh}, {lf}, {rh}, {rf}};
  }
  return {};
}

std::vector<Vec2> nominalStance(const std::vector<std::string>& foot_names, double stance_length,
                                double stance_width) {
  std::vector<Vec2> out;
  for (const auto& n : foot_names) {
    const FootRole r = footRole(n);
    out.emplace_back((r.fore ? 0.5 : -0.5) * stance_length, (r.left ? 0.5 : -0.5) * stance_width);
  }
  return out;
}

ContactPlan layoutGait(const GaitLayout& L) {
  if (!(L.step_length > 0.0)) throw Error(fmt::format("gait layout: step_length must be > 0, got {}", L.step_length));
  if (!(L.distance >= 0.0)) throw Error("gait layout: distance must be >= 0");
  const auto phases = gaitPhases(L.gait, L.foot_names);
  const auto stance = nominalStance(L.foot_names, L.stance_length, L.stance_width);
  const std::size_t nf = L.foot_names.size();
  const Eigen::Rotation2Dd R(L.heading);
  const Vec2 fwd = R * Vec2::UnitX();
  const Vec2 start(L.start_W.x(), L.start_W.y());

  // Whole cycles only: every foot moves once per cycle, so the last stance is square again.
  const int cycles = static_cast<int>(std::ceil(L.distance / L.step_length - 1e-9));
  std::vector<int> steps(nf, 0);
  ContactPlan plan;
  plan.foot_names = L.foot_names;
  auto emit = [&](int duration) {
    Stage st;
    double mean = 0.0;
    for (std::size_t i = 0; i < nf; ++i) {
      const Vec2 xy = start + R * stance[i] + fwd * (L.direction * steps[i] * L.step_length);
      FootTarget t;
      t.center_W = Vec3(xy.x(), xy.y(), L.start_W.z() + L.contact_height);
      t.radius = L.radius;
      t.duration = duration;
      st.feet.push_back(t);
      mean += steps[i];
    }
    mean /= static_cast<double>(nf);
    const Vec2 b = start + fwd * (L.direction * mean * L.step_length);
    st.base = BaseTarget{Vec3(b.x(), b.y(), L.start_W.z() + L.base_height), L.heading};
    plan.stages.push_back(std::move(st));
  };
  emit(L.initial_duration);
  for (int c = 0; c < cycles; ++c)
    for (const auto& phase : phases) {
      for (int i : phase) ++steps[static_cast<std::size_t>(i)];
      emit(L.duration);
    }
  return plan;
}

}  // namespace gecco::plan
