#pragma once
// Internal to the eval module: every trial's evaluation plan of a suite, built exactly as a run
// builds it (terrain, start pose and step length from the trial key), handed to a check on a
// thread arena of its own.
#include <cstddef>
#include <functional>

#include "gecco/eval/plan_reach.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::eval {

/// The suite's trials in its order (terrain, seed, trial), progress not yet filled in.
std::vector<SuiteTrialPlan> suiteTrials(const Suite& suite);

/// fn(k, trial k of suiteTrials with its stages' progress, its terrain, its plan), in parallel.
void forEachTrialPlan(const Suite& suite, const robot::Robot& robot, int threads,
                      const std::function<void(std::size_t, SuiteTrialPlan, const terrain::Terrain&,
                                               const plan::ContactPlan&)>& fn);

}  // namespace gecco::eval
