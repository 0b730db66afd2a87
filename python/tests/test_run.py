"""gecco_bench.run against the CLI: the same trials, records and folders."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import gecco_bench as gb
from conftest import CHECKPOINT, ISAAC_FILE, ROOT, cli, trial_lines

ZERO = lambda obs: np.zeros((obs.shape[0], 12), np.float32)  # noqa: E731


def test_the_issue_snippet_prints_trials_2_as_written():
    snippet = (
        "import numpy as np, gecco_bench as gb\n"
        's = gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=2, seeds=1)\n'
        'p = gb.Policy("policies/isaaclab_anymal_c_flat.yaml", act=lambda obs: np.zeros((obs.shape[0], 12), np.float32))\n'
        'r = gb.run(s, policies={"zero": p}, only=["zero"], threads=2)\n'
        'print("trials", len(r.trials))\n'
    )
    p = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    assert p.stdout == "trials 2\n"


def test_the_project_network_through_a_callable_writes_the_cli_s_records(shared, tmp_out):
    args = ["--terrain", "flat", "--terrain", "rough", "--terrain", "slope_down", "--seeds", "2", "--trials", "4"]
    cli("run", "bench/smoke.yaml", "--policy", f"isaaclab_flat={ISAAC_FILE}", "--only", "isaaclab_flat",
        "--threads", "2", "-q", "--out", tmp_out / "cli", *args)
    net = gb.OnnxNetwork(CHECKPOINT)
    s = gb.load_suite("bench/smoke.yaml", terrains=["flat", "rough", "slope_down"], seeds=2, trials=4)
    r = gb.run(s, policies={"isaaclab_flat": gb.Policy(ISAAC_FILE, act=net)}, only=["isaaclab_flat"],
               threads=2, out=tmp_out / "py")
    assert r.errors == {}
    cli_lines = trial_lines(tmp_out / "cli")
    assert len(cli_lines) == 3 * 2 * 4
    assert trial_lines(tmp_out / "py") == cli_lines
    # The in-memory records are the file's.
    recs = [json.loads(l) for l in cli_lines]
    assert list(r.trials["outcome"]) == [x["outcome"] for x in recs]
    assert list(r.trials["distance"]) == [x["distance"] for x in recs]
    # The callable is identified as such, never as the checkpoint's bytes.
    assert r.header["identities"][0]["kind"] == "python"


def test_a_python_run_folder_is_read_by_the_cli_report_and_gate(tmp_out):
    s = gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=2, seeds=2)
    r = gb.run(s, policies={"zero": gb.Policy(ISAAC_FILE, act=ZERO)}, threads=2, out=tmp_out / "run")
    for f in ["trials.jsonl", "run.json", "report.md", "summary.json", "summary.csv", "table.tex"]:
        assert (tmp_out / "run" / f).exists(), f
    # The summary in memory is the file the run wrote.
    with open(tmp_out / "run" / "summary.json") as f:
        assert json.load(f) == r.summary
    cli("report", tmp_out / "run", "--out", tmp_out / "report")
    with open(tmp_out / "report" / "summary.json") as f:
        assert json.load(f) == r.summary
    # Against itself the gate passes (exit 0) and names every cell.
    p = cli("gate", "--reference", tmp_out / "run" / "summary.json", "--candidate", tmp_out / "run")
    assert "zero" in p.stdout and "contact_ref" in p.stdout


def test_records_do_not_depend_on_threads_or_batch():
    s = gb.load_suite("bench/smoke.yaml", terrains=["flat", "rough"], trials=3, seeds=1)
    p = gb.Policy(ISAAC_FILE, act=lambda obs: np.full((obs.shape[0], 12), 0.3, np.float32))
    a = gb.run(s, policies={"c": p}, only=["c"], threads=1, batch=1)
    b = gb.run(s, policies={"c": p}, only=["c"], threads=2, batch=5)
    assert a.trials.tobytes() == b.trials.tobytes()


def test_act_is_called_once_per_policy_step_with_the_batch_as_rows():
    calls = []

    def act(obs):
        assert obs.dtype == np.float32 and obs.flags["C_CONTIGUOUS"]
        calls.append(obs.shape)
        return np.zeros((obs.shape[0], 12), np.float32)

    s = gb.load_suite("bench/smoke.yaml", terrains=["rough"], trials=3, seeds=1, batch=16)
    r = gb.run(s, policies={"z": gb.Policy(ISAAC_FILE, act=act)}, only=["z"], threads=1)
    steps = np.rint(r.trials["time"] / 0.02).astype(int)  # 50 Hz policy steps per trial, from its record
    assert all(shape[1] == 48 for shape in calls)  # IsaacLab's flat layout: 48 observations
    assert len(calls) == steps.max()  # all three trials share one batch: one call per step
    assert sum(shape[0] for shape in calls) == steps.sum()


def test_results_as_numpy_and_pandas():
    s = gb.load_suite("bench/smoke.yaml", terrains=["flat", "rough"], trials=2, seeds=2)
    r = gb.run(s, policies={"zero": gb.Policy(ISAAC_FILE, act=ZERO)}, only=["zero"], threads=2)
    assert len(r.trials) == 2 * 2 * 2
    assert r.trials.dtype.names[:4] == ("terrain", "policy", "seed", "trial")
    assert list(r.trials["terrain"]) == ["flat"] * 4 + ["rough"] * 4  # canonical order
    assert list(r.trials["seed"]) == [0, 0, 1, 1] * 2
    df = r.to_pandas()
    assert list(df.columns) == [n for n, _ in gb.TRIAL_DTYPE_FIELDS]
    assert len(df) == 8 and set(df["policy"]) == {"zero"}
    cells = {(c["terrain"], c["policy"]): c for c in r.summary["cells"]}
    assert set(cells) == {("flat", "zero"), ("rough", "zero")}
    # The summary counts what the trials say.
    for (t, _), c in cells.items():
        assert c["n"] == 4
        assert c["successes"] == int(r.trials["success"][r.trials["terrain"] == t].sum())
    assert r.success_table().startswith("| terrain | zero |")


def test_progress_counts_every_finished_trial_and_its_successes():
    seen = []
    s = gb.load_suite("bench/smoke.yaml", terrains=["flat", "rough"], trials=2, seeds=1)
    assert s.total_trials == 2 * 2 * 1 * 2  # terrains x the suite's two policies x seeds x trials
    r = gb.run(s, threads=2, progress=lambda done, total, ok: seen.append((done, total, ok)))
    assert seen[-1] == (8, 8, int(r.trials["success"].sum()))
    assert [d for d, _, _ in seen] == sorted(d for d, _, _ in seen)


def test_a_raising_progress_callback_is_reported_after_the_run():
    s = gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=1, seeds=1, only=["velocity_ref"])
    with pytest.raises(gb.Error, match="progress callback raised ValueError: stop"):
        gb.run(s, threads=1, progress=lambda *a: (_ for _ in ()).throw(ValueError("stop")))


def test_the_engine_override_runs_the_same_trials_on_mujoco():
    """engine= is `run --engine`: the same trial keys, another engine (a suite digest of its own)."""
    bullet = gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=2, seeds=1, only=["velocity_ref"])
    mujoco = gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=2, seeds=1, only=["velocity_ref"],
                           engine="mujoco")
    assert bullet.digest != mujoco.digest
    rb, rm = gb.run(bullet, threads=2), gb.run(mujoco, threads=2)
    assert list(rb.trials["key"]) == list(rm.trials["key"])
    assert "mujoco 2.2.2" in rm.header["sim_params"] and "bullet" in rb.header["sim_params"]
    assert not np.array_equal(rb.trials["distance"], rm.trials["distance"])
