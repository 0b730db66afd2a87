#pragma once
// Can the robot stand on a plan at all? For every stage, whether some base pose puts each foot
// inside its target region (on the region's surface) within the leg's reach while the termination
// bodies stay clear of the terrain. A stage that fails this cannot be satisfied by any policy, so a
// terrain whose plans have such stages measures the planner, not the policy.
//
// The search is over the base's height, pitch and fore-aft position (roll 0, the stage's heading,
// the targets' lateral centre); each foot may use any of 17 points of its region at the height of
// the region's centre (the centre, and rings at half and the full `region_use` x radius). The base
// and the legs' links (thigh, shank, shin tube: every collision shape but the foot's contact
// region) must stay above the terrain. It is a necessary condition for a stage (all four feet down
// at once, as a stage asks), not a sufficient one: it does not check balance, joint torques or the
// motion from one stage to the next.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/surface_map.hpp"

namespace gecco::robot {
class QuadrupedKinematics;
}

namespace gecco::eval {

struct ReachSearch {
  double max_pitch = 0.9;       ///< rad, searched in [-max, max]
  double pitch_step = 0.05;     ///< rad
  double fore_aft_range = 0.3;  ///< m around the targets' centre, along the heading
  double fore_aft_step = 0.025; ///< m
  double height_min = 0.15;     ///< m of the base origin above the targets' mean centre height
  double height_max = 0.80;
  double height_step = 0.025;
  double region_use = 0.9;      ///< share of a target's radius a foot may stand off its centre
  double body_clearance = 0.02; ///< m the base and the legs keep above the terrain (samples are 5 cm apart)
};

struct StageReach {
  bool reachable = false;
  double pitch = 0.0;    ///< of the pose found (reachable stages), rad
  double height = 0.0;   ///< base origin above the targets' mean centre height, m
  double fore_aft = 0.0; ///< base origin ahead of the targets' centre, m
  Vec3 p_WB = Vec3::Zero();              ///< the pose found: base-link origin, world
  Quat q_WB = Quat::Identity();          ///< ... base orientation (the stage's heading, the pitch)
  VecX q;                                ///< ... joint positions, policy order
  std::vector<Vec3> feet_W;              ///< ... foot-sphere centres, plan foot order
  /// Unreachable stages: legs that no searched pose reaches (with the body clear), in plan foot
  /// order; empty when every leg alone can be reached but not all at once.
  std::vector<int> legs_out_of_reach;
};

struct PlanReach {
  std::vector<StageReach> stages;
  int unreachable() const;
  int firstUnreachable() const;  ///< stage index, -1 when every stage is reachable
};

/// The limits a standing diagonal is held to, and the pose grid searched for it.
struct SupportLimits {
  double effort_limit = 80.0;     ///< N m, every joint (ANYdrive's, robot.yaml's actuator)
  double friction = 0.8;          ///< Coulomb coefficient foot-ground (the simulator's robot 0.8 x ground 1.0)
  double pitch_range = 0.5;       ///< rad searched either side of the targets' slope ...
  double max_pitch = 0.9;         ///< ... within +-this, rad
  double max_leg = 0.0;           ///< m: standing legs' hip (HFE origin) to foot distance at most this (0: the legs' reach)
  double pitch_step = 0.05;
  double fore_aft_range = 0.3;    ///< m around the targets' centre, along the heading
  double fore_aft_step = 0.025;
  double height_min = 0.25;       ///< m of the base origin above the targets' mean centre height
  double height_max = 0.70;
  double height_step = 0.025;
};

/// A trot stage's statics: can the diagonal that stands while the other steps hold the robot?
struct StageSupport {
  bool applicable = false;  ///< exactly one diagonal pair moves from the previous stage's targets
  bool balanced = false;    ///< some pose whose standing legs reach their feet, with the body and
                            ///< those legs clear of the terrain, has the centre of mass over the
                            ///< standing diagonal, between its feet
  double torque_ratio = 0.0;  ///< the best such pose's largest |joint torque| / effort_limit (inf: none)
  bool stepping_reach = false;  ///< that pose also reaches the stepping pair's new targets
  double torque_ratio_reaching = 0.0;  ///< the best among poses that do (inf: none)
  int worst_joint = -1;       ///< policy index of the joint that sets it
  double hind_share = 0.0;    ///< share of the weight on the standing hind foot
  double pitch = 0.0, height = 0.0, fore_aft = 0.0, lateral = 0.0;  ///< that pose (as StageReach; lateral: left of the targets' centre)
  std::array<int, 2> stance{-1, -1};  ///< the standing feet (plan order), front first
  /// A balanced pose whose joint torques are within effort_limit, its forces in the cones.
  bool feasible() const { return balanced && torque_ratio <= 1.0; }
};

/// The forces two point feet exert to hold a body with its centre of mass over their line, and the
/// joint torques they cost. Gravity alone fixes the vertical shares; what is free is a squeeze
/// along the line between the feet, chosen to keep the largest |torque| smallest inside the cones.
struct DiagonalStatics {
  bool balanced = false;          ///< the centre of mass lies over the segment between the feet
  double torque_ratio = 0.0;      ///< with both forces in their cones (set when worst_joint >= 0)
  int worst_joint = -1;           ///< policy index
  double share_a = 0.0;           ///< weight share of the first foot
  std::array<Vec3, 2> force_W{Vec3::Zero(), Vec3::Zero()};  ///< ground on foot
  std::array<Vec3, 2> torque{Vec3::Zero(), Vec3::Zero()};   ///< joint torques the legs must apply
};

class PlanReachChecker {
 public:
  /// The plan's feet must be the robot's feet (robot.yaml order); the termination bodies must be
  /// the base (the only body whose shape does not move with the joints).
  explicit PlanReachChecker(const robot::Robot& robot, ReachSearch search = {});
  ~PlanReachChecker();
  PlanReachChecker(const PlanReachChecker&) = delete;
  PlanReachChecker& operator=(const PlanReachChecker&) = delete;

