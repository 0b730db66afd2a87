# contact-crawl: the single-step (crawl) contact-plan tracker (src/policy/reference/contact_ref.cpp):
# one foot at a time with the body shifted over the support triangle. EXPERIMENTAL: on the
# planner's 0.2 m stance it tips sideways in the first stages and does not walk (README,
# "Reference controllers"); the shipped contact reference is policies/contact_ref.yaml, which
# follows crawl plans too. It reads only the 77 values of GeCCo's actor observation.
name: contact_crawl
kind: contact_crawl
layout: layouts/gecco_actor_77.yaml
command: contact_plan
# q_des = default pose + 0.5 * action, IsaacLab's JointPositionAction (what a GeCCo checkpoint uses).
action:
  scale: 0.5
  offset: default_pose
joint_order: [LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE,
              LF_KFE, LH_KFE, RF_KFE, RH_KFE]
# A stiffer PD than robot.yaml's 80/2 tracks the swing trajectories more closely; the feedforward
# divides its torques by this kp.
actuator:
  type: pd
  kp: 150.0
  kd: 4.0
  effort_limit: 80.0
params:
  swing_time: 0.45
  pair_swing_time: 0.35
  clearance: 0.09
