#pragma once
// Internal to the eval module: every trial's evaluation plan of a suite, built exactly as a run
// builds it (terrain, start pose and step length from the trial key), handed to a check on a
// thread arena of its own.
#include <cstddef>
#include <functional>

#include "gecco/eval/suite.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::eval {

struct SuiteTrial {
  int terrain_index = 0;
  int seed = 0, trial = 0;
};

/// The suite's trials in its order (terrain, seed, trial).
std::vector<SuiteTrial> suiteTrials(const Suite& suite);

/// fn(k, trial k of suiteTrials, its terrain, its plan, each stage's base-target progress along the course), in parallel.
void forEachTrialPlan(const Suite& suite, const robot::Robot& robot, int threads,
                      const std::function<void(std::size_t, const SuiteTrial&, const terrain::Terrain&,
                                               const plan::ContactPlan&, std::vector<double>)>& fn);

}  // namespace gecco::eval