  StageReach checkStage(const plan::Stage& stage, const terrain::SurfaceMap& map) const;
  PlanReach check(const plan::ContactPlan& plan, const terrain::SurfaceMap& map) const;

  /// Statics of a trot stage (`before` is the previous stage): the best base pose that reaches all
  /// four targets' centres with the body and the standing legs clear, the centre of mass over the
  /// standing diagonal, for the smallest largest joint torque. Quasi-static: the swing's dynamics
  /// and the motion between stages are not modelled.
  StageSupport checkSupport(const plan::Stage& before, const plan::Stage& stage, const terrain::SurfaceMap& map,
                            const SupportLimits& limits) const;
  /// Every stage of a plan after the first (the first has no previous stage: not applicable).
  std::vector<StageSupport> checkSupport(const plan::ContactPlan& plan, const terrain::SurfaceMap& map,
                                         const SupportLimits& limits) const;
  /// The statics of the robot at pose (T_WB, q) standing on the feet `a`, `b` (plan order, foot
  /// points in the world).
  DiagonalStatics diagonalStatics(const Iso3& T_WB, const VecX& q, int a, int b, const SupportLimits& limits) const;

  /// Points sampled on the termination bodies' collision shapes, base frame.
  const std::vector<Vec3>& bodySamples() const { return body_points_B_; }

 private:
  std::unique_ptr<robot::QuadrupedKinematics> kin_;
  bool clear(const std::vector<Vec3>& pts_B, const Iso3& T_WB, const terrain::SurfaceMap& map) const;
  bool legClear(int leg, const Vec3& q_leg, const Iso3& T_WB, const terrain::SurfaceMap& map) const;

  ReachSearch search_;
  double foot_radius_ = 0.0;
  std::vector<Vec3> body_points_B_;
  std::vector<std::array<std::vector<Vec3>, 3>> link_points_;  ///< per leg, per link, in the link's frame
};

struct Suite;

/// Which trial of a suite a checked plan belongs to.
struct SuiteTrialPlan {
  int terrain_index = 0;        ///< into Suite::terrains
  int seed = 0, trial = 0;
  std::vector<double> progress; ///< per stage: its base target's progress along the course, m
};

/// One trial's evaluation plan, checked.
struct TrialReach : SuiteTrialPlan {
  PlanReach reach;
};

/// Every trial's evaluation plan of the suite (each terrain x seed x trial, the plans contact
/// policies get in a run: same terrain, start pose and step length), checked on `threads` threads.
/// Trials come back in the suite's order.
std::vector<TrialReach> checkSuitePlans(const Suite& suite, const robot::Robot& robot, int threads,
                                        const ReachSearch& search = {});

/// How long each trial's evaluation plan is, for the paper's ablation metric (the mean maximum
/// contact stage reached, and that as a share of the plan): per terrain name and trial key hash, the
/// number of stages of the plan a plan-following policy was given in that trial.
struct PlanLengths {
  std::vector<std::string> plan_policies;  ///< the suite's policies whose command is the contact plan
  std::map<std::pair<std::string, std::uint64_t>, int> stages;
  /// The plan's stage count of a trial; -1 when not known.
  int of(const std::string& terrain, std::uint64_t key) const {
    const auto it = stages.find({terrain, key});
    return it == stages.end() ? -1 : it->second;
  }
  bool followsPlan(const std::string& policy) const;
};

/// Every trial's plan length of the suite, on `threads` threads (no plan is built when no policy of
/// the suite follows one). Policy files are read for their command only; nothing is simulated.
PlanLengths planLengths(const Suite& suite, const robot::Robot& robot, int threads);

/// One trial's evaluation plan, its trot stages' statics.
struct TrialSupport : SuiteTrialPlan {
  std::vector<StageSupport> stages;
};

/// checkSupport for every trial's evaluation plan of the suite, on `threads` threads, in the
/// suite's order.
std::vector<TrialSupport> checkSuiteSupport(const Suite& suite, const robot::Robot& robot, int threads,
                                            const SupportLimits& limits);

}  // namespace gecco::eval
