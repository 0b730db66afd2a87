"""Bad input from Python: the CLI's messages as exceptions, a failing callable as a documented outcome."""
import warnings

import numpy as np
import pytest

import gecco_bench as gb
from conftest import ISAAC_FILE, cli_error

ZERO = lambda obs: np.zeros((obs.shape[0], 12), np.float32)  # noqa: E731


def small(**kw):
    return gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=2, seeds=1, **kw)


def reference_records():
    """velocity_ref alone: what its trials are when no Python policy runs beside it."""
    return gb.run(small(), only=["velocity_ref"], threads=2).trials


def run_with(act, **kw):
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        r = gb.run(small(), policies={"bad": gb.Policy(ISAAC_FILE, act=act)}, only=["bad", "velocity_ref"],
                   threads=1, **kw)  # one worker: both trials of a policy in one batch
    return r, [str(x.message) for x in w]


@pytest.mark.parametrize(
    "act, message",
    [
        (lambda obs: np.zeros((obs.shape[0], 11), np.float32), "act returned shape (2, 11), expected (2, 12)"),
        (lambda obs: np.zeros(12, np.float32), "act returned shape (12,), expected (2, 12)"),
        (lambda obs: np.zeros((obs.shape[0], 12), np.int64), "act returned dtype int64, expected a floating-point"),
        (lambda obs: "no", "act returned dtype <U2, expected a floating-point"),
        (lambda obs: 1 / 0, "act raised ZeroDivisionError: division by zero"),
    ],
)
def test_a_failing_callable_ends_its_policy_s_trials_and_no_other(act, message):
    r, warned = run_with(act)
    assert list(r.errors) == ["bad"]
    assert r.errors["bad"].startswith("policy 'bad': " + message), r.errors["bad"]
    assert any(message in w for w in warned)
    bad = r.trials[r.trials["policy"] == "bad"]
    assert len(bad) == 2 and set(bad["outcome"]) == {"invalid_action"}
    # Failed at the first policy step: the trial's clock never moved.
    assert list(bad["time"]) == [0.0, 0.0]
    # velocity_ref ran as it runs alone.
    assert r.trials[r.trials["policy"] == "velocity_ref"].tolist() == reference_records().tolist()


def test_nan_in_one_row_ends_that_trial_as_invalid_action_as_in_the_cli():
    calls = []

    def act(obs):
        calls.append(obs.shape[0])
        a = np.zeros((obs.shape[0], 12), np.float32)
        if len(calls) == 3:
            a[0, 4] = np.nan  # row 0 only: the batch's other trial goes on
        return a

    s = small()
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        r = gb.run(s, policies={"bad": gb.Policy(ISAAC_FILE, act=act)}, only=["bad"], threads=1)
    assert r.errors == {} and w == []
    assert calls[:3] == [2, 2, 2]  # both trials in one batch
    outcomes = list(r.trials["outcome"])
    assert outcomes.count("invalid_action") == 1
    ended = r.trials[r.trials["outcome"] == "invalid_action"][0]
    assert ended["time"] == pytest.approx(2 * 0.02)  # after two good policy steps


def test_an_unknown_terrain_raises_the_cli_s_message():
    want = cli_error("run", "bench/smoke.yaml", "--terrain", "flt", "--trials", "1")
    with pytest.raises(gb.Error) as e:
        gb.load_suite("bench/smoke.yaml", terrains=["flt"])
    assert str(e.value) == want
    assert "did you mean 'flat'" in want


def test_an_unknown_engine_raises_the_cli_s_message():
    want = cli_error("run", "bench/smoke.yaml", "--engine", "mujocoo")
    with pytest.raises(gb.Error) as e:
        gb.load_suite("bench/smoke.yaml", engine="mujocoo")
    assert str(e.value) == want
    assert "did you mean 'mujoco'" in want


def test_an_unknown_policy_name_in_only_raises_the_cli_s_message():
    want = cli_error("run", "bench/smoke.yaml", "--only", "contact_rf")
    with pytest.raises(gb.Error) as e:
        gb.load_suite("bench/smoke.yaml", only=["contact_rf"])
    assert str(e.value) == want


def test_counts_out_of_range_raise_the_cli_s_message():
    want = cli_error("run", "bench/smoke.yaml", "--trials", "0")
    with pytest.raises(gb.Error) as e:
        gb.load_suite("bench/smoke.yaml", trials=0)
    assert str(e.value) == want == "--trials 0: must be between 1 and 1000000"


def test_a_missing_policy_file_raises_the_cli_s_message():
    want = cli_error("run", "bench/smoke.yaml", "--policy", "x=policies/nope.yaml")
    with pytest.raises(gb.Error) as e:
        gb.load_suite("bench/smoke.yaml", policies={"x": "policies/nope.yaml"})
    assert str(e.value) == want


def test_a_policy_file_that_does_not_validate_raises_a_config_error_with_file_line_and_key(tmp_path):
    f = tmp_path / "typo.yaml"
    src = open(gb._core.project_root() + "/" + ISAAC_FILE).read()
    f.write_text(src.replace("layout:", "layuot:", 1))
    want = cli_error("policy", "info", f)
    with pytest.raises(gb.ConfigError) as e:
        gb.Policy(f, act=ZERO)
    assert str(e.value) == want
    assert str(f) in want and "layuot" in want


def test_a_missing_suite_file_raises():
    with pytest.raises(gb.Error) as e:
        gb.load_suite("bench/nope.yaml")
    assert "bench/nope.yaml" in str(e.value)


def test_a_typo_d_override_keyword_is_a_type_error():
    with pytest.raises(TypeError):
        gb.load_suite("bench/smoke.yaml", terrain=["flat"])


def test_act_must_be_callable():
    with pytest.raises(TypeError):
        gb.Policy(ISAAC_FILE, act=3)


def test_a_python_kind_policy_file_names_the_module_in_the_cli(tmp_path):
    f = tmp_path / "mine.yaml"
    src = open(gb._core.project_root() + "/" + ISAAC_FILE).read()
    lines = [l for l in src.splitlines() if not l.startswith("checkpoint:")]
    text = "\n".join(lines).replace("kind: onnx", "kind: python", 1)
    text = text.replace("layout: ", "layout: " + gb._core.project_root() + "/policies/", 1) \
        if "layout: layouts/" in text else text
    f.write_text(text + "\n")
    msg = cli_error("policy", "info", f)
    assert "kind 'python' is a policy for a Python callable" in msg
    # From Python the same file runs.
    r = gb.run(small(), policies={"mine": gb.Policy(f, act=ZERO)}, only=["mine"], threads=1)
    assert len(r.trials) == 2 and r.errors == {}
