#pragma once
// contact-trot: a second, deliberately simple contact-plan follower (policy kind "contact_trot",
// policies/contact_trot.yaml). It is velocity-ref's trot steered by the plan instead of a
// velocity command, for plans made with the trot gait:
//  * the body velocity it asks for points from the body to the plan: the mean of the four current
//    targets (foot_B + error_B, exact every step since the tracker measures the error against the
//    world-fixed target) minus the mean of the feet at the default pose, times a gain, saturated;
//    the heading follows the targets' hind-to-fore axis, the height and pitch their mean height and
//    slope;
//  * the diagonal pair that holds unsatisfied targets swings onto them (a swing re-anchored on the
//    target each step, apex above the higher end: step-ups and downs), with a small Raibert
//    correction that stays well inside the 0.1 m region; a target out of reach is clamped to a
//    reachable foothold under the hip, and the foot steps again from there;
//  * between swings all four feet stand (double support) until the tracker's stage has been held
//    and the next stage's targets appear, so the plan's "all four feet satisfied together for the
//    stage's duration" is met; the stance feet carry the body with velocity-ref's stance drive;
//    a pair whose goal lies more than lift_reach fore-aft from its foot's place (legs plumb under
//    the body) waits there for the body to come on (a body lagging the plan by a stone's gap
//    otherwise stepped at full reach, and the feet that stayed lost the ground and left their stones);
//  * the stance legs: the height and pitch targets are low-passed (a riser or the first target on
//    a slope moves them by a step at once), each foot's push is held inside a friction cone (a
//    lightly loaded foot pushed sideways by the others slid off stones and treads), and a stance
//    foot that has lost the ground reaches down for it instead of folding up while the drive
//    levels the body (which then tipped towards it: most slope_down falls), and a small horizontal
//    force for the body's velocity error is shared over the stance feet (the drive's foot moves are
//    a soft spring through the PD joints; a body drifting sideways in four-foot stance stayed off);
//  * landing: a step longer than long_step gets more swing time, and the swing's end and the
//    landing lean back against the foot's velocity over the ground (fast feet overshot their goal
//    by 5-7 cm, onto a stone's edge).
// It reads only what GeCCo's actor observes (the 77 values of gecco_actor_77.yaml).
#include <memory>
#include <vector>

#include "gecco/core/config.hpp"
#include "gecco/core/types.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/policy/reference/common.hpp"
#include "gecco/policy/reference/leg_kinematics.hpp"

