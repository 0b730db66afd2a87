# The two published Unitree Go2 checkpoints (NVIDIA's IsaacLab PhysX and MuJoCo Warp flat velocity
# policies, ../shared/checkpoints) on the terrains a blind flat-ground policy can be asked to walk, as
# bench/validation.yaml asks of the ANYmal C ones: flat, both 15 deg slopes, and the rough ground and
# easy stepping stones scaled to the Go2 (k = 0.6955, docs/go2.md). Each checkpoint through the policy
# file that states what it was trained with; neither passes the flat acceptance yet
# (docs/checkpoints.md). 3 seeds x 50 trials, the paper suite's velocity command and terminations.
# Needs ../shared (or GECCO_SHARED_DIR) for the checkpoints.
name: go2_validation
seed: 2026
seeds: 3
trials: 50
robot: ../robots/go2/robot.yaml
terrains:
  - flat
  - slope_up
  - slope_down
  - {name: rough, spec: ../terrains/go2/rough.yaml}
  - {name: stepping_stones_easy, spec: ../terrains/go2/stepping_stones_easy.yaml}
policies:
  isaaclab_go2_flat: ../policies/isaaclab_go2_flat.yaml
  mjw_go2_flat: ../policies/mjw_go2_flat.yaml
velocity_command:
  speed: 0.5          # m/s along the course, as in bench/paper.yaml
success_distance: 5.0
time_limit: 60.0
stall_time: 8.0
start_xy_jitter: 0.035   # bench/validation.yaml's 0.05 m x k (docs/go2.md)
start_yaw_jitter: 0.05
batch_size: 16
