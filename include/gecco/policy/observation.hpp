#pragma once
// Observation terms and layouts, in the spirit of IsaacLab's observation manager: a layout is a file
// (policies/layouts/*.yaml) listing named terms in order, each with its size, scale, clip and offset;
// each term is a small named function of an ObservationContext. A checkpoint with another order
// needs a new layout file, not new code.
//
// Per-term processing (fixed order): y = scale * clip(raw - offset, clip_lo, clip_hi).
// Clip-then-scale is IsaacLab's order (ObservationManager: compute -> noise -> clip -> scale); the
// offset is ours and exists so that e.g. the height scan's "- 0.5" is data in the layout.
// Noise is added only when a suite's `perturbations: observation_noise:` asks for it (setNoise):
// y = scale * clip(raw + noise - offset, clip_lo, clip_hi); a builder without noise is as before.
//
// Joint terms are written in the CHECKPOINT joint order (the policy file's joint_order, which
// defaults to the robot's policy order); feet in robot.yaml feet order, xyz interleaved per foot.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/rng.hpp"
#include "gecco/core/types.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/plan/velocity_command.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/state.hpp"

namespace gecco::terrain {
class SurfaceMap;
}

namespace gecco::policy {

/// Answers "what does a vertical ray from (x, y, z_from) downward hit?" for the height_scan term.
/// Implementations: FlatGroundScanner (below), SurfaceMapScanner (terrain::SurfaceMap::raycastDown),
/// or a physics-engine ray sensor.
class HeightScanner {
 public:
  virtual ~HeightScanner() = default;
  /// World z of the first hit, or nullopt when the ray hits nothing.
  virtual std::optional<double> hitZ(double x, double y, double z_from) const = 0;
};

/// An infinite horizontal plane at height z (flat-ground runs need no terrain module).
class FlatGroundScanner final : public HeightScanner {
 public:
  explicit FlatGroundScanner(double z = 0.0) : z_(z) {}
  std::optional<double> hitZ(double, double, double z_from) const override {
    if (z_from < z_) return std::nullopt;
    return z_;
  }

 private:
  double z_;
};

/// Rays against a terrain's SurfaceMap (the map must outlive the scanner).
class SurfaceMapScanner final : public HeightScanner {
 public:
  explicit SurfaceMapScanner(const terrain::SurfaceMap& map) : map_(&map) {}
  std::optional<double> hitZ(double x, double y, double z_from) const override;

