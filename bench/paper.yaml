# The GeCCo paper's evaluation: 3 seeds x 500 trials on every terrain, for the shipped policies.
# Success = 5 m of progress along the course without a termination (benchmark_spec.md).
name: paper
seed: 2026
seeds: 3
trials: 500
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
  contact_ref: ../policies/contact_ref.yaml     # contact-conditioned (stands in for GeCCo)
  velocity_ref: ../policies/velocity_ref.yaml   # blind velocity tracking (stands in for the baselines)
success_distance: 5.0
time_limit: 40.0      # s; a policy that needs longer than this for 5 m fails with time_limit
stall_time: 8.0       # s without contact-stage progress (the paper's termination)
start_xy_jitter: 0.05
start_yaw_jitter: 0.05
batch_size: 16
