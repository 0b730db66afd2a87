#pragma once
// Synthetic runs with hand-countable numbers, shared by the report tests.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"

namespace gecco::test {

inline eval::RunHeader fixtureHeader() {
  eval::RunHeader h;
  h.suite_name = "fixture";
  h.suite_digest = "d1";
  h.revision = "r1";
  h.sim_params = "dt=0.005";
  h.terrains = {"stairs_up", "flat"};
  h.policies = {"gecco", "baseline"};
  h.seeds = 3;
  h.trials = 10;
  return h;
}

/// Successes per seed of each cell; in seed s, trials t < k[s] succeed. A failure at t == 9 is a
/// time limit, any other a body contact. Successful trials go 5 m in 10 s, failures 1 m in 4 s.
inline const std::map<std::pair<std::string, std::string>, std::vector<int>>& fixtureSuccesses() {
  static const std::map<std::pair<std::string, std::string>, std::vector<int>> m = {
      {{"stairs_up", "gecco"}, {8, 7, 9}},
      {{"stairs_up", "baseline"}, {3, 0, 0}},
      {{"flat", "gecco"}, {10, 10, 10}},
      {{"flat", "baseline"}, {10, 9, 10}},
  };
  return m;
}

inline std::vector<eval::TrialResult> fixtureTrials() {
  std::vector<eval::TrialResult> v;
  const auto h = fixtureHeader();
  for (const auto& [cell, ks] : fixtureSuccesses())
    for (std::uint32_t s = 0; s < ks.size(); ++s)
      for (std::uint32_t t = 0; t < h.trials; ++t) {
        eval::TrialResult r;
        r.terrain = cell.first;
        r.policy = cell.second;
        r.seed_index = s;
        r.trial_index = t;
        r.key = TrialKey{11, cell.first, s, t}.hash();
        r.success = int(t) < ks[s];
        r.outcome = r.success ? eval::Outcome::Success
                              : (t == 9 ? eval::Outcome::TimeLimit : eval::Outcome::BodyContact);
        r.distance = r.success ? 5.0 : 1.0;
        r.time = r.success ? 10.0 : 4.0;
        r.leg_contact = r.success ? 0.0 : 0.25;
        v.push_back(r);
      }
  return v;
}

inline std::filesystem::path outputDir(const std::string& name) {
  const auto d = std::filesystem::path(GECCO_TEST_OUTPUT_DIR) / "report" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace gecco::test
