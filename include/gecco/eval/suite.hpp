#pragma once
// Suite: a benchmark as a file (bench/paper.yaml, bench/smoke.yaml): which terrains, which policies,
// how many seeds and trials, what success means, and the simulation settings. A suite expands into
// TrialSpecs; every random draw of a trial comes from its TrialKey, never from the policy, so every
// policy meets the same trials (paired comparison).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/rng.hpp"
#include "gecco/eval/level_search.hpp"
#include "gecco/eval/perturbation.hpp"
#include "gecco/eval/physics_variant.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/velocity_command.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/sim/world.hpp"

namespace gecco::eval {

struct SuitePolicy {
  std::string name;                 ///< the name reports use (e.g. "contact_ref")
  std::filesystem::path file;       ///< policies/<x>.yaml, resolved
  /// A checkpoint replacing the policy file's `checkpoint:` (`run --checkpoint`); empty: the file's.
  std::filesystem::path checkpoint;
  /// A policy made in code (the Python module's callables) in place of the file's kind; the file
  /// still gives everything else (policy::LoadOptions::make_policy).
  policy::PolicyFactory make_policy;
  /// What made it ("python"), non-empty exactly when make_policy is set: it enters the digest (a
  /// run of the callable never resumes or merges with a run of the file's network) and the identity.
  std::string made_in_code;
};

struct SuiteTerrain {
  std::string name;                 ///< the name reports use (e.g. "stairs_up")
  std::string spec;                 ///< a terrain name (terrains/<spec>.yaml) or a path to a terrain file
};

struct Suite {
  std::filesystem::path file;       ///< the suite file it came from ("" when built in code)
  std::string name;
  std::uint64_t seed = 0;           ///< suite seed: first part of every trial key
  int num_seeds = 3;                ///< seeds per terrain (the paper: 3)
  int trials_per_seed = 500;        ///< trials per seed (the paper: 500)
  std::filesystem::path robot;      ///< robot.yaml, resolved
  std::vector<SuiteTerrain> terrains;
  std::vector<SuitePolicy> policies;
  double success_distance = 5.0;    ///< m of progress along the course (the paper: 5 m)
  double time_limit = 60.0;         ///< s per trial
  double stall_time = 8.0;          ///< s without stage progress ends a contact-plan trial (the paper: 8 s)
  double start_xy_jitter = 0.05;    ///< m, uniform, per trial (from the key's "start" stream)
  double start_yaw_jitter = 0.05;   ///< rad, uniform, per trial
  double out_of_course_margin = 1.0;  ///< m beyond the course half-width that counts as "left the course"
  int batch_size = 16;              ///< environments stepped in lockstep per worker
  /// The physics engine of every trial (`engine:`, default bullet).
  sim::Engine engine = sim::Engine::Bullet;
  int solver_iterations = -1;       ///< Bullet's solver iterations (-1: the World's default); Bullet only
  /// `physics_variants:` (docs/physics_variants.md): every trial runs once per variant, the variant
  /// part of its record's identity. Empty: one physics, from `engine:` / `solver_iterations:`, and
  /// records, header and digest exactly as without the feature.
  std::vector<PhysicsVariant> variants;
  /// Index into `variants` of the one flips are counted against (`physics_reference:`, default the
  /// first listed).
  int reference_variant = 0;
  /// `perturbations:` (docs/robustness.md): what every trial meets, drawn from its key. None given:
  /// records, header and digest exactly as without the feature.
  Perturbations perturbations;
  /// Perturbations::levelLabels(), cached: each trial runs once per level (empty without levels).
  std::vector<std::string> levels;
  /// `search:` (`gecco-bench robustness`): the axis whose levels a level search bisects and its
  /// threshold. Not part of the digest: it chooses which trials run, not what any trial does, so
  /// a search's records are those of a full grid run of the same suite.
  std::optional<LevelSearchSpec> search;
  /// The fixed evaluation planner, the same for every trial (contact-plan policies): the robot's
  /// sizes (robot.yaml `planner:`, plan::robotPlannerDefaults) under the suite's `planner:` keys.
  plan::EvaluationPlannerParams planner;
  /// Which robot-sized keys (step_length_min/max, stance_width, stance_length, base_height) the
  /// suite's `planner:` gives: the others follow the robot, also when `--robot` replaces it.
  std::vector<std::string> planner_keys;
  /// The suite file has a `planner:` block; without one, `planner` is the defaults (the single-step gait),
  /// which the plan commands say.
  bool planner_given = false;
  /// The velocity command along the course (velocity-tracking policies).
  plan::CourseCommandParams command;

