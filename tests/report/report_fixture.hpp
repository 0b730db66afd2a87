#pragma once
// Synthetic runs with hand-countable numbers, shared by the report tests, and the folders they are
// written to.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gecco/core/rng.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"

namespace gecco::test {

/// A run of suite `name` (digest `digest`) over stairs_up and `second_terrain`, policies gecco and
/// baseline, 3 seeds of `trials` trials.
inline eval::RunHeader runHeader(const std::string& name, const std::string& digest, const std::string& second_terrain,
                                 std::uint32_t trials) {
  eval::RunHeader h;
  h.suite_name = name;
  h.suite_digest = digest;
  h.revision = "r1";
  h.sim_params = "dt=0.005";
  h.terrains = {"stairs_up", second_terrain};
  h.policies = {"gecco", "baseline"};
  h.seeds = 3;
  h.trials = trials;
  return h;
}

inline eval::RunHeader fixtureHeader() { return runHeader("fixture", "d1", "flat", 10); }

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

/// An empty folder of this process (ctest runs the tests of one binary in parallel processes).
inline std::filesystem::path outputDir(const std::string& name) {
  const auto d = std::filesystem::path(GECCO_TEST_OUTPUT_DIR) / "report" / ("p" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// `trials` written to the run folder `dir` (replacing what was there) as the runner writes them.
inline std::filesystem::path writeRun(const std::filesystem::path& dir, const eval::RunHeader& h,
                                      const std::vector<eval::TrialResult>& trials) {
  std::filesystem::remove_all(dir);
  eval::ResultsWriter w(dir, h, false);
  for (const auto& t : trials) w.append(t);
  return dir;
}

}  // namespace gecco::test
