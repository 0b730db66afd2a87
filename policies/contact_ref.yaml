# contact-ref: the project's model-based contact-plan follower (kind contact_ref,
# src/policy/reference/contact_ref.cpp), shipped in the place of a GeCCo checkpoint so that the
# suites run out of the box. A reference controller, not a reproduction of GeCCo's network: it
# reads only the 77 values of GeCCo's actor observation and answers through the same action map a
# GeCCo checkpoint would use. Feet whose targets are unsatisfied step onto them a diagonal pair at
# a time (a pronk's four feet or a crawl's one foot included), lift-off waits for the body's
# capture point to reach the line of the feet that stay, and the body is carried towards the
# targets' centre. Best on trot plans (the suites' planner: {gait: trot, duration: 2}).
name: contact_ref
kind: contact_ref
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
# No params: the controller's choices are constants (include/gecco/policy/reference/contact_ref.hpp,
# their measurements in docs/reference_controllers_record.md); the keys a file may set are its
# parameter table (contactRefParamTable: capture_tolerance, shift_timeout, max_pitch_up, push_gain,
# max_push).