 private:
  const terrain::SurfaceMap* map_;
};

/// Everything one environment's observation is computed from, for one policy step. Pointers are
/// borrowed; a term whose input is missing (e.g. contact_satisfied without a tracker) is an error.
struct ObservationContext {
  const robot::RobotState* state = nullptr;             ///< required by every robot term
  const plan::TrackerOutput* tracker = nullptr;         ///< contact-plan terms
  const plan::VelocityCommand* velocity_command = nullptr;  ///< velocity_commands
  /// The previous raw network output (after the action map's clip), checkpoint joint order;
  /// nullptr reads as zeros (IsaacLab resets it to 0).
  const VecX* last_action = nullptr;
  const HeightScanner* height_scanner = nullptr;        ///< height_scan
  const robot::RobotConfig* robot = nullptr;            ///< optional; the builder has its own copy
};

/// The term functions this build knows, in a fixed list (for messages and `policy info`).
const std::vector<std::string>& knownObservationTerms();

/// One term of a layout as read from its file.
struct TermSpec {
  std::string name;               ///< one of knownObservationTerms()
  int size = 0;                   ///< as declared in the layout (checked against the robot)
  VecX scale;                     ///< size() == size
  VecX offset;                    ///< size() == size
  double clip_lo = -std::numeric_limits<double>::infinity();
  double clip_hi = std::numeric_limits<double>::infinity();
  // height_scan only: the grid (IsaacLab GridPatternCfg), x fastest: index = iy * nx + ix.
  double resolution = 0.1;        ///< m
  Vec2 extent = Vec2(1.6, 1.0);   ///< full length (x) and width (y), m
  double ray_start_height = 20.0; ///< rays start this far above the base origin, m
  // where it came from, for errors found later (size mismatch against a robot)
  std::string file;
  int line = 0;
  std::string key;
};

struct ObservationLayout {
  std::filesystem::path file;
  std::string name;
  std::vector<TermSpec> terms;
  /// Sum of the term sizes.
  int size() const;
  /// Index of the first value of term `i`.
  int offsetOf(std::size_t i) const;
};

/// Reads a layout file. Unknown keys, unknown term names, bad sizes: ConfigError (file:line: key).
ObservationLayout loadObservationLayout(const std::filesystem::path& file);

/// Size a term has for a robot with `num_joints` joints, `num_actions` actions and `num_feet` feet.
int naturalTermSize(const TermSpec& term, int num_joints, int num_actions, int num_feet);

/// Additive noise on a term's raw values (IsaacLab's UniformNoiseCfg / GaussianNoiseCfg with
/// operation "add"), one independent draw per value.
struct NoiseSpec {
  enum class Kind { None, Uniform, Gaussian };
  Kind kind = Kind::None;
  double a = 0.0;  ///< uniform: low; gaussian: mean
  double b = 0.0;  ///< uniform: high; gaussian: standard deviation
  /// One value (0 for None, which draws nothing).
  double draw(Rng& rng) const {
    switch (kind) {
      case Kind::Uniform: return rng.uniform(a, b);
      case Kind::Gaussian: return rng.normal(a, b);
      default: return 0.0;
    }
  }
  /// "uniform [a, b]", "gaussian [mean, std]" or "none".
  std::string describe() const;
};

/// Fills observation rows from contexts. Construction validates the layout against the robot
/// (term sizes; ConfigError naming the layout's line). build() does not allocate; it uses the
/// builder's scratch space, so each worker thread uses its own builder (they are cheap to copy).
class ObservationBuilder {
 public:
  ObservationBuilder() = default;
  /// `checkpoint_to_robot[i]` = robot policy-order index of checkpoint joint i (size = num joints);
  /// empty means the identity.
  ObservationBuilder(ObservationLayout layout, const robot::RobotConfig& robot,
                     std::vector<int> checkpoint_to_robot = {});

  int size() const { return size_; }
  const ObservationLayout& layout() const { return layout_; }

  /// Writes one observation into `out` (length size(), any inner stride: a row of a column-major
  /// MatX works). Throws gecco::Error when a term's input is missing from `ctx`.
  void build(const ObservationContext& ctx, Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out);
  /// Convenience: row `row` of a B x size() matrix.
  void build(const ObservationContext& ctx, MatX& obs, Eigen::Index row);
  /// Raw (unprocessed) value of one term, for tests and `policy check`.
  void rawTerm(const ObservationContext& ctx, std::size_t term, Eigen::Ref<VecX> out);

  /// Noise per term (layout order, one spec per term) and the streams it is drawn from, one per
  /// term (the caller's: an episode seeds them from its trial key). Every later build() draws one
  /// value per element of each noisy term, in element order, from that term's stream, and adds it
  /// to the raw value before offset, clip and scale. Throws gecco::Error for a size mismatch.
  void setNoise(std::vector<NoiseSpec> per_term, std::vector<Rng> streams);
  bool hasNoise() const { return !noise_.empty(); }

 private:
  ObservationLayout layout_;
  std::vector<int> kinds_;
  std::vector<int> ckpt_to_robot_;
  VecX default_q_;  // robot policy order
  int num_joints_ = 0;
  int num_feet_ = 0;
  int size_ = 0;
  VecX scratch_;
  std::vector<Vec2> scan_points_;  // per height_scan term: the grid offsets, concatenated
  std::vector<int> scan_first_;    // per term: first index into scan_points_ (or -1)
  std::vector<NoiseSpec> noise_;   // per term; empty: no noise
  std::vector<Rng> noise_rng_;     // per term
};

}  // namespace gecco::policy
