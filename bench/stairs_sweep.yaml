# How success falls with the riser height: the paper's 0.25 m tread with 0.05, 0.10, 0.15 and
# 0.20 m risers, up and down, for the shipped policies, under the paper suite's planner and
# terminations (bench/paper.yaml). Only the 0.20 m flights are the paper's terrains; the lower ones
# show where a controller stops climbing, which a 0 % on the paper's stairs alone does not.
name: stairs_sweep
seed: 2026
seeds: 3
trials: 50
robot: ../robots/anymal_c/robot.yaml
terrains:
  - stairs_up_05
  - stairs_up_10
  - stairs_up_15
  - stairs_up
  - stairs_down_05
  - stairs_down_10
  - stairs_down_15
  - stairs_down
policies:
  contact_ref: ../policies/contact_ref.yaml
  velocity_ref: ../policies/velocity_ref.yaml
planner:
  gait: trot
  step_length_min: 0.15
  step_length_max: 0.20
  stance_width: 0.2
  duration: 2
  initial_duration: 10
velocity_command:
  speed: 0.5
success_distance: 5.0
time_limit: 60.0
stall_time: 8.0
start_xy_jitter: 0.05
start_yaw_jitter: 0.05
batch_size: 16
