#pragma once
// A run folder's run.json: the suite file and the overrides a run was started with, and from it the
// suite as the run ran it (suiteOfRun). `run --resume --out DIR` continues from it alone, and
// `report DIR --gallery N` and `trace --run DIR` re-run trials of the suite as it ran (with its
// --policy, --terrain, --trials, --engine, ... applied), not of the suite file as it is.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gecco/eval/suite.hpp"

namespace gecco::eval {

inline constexpr const char* kRunRecordFile = "run.json";

struct RunRecord {
  std::string suite;  ///< absolute path of the suite file
  std::string shard;  ///< "i/N" or ""
  SuiteOverrides overrides;
};

/// Writes DIR/run.json (through a temporary file: a full disk never leaves a half record). Paths in
/// `r` are stored absolute, so that a resume may start from another working directory.
void writeRunRecord(const std::filesystem::path& dir, const RunRecord& r);
/// DIR/run.json, or nothing when the folder has none (a run from before run.json). A damaged file
/// is a ConfigError naming its line and key.
std::optional<RunRecord> readRunRecord(const std::filesystem::path& dir);
/// The record of the run that shard parts (their folders, or their trials.jsonl) belong to: their
/// common run.json without the shard, or nothing when no part has one. An Error when only some parts
/// have one or when the parts' records differ (another suite file or other overrides).
std::optional<RunRecord> mergedRunRecord(const std::vector<std::filesystem::path>& part_dirs);
/// What a resume takes from the command line: each part may be empty (not given).
struct ResumeArgs {
  std::string suite_file;
  SuiteOverrides overrides;
  std::string shard;
};
/// The suite a resume of the run in `dir` continues (`run --resume`, `robustness --resume`), and
/// `args` filled from `dir`/run.json where the command line left them out (the suite file, the
/// overrides when none is given, the shard). With neither a suite file nor an override given, the
/// suite as the run ran it (suiteOfRun: refused when its digest is no longer the run's); otherwise
/// the given ones, which the results header check then holds against the run's. Without run.json
/// and without a suite file, throws gecco::Error naming run.json and what to give (`to_give`).
Suite resumedSuite(const std::filesystem::path& dir, ResumeArgs& args, const std::string& to_give);

/// The suite as the run in `dir` ran it: run.json's suite file with its overrides applied, proven
/// by the run's own suite digest (the header of `dir`/trials.jsonl). Every command that re-runs or
/// continues a run's trials takes its suite from here (`run --resume`, `robustness --resume`,
/// `trace --run`, `report --gallery`, report's contact-stage metric), so none re-runs trials of a
/// suite that changed since. With `suite_file` (a folder from before run.json, or `report --suite`),
/// that file as it is instead of run.json's. Throws gecco::Error naming the folder: without
/// trials.jsonl, without run.json (and no `suite_file`), or with both digests when they differ.
Suite suiteOfRun(const std::filesystem::path& dir, const std::string& suite_file = "");

}  // namespace gecco::eval
