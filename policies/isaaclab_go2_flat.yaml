# NVIDIA's IsaacLab-trained Unitree Go2 flat velocity policy (PhysX, rsl_rl, 48 -> [128, 128, 128]
# ELU -> 12), as published by Newton's team. The checkpoint is user-supplied data, not part of the
# project: it lives in the shared folder beside the checkout (../shared/checkpoints/isaaclab_go2_flat/,
# Apache-2.0). Everything below is what that checkpoint's README and go2.yaml state; where they are
# silent (the drive) it is IsaacLab's stock Go2. Nothing is tuned. Runs on robots/go2/robot.yaml.
name: isaaclab_go2_flat
kind: onnx
checkpoint: ${GECCO_SHARED_DIR}/checkpoints/isaaclab_go2_flat/physx_go2.onnx
# The 48 unscaled terms of IsaacLab's flat velocity task.
layout: layouts/isaaclab_velocity_flat_48.yaml
command: velocity
# go2.yaml action_scale: joint target = default pose + 0.25 * action, no clip.
action:
  scale: 0.25
  offset: default_pose
# go2.yaml physx_joint_names: IsaacLab's articulation order, joint type by type. Mapped by name.
joint_order: [FL_hip_joint, FR_hip_joint, RL_hip_joint, RR_hip_joint,
              FL_thigh_joint, FR_thigh_joint, RL_thigh_joint, RR_thigh_joint,
              FL_calf_joint, FR_calf_joint, RL_calf_joint, RR_calf_joint]
# The README does not state the training drive. IsaacLab's stock Go2 (UNITREE_GO2_CFG) is an explicit
# DC motor, stiffness 25, damping 0.5, effort and saturation 23.5 N m, velocity limit 30 rad/s, no
# friction or armature (docs/checkpoints.md has the alternatives measured).
actuator:
  type: dc_motor
  kp: 25.0
  kd: 0.5
  effort_limit: 23.5
  saturation_effort: 23.5
  velocity_limit: 30.0
