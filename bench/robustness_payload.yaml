# The robustness study's a payload on the base (kg). The level search (`gecco-bench robustness`,
# docs/robustness.md)
# finds, per policy and terrain, the hardest level whose success pooled over seeds is >= 80 %.
# One suite per axis, each the same but for its perturbation and search (scripts/robustness runs
# them all, and contact_ref on stepping_stones_easy with --terrain/--only); nominal otherwise.
# Size: 3 seeds x 20 trials per level, 7 levels (so every search visits exactly 3 of them).
name: robustness_payload
seed: 37
seeds: 3
trials: 20
robot: ../robots/anymal_c/robot.yaml
terrains:
  - flat
  - rough
policies:
  contact_ref: ../policies/contact_ref.yaml
  velocity_ref: ../policies/velocity_ref.yaml
  isaaclab_anymal_c_flat: ../policies/isaaclab_anymal_c_flat.yaml   # learned (IsaacLab, PhysX); ../shared
  mjw_anymal_c_flat: ../policies/mjw_anymal_c_flat.yaml             # learned (MuJoCo Warp); ../shared
planner:                # the paper suite's
  gait: trot
  step_length_min: 0.15
  step_length_max: 0.20
  stance_width: 0.2
  duration: 2
  initial_duration: 10
velocity_command:
  speed: 0.5
success_distance: 3.0   # m; contact_ref walks 0.19 m/s, so 3 m take it about 16 s
time_limit: 25.0
stall_time: 8.0
batch_size: 8
perturbations:
  payload: {mass: {levels: [0, 5, 10, 15, 20, 30, 40]}}   # kg on the base origin (ANYmal C: about 50 kg)
search:
  axis: payload
  threshold: 0.8
