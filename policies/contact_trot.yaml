# contact-trot: a second model-based contact-plan follower (src/policy/reference/contact_trot.cpp):
# velocity-ref's trot steered by the plan (body velocity towards the targets' centre, swing feet
# onto their targets). A reference controller, not a reproduction of GeCCo's network: it reads
# only the 77 values of GeCCo's actor observation and answers through the same action map a GeCCo
# checkpoint would use. It walks plans made with the trot gait; in a suite set
#   planner: {gait: trot, duration: 2, initial_duration: 10}
name: contact_trot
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
params:
  swing_time: 0.3
  clearance: 0.08
