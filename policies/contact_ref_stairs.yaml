# contact-ref with the reach placement (experimental, not the suites' default): contact_ref's
# controller (policies/contact_ref.yaml; its parameters but for those below) where the targets'
# heights spread more than 0.15 m and the usual body placement leaves a leg out of reach, places
# the body for the legs' reach instead (pitch up to 0.7 rad nose up and 0.5 rad nose down, height,
# a fore-aft shift), leaves out the learnt landing aim and lets step-down swings finish their
# travel before they descend. The usual placement may pitch 0.7 rad nose up (0.35 nose down, as
# contact_ref), swings onto a higher foothold bulge 0.1 m outwards (the abduction joints otherwise
# sat at their limit on the higher flights), and a pair lifts off after 0.5 s of double support at
# the latest. It climbs the 0.10 and 0.15 m flights of bench/stairs_sweep.yaml, which contact_ref
# does not; it fails on the paper's 0.20 m flights and on the way down from 0.15 m. It is not the
# default because it costs the paper suite elsewhere (README, "The riser sweep").
name: contact_ref_stairs
kind: contact_trot
layout: layouts/gecco_actor_77.yaml
command: contact_plan
action:
  scale: 0.5
  offset: default_pose
joint_order: [LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE,
              LF_KFE, LH_KFE, RF_KFE, RH_KFE]
actuator:
  type: pd
  kp: 150.0
  kd: 4.0
  effort_limit: 80.0
params:
  swing_time: 0.2
  clearance: 0.08
  max_correction: 0.02
  aim_gain: 0.3
  max_aim: 0.06
  velocity_gain: 2.0
  shift_gain: 12.0
  max_shift_speed: 0.5
  capture_tolerance: 0.006
  target_filter: 0.5
  slip_guard: 0.4
  reach_down: 0.005
  reach_delay: 1
  long_step: 0.22
  long_step_speed: 0.9
  max_swing_time: 0.5
  max_pitch_up: 0.7
  shift_timeout: 0.5
  swing_outward: 0.1
  landing_damping: 0.05
  lift_reach: 0.2
  push_gain: 3.0
  max_push: 0.2
  reach_placement: true
  reach_spread: 0.15
  reach_leg_max: 0.58
  reach_max_pitch: 0.5
  reach_max_pitch_up: 0.7
  reach_shift: 0.15
  reach_shift_gain: 2.0
  reach_pitch_weight: 0.5
  reach_shift_weight: 0.02
  step_down_travel_end: 0.65
