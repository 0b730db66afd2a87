# The GeCCo paper's nine terrains (bench/paper.yaml) scaled to the Unitree Go2 by one rule
# (docs/go2.md): every length of a terrain's feature, of the planner's gait and of the start jitter
# times the leg length ratio k = 0.6955 (Go2 / ANYmal C, thigh + shank from the two URDFs), rounded
# to the mm; angles, the course (5 m goal, platforms), the speed and the times are the paper's.
# terrains/go2/ holds the scaled features; the slopes (15 deg) and flat ground are the shipped ones.
# The terrain names are the paper's, so the two robots' tables line up row by row.
#
# Policies: the two published Go2 checkpoints, each through the policy file that states what it
# was trained with (../shared/checkpoints; they fall short of the flat acceptance: docs/checkpoints.md),
# and the reference controllers through Go2 policy files with no per-robot tuning (robot.yaml's
# actuator; their sizes ANYmal's times the same leg length ratio, computed from the URDF, and their
# times and gains ANYmal's; docs/go2.md says what they can and cannot do here).
# 3 seeds x 500 trials, as the paper. Needs ../shared (or GECCO_SHARED_DIR) for the checkpoints.
name: go2_paper
seed: 2026
seeds: 3
trials: 500
robot: ../robots/go2/robot.yaml
terrains:
  - flat
  - slope_up
  - slope_down
  - {name: rough, spec: ../terrains/go2/rough.yaml}
  - {name: stairs_up, spec: ../terrains/go2/stairs_up.yaml}
  - {name: stairs_down, spec: ../terrains/go2/stairs_down.yaml}
  - {name: stepping_stones_easy, spec: ../terrains/go2/stepping_stones_easy.yaml}
  - {name: stepping_stones, spec: ../terrains/go2/stepping_stones.yaml}
  - {name: narrow_beam, spec: ../terrains/go2/narrow_beam.yaml}
policies:
  contact_ref: ../policies/contact_ref_go2.yaml     # contact-conditioned, in GeCCo's place
  velocity_ref: ../policies/velocity_ref_go2.yaml   # blind velocity tracking
  isaaclab_go2_flat: ../policies/isaaclab_go2_flat.yaml
  mjw_go2_flat: ../policies/mjw_go2_flat.yaml
# The paper's trot, contacts held 2 policy steps. Step lengths (0.104-0.139 m) and the stance
# (0.139 m wide, 0.4486 m long, base 0.319 m over the footholds, targets 0.022 m up) are the Go2's
# robot.yaml values; the edge margin and the target radius are the planner's 0.05 m and 0.1 m x k.
planner:
  gait: trot
  duration: 2
  initial_duration: 10
  edge_margin: 0.035
  radius: 0.070
velocity_command:
  speed: 0.5          # m/s along the course, as in bench/paper.yaml
success_distance: 5.0
time_limit: 60.0
stall_time: 8.0
start_xy_jitter: 0.035   # the paper suite's 0.05 m x k
start_yaw_jitter: 0.05
batch_size: 16
