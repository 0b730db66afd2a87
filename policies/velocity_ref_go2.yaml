# velocity_ref (policies/velocity_ref.yaml) on the Unitree Go2 (robots/go2/robot.yaml): the same
# blind trot and parameters, only what a robot must say changed, nothing tuned for the Go2. Its body
# height is robot.yaml's (nominal_base_height - the feet's radius), its legs' kinematics the URDF's,
# its other sizes (step cap, clearance, ...) the design's (ANYmal C's) times the leg length ratio 0.6955
# (legScale: this robot's leg over ANYmal C's, docs/reference_controllers.md); times, speeds and
# gains are the design's.
name: velocity_ref_go2
kind: velocity_ref
layout: layouts/isaaclab_velocity_flat_48.yaml
command: velocity
action:
  scale: 0.5
  offset: default_pose
# robot.yaml's order (IsaacLab's, joint type by type). Mapped by name.
joint_order: [FL_hip_joint, FR_hip_joint, RL_hip_joint, RR_hip_joint,
              FL_thigh_joint, FR_thigh_joint, RL_thigh_joint, RR_thigh_joint,
              FL_calf_joint, FR_calf_joint, RL_calf_joint, RR_calf_joint]
# No actuator block: robot.yaml's, IsaacLab's stock Go2 drive (DC motor 25 / 0.5, 23.5 N m). The
# ANYmal file's PD 150 / 4 is ANYmal's; choosing gains for the Go2 would be tuning.
params:
  swing_time: 0.25   # s, as policies/velocity_ref.yaml
