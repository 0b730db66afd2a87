#pragma once
// A run folder's run.json: the suite file and the overrides a run was started with. `run --resume
// --out DIR` continues from it alone, and `report DIR --gallery N` re-runs trials of the suite as it
// ran (with its --policy, --terrain, --trials, ... applied), not of the suite file as it is.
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
/// The suite as the run ran it: the recorded file with the recorded overrides applied.
Suite suiteOf(const RunRecord& r);

}  // namespace gecco::eval
