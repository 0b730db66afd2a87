# The paper suite's shape, small enough for CI: every terrain, 3 seeds x 16 trials (48 per cell: the gate
# flags a cell losing 6 of 48 trials, 12.5 points; see docs/ci.md for what that can and cannot detect).
# CI gates this run against results/smoke/summary.json (gecco-bench compare).
name: smoke
seed: 2026
seeds: 3
trials: 16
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
  velocity_ref: ../policies/velocity_ref.yaml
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
time_limit: 60.0
stall_time: 8.0
start_xy_jitter: 0.05
start_yaw_jitter: 0.05
batch_size: 8
