#pragma once
// A training-style plan sampler after the paper's Table "sampling", for users who want randomised
// plans (robustness studies, or training a policy against the harness).
//
// One plan: gait uniform over the five skeletons (p 0.2 each); walking direction forward/backward
// (Bernoulli 0.5); footstep width b ~ N(0.2, 0.1) m (per plan, clipped to [min_width, max_width]:
// ours, a negative width would cross the legs); feet progress independently with p 0.1 (the whole
// plan). For every stage: base position deviation dp ~ U(0, 0.4) m and heading deviation
// dh ~ U(-pi/8, pi/8) propagate the desired base pose (heading += dh, then position += dp along the
// walking direction); the feet the gait moves in that stage get footholds at their nominal place at
// the new base pose plus N(0, 0.05) m noise in x and y, projected onto the terrain when a
// FootholdProjector is given (else onto the ground plane z = ground_z); durations ~ U{1..50} policy
// steps (one per stage, or one per foot when independent). Manipulation plans (p 0.3): one foot,
// chosen uniformly, reaches targets at (U(-0.6, 0.6), U(-0.4, 0.4), U(0, 1.2)) m in the stage's base
// yaw frame, measured from the base's ground point (mode Manipulation); with p 0.2 the other feet walk
// meanwhile (walk+manipulate), otherwise the base stays put and the other feet hold their stance.
// Contacts at or beyond 1 m from the stage's base target are dropped (the foot keeps its previous
// target), as the paper filters infeasible ones.
#include <optional>

#include "gecco/core/rng.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/gait.hpp"

namespace gecco::plan {

struct SamplerParams {
  int num_stages = 20;  ///< stages after the initial stance
  double base_dev_min = 0.0, base_dev_max = 0.4;  ///< m
  double heading_dev = 3.14159265358979323846 / 8.0;               ///< rad, U(-h, h)
  double footstep_noise = 0.05;                   ///< m, std
  double p_independent = 0.1;
  double p_backward = 0.5;
  double width_mean = 0.2, width_std = 0.1;       ///< m
  double min_width = 0.05, max_width = 0.5;       ///< m (ours)
  int duration_min = 1, duration_max = 50;        ///< policy steps
  double p_manipulation = 0.3;
  double p_walk_and_manipulate = 0.2;
  double manip_x = 0.6, manip_y = 0.4;            ///< m, U(-x, x), U(-y, y)
  double manip_z_min = 0.0, manip_z_max = 1.2;    ///< m
  double gait_p[5] = {0.2, 0.2, 0.2, 0.2, 0.2};   ///< trot, pace, bound, pronk, single_step
  double stance_length = 0.9054;                  ///< m
  double base_height = 0.55;                      ///< m
  double contact_height = 0.03;                   ///< m
  double radius = 0.1;                            ///< m
  double max_body_distance = 1.0;                 ///< m
  double edge_margin = 0.05, search_radius = 0.3; ///< m, for projection
  int initial_duration = 25;                      ///< policy steps
};

/// What the sampler chose for a plan (for logs and tests).
struct SampledPlanInfo {
  Gait gait = Gait::Trot;
  bool independent = false;
  bool backward = false;
  double width = 0.2;
  bool manipulation = false;
  bool walk_and_manipulate = false;
  int manip_foot = -1;
  int dropped_contacts = 0;
};

ContactPlan samplePlan(Rng& rng, const StartPose& start, const SamplerParams& params = {},
                       const FootholdProjector* footholds = nullptr, SampledPlanInfo* info = nullptr,
                       const std::vector<std::string>& foot_names = defaultFootNames());

}  // namespace gecco::plan
