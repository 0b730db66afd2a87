# Every perturbation axis once (docs/robustness.md), small enough for a test: flat ground, the two
# reference controllers, 2 trials x 2 friction levels each (8 trials of at most 20 s). Ground friction
# is given as levels, so each level is a cell of its own ("flat @ friction_ground=0.4"); the other
# axes are fixed or drawn per trial from the trial's key, the same for both policies.
name: robustness_smoke
seed: 37
seeds: 1
trials: 2
robot: ../robots/anymal_c/robot.yaml
terrains:
  - flat
policies:
  contact_ref: ../policies/contact_ref.yaml
  velocity_ref: ../policies/velocity_ref.yaml
planner:                # bench/smoke.yaml's
  gait: trot
  step_length_min: 0.15
  step_length_max: 0.20
  stance_width: 0.2
  duration: 2
  initial_duration: 10
velocity_command:
  speed: 0.5
success_distance: 3.0
time_limit: 20.0
perturbations:
  friction_ground: {levels: [1.0, 0.4]}       # easiest first: friction gets harder as it decreases
  payload:
    mass: {range: [0.0, 5.0]}                 # kg on the base
    offset: [{range: [-0.05, 0.05]}, 0.0, 0.0]  # m, base frame: a centre-of-mass shift along x
  push:
    speed: 0.5                                # m/s, horizontal, direction drawn per push
    interval: [3.0, 5.0]                      # s between pushes (IsaacLab's velocity task: 10-15 s)
  observation_noise: default                  # IsaacLab's velocity-task noise per term
  motor_strength: {range: [0.8, 1.0]}
  actuation_latency: {range: [0, 2]}          # physics steps added to the policy file's delay
  observation_latency: 1
batch_size: 4
