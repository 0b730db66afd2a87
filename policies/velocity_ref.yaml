# velocity-ref: the project's blind trot (src/policy/reference/velocity_ref.cpp), shipped in the place
# of the paper's velocity-tracking baselines. A reference controller, not a reproduction of those
# networks: it reads the 48 values of IsaacLab's flat velocity observation (no terrain, no foot
# contacts) and answers through IsaacLab's action map.
name: velocity_ref
kind: velocity_ref
layout: layouts/isaaclab_velocity_flat_48.yaml
command: velocity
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
  swing_time: 0.25   # s (the kind's default 0.3; its other choices are constants, velocity_ref.hpp)
