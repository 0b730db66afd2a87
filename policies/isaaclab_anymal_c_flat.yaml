# NVIDIA's IsaacLab-trained ANYmal C flat velocity policy (Isaac-Velocity-Flat-Anymal-C-v0, rsl_rl,
# 48 -> [128, 128, 128] ELU -> 12). The checkpoint is user-supplied data, not part of the project:
# it lives in the shared folder beside the checkout (../shared/checkpoints/isaaclab_anymal_c_flat/,
# Apache-2.0). ${GECCO_SHARED_DIR} is that folder unless the environment variable says otherwise;
# `gecco-bench policy ... --checkpoint FILE` replaces the path for one run.
name: isaaclab_anymal_c_flat
kind: onnx
checkpoint: ${GECCO_SHARED_DIR}/checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx
layout: layouts/isaaclab_velocity_flat_48.yaml
command: velocity
# IsaacLab's JointPositionAction: q_des = default pose + 0.5 * action, no clip.
action:
  scale: 0.5
  offset: default_pose
# IsaacLab's articulation (breadth-first) order; the URDF lists joints leg by leg. Mapped by name.
joint_order: [LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE,
              LF_KFE, LH_KFE, RF_KFE, RH_KFE]
# The policy was trained on IsaacLab's ANYdrive 3 LSTM actuator net; the public legged_gym ANYdrive
# LSTM, followed by IsaacLab's DC-motor torque-speed clip, is the faithful stand-in (see README,
# "The real policy walks" for the measured alternatives).
actuator:
  type: lstm
  network: ${GECCO_SHARED_DIR}/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx
  effort_limit: 80.0
  saturation_effort: 120.0
  velocity_limit: 7.5
  input_scale_pos: 2.0
  input_scale_vel: 0.25
  output_scale: 20.0
