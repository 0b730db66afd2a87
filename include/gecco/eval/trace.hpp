#pragma once
// Trial traces: one trial re-run on its own, recorded at every policy step, to see why it ended
// the way it did (`gecco-bench trace`). A trial depends only on its TrialSpec, so the traced run
// is the same trial as the one in a run's trials.jsonl (same outcome, time and distance).
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trial_result.hpp"

namespace gecco::eval {

struct FootTrace {
  Vec3 p_W = Vec3::Zero();       ///< contact-sphere centre, world, m
  bool contact = false;
  double normal_force = 0.0;     ///< N
  double leg_force = 0.0;        ///< terrain on the rest of the leg (shank, knee, thigh), N
  /// Centre of the foot's current contact target, world (NaN for velocity-command policies).
  Vec3 target_W = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  bool satisfied = false;
};

/// The state after one policy step (the first row: after the reset, before any action).
struct TraceStep {
  double time = 0.0;           ///< s
  int stage = -1;              ///< the tracker's stage (-1: velocity-command policy)
  double progress = 0.0;       ///< along the course, m (the success distance is measured on it)
  double lateral = 0.0;        ///< left of the course line, m
  Vec3 p_WB = Vec3::Zero();    ///< base origin, world, m
  Vec3 rpy = Vec3::Zero();     ///< base roll, pitch, yaw (z-y-x Euler), rad
  Quat q_WB = Quat::Identity(); ///< base orientation (w, x, y, z); what a renderer poses the robot with
  Vec3 v_B = Vec3::Zero();     ///< base COM velocity, base frame, m/s
  Vec3 w_B = Vec3::Zero();     ///< base angular velocity, base frame, rad/s
  double terrain_height = 0.0; ///< terrain surface under the base origin, m (NaN over a pit)
  Vec3 command = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  ///< vx, vy, wz (velocity policies)
  std::vector<FootTrace> feet; ///< robot.yaml feet order
  VecX q;                      ///< joint positions, policy order, rad
  VecX q_des;                  ///< joint targets of the step just taken, rad
  bool body_contact = false;   ///< a termination body touches the terrain
};

struct TrialTrace {
  std::string suite;
  TrialKey key;
  std::string policy;
  double policy_dt = 0.02;
  std::vector<std::string> foot_names;
  std::vector<std::string> joint_names;  ///< policy order
  std::vector<TraceStep> steps;
  TrialResult result;
};

/// The trial of `suite` with these names and indices (and perturbation level: empty is the suite's
/// first; physics variant: empty is the suite's reference); a message naming what is wrong (unknown
/// terrain, policy, level or variant, index out of the suite's range) otherwise.
TrialSpec findTrial(const Suite& suite, const std::string& terrain, const std::string& policy, int seed_index,
                    int trial_index, const std::string& level = "", const std::string& variant = "");

/// One header line, then one row per step; units in the column names' comments of the README.
void writeTraceCsv(const TrialTrace& trace, std::ostream& out);

}  // namespace gecco::eval
