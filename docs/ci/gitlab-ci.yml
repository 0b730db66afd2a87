# The gecco-bench regression gate for a new checkpoint, as a GitLab CI job.
# Copy into .gitlab-ci.yml of your clone of gecco-bench (docs/ci.md explains each step). It builds
# gecco-bench, fetches the candidate checkpoint, runs the smoke suite on it, compares the run with
# the committed summary of the checkpoint it replaces and fails the pipeline on a regression
# (compare's exit code 1) or bad input (2). The markdown verdict is printed in the job log
# (after_script) and linked from the merge request as an exposed artifact.
#
# CI/CD variables to set: CHECKPOINT_URL (where the candidate .onnx can be downloaded) and
# ACTUATOR_URL (the ANYdrive LSTM network anydrive_v3_lstm.onnx, if the policy file uses `type: lstm`).
# Files to commit: policies/my_policy.yaml (checkpoint: ${GECCO_SHARED_DIR}/checkpoints/my_policy/policy.onnx)
# and ci/reference/my_policy_smoke.json (the accepted checkpoint's summary.json, docs/ci.md).
checkpoint-gate:
  image: debian:12
  timeout: 1h
  variables:
    GECCO_SHARED_DIR: "$CI_PROJECT_DIR/shared"
  before_script:
    - apt-get update -qq && apt-get install -y -qq git ca-certificates curl
    - bash scripts/setup build
    - mkdir -p "$GECCO_SHARED_DIR/checkpoints/my_policy" "$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm"
    - curl -fsSL "$CHECKPOINT_URL" -o "$GECCO_SHARED_DIR/checkpoints/my_policy/policy.onnx"
    - curl -fsSL "$ACTUATOR_URL" -o "$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx"
  script:
    - build/gecco-bench policy info policies/my_policy.yaml
    - build/gecco-bench run bench/smoke.yaml --policy my_policy=policies/my_policy.yaml --threads 2 --out run
    - build/gecco-bench compare --reference ci/reference/my_policy_smoke.json --candidate run --policy my_policy --markdown verdict.md
  after_script:
    - cat verdict.md || echo "no verdict (the run failed before the gate)"
  artifacts:
    when: always
    expose_as: gecco-bench verdict
    paths:
      - verdict.md
      - run/report.md
      - run/summary.json
    expire_in: 30 days
