# The ANYmal C flat velocity policy NVIDIA's Newton team trained in MuJoCo Warp (48 -> [128, 128, 128]
# ELU -> 12, the IsaacLab flat observation). User-supplied data, not part of the project: it lives in
# the shared folder beside the checkout (../shared/checkpoints/mjw_anymal_c_flat/, Apache-2.0).
# Everything below is what that checkpoint's README states about its training; nothing is tuned.
name: mjw_anymal_c_flat
kind: onnx
checkpoint: ${GECCO_SHARED_DIR}/checkpoints/mjw_anymal_c_flat/mjw_anymal.onnx
layout: layouts/isaaclab_velocity_flat_48.yaml
command: velocity
# joint target = default + 0.5 * action (the defaults are robot.yaml's, which the README's equal).
action:
  scale: 0.5
  offset: default_pose
# Leg by leg, not IsaacLab's breadth-first order. Mapped by name.
joint_order: [LF_HAA, LF_HFE, LF_KFE, LH_HAA, LH_HFE, LH_KFE,
              RF_HAA, RF_HFE, RF_KFE, RH_HAA, RH_HFE, RH_KFE]
# A joint-space PD drive of 300 N m/rad and 10 N m s/rad that the simulator integrates (MuJoCo position
# actuators), on joints with 0.06 kg m^2 of armature. The README gives no torque limit; 80 N m is
# ANYdrive's (robot.yaml), which a 300 N m/rad drive reaches only 0.27 rad from its target.
actuator:
  type: implicit_pd
  kp: 300.0
  kd: 10.0
  effort_limit: 80.0
joint_dynamics:
  armature: 0.06
