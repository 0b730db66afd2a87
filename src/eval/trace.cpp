#include "gecco/eval/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "gecco/core/error.hpp"
#include "gecco/core/suggest.hpp"

namespace gecco::eval {

TrialSpec findTrial(const Suite& suite, const std::string& terrain, const std::string& policy, int seed_index,
                    int trial_index, const std::string& level, const std::string& variant) {
  auto names = [](const auto& list) {
    std::string s;
    for (const auto& x : list) s += (s.empty() ? "" : ", ") + x.name;
    return s;
  };
  auto list = [](const auto& items) {
    std::vector<std::string> v;
    for (const auto& x : items) v.push_back(x.name);
    return v;
  };
  int ti = -1, pi = -1;
  for (std::size_t i = 0; i < suite.terrains.size(); ++i)
    if (suite.terrains[i].name == terrain) ti = static_cast<int>(i);
  for (std::size_t i = 0; i < suite.policies.size(); ++i)
    if (suite.policies[i].name == policy) pi = static_cast<int>(i);
  if (ti < 0)
    throw Error(fmt::format("suite {}: no terrain '{}'{} (it has: {})", suite.file.string(), terrain,
                            didYouMean(terrain, list(suite.terrains)), names(suite.terrains)));
  if (pi < 0)
    throw Error(fmt::format("suite {}: no policy '{}'{} (it has: {})", suite.file.string(), policy,
                            didYouMean(policy, list(suite.policies)), names(suite.policies)));
  if (seed_index < 0 || seed_index >= suite.num_seeds)
    throw Error(fmt::format("suite {}: seed {} is outside 0..{}", suite.file.string(), seed_index, suite.num_seeds - 1));
  if (trial_index < 0 || trial_index >= suite.trials_per_seed)
    throw Error(fmt::format("suite {}: trial {} is outside 0..{}", suite.file.string(), trial_index,
                            suite.trials_per_seed - 1));
  int li = suite.levels.empty() ? -1 : 0;
  if (!level.empty()) {
    const auto it = std::find(suite.levels.begin(), suite.levels.end(), level);
    if (it == suite.levels.end())
      throw Error(fmt::format("suite {}: no perturbation level '{}'{}{}", suite.file.string(), level,
                              didYouMean(level, suite.levels),
                              suite.levels.empty() ? " (it has none)" : " (it has: " + [&] {
                                std::string s;
                                for (const auto& l : suite.levels) s += (s.empty() ? "" : ", ") + l;
                                return s;
                              }() + ")"));
    li = static_cast<int>(it - suite.levels.begin());
  }
  int vi = suite.variants.empty() ? -1 : suite.reference_variant;
  if (!variant.empty()) {
    std::vector<std::string> known;
    for (const auto& v : suite.variants) known.push_back(v.name);
    const auto it = std::find(known.begin(), known.end(), variant);
    if (it == known.end())
      throw Error(fmt::format("suite {}: no physics variant '{}'{}{}", suite.file.string(), variant,
                              didYouMean(variant, known),
                              known.empty() ? " (it has none: --engine chooses the engine)"
                                            : " (it has: " + names(suite.variants) + ")"));
    vi = static_cast<int>(it - known.begin());
  }
  for (const TrialSpec& t : enumerateTrials(suite))
    if (t.terrain_index == ti && t.policy_index == pi && t.key.seed_index == static_cast<std::uint32_t>(seed_index) &&
        t.key.trial_index == static_cast<std::uint32_t>(trial_index) && t.level_index == li && t.variant_index == vi)
      return t;
  throw Error("internal: trial not enumerated");  // every in-range index is
}

void writeTraceCsv(const TrialTrace& tr, std::ostream& out) {
  std::string h = "time,stage,progress,lateral,base_x,base_y,base_z,roll,pitch,yaw,v_x,v_y,v_z,w_x,w_y,w_z,"
                  "terrain_z,cmd_vx,cmd_vy,cmd_wz,body_contact";
  for (const auto& f : tr.foot_names)
    for (const char* c : {"_x", "_y", "_z", "_contact", "_force", "_leg_force", "_target_x", "_target_y", "_target_z",
                          "_satisfied"})
      h += "," + f + c;
  for (const auto& j : tr.joint_names) h += "," + j + "_q";
  for (const auto& j : tr.joint_names) h += "," + j + "_q_des";
  out << h << '\n';
  // Positions to 0.1 mm and angles to 1e-4 rad: enough to see a foot slip or a body roll.
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.4f}", v) : std::string(); };
  for (const TraceStep& s : tr.steps) {
    std::string r = fmt::format("{:.3f},{}", s.time, s.stage);
    for (double v : {s.progress, s.lateral, s.p_WB.x(), s.p_WB.y(), s.p_WB.z(), s.rpy.x(), s.rpy.y(), s.rpy.z(),
                     s.v_B.x(), s.v_B.y(), s.v_B.z(), s.w_B.x(), s.w_B.y(), s.w_B.z(), s.terrain_height,
                     s.command.x(), s.command.y(), s.command.z()})
      r += "," + num(v);
    r += s.body_contact ? ",1" : ",0";
    for (const FootTrace& f : s.feet) {
      r += fmt::format(",{},{},{},{},{:.1f},{:.1f}", num(f.p_W.x()), num(f.p_W.y()), num(f.p_W.z()),
                       f.contact ? 1 : 0, f.normal_force, f.leg_force);
      r += fmt::format(",{},{},{},{}", num(f.target_W.x()), num(f.target_W.y()), num(f.target_W.z()),
                       f.satisfied ? 1 : 0);
    }
    for (Eigen::Index j = 0; j < s.q.size(); ++j) r += "," + num(s.q[j]);
    for (Eigen::Index j = 0; j < s.q_des.size(); ++j) r += "," + num(s.q_des[j]);
    out << r << '\n';
  }
}

}  // namespace gecco::eval
