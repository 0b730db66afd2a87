#pragma once
// Gait skeletons (paper, "Sampling"): which feet move in each stage of a gait cycle, and a layout
// that turns a skeleton into a flat-ground contact plan along a straight line. The evaluation
// planner and the training-style sampler both start from here.
//
// Feet are identified by their role (left/right, fore/hind), read from the foot names' first two
// letters (ANYmal's LF_FOOT, LH_FOOT, RF_FOOT, RH_FOOT; the Go2's FL_foot, FR_foot, RL_foot, RR_foot),
// so a plan with another foot order still gets the right legs.
#include <string>
#include <vector>

#include "gecco/plan/contact_plan.hpp"

namespace gecco::plan {

enum class Gait { Trot, Pace, Bound, Pronk, SingleStep };

const char* gaitName(Gait g);
/// "trot", "pace", "bound", "pronk", "single_step" (also "crawl"); anything else is a gecco::Error.
Gait gaitFromName(const std::string& name);
std::vector<Gait> allGaits();

struct FootRole {
  bool left = true;  ///< +y side of the body
  bool fore = true;  ///< +x side of the body
};
/// Role of a foot from its name ("LF...", "LH...", "RF...", "RH...", or Unitree's "FL...", "FR...",
/// "RL...", "RR..."); throws gecco::Error otherwise.
FootRole footRole(const std::string& name);

/// The feet (indices into `foot_names`) that move in each stage of one gait cycle:
///   trot  {LF,RH} {RF,LH};  pace {LF,LH} {RF,RH};  bound {LF,RF} {LH,RH};  pronk {all};
///   single_step (a crawl, one foot at a time, hind foot before the fore foot of the same side,
///   the static walk's order) {LH} {LF} {RH} {RF}.
std::vector<std::vector<int>> gaitPhases(Gait gait, const std::vector<std::string>& foot_names);

struct GaitLayout {
  Gait gait = Gait::SingleStep;
  std::vector<std::string> foot_names = defaultFootNames();
  double step_length = 0.175;   ///< how far a foot moves at each of its steps (= base advance per cycle), m
  double stance_width = 0.2;    ///< lateral distance between left and right footholds, m
  double stance_length = 0.9054;  ///< fore-aft distance between fore and hind footholds, m (ANYmal C at its default pose: 2 x 0.4527)
  double base_height = 0.55;    ///< nominal base-origin height above the footholds, m
  double contact_height = 0.03; ///< target centre above the surface (foot sphere radius), m
  double radius = 0.1;          ///< target region radius, m
  int duration = 10;            ///< policy steps every stage's contacts are held
  int initial_duration = 25;    ///< policy steps of the first (standing) stage
  double distance = 6.0;        ///< the base travels at least this far, m
  Vec3 start_W = Vec3::Zero();  ///< base origin projection on the ground at the start (z = ground height)
  double heading = 0.0;         ///< direction of travel, rad
  double direction = 1.0;       ///< +1 walks forward, -1 backward (the body keeps facing `heading`)
};

/// Counts of steps taken per foot, turned into positions: foot i's target after n_i steps is its
/// nominal stance position + n_i * step_length along the direction of travel. The base target is
/// the mean of the feet's progress. Stage 0 is the standing stance; the plan ends with a closing
/// stage that brings every foot level with the others.
ContactPlan layoutGait(const GaitLayout& layout);

/// Nominal stance position of each foot relative to the base, in the base's yaw frame (z = 0).
std::vector<Vec2> nominalStance(const std::vector<std::string>& foot_names, double stance_length,
                                double stance_width);

}  // namespace gecco::plan
