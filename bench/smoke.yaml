# The paper suite's shape, small enough for CI: every terrain, 3 seeds x 8 trials.
# CI gates this run against results/smoke/summary.json (gecco-bench compare).
name: smoke
seed: 2026
seeds: 3
trials: 8
robot: ../robots/anymal_c/robot.yaml
terrains:
  - flat
  - slope_up
  - slope_down
  - rough
  - stairs_up
  - stairs_down
  - stepping_stones_easy
  - stepping_stones
  - narrow_beam
policies:
  contact_ref: ../policies/contact_ref.yaml
  velocity_ref: ../policies/velocity_ref.yaml
success_distance: 5.0
time_limit: 40.0
stall_time: 8.0
start_xy_jitter: 0.05
start_yaw_jitter: 0.05
batch_size: 8
