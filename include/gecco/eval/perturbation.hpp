#pragma once
// Perturbations: a suite's `perturbations:` block (docs/robustness.md). Each axis is a fixed value, a
// range drawn per trial from the trial's key, or ordered levels (each level a cell of its own). The
// draws come from the key's "perturb/<axis>" streams and nothing else (never the policy, thread,
// batch or shard), so every policy meets the same perturbation in the same trial, and trials of
// every level share their keys (paired across levels).
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/config.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/core/types.hpp"
#include "gecco/eval/trial_result.hpp"
#include "gecco/policy/observation.hpp"

namespace gecco::eval {

/// One perturbation value: fixed, a uniform range drawn per trial, or levels (ordered easiest first).
struct AxisValue {
  enum class Kind { Fixed, Range, Levels };
  Kind kind = Kind::Fixed;
  double value = 0.0;           ///< Fixed
  double lo = 0.0, hi = 0.0;    ///< Range: uniform in [lo, hi] (integers: each of lo..hi equally likely)
  std::vector<double> levels;   ///< Levels
  /// "0.4", "range [0.3, 1]", "levels [1, 0.7, 0.4]".
  std::string describe() const;
  static AxisValue fixed(double v) {
    AxisValue a;
    a.value = v;
    return a;
  }
};

/// Noise on one observation term (IsaacLab's NoiseCfg, operation "add"), as the suite gives it.
struct TermNoiseSpec {
  std::string term;                 ///< an observation term name (policy::knownObservationTerms())
  policy::NoiseSpec noise;
  bool from_default = false;        ///< filled in by `default: true`, not written
  std::string file, key;            ///< where it was written (errors found when a policy meets it)
  int line = 0;
};

/// IsaacLab's velocity-task observation noise (LocomotionVelocityRoughEnvCfg; legged_gym's
/// noise_scales agree): uniform, added to the raw value. Terms without one get none.
std::optional<policy::NoiseSpec> defaultObservationNoise(const std::string& term);

struct Perturbations {
  std::optional<AxisValue> friction_ground;   ///< WorldOptions::friction_ground (the terrain's; the robot's stays)
  struct Payload {
    AxisValue mass;                           ///< kg, >= 0
    AxisValue offset[3];                      ///< m, base frame xyz: fixed or range per component
  };
  std::optional<Payload> payload;
  struct Push {
    AxisValue speed;                          ///< m/s, drawn once per trial
    bool vertical = false;                    ///< false: direction uniform in the horizontal plane; true: on the sphere
    double interval_lo = 10.0, interval_hi = 15.0;  ///< s between pushes (IsaacLab's interval event), when no times
    std::vector<double> times;                ///< s, ascending; replaces the interval when given
  };
  std::optional<Push> push;
  struct Noise {
    std::vector<TermNoiseSpec> terms;         ///< given terms, then the defaults (`default: true`) not given
    bool use_default = false;
    AxisValue scale = AxisValue::fixed(1.0);  ///< every noise value times this
  };
  std::optional<Noise> observation_noise;
  std::optional<AxisValue> motor_strength;    ///< WorldOptions::motor_strength, > 0
  std::optional<AxisValue> actuation_latency;    ///< physics steps added to the policy file's delay
  std::optional<AxisValue> observation_latency;  ///< physics steps added to the policy file's delay

  bool any() const {
    return friction_ground || payload || push || observation_noise || motor_strength || actuation_latency ||
           observation_latency;
  }
  /// One line per axis given ("friction_ground: levels [1, 0.7, 0.4] (harder: lower)"), for the
  /// canonical suite text and the results header.
  std::vector<std::string> describe() const;
  /// The level labels in enumeration order: the cross product of the axes given with levels, the
  /// first axis slowest ("friction_ground=0.4,payload=5"). Empty without levels.
  std::vector<std::string> levelLabels() const;
  /// Number of levels (1 without).
  std::size_t levelCount() const;
};

/// The axis names of the block, in the order levels and records list them.
const std::vector<std::string>& perturbationAxisNames();

/// True when `axis` (one of perturbationAxisNames()) gets harder as its value increases (payload,
/// push, observation_noise, latencies); false for friction_ground and motor_strength.
bool axisHarderUp(const std::string& axis);

/// Makes `axis` take `levels` (the level search's `--levels`), replacing what the suite gave it; an
/// axis the suite did not give is added with its defaults (payload at the base origin, pushes every
/// 10-15 s, IsaacLab's default noise). Throws gecco::Error (no file: the caller names its flag) for
/// an unknown axis (with the closest name), no levels, a value out of the axis's range, a fractional
/// latency, or levels not strictly ordered easiest first.
void setAxisLevels(Perturbations& p, const std::string& axis, const std::vector<double>& levels);

/// The axes given with levels, by name (perturbationAxisNames() order).
std::vector<std::string> levelAxisNames(const Perturbations& p);

/// Reads the `perturbations:` map. Throws ConfigError naming file, line and key for an unknown
/// axis or term (with the closest name), a negative friction or mass, a range with lo > hi, levels
/// not strictly ordered easiest first, or a value out of range.
Perturbations readPerturbations(const ConfigNode& node);

/// What one trial meets: every axis's value, drawn from the key or taken from the level.
struct TrialPerturbation {
  std::optional<double> friction_ground;
  std::optional<double> payload_mass;
  Vec3 payload_offset_B = Vec3::Zero();
  struct Push {
    double time = 0.0;    ///< s, when it is due (applied at the first policy step boundary at or after it)
    Vec3 dv_W = Vec3::Zero();
  };
  std::optional<double> push_speed;
  std::vector<Push> pushes;  ///< every push due before the time limit, in time order
  std::optional<double> noise_scale;
  std::optional<double> motor_strength;
  int actuation_latency = 0, observation_latency = 0;
  bool has_actuation_latency = false, has_observation_latency = false;
};

/// The perturbation of trial `key` at level `level_index` (-1: no levels), pushes up to `time_limit`.
TrialPerturbation drawPerturbation(const Perturbations& p, const TrialKey& key, int level_index, double time_limit);

/// TrialResult::perturbation of a trial that met `t`: each axis the suite gives, in perturbationAxisNames()
/// order (payload as payload_mass and payload_offset, push as push_speed, then `pushes` applied
/// and, when one was, `first_push`, the time it was applied), latencies as the steps added.
std::vector<PerturbationValue> perturbationRecord(const TrialPerturbation& t, int pushes_applied, double first_push_time);

/// The per-term noise a policy's layout gets (ObservationBuilder::setNoise): the suite's term specs
/// times the trial's scale, for the terms the layout has; none elsewhere.
std::vector<policy::NoiseSpec> layoutNoise(const Perturbations& p, const policy::ObservationLayout& layout,
                                           double scale);

/// A term's noise stream name: "perturb/noise/<term>" (a term listed twice: "#<index>" after the second).
std::string noiseStreamName(const policy::ObservationLayout& layout, std::size_t term);

/// The cell a record of `terrain` at `level` is reported in: the terrain itself without a level,
/// else "<terrain> @ <level>" (reports, charts and the gate use it as the terrain's name).
std::string cellTerrain(const std::string& terrain, const std::string& level);

}  // namespace gecco::eval
