# Physics sensitivity of the paper's verdicts (issue 35, docs/physics_variants.md): the paper's nine
# terrains, 3 seeds x 50 trials, the shipped reference controllers and both learned ANYmal C flat
# checkpoints, each trial run under seven physics variants on the same trial key (same terrain,
# start and plan). Reports give, per cell and variant, the outcome flips against `bullet`.
# 9 terrains x 4 policies x 7 variants x 150 = 37,800 trials.
# Needs ../shared (or GECCO_SHARED_DIR) for the learned checkpoints and the LSTM actuator network.
name: sensitivity
seed: 2026
seeds: 3
trials: 50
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
  isaaclab_anymal_c_flat: ../policies/isaaclab_anymal_c_flat.yaml   # IsaacLab (PhysX), LSTM actuator
  mjw_anymal_c_flat: ../policies/mjw_anymal_c_flat.yaml             # MuJoCo Warp, implicit PD
physics_reference: bullet
physics_variants:
  bullet: {engine: bullet}                     # the defaults every committed result ran with
  bullet_50it: {engine: bullet, solver_iterations: 50}
  # Contact stiffness x 0.3 (3e5 -> 9e4 N/m) at the same damping ratio: zeta = d / (2 sqrt(k m)),
  # so the damping scales with sqrt(0.3): 3e3 x 0.5477 = 1643 N s/m. Only the stiffness changes.
  bullet_soft: {engine: bullet, contact_stiffness: 9.0e4, contact_damping: 1643.17}
  bullet_mu06: {engine: bullet, friction_ground: 0.6}   # robot 0.8 x ground 0.6 = 0.48 combined
  bullet_noself: {engine: bullet, self_collision: false}
  mujoco: {engine: mujoco}                     # MuJoCo's own defaults: pyramidal cone, impratio 1
  mujoco_elliptic: {engine: mujoco, cone: elliptic, impratio: 100}   # MuJoCo Menagerie's quadruped setting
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
