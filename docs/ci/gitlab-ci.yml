# The gecco-bench regression gate for a new checkpoint, as a GitLab CI job: is checkpoint B (this
# pipeline's) worse than checkpoint A (the accepted one, whose summary is committed)?
# Copy into .gitlab-ci.yml of your clone of gecco-bench (docs/ci.md explains each step). It checks
# out and builds gecco-bench, puts the candidate checkpoint under $GECCO_SHARED_DIR, runs the smoke
# suite on it, gates the run against the accepted checkpoint's summary and fails the pipeline on a
# regression (the gate's exit code 1) or bad input (2). The markdown verdict is printed in the job
# log (after_script) and linked from the merge request as an exposed artifact.
#
# Where the checkpoint comes from (CI/CD variables; set one): CHECKPOINT_URL (a download: an
# artifact of the training job, object storage) or CHECKPOINT_PATH (a file in the repository, e.g.
# Git LFS); with neither, $GECCO_SHARED_DIR must already hold it (a runner with the shared folder
# mounted). ACTUATOR_URL / ACTUATOR_PATH likewise for the ANYdrive LSTM network.
# Files to commit: policies/my_policy.yaml (name: my_policy,
# checkpoint: ${GECCO_SHARED_DIR}/checkpoints/my_policy/policy.onnx) and
# ci/reference/my_policy_smoke.json (the accepted checkpoint's summary.json, docs/ci.md).
#
# Built or installed: as written, the job runs in a clone of gecco-bench and builds it (build/gecco-bench).
# In a repository of your own (your training code) the job needs no build: install the .deb instead
# of `bash scripts/setup build` (a release's gecco-bench_<version>_amd64.deb, made in a gecco-bench build
# folder by `cpack -G DEB`; apt-get fetches its Debian dependencies):
#     apt-get install -y ./gecco-bench_0.1.0_amd64.deb
# or `cmake --install build --prefix /usr/local` after building a clone, and write `gecco-bench`
# (on PATH) for `build/gecco-bench` in the steps below. The installed binary finds the suites,
# robots, terrains and policies it ships in /usr/share/gecco-bench (bench/smoke.yaml needs no copy);
# your policy file names the shipped layout as ${GECCO_HOME}/policies/layouts/<layout>.yaml; runs
# without --out go to ./results/runs. docs/ci.md, "Built or installed".
checkpoint-gate:
  image: debian:12
  timeout: 1h
  variables:
    GECCO_SHARED_DIR: "$CI_PROJECT_DIR/shared"
  before_script:
    - apt-get update -qq && apt-get install -y -qq git ca-certificates curl
    - bash scripts/setup build
    - mkdir -p "$GECCO_SHARED_DIR/checkpoints/my_policy" "$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm"
    - if [ -n "${CHECKPOINT_URL:-}" ]; then curl -fsSL "$CHECKPOINT_URL" -o "$GECCO_SHARED_DIR/checkpoints/my_policy/policy.onnx"; elif [ -n "${CHECKPOINT_PATH:-}" ]; then cp "$CHECKPOINT_PATH" "$GECCO_SHARED_DIR/checkpoints/my_policy/policy.onnx"; fi
    - if [ -n "${ACTUATOR_URL:-}" ]; then curl -fsSL "$ACTUATOR_URL" -o "$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx"; elif [ -n "${ACTUATOR_PATH:-}" ]; then cp "$ACTUATOR_PATH" "$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx"; fi
    - sha256sum "$GECCO_SHARED_DIR/checkpoints/my_policy/policy.onnx"
  script:
    - build/gecco-bench policy info policies/my_policy.yaml
    - build/gecco-bench run bench/smoke.yaml --policy my_policy=policies/my_policy.yaml --only my_policy --threads 2 --out run
    - build/gecco-bench gate --reference ci/reference/my_policy_smoke.json --candidate run --markdown verdict.md
  after_script:
    - cat verdict.md || echo "no verdict (the job failed before the gate)"
  artifacts:
    when: always
    expose_as: gecco-bench verdict
    paths:
      - verdict.md
      - run/report.md
      - run/summary.json
    expire_in: 30 days
