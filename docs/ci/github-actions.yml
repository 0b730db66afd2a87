# The gecco-bench regression gate for a new checkpoint, as a GitHub Actions workflow: is checkpoint
# B (this job's) worse than checkpoint A (the accepted one, whose summary is committed)?
# Copy to .github/workflows/checkpoint-gate.yml in your clone of gecco-bench (docs/ci.md explains
# each step). It checks out and builds gecco-bench, puts the candidate checkpoint under
# $GECCO_SHARED_DIR, runs the smoke suite on it, gates the run against the accepted checkpoint's
# summary, writes the markdown verdict as the job summary and fails the job on a regression (the
# gate's exit code 1) or bad input (2).
#
# Where the checkpoint comes from (repository variables; set one): CHECKPOINT_URL (a download: an
# artifact of the training job, object storage) or CHECKPOINT_PATH (a file in the repository, e.g.
# Git LFS); with neither, $GECCO_SHARED_DIR must already hold it (a self-hosted runner with the
# shared folder mounted: set GECCO_SHARED_DIR below to it). ACTUATOR_URL / ACTUATOR_PATH likewise
# for the ANYdrive LSTM network the IsaacLab policy file's actuator names.
# Files to commit: policies/my_policy.yaml (name: my_policy,
# checkpoint: ${GECCO_SHARED_DIR}/checkpoints/my_policy/policy.onnx) and
# ci/reference/my_policy_smoke.json (the accepted checkpoint's summary.json, docs/ci.md).
#
# Built or installed: as written, the job runs in a clone of gecco-bench and builds it (build/gecco-bench).
# In a repository of your own (your training code) the job needs no build: install the .deb instead
# of "Set up and build" (a release's gecco-bench_<version>_amd64.deb, made in a gecco-bench build
# folder by `cpack -G DEB`; apt-get fetches its Debian dependencies):
#     apt-get install -y ./gecco-bench_0.1.0_amd64.deb
# or `cmake --install build --prefix /usr/local` after building a clone, and write `gecco-bench`
# (on PATH) for `build/gecco-bench` in the steps below. The installed binary finds the suites,
# robots, terrains and policies it ships in /usr/share/gecco-bench (bench/smoke.yaml needs no copy);
# your policy file names the shipped layout as ${GECCO_HOME}/policies/layouts/<layout>.yaml; runs
# without --out go to ./results/runs. docs/ci.md, "Built or installed".
name: checkpoint-gate
on:
  pull_request:
  workflow_dispatch:

jobs:
  gate:
    runs-on: ubuntu-latest
    container: debian:12          # scripts/setup installs Debian 12's packages
    timeout-minutes: 60
    env:
      GECCO_SHARED_DIR: ${{ github.workspace }}/shared
      CHECKPOINT_URL: ${{ vars.CHECKPOINT_URL }}
      CHECKPOINT_PATH: ${{ vars.CHECKPOINT_PATH }}
      ACTUATOR_URL: ${{ vars.ACTUATOR_URL }}
      ACTUATOR_PATH: ${{ vars.ACTUATOR_PATH }}
    steps:
      - name: Tools the checkout needs
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates curl
      - uses: actions/checkout@v4
      - name: Set up and build (Debian packages, CMake Release)
        run: bash scripts/setup build
      - name: Get the candidate checkpoint (and the actuator network its policy file names)
        run: |
          set -eu
          ckpt="$GECCO_SHARED_DIR/checkpoints/my_policy/policy.onnx"
          net="$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx"
          mkdir -p "$(dirname "$ckpt")" "$(dirname "$net")"
          if [ -n "$CHECKPOINT_URL" ]; then curl -fsSL "$CHECKPOINT_URL" -o "$ckpt"
          elif [ -n "$CHECKPOINT_PATH" ]; then cp "$CHECKPOINT_PATH" "$ckpt"; fi
          if [ -n "$ACTUATOR_URL" ]; then curl -fsSL "$ACTUATOR_URL" -o "$net"
          elif [ -n "$ACTUATOR_PATH" ]; then cp "$ACTUATOR_PATH" "$net"; fi
          test -s "$ckpt" || { echo "no checkpoint at $ckpt (set CHECKPOINT_URL or CHECKPOINT_PATH)"; exit 2; }
          sha256sum "$ckpt"
      - name: Check the policy file against the checkpoint
        run: build/gecco-bench policy info policies/my_policy.yaml
      - name: Run the smoke suite on the checkpoint
        run: build/gecco-bench run bench/smoke.yaml --policy my_policy=policies/my_policy.yaml --only my_policy --threads 2 --out run
      - name: Gate against the accepted checkpoint's summary
        run: build/gecco-bench gate --reference ci/reference/my_policy_smoke.json --candidate run --markdown verdict.md
      - name: Verdict as the job summary
        if: always()
        run: test -f verdict.md && cat verdict.md >> "$GITHUB_STEP_SUMMARY" || echo "no verdict (the job failed before the gate)" >> "$GITHUB_STEP_SUMMARY"
      - name: Keep the run
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: gecco-bench-run
          path: |
            run/report.md
            run/summary.json
            run/trials.jsonl
            verdict.md
          if-no-files-found: ignore
