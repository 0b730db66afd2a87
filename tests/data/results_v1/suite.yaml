# The suite of the checked-in version-1 results files beside it (tests/eval/test_results_v1.cpp):
# two shipped reference controllers, two terrains, 1 seed x 2 trials, 4 s trials. Do not edit:
# its digest is in shard0/ and shard1/.
name: results_v1
seed: 29
seeds: 1
trials: 2
robot: ../../../robots/anymal_c/robot.yaml
terrains: [flat, stepping_stones_easy]
policies:
  contact: ../../../policies/contact_ref.yaml
  velocity: ../../../policies/velocity_ref.yaml
planner:
  gait: trot
  duration: 2
  initial_duration: 10
time_limit: 4.0
success_distance: 1.0
