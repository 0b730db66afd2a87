#pragma once
// contact_ref (policy kind "contact_ref", policies/contact_ref.yaml): the shipped contact-plan
// follower, velocity_ref's trot steered by the plan. Reads only GeCCo's 77-value actor observation
// (gecco_actor_77.yaml) and returns joint position targets (robot policy order). Per policy step:
//   sense      feet by forward kinematics in B and H, the targets (foot_B + error_B: exact, since
//              the tracker measures the error against the world-fixed target);
//   planBody   the body velocity towards the targets' centre, the heading along their hind-to-fore
//              axis, the height and pitch from their mean height and slope;
//   filterBody low-pass of the height/pitch targets and of the speed (targets jump at each stage);
//   gait       a diagonal pair holding unsatisfied targets lifts off once the capture point lies on
//              the other pair's line and its goals lie within lift reach;
//   swing      each swinging foot onto its target (Raibert-corrected, reach-capped, landing aim),
//              leaning back against its own velocity late in the swing and while landing;
//   stance     the stance drive carries the body; a stance foot without contact reaches down;
//   joints     IK + feedforward with a horizontal push for the velocity error, and each held
//              foot's implied force kept inside a friction cone.
// The measurements behind each choice: docs/reference_controllers_record.md.
#include <memory>
#include <vector>

#include "gecco/policy/reference/trot_core.hpp"

namespace gecco::policy::reference {

/// What a policy file may change (params: of the policy file, read through contactRefParamTable).
/// The sizes (unit m) are the design robot's (ANYmal C, kDesignLegLength); a robot gets them times
/// legScale unless its policy file gives them, in its own metres. The values and the reasons for
/// them: docs/reference_controllers_record.md.
struct ContactRefParams {
  double base_height = 0.52;        ///< m, base above the targets' mean (robot.yaml's nominal height less the foot radius)
  double feedforward_stiffness = 0; ///< N m/rad, the actuator's kp the feedforward is divided by (0: no feedforward)
  double capture_tolerance = 0.006; ///< m: lift off when the capture point is this close to the support line
  double shift_timeout = 1.0;       ///< s: lift off anyway after this long in double support
  double max_pitch_up = 0.35;       ///< rad, nose-up cap of the body pitch (nose down: max_pitch)
  double push_gain = 5.0;           ///< 1/s: horizontal stance force per kg and m/s of velocity error
  double max_push = 0.05;           ///< the push's cap, share of the weight
  double swing_time = 0.2;          ///< s (0.3 tips the body about the diagonal)
  double clearance = 0.08;          ///< m, apex above the higher end of a swing
  double position_gain = 2.0;       ///< 1/s, body speed per m of offset from the targets' centre
  double max_speed = 0.4;           ///< m/s
  double yaw_gain = 2.0;            ///< 1/s per rad of heading error to the targets' axis
  double max_yaw_rate = 0.5;        ///< rad/s
  double raibert_gain = 0.15;       ///< s, foothold shift per m/s of velocity error
  double max_correction = 0.02;     ///< m (more puts feet over stone edges; the planner keeps 0.05)
  double step_tolerance = 0.06;     ///< m, an unsatisfied foot farther than this from its target steps
  double max_reach = 0.32;          ///< m, foothold cap from the default place under the pitched body
  double min_stand_time = 0.04;     ///< s of double support between swings
  double land_speed = 0.3;          ///< m/s, descent after the swing until contact
  double max_land_depth = 0.1;      ///< m
  double velocity_gain = 2.0;       ///< stance drive: reference = desired + this x error
  double velocity_integral = 1.0;   ///< 1/s
  double max_integral = 0.1;        ///< m/s (more winds up on the diagonal stances' lateral error)
  double max_pitch = 0.35;          ///< rad, nose-down cap of the body pitch
  double settle_time = 0.4;         ///< s, all feet held after a reset
  double shift_gain = 12.0;         ///< 1/s, double-support speed per m of capture-point offset
  double max_shift_speed = 0.5;     ///< m/s
  double aim_gain = 0.3;            ///< share of each fore-aft landing miss added to the aim
  double max_aim = 0.06;            ///< m
  double speed_filter = 0.6;        ///< s, low-pass on the desired body velocity
  double target_filter = 0.5;       ///< s, low-pass on the body's height and pitch targets
  double slip_guard = 0.4;          ///< friction coefficient the held feet's forces are kept to
  double reach_down = 0.005;        ///< m per step a stance foot without contact is sent down
  double long_step = 0.22;          ///< m, a longer swing (horizontally) gets extra time ...
  double long_step_speed = 0.9;     ///< ... (length - long_step) / this, m/s
  double max_swing_time = 0.5;      ///< s, the cap of a stretched swing
  double landing_damping = 0.05;    ///< s, the swing's end and landing lean back by this x the foot's velocity
  double lift_reach = 0.2;          ///< m, a pair waits while a goal lies farther fore-aft from its plumb place
  double touchdown_share = 0.7;     ///< a contact after this share of the swing ends it
  double drive_max_translation = 0.05;  ///< m per step, the stance drive's cap
  // contact_ref_stairs only.
  double stairs_spread = 0.15;          ///< m, highest minus lowest target
  double stairs_leg_max = 0.58;         ///< m, hip (HFE origin) to target
  double stairs_placement_gain = 2.0;   ///< 1/s, body speed per m of the placement's shift
  double stairs_step_down_travel_end = 0.65;  ///< share of a step-down swing (> stairs_step_down) by which it has travelled
  double stairs_step_down = 0.05;       ///< m
  double stairs_outward = 0.1;          ///< m, bulge of a swing onto a foothold more than stairs_outward_rise up
  double stairs_outward_rise = 0.05;    ///< m
  double stairs_max_pitch = 0.5;        ///< rad, the placement's nose-down search range
  double stairs_max_pitch_up = 0.7;     ///< rad, its nose-up range
  double stairs_max_shift = 0.15;       ///< m, its fore-aft range
  double stairs_pitch_weight = 0.5;     ///< m^2/rad^2, its pitch cost (scaled by legScale squared)
  double stairs_shift_weight = 0.02;    ///< its shift cost, m^2/m^2
};
const std::vector<Param<ContactRefParams>>& contactRefParamTable();

class ContactRefController : protected TrotCore {
 public:
  static constexpr int kReachDelay = 1;  ///< policy steps without contact before a stance foot reaches down

