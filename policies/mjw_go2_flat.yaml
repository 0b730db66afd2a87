# The Unitree Go2 flat velocity policy NVIDIA's Newton team trained in MuJoCo Warp (48 -> [128, 128,
# 128] ELU -> 12, the IsaacLab flat observation). User-supplied data, not part of the project: it
# lives in the shared folder beside the checkout (../shared/checkpoints/mjw_go2_flat/, Apache-2.0).
# Everything below is what that checkpoint's README and go2.yaml state about its training; nothing is
# tuned. Runs on robots/go2/robot.yaml.
name: mjw_go2_flat
kind: onnx
checkpoint: ${GECCO_SHARED_DIR}/checkpoints/mjw_go2_flat/mjw_go2.onnx
layout: layouts/isaaclab_velocity_flat_48.yaml
command: velocity
# go2.yaml action_scale: joint target = default + 0.25 * action (go2.yaml's mjw_joint_pos equals
# robot.yaml's default pose).
action:
  scale: 0.25
  offset: default_pose
# go2.yaml mjw_joint_names: leg by leg, not IsaacLab's order. Mapped by name.
joint_order: [FL_hip_joint, FL_thigh_joint, FL_calf_joint, FR_hip_joint, FR_thigh_joint, FR_calf_joint,
              RL_hip_joint, RL_thigh_joint, RL_calf_joint, RR_hip_joint, RR_thigh_joint, RR_calf_joint]
# go2.yaml mjw_joint_stiffness / damping / armature: a joint-space PD drive of 50 N m/rad and
# 1 N m s/rad that the simulator solves (MuJoCo position actuators), on joints with 0.1 kg m^2 of
# armature. The source gives no torque limit; 23.7 N m, the URDF's hip and thigh limit, on every
# joint, as this file has said since it was written. A per-joint limit could now state the URDF's
# 45.43 N m at the calves ({'*_hip_joint': 23.7, '*_thigh_joint': 23.7, '*_calf_joint': 45.43}), but
# the source does not say the training used it; docs/checkpoints.md has the walk with both.
actuator:
  type: implicit_pd
  kp: 50.0
  kd: 1.0
  effort_limit: 23.7
joint_dynamics:
  armature: 0.1
