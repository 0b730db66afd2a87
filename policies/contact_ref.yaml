# contact-ref: the project's model-based contact-plan follower (kind contact_trot,
# src/policy/reference/contact_trot.cpp), shipped in the place of a GeCCo checkpoint so that the
# suites run out of the box. A reference controller, not a reproduction of GeCCo's network: it
# reads only the 77 values of GeCCo's actor observation and answers through the same action map a
# GeCCo checkpoint would use. Feet whose targets are unsatisfied step onto them a diagonal pair at
# a time (a pronk's four feet or a crawl's one foot included), lift-off waits for the body's
# capture point to reach the line of the feet that stay, and the body is carried towards the
# targets' centre. Best on trot plans (the suites' planner: {gait: trot, duration: 2}).
name: contact_ref
kind: contact_trot
layout: layouts/gecco_actor_77.yaml
command: contact_plan
# q_des = default pose + 0.5 * action, IsaacLab's JointPositionAction (what a GeCCo checkpoint uses).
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
# The controller's defaults (include/gecco/policy/reference/contact_trot.hpp), spelled out: the
# measured choices (README, "Reference controllers").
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
  landing_damping: 0.05
  lift_reach: 0.2
  push_gain: 5.0
  max_push: 0.05
