#pragma once
// Results files: a run directory holds `trials.jsonl`, written while the run goes. This header: the
// file's types, reading, sorting and whole-file writing; appending while a run goes is
// results_writer.hpp, joining shard parts results_merge.hpp, and whether two headers may meet (resume,
// merge, the gate) header_check.hpp.
//
//   line 1   the header: {"format":"gecco-bench-trials","version":1,"suite":...,"suite_digest":...,
//            "revision":...,"sim_params":...,"shard":"i/N","created":...,"terrains":[...],
//            "policies":[...],"seeds":S,"trials":T,"contracts":[...one line per policy...]}
//            ("contracts" is optional: headers from before it are read as having none),
//            "identities":[...one object per policy: policy::identitiesToJson...] (optional likewise),
//            "variants":[...physics variant names, the reference first...] and "variant_params":[...one
//            "name: <engine version> | <parameters>" line per variant...] (only in a run of a suite with
//            physics_variants; then every trial line carries "variant" after "policy"),
//            "perturbations":[...one line per axis: Perturbations::describe()...] (only in a run of a suite
//            with perturbations; then every trial line ends with "perturbation":{axis: value, ...}) and
//            "levels":[...level labels...] (only with levels; then every trial line carries "level" after
//            "policy" and "variant"), "robot":{name, mass_kg, robot_yaml(_sha256), urdf(_sha256), recorded}
//            (eval::RobotIdentity; optional: headers from before it are read as an unknown robot)
//   line 2.. one JSON object per finished trial (TrialResult), appended and flushed as the trial ends
//
// A killed run therefore keeps every finished line; at worst its last line is cut short, which the
// reader tolerates (and a resumed writer cuts off before appending). A full disk leaves whole lines
// only (the writer takes back a partial record), and a folder has one writer at a time (run.lock). Anything else that does not
// parse is an error naming the file and line: finished work is never silently dropped.
//
// Canonical order of trials (used when sorting and merging): terrain in the suite's order (header
// "terrains"), then policy in the suite's order (header "policies"), then physics variant in the
// suite's order (header "variants"; none without), then perturbation level (header "levels"; none
// without), then seed index, then trial index. Files sorted this way are byte-identical whatever the thread count, batch size or shard
// split that produced them, apart from the header's "created" time.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "gecco/eval/robot_identity.hpp"
#include "gecco/eval/trial_result.hpp"
#include "gecco/policy/identity.hpp"

namespace gecco::eval {

/// The header's "format": what makes a file a results file.
inline constexpr const char* kResultsFormatName = "gecco-bench-trials";
/// Format version of trials.jsonl this binary writes and reads.
inline constexpr int kResultsFormatVersion = 1;
/// The file name inside a run directory.
inline constexpr const char* kTrialsFileName = "trials.jsonl";
/// Beside it: locked (flock) by the run that writes the folder, for as long as that run lives.
inline constexpr const char* kLockFileName = "run.lock";

/// Part `index` of `count`, 0-based as `--shard`: "0/3", "1/3", "2/3"; "0/1" is a
/// whole run.
struct Shard {
  std::uint32_t index = 0;
  std::uint32_t count = 1;

  /// Parses "i/N" with 0 <= i < N; throws gecco::Error naming `what` (e.g. "--shard") otherwise.
  static Shard parse(const std::string& s, const std::string& what = "shard");
  std::string str() const;
  /// Round-robin split (eval::shardTrials uses it): the trial at position `ordinal` of the canonical
  /// enumeration belongs to this shard.
  bool owns(std::size_t ordinal) const { return ordinal % count == index; }
  bool operator==(const Shard& o) const { return index == o.index && count == o.count; }
  bool operator!=(const Shard& o) const { return !(*this == o); }
};

/// What a run is: the first line of trials.jsonl.
struct RunHeader {
  int format_version = kResultsFormatVersion;
  std::string suite_name;
  std::string suite_digest;       ///< hash of the canonical resolved suite, given by the runner
  std::string revision;           ///< gecco::gitRevision() of the binary that wrote the file
  std::string sim_params;         ///< simulator parameters (time steps, solver, ...) as one string
  /// Per policy, in `policies` order: its contract with the checkpoint in one line
  /// (eval::PolicyContract::line()). Empty in headers written before contracts existed; a resume or
  /// merge compares them only when both sides have them.
  std::vector<std::string> contracts;
  /// Per policy, in `policies` order: which files it was (policy file, checkpoint, digests). Empty in
  /// headers written before identities existed; a resume or merge compares them only when both
  /// sides have them, and refuses differing digests naming both identities.
  std::vector<policy::PolicyIdentity> identities;
  /// The robot the run simulated; its name is empty in headers written before robot identities.
  RobotIdentity robot;
  Shard shard;
  std::string created;            ///< UTC, ISO 8601; filled by ResultsWriter when empty
  std::vector<std::string> terrains;  ///< suite order: the canonical order of terrains
  std::vector<std::string> policies;  ///< suite order: the canonical order of policies
  std::uint32_t seeds = 0;            ///< seeds per terrain x policy cell (0: not known)
  std::uint32_t trials = 0;           ///< trials per seed (0: not known)
  /// Physics variants in the suite's order (eval::Suite::variants); `reference_variant` names the
  /// one flips are counted against. Empty: a run without variants (its trials carry no variant).
  std::vector<std::string> variants;
  std::string reference_variant;      ///< one of `variants` (empty without)
  /// Per variant, `variants` order: "name: <engine version> | <WorldOptions::describe()>".
  std::vector<std::string> variant_params;
  /// The suite's perturbation axes, one line each (eval::Perturbations::describe()); empty without.
  std::vector<std::string> perturbations;
  /// Perturbation levels in the suite's order (eval::Perturbations::levelLabels()); empty without
  /// (then its trials carry no level).
  std::vector<std::string> levels;