namespace gecco::policy::reference {

/// One environment's view at a policy step (raw values of the 77-value observation).
struct ContactTrotInput {
  Vec3 v_B = Vec3::Zero();
  Vec3 w_B = Vec3::Zero();
  Vec3 g_B = Vec3(0, 0, -1);
  std::vector<bool> contact;
  std::vector<Vec3> foot_B;    ///< contact-sphere centres, base frame
  std::vector<Vec3> error_B;   ///< target centre minus foot, base frame
  std::vector<bool> satisfied;
  VecX q, qd;                  ///< robot policy order, absolute
};

struct ContactTrotParams {
  double dt = 0.02;
  double base_height = 0.52;       ///< base above the mean target height (sphere centres), m
  double swing_time = 0.2;         ///< s (0.3 s: the body tips further about the diagonal during a swing: ~30 % instead of ~100 % on the beam)
  double clearance = 0.08;         ///< apex above the higher end of a swing, m
  double position_gain = 2.0;      ///< 1/s: body speed per m of offset from the targets' centre
  double max_speed = 0.4;          ///< m/s
  double yaw_gain = 2.0;           ///< 1/s per rad of heading error to the targets' axis
  double max_yaw_rate = 0.5;       ///< rad/s
  double raibert_gain = 0.15;      ///< s: foothold shift per m/s of velocity error
  double max_correction = 0.02;    ///< cap of that shift, m (a larger one puts feet over stone edges: the planner keeps 0.05 m)
  double step_tolerance = 0.06;    ///< an unsatisfied foot farther than this from its target steps, m
  double max_reach = 0.32;         ///< horizontal cap of a foothold's distance from the default pose's foot place, in the gravity-aligned frame, m
  double min_stand_time = 0.04;    ///< double support between swings, s
  double land_speed = 0.3;         ///< descent after the swing until contact, m/s
  double max_land_depth = 0.1;     ///< m
  double velocity_gain = 2.0;      ///< stance drive: reference = desired + this x error (1: ~15 % instead of ~80 % on rough)
  double velocity_integral = 1.0;  ///< 1/s
  double max_integral = 0.1;       ///< m/s (larger: the integral winds up on the lateral error of the diagonal stances, which the stance feet cannot act on)
  double drive_time = 0.04;
  double pose_gain = 1.5;
  double max_translation = 0.05;
  double max_rotation = 0.1;
  double max_pitch = 0.35;         ///< rad
  double max_pitch_up = -1.0;      ///< rad, the nose-up cap (negative, or absent from a policy file: max_pitch)
  double feedforward_stiffness = 80;
  double settle_time = 0.4;        ///< s
  double shift_gain = 12.0;        ///< 1/s: double-support body speed per m of capture-point offset from the next support line
  double max_shift_speed = 0.5;    ///< m/s (a slow shift leaves the body standing on the diagonal longer, drifting sideways)
  double capture_tolerance = 0.006;///< lift off when the capture point is this close to the support line, m
  double shift_timeout = 1.0;      ///< lift off anyway after this long in double support, s
  double aim_gain = 0.3;           ///< share of each fore-aft landing miss added to the leg's aim offset
  double max_aim = 0.06;           ///< m
  double speed_filter = 0.6;       ///< s: time constant of the low-pass on the desired body velocity
  double target_filter = 0.5;      ///< s: low-pass on the body's height and pitch targets (0: off; without it a riser or a slope's first target kicks the body)
  double slip_guard = 0.4;         ///< friction coefficient the stance feet's implied forces are held to (0: off)
  double reach_down = 0.005;       ///< m per step a stance foot without contact is sent down (0: off)
  int reach_delay = 1;             ///< policy steps without contact before it is (2: slope_down 67 % instead of 84 % at 3 x 40)
  double long_step = 0.22;         ///< m: a swing longer than this (horizontally) gets extra time ...
  double long_step_speed = 0.9;    ///< ... (length - long_step) / this, m/s
  double max_swing_time = 0.5;     ///< s, the cap of a stretched swing
  double swing_outward = 0.0;      ///< m: a swing onto a foothold more than outward_rise above its lift-off bulges this far outwards (0: off)
  double outward_rise = 0.05;      ///< m
  double landing_damping = 0.05;   ///< s: the swing's last part and the landing lean back by this x the foot's velocity (0: off)
  double lift_reach = 0.2;         ///< m: a pair waits in double support while a goal lies farther than this fore-aft from its foot's place, legs plumb (0: off)
  double push_gain = 5.0;          ///< 1/s: horizontal stance force per kg and m/s of velocity error (0: off; rough 90 -> 98 % at 3 x 40)
  double max_push = 0.05;          ///< its cap, share of the weight (0.2: stepping stones 87 -> 70 %)
  // Reach placement (off by default; policies/contact_ref_stairs.yaml turns it on). Where the
  // targets' heights spread more than reach_spread and the usual placement (base_height above
  // their mean, pitched with their axis up to max_pitch) leaves a hip farther than reach_leg_max
  // from its target, the body is placed by reachPlacement instead (pitch up to reach_max_pitch, a
  // fore-aft shift up to reach_shift driven at reach_shift_gain), the learnt landing aim is not
  // applied, and every step-down swing finishes its travel by step_down_travel_end. The heading
  // then follows the feet that stand and the targets of those that swing.
  bool reach_placement = false;
  double reach_spread = 0.15;       ///< m, highest minus lowest target
  double reach_leg_max = 0.58;      ///< m, hip (HFE origin) to target
  double reach_max_pitch = 0.5;     ///< rad
  double reach_max_pitch_up = -1.0; ///< rad, the nose-up end of its range (negative, or absent: reach_max_pitch)
  double reach_shift = 0.15;        ///< m
  double reach_shift_gain = 2.0;    ///< 1/s: body speed per m of shift
  double reach_pitch_weight = 0.5;  ///< of (pitch - the targets' slope)^2 against the legs' squared length errors
  double reach_shift_weight = 0.02; ///< of shift^2
  double step_down_travel_end = 0.65;  ///< share of a step-down swing (more than 5 cm down) by which it has travelled
};

ContactTrotParams parseContactTrotParams(const ConfigNode& node, ContactTrotParams def = {});

class ContactTrotController {
 public:
  ContactTrotController(const QuadrupedKinematics& kin, ContactTrotParams params);
  void reset();
  VecX step(const ContactTrotInput& in);
  bool swinging(int leg) const { return legs_[leg].swing; }

 private:
  struct LegState {
    bool swing = false;
    bool landing = false;   ///< swing time is over, still searching for the ground
    double t = 0.0;
    Vec3 d0 = Vec3::Zero();
    double apex = 0.08;
    double depth = 0.0;
    int air = 0;       ///< consecutive policy steps in stance without contact
    double aim = 0.0;  ///< learnt fore-aft offset of the swing goal (the leg's systematic landing miss), m
    double duration = 0.2;  ///< this swing's time, s (swing_time, stretched for a long step)
  };
  const QuadrupedKinematics* kin_;
  ContactTrotParams p_;
  std::vector<LegState> legs_;
  std::vector<Vec3> nominal_B_;
  ReachQuery reach_;  ///< the reach placement's query: hips, leg lengths, ranges and weights set once; feet and pitch_ref per step
  int steps_ = 0;
  double stand_time_ = 0.0;
  Vec3 integral_ = Vec3::Zero();
  Vec2 v_filt_ = Vec2::Zero();
  double z_base_ = 0.0;       ///< base height by dead reckoning of the vertical velocity (only differences are used)
  double ground_filt_ = 0.0;  ///< filtered mean target height, same reference as z_base_
  double pitch_filt_ = 0.0;
  bool filt_init_ = false;
};

std::unique_ptr<Policy> makeContactTrotPolicy(const PolicySpec& spec, const robot::RobotConfig& robot);

}  // namespace gecco::policy::reference