  /// A digest of everything that changes results (canonical text of the resolved suite and the
  /// content of every file it names). Runs and shards of different digests never mix.
  std::string digest() const;
  /// The canonical resolved text the digest is taken of (also stored in run directories).
  std::string canonicalText() const;
};

/// Most trials one run (all its shards together) may hold. Memory per trial, at its peak (the end of a
/// run): its TrialSpec (~64 B, enumerated twice: all trials, then this shard's), its TrialResult in
/// the runner (~150 B), and the sort of trials.jsonl (its line, ~250 B, read, parsed and written
/// again: ~650 B): about 1 KB, so 1 GB at the limit, on a machine whose 2 cores would also need 21 h
/// for it (13 trials/s). 37 times the paper suite (27,000); a larger study is several suites.
inline constexpr std::size_t kMaxTrialsPerRun = 1'000'000;

/// terrains x policies x variants (1 without) x levels (1 without) x seeds x trials per seed.
std::size_t totalTrials(const Suite& s);

/// Reads and validates a suite file. Paths inside are resolved relative to the suite file, then to
/// the project root. Unknown keys, a terrain or policy that does not exist -> ConfigError naming the key.
Suite loadSuite(const std::filesystem::path& file);

/// Command-line overrides. Every field is optional; a given value outside what a suite file may
/// hold (0 trials, -1 seeds, ...) is refused with a message naming its flag, never ignored.
struct SuiteOverrides {
  /// "name=path.yaml": adds that policy, or replaces the file of the suite's policy of that name
  /// (same position); the suite's other policies stay (`run --policy`).
  std::vector<std::string> policies;
  /// "name=model.onnx": the checkpoint of the named policy (after `policies`), its policy file
  /// kept (`run --checkpoint`). The checkpoint's content enters the digest.
  std::vector<std::string> checkpoints;
  /// Policy names: just these, in the suite's order (`run --only`, applied last).
  std::vector<std::string> only;
  std::vector<std::string> terrains;  ///< terrain names or files (replaces the list)
  std::string robot;                  ///< robot.yaml replacing the suite's (e.g. another foot_contact)
  std::optional<int> trials_per_seed;
  std::optional<int> num_seeds;
  std::optional<int> batch_size;
  std::optional<double> time_limit;   ///< s
  std::string engine;                 ///< "bullet" or "mujoco" replacing the suite's `engine:` (`--engine`)

  bool any() const {
    return !policies.empty() || !checkpoints.empty() || !only.empty() || !terrains.empty() || !robot.empty() ||
           trials_per_seed || num_seeds || batch_size || time_limit ||
           !engine.empty();
  }
};
/// Throws gecco::Error naming the flag (--policy, --only, --trials, ...) for a bad override: an
/// unknown name (with the closest known one), a missing file, a count out of range.
/// A run that then exceeds kMaxTrialsPerRun is refused too.
void applyOverrides(Suite& suite, const SuiteOverrides& o);

/// One trial of one policy.
struct TrialSpec {
  TrialKey key;            ///< (suite seed, terrain name, seed index, trial index)
  int terrain_index = 0;   ///< into Suite::terrains
  int policy_index = 0;    ///< into Suite::policies
  int variant_index = -1;  ///< into Suite::variants; -1: the suite has none
  int level_index = -1;    ///< into Suite::levels; -1: the suite has none
  std::size_t ordinal = 0; ///< position in the canonical enumeration (terrain, policy, variant, level, seed, trial)
};

/// Every trial of the suite in canonical order: terrain, policy, variant, level, seed, trial.
std::vector<TrialSpec> enumerateTrials(const Suite& suite);

/// The trials a shard owns (eval::Shard::owns on the canonical ordinal, so shards interleave
/// terrains evenly).
std::vector<TrialSpec> shardTrials(const std::vector<TrialSpec>& all, const Shard& shard);

}  // namespace gecco::eval
