"""trace, policy_walk, compare and gate against the CLI's outputs."""
import json
import re

import numpy as np
import pytest

import gecco_bench as gb
from conftest import CHECKPOINT, ISAAC_FILE, cli


def test_trace_arrays_are_the_cli_s_trace(tmp_path, shared):
    cli("trace", "bench/smoke.yaml", "--terrain", "rough", "--policy", f"isaaclab_flat={ISAAC_FILE}",
        "--seed", "1", "--trial", "2", "--out", tmp_path / "cli.csv")
    s = gb.load_suite("bench/smoke.yaml", policies={"isaaclab_flat": ISAAC_FILE})
    t = gb.trace(s, terrain="rough", policy="isaaclab_flat", seed=1, trial=2, csv=tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "cli.csv").read_text()
    T = len(t["time"])
    assert t["p_WB"].shape == (T, 3) and t["q_WB"].shape == (T, 4) and t["q"].shape == (T, 12)
    assert t["foot_p_W"].shape == (T, 4, 3)
    assert t["record"]["seed"] == 1 and t["record"]["trial"] == 2
    # One row per policy step after the reset: the record's time in steps of 0.02 s.
    assert T == round(t["record"]["time"] / 0.02) + 1
    assert t["progress"][-1] == pytest.approx(t["record"]["distance"])


def test_trace_of_a_python_policy_is_the_same_trial_as_its_run(shared):
    net = gb.OnnxNetwork(CHECKPOINT)
    s = gb.load_suite("bench/smoke.yaml", terrains=["slope_down"], trials=2, seeds=1,
                      policies={"mine": gb.Policy(ISAAC_FILE, act=net)}, only=["mine"])
    r = gb.run(s, threads=1)
    t = gb.trace(s, terrain="slope_down", policy="mine", seed=0, trial=1)
    assert t["record"]["outcome"] == r.trials["outcome"][1]
    assert t["record"]["distance"] == r.trials["distance"][1]


def test_policy_walk_is_the_cli_s_walk(shared):
    out = cli("policy", "walk", ISAAC_FILE).stdout
    dist = float(re.search(r"distance along the heading ([0-9.]+) m", out).group(1))
    verdict = out.strip().splitlines()[-1]
    w = gb.policy_walk(ISAAC_FILE)
    assert w["verdict"] == verdict and w["accepted"]
    assert round(w["distance_along_heading"], 3) == dist
    # Through a Python callable returning the network's outputs: the same walk to the bit.
    wp = gb.policy_walk(gb.Policy(ISAAC_FILE, act=gb.OnnxNetwork(CHECKPOINT)))
    assert wp["distance_along_heading"] == w["distance_along_heading"]
    assert np.array_equal(wp["p_WB"], w["p_WB"])


def test_policy_check_is_the_cli_s_check_for_a_file_and_for_a_callable(shared):
    out = cli("policy", "check", ISAAC_FILE).stdout
    worst = float(re.search(r"max \|diff\| ([0-9.e+-]+) \(tolerance", out).group(1))
    cases = re.findall(r"reference case (\S+)\s+max \|diff\| ([0-9.e+-]+)", out)
    c = gb.policy_check(ISAAC_FILE)
    assert c["ok"] and len(c["cases"]) == len(cases) == 6
    assert [x["name"] for x in c["cases"]] == [n for n, _ in cases]
    assert float(f"{c['worst']:.3g}") == worst
    # The project's network from Python is the file's network: the same answers to the trainer's pairs.
    cp = gb.policy_check(gb.Policy(ISAAC_FILE, act=gb.OnnxNetwork(CHECKPOINT)))
    assert cp["worst"] == c["worst"] and np.array_equal(cp["action"], c["action"])
    # A callable that is not the trained network fails the check (zeros are not its actions).
    z = gb.policy_check(gb.Policy(ISAAC_FILE, act=lambda o: np.zeros((o.shape[0], 12), np.float32)))
    assert not z["ok"] and z["worst"] > 1e-3


def test_compare_and_gate_give_the_cli_s_verdict(tmp_path):
    ref = gb.run(gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=3, seeds=1), threads=2,
                 out=tmp_path / "ref")
    bad = gb.Policy("policies/velocity_ref.yaml", act=lambda obs: np.full((obs.shape[0], 12), np.nan, np.float32))
    cand = gb.run(gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=3, seeds=1), threads=2,
                  policies={"vr2": bad}, only=["vr2"], out=tmp_path / "cand")
    g = gb.gate(tmp_path / "ref" / "summary.json", cand, roles={"vr2": "velocity_ref"}, tolerance=0.05, alpha=0.5)
    p = cli("gate", "--reference", tmp_path / "ref" / "summary.json", "--candidate", tmp_path / "cand",
            "--role", "vr2=velocity_ref", "--alpha", "0.5", check=False)
    # velocity_ref walks flat ground (3/3); NaN actions pass none: a drop of 100 points.
    assert [c["verdict"] for c in g["cells"]] == ["REGRESSION"]
    assert g["cells"][0]["b"] == 3 and g["cells"][0]["c"] == 0
    assert p.returncode == 1 == g["exit_code"]
    c = gb.compare(ref, tmp_path / "ref")
    assert not c.regression and {x["verdict"] for x in c["cells"]} == {"ok"}
