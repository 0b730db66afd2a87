#pragma once
// contact-crawl (policy kind "contact_crawl", policies/contact_crawl.yaml; experimental: on the
// planner's 0.2 m stance it tips sideways, see README): a one-foot-at-a-time contact-plan tracker.
// The shipped contact reference is contact_trot.hpp. It reads only
// what GeCCo's actor observes (ContactRefInput: the quantities of the 77-value observation) and
// returns joint position targets, which the policy wrapper turns into actions through the same
// action map as a checkpoint (q_des = offset + scale * a).
//
// Inside, per environment and policy step:
//  * each foot is in stance, swing or landing. A stance foot whose target is not satisfied and is
//    out of reach of a vertical press becomes a swing candidate; at most one swing group is in the
//    air at a time: a diagonal pair together (trot-like; also how pronk, pace and bound stages are
//    served, pair by pair or foot by foot), otherwise one foot after the body has shifted its
//    centre of mass over the centroid of the three others (the single-step gait's static balance);
//  * a swing runs from the lift-off point to target = foot_B + error_B, re-anchored on the target
//    each step (the tracker reports the error against the world-fixed target, so the target in the
//    base frame is exact every step), with an apex above the higher end (step-ups and downs);
//  * stance feet stay where they are in the world: each is anchored, at touchdown, in an odometry
//    frame O (z up) in which the base pose is estimated every step from the stance feet (tilt from
//    projected gravity, heading and position by a 2D Procrustes fit of the measured feet onto their
//    anchors). A desired base pose D moves at bounded speed towards its target (height above the
//    mean foothold, heading along the footprint, pitch along the footholds' slope, no roll, COM
//    over the support centroid) and never far ahead of the estimate; stance commands are the
//    anchors seen from D, so the joint controllers carry the body there. A feedforward of the leg
//    weights and of each stance foot's share of the body weight (J^T f, divided by the actuator
//    stiffness) removes the PD's sag.
// Targets a swing never reaches (out of the leg's workspace) are clamped by the IK.
#include <string>
#include <vector>

#include "gecco/core/config.hpp"
#include "gecco/core/types.hpp"
#include "gecco/policy/reference/leg_kinematics.hpp"

namespace gecco::policy::reference {

/// One environment's view at a policy step: the GeCCo actor's observation, decoded (raw values).
/// Feet in robot.yaml order; joint vectors in the robot's policy order.
struct ContactRefInput {
  Vec3 v_B = Vec3::Zero();                  ///< base linear velocity, base frame
  Vec3 w_B = Vec3::Zero();                  ///< base angular velocity, base frame
  Vec3 g_B = Vec3(0, 0, -1);                ///< projected gravity (unit)
  std::vector<bool> contact;                ///< foot touches the ground
  std::vector<Vec3> foot_B;                 ///< contact-sphere centres, base frame
  std::vector<Vec3> error_B;                ///< target centre minus foot, base frame
  std::vector<bool> satisfied;              ///< contact command satisfied
  VecX q, qd;                               ///< joint positions and velocities (absolute), rad
};

struct ContactRefParams {
  double dt = 0.02;                 ///< policy period, s
  double base_height = 0.52;        ///< base origin above the mean foothold (foot-sphere centre), m
  double swing_time = 0.45;         ///< single-foot swing, s
  double pair_swing_time = 0.35;    ///< diagonal-pair swing, s
  double clearance = 0.09;          ///< apex above the higher end of a swing, m
  double land_speed = 0.3;          ///< descent after the swing's end until contact, m/s
  double max_land_depth = 0.15;     ///< how far below the target a landing searches, m
  double press_tolerance = 0.04;    ///< unsatisfied foot this close (horizontally) to its target: press down, don't swing, m
  double shift_tolerance = 0.025;   ///< COM within this of the support centroid before a single lift-off, m
  double com_margin = 0.05;         ///< the COM must be this far inside the three-foot support before a single lift-off, m
  double shift_timeout = 1.5;       ///< lift off anyway after this long, s
  double body_speed = 0.3;          ///< how fast the desired base pose moves towards its target, m/s
  double body_turn_rate = 0.5;      ///< the same for heading and pitch, rad/s
  double max_lead = 0.06;           ///< the desired base never runs further than this ahead of the estimate, m
  double slip_tolerance = 0.05;     ///< a stance foot this far from its anchor is re-anchored where it is, m
  double max_pitch = 0.45;          ///< cap on the slope-following pitch, rad
  double feedforward_stiffness = 80;///< N m/rad the feedforward torques are divided by (the actuator's kp); 0 disables
  double settle_time = 0.6;         ///< hold all feet after a reset, s
  bool pairs = true;                ///< lift diagonal pairs together when both must move
  double touchdown_phase = 0.7;     ///< a contact after this fraction of the swing ends it
};

/// Reads the `params` map of contact_ref.yaml (unknown keys are errors). Missing keys keep `def`.
ContactRefParams parseContactRefParams(const ConfigNode& node, ContactRefParams def = {});

class ContactRefController {
 public:
  ContactRefController(const QuadrupedKinematics& kin, ContactRefParams params);

  /// Clears the phase state of one environment (episode start).
  void reset();
  /// Joint position targets (robot policy order) for this step.
  VecX step(const ContactRefInput& in);

  enum class Phase { Stance, Swing, Land };
  Phase phase(int leg) const { return legs_[leg].phase; }
  const ContactRefParams& params() const { return p_; }

 private:
  VecX stepCrawl(const ContactRefInput& in);
  struct LegState {
    Phase phase = Phase::Stance;
    double t = 0.0;          ///< time in the current swing or landing, s
    double duration = 0.4;
    Vec3 d0 = Vec3::Zero();  ///< lift-off minus target, odometry frame
    double apex = 0.1;
    double land_depth = 0.0; ///< extra descent below the target so far, m
    Vec3 anchor_O = Vec3::Zero();  ///< stance: where the foot stands, odometry frame
  };
  const QuadrupedKinematics* kin_;
  ContactRefParams p_;
  std::vector<LegState> legs_;
  int steps_ = 0;
  int pending_ = -1;          ///< leg waiting for the body shift before its lift-off
  double pending_time_ = 0.0;
  // Odometry frame O: z up, fixed to the ground while feet stand (drifts only with slips). The base
  // estimate B (from the stance feet) and the desired base D, both as yaw + position; D also pitches.
  bool started_ = false;
  double yaw_B_ = 0.0;
  Vec3 t_B_ = Vec3::Zero();
  double yaw_D_ = 0.0, pitch_D_ = 0.0;
  Vec3 t_D_ = Vec3::Zero();
  Vec2 last_com_target_ = Vec2::Zero();
  Vec2 balance_target_ = Vec2::Zero();  ///< COM target for the current single step
  int balance_leg_ = -1;                ///< the leg it was chosen for
};

}  // namespace gecco::policy::reference
