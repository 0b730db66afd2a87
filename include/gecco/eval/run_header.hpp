#pragma once
// The results header of a run of a suite: what `gecco-bench run` and the Python module's
// run(out=...) write as the first line of trials.jsonl, built in one place so the two agree.
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"

namespace gecco::eval {

/// The header of a run of `factory`'s suite (its policies loaded): name, digest, revision,
/// simulator parameters, contracts, identities, shard, terrains, policies and counts. A policy made
/// in code (SuitePolicy::made_in_code) is identified as that kind, without the file's checkpoint,
/// which it did not run.
RunHeader runHeader(const SuiteEnvironmentFactory& factory, const Shard& shard);

}  // namespace gecco::eval
