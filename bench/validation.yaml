# The learned checkpoints in ../shared on the terrains a blind flat-ground policy can be asked to walk:
# NVIDIA's IsaacLab-trained (PhysX, ANYdrive LSTM actuator) and MuJoCo-Warp-trained (implicit PD
# 300 / 10, armature 0.06) ANYmal C flat velocity policies, each through the policy file that states
# what it was trained with. 3 seeds x 50 trials, the paper suite's velocity command and terminations.
# Needs ../shared (or GECCO_SHARED_DIR) for the checkpoints and the LSTM actuator network.
name: validation
seed: 2026
seeds: 3
trials: 50
robot: ../robots/anymal_c/robot.yaml
terrains:
  - flat
  - slope_up
  - slope_down
  - rough
  - stepping_stones_easy
policies:
  isaaclab_anymal_c_flat: ../policies/isaaclab_anymal_c_flat.yaml
  mjw_anymal_c_flat: ../policies/mjw_anymal_c_flat.yaml
velocity_command:
  speed: 0.5          # m/s along the course, as in bench/paper.yaml
success_distance: 5.0
time_limit: 60.0
stall_time: 8.0
start_xy_jitter: 0.05
start_yaw_jitter: 0.05
batch_size: 16
