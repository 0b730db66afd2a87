#pragma once
// Joining the shard parts of one run (`gecco-bench merge`).
#include <filesystem>
#include <vector>

#include "gecco/eval/results_file.hpp"

namespace gecco::eval {

/// Joins shard parts into `out_dir`/trials.jsonl, sorted canonically, with a "0/1" header: the
/// trial lines are identical to those of one unsharded run of the same suite and binary (sorted).
/// Refuses (gecco::Error, nothing written) parts whose headers may not meet for a merge
/// (eval::headerDifferences, HeaderUse::Merge: the error names the key), a shard given twice or
/// missing, a trial present in two parts, a run that is incomplete (when the header knows its
/// counts), and an output folder that already holds a trials.jsonl. Returns the merged file.
ResultsFile merge(const std::vector<std::filesystem::path>& part_dirs, const std::filesystem::path& out_dir);

}  // namespace gecco::eval
