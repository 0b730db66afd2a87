# The GeCCo paper's evaluation: 3 seeds x 500 trials on every terrain, for the shipped policies.
# Success = 5 m of progress along the course without a termination (the GeCCo paper's
# benchmark, as ../shared/reference/benchmark_spec.md beside the checkout states it).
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
  contact_ref: ../policies/contact_ref.yaml     # contact-conditioned, in GeCCo's place
  velocity_ref: ../policies/velocity_ref.yaml   # blind velocity tracking (stands in for the baselines)
# The fixed evaluation planner (the same for every trial): the paper's step length [0.15, 0.20] m
# and stance width 0.2 m, laid out as a trot, contacts held 2 policy steps. (contact_ref follows
# single-step plans too, but a crawl needs four stages per cycle: most trials hit the time limit.)
planner:
  gait: trot
  step_length_min: 0.15
  step_length_max: 0.20
  stance_width: 0.2
  duration: 2
  initial_duration: 10
velocity_command:
  speed: 0.5          # m/s along the course (IsaacLab heading control keeps the robot on it)
success_distance: 5.0
time_limit: 60.0      # s; a policy that needs longer than this for 5 m fails with time_limit
stall_time: 8.0       # s without contact-stage progress (the paper's termination)
start_xy_jitter: 0.05
start_yaw_jitter: 0.05
batch_size: 16
