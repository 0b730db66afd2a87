# The gecco-bench regression gate for a new checkpoint, as a GitHub Actions workflow.
# Copy to .github/workflows/checkpoint-gate.yml in your clone of gecco-bench (docs/ci.md explains
# each step). It builds gecco-bench, fetches the candidate checkpoint, runs the smoke suite on it,
# compares the run with the committed summary of the checkpoint it replaces, writes the markdown
# verdict as the job summary and fails the job on a regression (compare's exit code 1) or bad
# input (2).
#
# Repository variables to set: CHECKPOINT_URL (where the candidate .onnx can be downloaded) and
# ACTUATOR_URL (the ANYdrive LSTM network anydrive_v3_lstm.onnx, if the policy file uses `type: lstm`).
# Files to commit: policies/my_policy.yaml (checkpoint: ${GECCO_SHARED_DIR}/checkpoints/my_policy/policy.onnx)
# and ci/reference/my_policy_smoke.json (the accepted checkpoint's summary.json, docs/ci.md).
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
    steps:
      - name: Tools the checkout needs
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates curl
      - uses: actions/checkout@v4
      - name: Set up and build (Debian packages, CMake Release)
        run: bash scripts/setup build
      - name: Get the candidate checkpoint (and the actuator network its policy file names)
        run: |
          mkdir -p "$GECCO_SHARED_DIR/checkpoints/my_policy" "$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm"
          curl -fsSL "${{ vars.CHECKPOINT_URL }}" -o "$GECCO_SHARED_DIR/checkpoints/my_policy/policy.onnx"
          curl -fsSL "${{ vars.ACTUATOR_URL }}" -o "$GECCO_SHARED_DIR/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx"
      - name: Check the policy file against the checkpoint
        run: build/gecco-bench policy info policies/my_policy.yaml
      - name: Run the smoke suite on the checkpoint
        run: build/gecco-bench run bench/smoke.yaml --policy my_policy=policies/my_policy.yaml --threads 2 --out run
      - name: Compare with the accepted checkpoint's summary
        run: build/gecco-bench compare --reference ci/reference/my_policy_smoke.json --candidate run --policy my_policy --markdown verdict.md
      - name: Verdict as the job summary
        if: always()
        run: test -f verdict.md && cat verdict.md >> "$GITHUB_STEP_SUMMARY" || echo "no verdict (the run failed before the gate)" >> "$GITHUB_STEP_SUMMARY"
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
