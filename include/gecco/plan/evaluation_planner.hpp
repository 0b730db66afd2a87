#pragma once
// The fixed evaluation planner (paper, Results: "we keep the planner fixed to a default stepping
// gait of length in [0.15, 0.2] m and width of 0.2 m").
//
// Decisions (ours, where the paper is silent):
// - The options' default gait is the single-step gait (one foot at a time, LH LF RH RF): the paper's
//   "stepping gait" read literally, three feet on the ground at every moment. Every shipped suite
//   sets `gait: trot` (bench/*.yaml), the plans the shipped contact_ref follows.
// - The robot-sized values (step lengths, stance, base and contact height) are the robot's
//   (robot.yaml `planner:`, robotPlannerDefaults); a suite's `planner:` keys override them. The
//   struct's defaults below are ANYmal C's, as robots/anymal_c/robot.yaml states them, for code that
//   plans without a robot (tests, tools).
// - Step length: drawn once per trial, uniform in [0.15, 0.20] m, from Rng::forKey(key, "plan").
// - Stance width 0.2 m: left footholds 0.10 m left of the course line, right ones 0.10 m right.
//   Stance length 0.9054 m: ANYmal C's fore/hind foot x (+-0.4527 m, foot-sphere centres at the
//   default joint pose, measured by forward kinematics of the published URDF, rounded to 0.1 mm).
// - Edge margin 0.05 m: the 0.30 m beam leaves the +-0.10 m feet exactly 0.05 m from its edges, and
//   a 0.25 m stair tread keeps its footholds 0.05 m from both the nosing and the next riser.
// - A foothold is projected onto the nearest horizontal surface (SurfaceMap::nearestFoothold) within
//   `search_radius` of its nominal place; a projection that lands in a pit, steps more than
//   `max_step_height` up or down, moves the foot backwards, or ends >= 1 m (horizontally, see
//   body_distance_horizontal) from the stage's base target is dropped: the foot keeps its previous foothold for that stage, and its next step
//   aims one step further (so it catches up). Stages that change nothing are merged away.
// - The base target of a stage sits at the mean progress of the feet along the course,
//   `base_height` above the mean foothold height.
// - The plan starts at the trial's start pose and converges linearly to the course line (y offset
//   and heading) over `merge_distance`; it runs until the base target is `beyond_goal` past the
//   course's goal distance.
#include <memory>
#include <optional>

#include "gecco/core/rng.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/plan/gait.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/geometry.hpp"
#include "gecco/terrain/surface_map.hpp"

namespace gecco::plan {

/// Where a foot can stand near a nominal place: the planner's only view of the terrain.
class FootholdProjector {
 public:
  virtual ~FootholdProjector() = default;
  /// A foothold (a point ON the support surface) near `nominal_W`, whose z is the planner's guess of
  /// the surface height there; `previous_W` is the foot's current foothold (on its surface).
  virtual std::optional<Vec3> project(const Vec3& nominal_W, const Vec3& previous_W, double search_radius,
                                      double edge_margin) const = 0;
};

/// The projector on a terrain: SurfaceMap::nearestFoothold, with pits refused.
class SurfaceFootholds : public FootholdProjector {
 public:
  explicit SurfaceFootholds(const terrain::SurfaceMap& map) : map_(map) {}
  std::optional<Vec3> project(const Vec3& nominal_W, const Vec3& previous_W, double search_radius,
                              double edge_margin) const override;

 private:
  const terrain::SurfaceMap& map_;
};

struct EvaluationPlannerParams {
  Gait gait = Gait::SingleStep;
  double step_length_min = 0.15;  ///< m
  double step_length_max = 0.20;  ///< m
  double stance_width = 0.2;      ///< m, left-right foothold distance
  double stance_length = 0.9054;  ///< m, fore-hind foothold distance
  double base_height = 0.55;      ///< m, base origin above the mean foothold
  double contact_height = 0.03;   ///< m, target centre above the surface (foot sphere radius)
  double radius = 0.1;            ///< m, target region radius
  int duration = 10;              ///< policy steps each stage's contacts are held
  int initial_duration = 25;      ///< policy steps of the first (standing) stage
  double edge_margin = 0.05;      ///< m, footholds keep at least this from every edge
  double search_radius = 0.3;     ///< m, how far a foothold may move from its nominal place
  double max_step_height = 0.3;   ///< m, largest height change between a foot's footholds
  double max_body_distance = 1.0; ///< m, contacts at or beyond this from the base target are dropped
  /// Measure that distance horizontally (default): the base target's height is only a model (mean
  /// foothold + base_height * cos(pitch)), and on the paper's 0.20/0.25 m stairs (38.7 deg) the
  /// leading fore foot going down lies ~0.9 m below it: a 3-D test would drop every such step and
  /// stall the plan. false: the 3-D distance, as the training-style sampler uses it.
  bool body_distance_horizontal = true;
  double merge_distance = 1.0;    ///< m, travel over which a start offset converges to the course line
  double beyond_goal = 0.5;       ///< m, the last base target lies this far past the goal
};

/// `base` with the robot-sized values taken from `robot` (robot.yaml `planner:`): each key robot.yaml
/// gives, else its rule: stance_length = the mean x of the fore feet minus that of the hind feet
/// (contact-sphere centres, base frame, at the default pose: forward kinematics of the URDF);
/// base_height = nominal_base_height; contact_height = the feet's radius (all feet alike).
/// step_length_min, step_length_max and stance_width have no rule. Throws ConfigError naming
/// robot.yaml, the line and the key for a value it neither gives nor can derive.
EvaluationPlannerParams robotPlannerDefaults(const robot::Robot& robot, EvaluationPlannerParams base = {});

struct StartPose {
  Vec3 p_W = Vec3::Zero();  ///< ground point under the base origin at the start
  double yaw = 0.0;
};

/// The step length of a trial: uniform in [min, max) from the trial's "plan" stream.
double drawStepLength(const TrialKey& key, const EvaluationPlannerParams& params = {});

/// The evaluation plan along `course` from `start` (the course's own start when not given).
ContactPlan planEvaluation(const terrain::Course& course, const FootholdProjector& footholds,
                           double step_length, const EvaluationPlannerParams& params = {},
                           std::optional<StartPose> start = std::nullopt,
                           const std::vector<std::string>& foot_names = defaultFootNames());

/// The same, with the trial's step length and the terrain's SurfaceMap.
ContactPlan planForTrial(const TrialKey& key, const terrain::Course& course, const terrain::SurfaceMap& map,
                         const EvaluationPlannerParams& params = {},
                         std::optional<StartPose> start = std::nullopt,
                         const std::vector<std::string>& foot_names = defaultFootNames());

/// Progress of a point along the course from its start, m.
double courseProgress(const terrain::Course& course, const Vec3& p_W);
/// Signed lateral offset of a point from the course line (positive to the left), m.
double courseOffset(const terrain::Course& course, const Vec3& p_W);

}  // namespace gecco::plan