  ContactRefController(const QuadrupedKinematics& kin, ContactRefParams params, ControlTiming timing);
  virtual ~ContactRefController() = default;
  ContactRefController(const ContactRefController&) = default;
  void reset();
  /// Joint position targets (robot policy order) for this step.
  VecX step(const ReferenceInput& in);
  bool swinging(int leg) const { return legs_[leg].swing; }
  const ContactRefParams& params() const { return p_; }

  struct LegState {
    bool swing = false;
    bool landing = false;   ///< swing time is over, still searching for the ground
    double t = 0.0;         ///< s into the swing
    Vec3 d0 = Vec3::Zero(); ///< lift-off minus aimed goal, H
    double apex = 0.08;     ///< m; < 0: set at the swing's first step
    double depth = 0.0;     ///< m searched below the goal while landing
    int air = 0;            ///< consecutive policy steps in stance without contact
    double aim = 0.0;       ///< learnt fore-aft offset of the swing goal, m
    double duration = 0.2;  ///< this swing's time, s
  };
  /// What the plan asks of the body (H frame).
  struct BodyGoal {
    Vec3 centre = Vec3::Zero();  ///< mean target, m
    Vec2 v = Vec2::Zero();       ///< desired horizontal velocity, m/s
    double w = 0.0;              ///< desired yaw rate, rad/s
    double pitch = 0.0;          ///< rad, nose down positive
    bool has_axis = false;       ///< fore and hind targets exist (heading and pitch are defined)
    bool apply_aim = true;       ///< the learnt landing aim applies
  };
  /// The body's filtered height and pitch targets and its planned speed.
  struct BodyPose {
    double ground = 0.0;         ///< m, H, relative to the base
    double pitch = 0.0;          ///< rad
    Vec2 v_plan = Vec2::Zero();  ///< m/s
  };

  // The stages of step(), in order; each reads and changes only what it names.
  /// Targets (foot + error) in H.
  std::vector<Vec3> targets(const ReferenceInput& in, const Sensed& s) const;
  /// The body's goal from the targets (pure); the stairs variant adds its placement.
  virtual BodyGoal planBody(const Sensed& s, const std::vector<Vec3>& target) const;
  /// Low-passes the goal's height and pitch (in a frame dead-reckoned from the vertical velocity)
  /// and its velocity.
  BodyPose filterBody(const Sensed& s, const BodyGoal& goal);
  /// Lift-off: counts double support, starts a pair's swings; returns the body velocity to drive.
  Vec2 gait(const ReferenceInput& in, const Sensed& s, const std::vector<Vec3>& target, const Vec2& v_plan,
            bool settling);
  /// Swinging feet's commands (B) and stance flags (false for a foot in the air).
  void swing(const ReferenceInput& in, const Sensed& s, const std::vector<Vec3>& target, const Vec2& v_des,
             const BodyGoal& goal, std::vector<Vec3>* cmd, std::vector<bool>* stance);
  /// A stance foot without contact for kReachDelay steps is sent reach_down below where it is.
  void reachDown(const ReferenceInput& in, const Sensed& s, const std::vector<bool>& stance, bool settling,
                 std::vector<Vec3>* cmd);
  /// Horizontal stance force (N, H) for the velocity error, capped at max_push of the weight.
  Vec2 push(const Vec2& e_v) const;
  /// Swing profile of leg `leg`'s current swing; the stairs variant shapes it.
  virtual SwingProfile swingProfile(int leg, const LegState& L) const;

  const LegState& leg(int i) const { return legs_[i]; }
  using TrotCore::sense;
  using TrotCore::nominalFeet;

 protected:
  ContactRefParams p_;
  std::vector<LegState> legs_;
  Vec2 nominal_xy_ = Vec2::Zero();  ///< mean of the default feet, B
  double stand_time_ = 0.0;
  Vec2 v_filt_ = Vec2::Zero();
  double z_base_ = 0.0;       ///< base height by dead reckoning of the vertical velocity (only differences are used)
  double ground_filt_ = 0.0;  ///< filtered mean target height, same reference as z_base_
  double pitch_filt_ = 0.0;
  bool filt_init_ = false;
};

/// contact_ref_stairs (kind "contact_ref_stairs", policies/contact_ref_stairs.yaml): contact_ref
/// that, where the targets' heights spread more than stairs_spread and the usual placement leaves a
/// hip farther than stairs_leg_max from its target, places the body by reachPlacement (and then leaves out the
/// learnt aim and heads by where the feet stand); step-down swings travel before they descend and
/// step-up swings bulge outwards (the abduction joints otherwise sat at their limit).
class ContactRefStairsController final : public ContactRefController {
 public:
  ContactRefStairsController(const QuadrupedKinematics& kin, ContactRefParams params, ControlTiming timing);
  BodyGoal planBody(const Sensed& s, const std::vector<Vec3>& target) const override;
  SwingProfile swingProfile(int leg, const LegState& L) const override;

 private:
  ReachQuery reach_;  ///< hips, leg lengths, ranges and weights set once; feet and pitch_ref per step
};

}  // namespace gecco::policy::reference