  /// Total trials of the whole run (all shards), 0 when seeds or trials are not known.
  std::size_t expectedTrials() const {
    return terrains.size() * policies.size() * std::max<std::size_t>(1, variants.size()) *
           std::max<std::size_t>(1, levels.size()) * std::size_t(seeds) * std::size_t(trials);
  }
};

/// Identifies one trial of one policy in a run (the key of a results line).
struct TrialId {
  std::string terrain;
  std::string policy;
  std::uint32_t seed_index = 0;
  std::uint32_t trial_index = 0;
  std::string variant;  ///< physics variant; empty in a run without variants
  std::string level;    ///< perturbation level; empty in a run without levels

  static TrialId of(const TrialResult& r) {
    return {r.terrain, r.policy, r.seed_index, r.trial_index, r.variant, r.level};
  }
  /// "terrain/policy/s<seed>/t<trial>", then "/<variant>" and "@<level>" when it has them
  std::string str() const;
  bool operator<(const TrialId& o) const {
    return std::tie(terrain, policy, variant, level, seed_index, trial_index) <
           std::tie(o.terrain, o.policy, o.variant, o.level, o.seed_index, o.trial_index);
  }
  bool operator==(const TrialId& o) const {
    return terrain == o.terrain && policy == o.policy && variant == o.variant && level == o.level &&
           seed_index == o.seed_index && trial_index == o.trial_index;
  }
};

/// The content of a trials.jsonl.
struct ResultsFile {
  std::filesystem::path path;
  RunHeader header;
  std::vector<TrialResult> trials;  ///< in file order
  bool truncated_tail = false;      ///< the last line was cut short (a killed run) and was skipped
  std::size_t valid_bytes = 0;      ///< length of the file up to the end of its last complete record
};

/// One trial as its JSON line (no newline), through core's JsonOut: shortest round-trip doubles,
/// non-finite ones as null, the fields in a fixed order (files are compared line by line).
std::string trialToJson(const TrialResult& r);
std::string headerToJson(const RunHeader& h);

/// Reads `path` (a trials.jsonl, or a run directory holding one). Throws gecco::Error naming the
/// file and line for a missing file, a foreign file (no header), a wrong format version, a corrupt
/// line that is not the last one, a trial of a terrain or policy the header does not list, and a
/// trial that appears twice. A last line cut short is skipped (truncated_tail).
ResultsFile readResults(const std::filesystem::path& path);
/// The header alone (the first line), with readResults' errors: for a question about the run (its
/// digest, its lists) that does not need its trials.
RunHeader readResultsHeader(const std::filesystem::path& path);
/// readResults on text in memory (what the fuzz target and tests feed): `file` names it in messages
/// and becomes ResultsFile::path; nothing is read from disk.
ResultsFile parseResults(const std::string& text, const std::filesystem::path& file);

/// Sorts in the canonical order (see the top of this file) given the suite's terrain, policy,
/// variant and level order; names missing from the lists sort after the listed ones, by name.
void sortCanonical(std::vector<TrialResult>& trials, const std::vector<std::string>& terrain_order,
                   const std::vector<std::string>& policy_order, const std::vector<std::string>& variant_order = {},
                   const std::vector<std::string>& level_order = {});

/// Writes a whole trials.jsonl (header + `trials` in the given order) atomically: a temporary file
/// beside it is renamed over `file`, so a failure never leaves half a file. (The writer of a run
/// that is going is ResultsWriter, results_writer.hpp; the join of shard parts, results_merge.hpp.)
void writeResultsFile(const std::filesystem::path& file, const RunHeader& header,
                      const std::vector<TrialResult>& trials);

/// Rewrites a run's trials.jsonl in canonical order (e.g. at the end of a run), atomically.
void sortResultsFile(const std::filesystem::path& run_dir_or_file);

/// Current UTC time as ISO 8601 ("2024-05-01T12:00:00Z").
std::string utcNowIso8601();

}  // namespace gecco::eval
