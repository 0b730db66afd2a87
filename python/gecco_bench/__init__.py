"""gecco-bench from Python: the benchmark's library (the same code as the ``gecco-bench`` CLI).

    import numpy as np, gecco_bench as gb
    s = gb.load_suite("bench/smoke.yaml", terrains=["flat"], trials=2, seeds=1)
    p = gb.Policy("policies/isaaclab_anymal_c_flat.yaml", act=lambda obs: np.zeros((obs.shape[0], 12), np.float32))
    r = gb.run(s, policies={"zero": p}, only=["zero"], threads=2)
    print("trials", len(r.trials))

Every rule (overrides, trial keys, episodes, terminations, the runner, results files, the
summary and the gate) is the C++ library's; this package converts between it and Python.
Errors from bad input raise :class:`Error` (or its subclass :class:`ConfigError` for a file
that does not validate) with the CLI's message, "file:line: key 'k': problem". See docs/python.md.
"""
from __future__ import annotations

import os as _os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

import numpy as _np

from . import _core
from ._core import ConfigError, Error, OnnxNetwork, Policy, Suite

__all__ = [
    "ConfigError", "Error", "OnnxNetwork", "Policy", "Suite", "Results", "GateResult",
    "load_suite", "run", "compare", "gate", "policy_walk", "policy_check", "trace",
    "TRIAL_DTYPE_FIELDS",
]

PathLike = Union[str, "_os.PathLike[str]"]

# Field order and types of Results.trials (the strings get the width of their longest value).
TRIAL_DTYPE_FIELDS = [
    ("terrain", "U"), ("policy", "U"), ("seed", "u4"), ("trial", "u4"), ("key", "u8"),
    ("success", "?"), ("outcome", "U"), ("distance", "f8"), ("time", "f8"),
    ("stages_reached", "i4"), ("mean_tracking_error", "f8"), ("step_length", "f8"),
    ("leg_contact", "f8"),
]


def _structured(columns: Mapping[str, Any]) -> "_np.ndarray":
    n = len(columns["terrain"])
    dtype = []
    for name, kind in TRIAL_DTYPE_FIELDS:
        if kind == "U":
            width = max([len(v) for v in columns[name]] + [1])
            dtype.append((name, f"U{width}"))
        else:
            dtype.append((name, kind))
    out = _np.empty(n, dtype=dtype)
    for name, _ in TRIAL_DTYPE_FIELDS:
        out[name] = columns[name]
    return out


class Results:
    """What :func:`run` returns.

    Attributes:
        trials: one row per trial, canonical order (terrain, policy, seed, trial), as a NumPy
            structured array whose fields are the trials.jsonl record's
            (``TRIAL_DTYPE_FIELDS``).
        summary: the summary.json content as Python objects (dicts, lists, numbers).
        errors: policy name -> message, for each Python policy whose callable raised or returned
            something other than a (batch, n_actions) floating-point array. That policy's trials
            from then on ended as ``invalid_action`` (as a network's NaN does); the others ran on.
        out: the run folder when ``run(out=...)`` was given, else None.
        header: the results header (trials.jsonl's first line) as Python objects.
        wall_seconds: the run's wall-clock time; ``threads``: worker threads used.
    """

    def __init__(self, raw: Dict[str, Any]):
        self.trials = _structured(raw["trials"])
        self.summary = raw["summary"]
        self.errors: Dict[str, str] = dict(raw["errors"])
        self.out: Optional[str] = raw["out"]
        self.header = raw["header"]
        self.wall_seconds: float = raw["wall_seconds"]
        self.threads: int = raw["threads"]
        self._markdown: str = raw["markdown"]

    def __len__(self) -> int:
        return len(self.trials)

    def __repr__(self) -> str:
        return (f"<gecco_bench.Results {len(self.trials)} trials, {len(self.summary.get('cells', []))} cells"
                f"{', errors: ' + ', '.join(self.errors) if self.errors else ''}>")

    @property
    def trials_per_second(self) -> float:
        return len(self.trials) / self.wall_seconds if self.wall_seconds > 0 else 0.0

    def to_pandas(self):
        """The trials as a pandas DataFrame (needs pandas: Debian's python3-pandas)."""
        import pandas as pd
        return pd.DataFrame({name: self.trials[name] for name, _ in TRIAL_DTYPE_FIELDS})

    def markdown(self) -> str:
        """report.md's text for this run (the library's report, the chart file name aside)."""
        return self._markdown

    def success_table(self) -> str:
        """The success-rate table (terrain x policy, mean ± std over seeds, percent) as report.md has it."""
        lines = self._markdown.splitlines()
        start = next((i for i, l in enumerate(lines) if l.startswith("| terrain")), None)
        if start is None:
            return ""
        end = start
        while end < len(lines) and lines[end].startswith("|"):
            end += 1
        return "\n".join(lines[start:end])

    def _summary_json(self) -> str:
        import json
        return json.dumps(self.summary)


class GateResult(dict):
    """compare() / gate() verdict: ``regression`` (bool), ``exit_code`` (the CLI's: 0 or 1),
    ``cells`` (one dict per cell: terrain, policy, b, c, delta, p, verdict, ...), ``notes``,
    ``untested`` and ``markdown`` (the CLI's verdict text)."""

    @property
    def regression(self) -> bool:
        return bool(self["regression"])

    @property
    def markdown(self) -> str:
        return self["markdown"]


_Overrides = dict(policies=None, only=None, checkpoints=None, terrains=None, trials=None, seeds=None,
                  batch=None, time_limit=None, robot=None, engine=None)


def load_suite(path: PathLike, *, policies: Optional[Mapping[str, Union[PathLike, Policy]]] = None,
               only: Optional[Sequence[str]] = None, checkpoints: Optional[Mapping[str, PathLike]] = None,
               terrains: Optional[Sequence[str]] = None, trials: Optional[int] = None,
               seeds: Optional[int] = None, batch: Optional[int] = None,
               time_limit: Optional[float] = None, robot: Optional[PathLike] = None,
               engine: Optional[str] = None) -> Suite:
    """Reads a suite file (bench/smoke.yaml, bench/paper.yaml) with the CLI's ``run`` overrides.

    ``policies`` is ``--policy NAME=FILE`` (a :class:`Policy` value runs a Python callable under
    that name), ``only`` is ``--only``, ``checkpoints`` is ``--checkpoint``, ``terrains``
    ``--terrain``, ``trials``/``seeds``/``batch``/``time_limit``/``robot``/``engine`` (``"bullet"``
    or ``"mujoco"``) as their flags. Paths
    are taken as given, else relative to the project checkout. Raises :class:`Error` with the
    CLI's message for an unknown name, a missing file or a count out of range.
    """
    return _core.load_suite(path, policies=policies, only=only, checkpoints=checkpoints, terrains=terrains,
                            trials=trials, seeds=seeds, batch=batch, time_limit=time_limit, robot=robot,
                            engine=engine)


def run(suite: Suite, *, threads: int = 0, out: Optional[PathLike] = None,
        progress: Optional[Callable[[int, int, int], Any]] = None,
        policies: Optional[Mapping[str, Union[PathLike, Policy]]] = None,
        only: Optional[Sequence[str]] = None, checkpoints: Optional[Mapping[str, PathLike]] = None,
        terrains: Optional[Sequence[str]] = None, trials: Optional[int] = None, seeds: Optional[int] = None,
        batch: Optional[int] = None, time_limit: Optional[float] = None,
        robot: Optional[PathLike] = None, engine: Optional[str] = None) -> Results:
    """Runs the suite's trials on ``threads`` worker threads (0: every core) and returns :class:`Results`.

    The overrides are load_suite's, added to the suite's: ``policies`` and ``checkpoints`` add to
    those given before, every other one replaces its earlier value. ``out=DIR`` writes the folder
    ``gecco-bench run --out DIR`` writes (trials.jsonl, run.json, the report files), which
    ``gecco-bench report`` and ``gecco-bench gate`` read; DIR must not hold a run already.
    ``progress(done, total, successes)`` is called from the calling thread as trials finish.
    Ctrl-C stops the run at the next policy step and raises KeyboardInterrupt (finished trials
    stay in DIR). Results are bit-identical for any thread count and batch size.
    """
    raw = _core.run(suite, threads=threads, out=None if out is None else _os.fspath(out), progress=progress,
                    policies=policies, only=only, checkpoints=checkpoints, terrains=terrains, trials=trials,
                    seeds=seeds, batch=batch, time_limit=time_limit, robot=robot, engine=engine)
    results = Results(raw)
    if results.errors:
        import warnings
        for msg in results.errors.values():
            warnings.warn(msg + " (its remaining trials ended as invalid_action)", RuntimeWarning, stacklevel=2)
    return results


def _summary_arg(x: Union[PathLike, Results]) -> Any:
    return x if isinstance(x, Results) else _os.fspath(x)


def compare(reference: Union[PathLike, Results], candidate: Union[PathLike, Results], *,
            tolerance: float = 0.05, alpha: float = 0.05, policies: Sequence[str] = ()) -> GateResult:
    """``gecco-bench compare``: the candidate (a run folder, a summary.json or :class:`Results`)
    against the reference, cell by cell (paired McNemar test, the CI gate's rule)."""
    return GateResult(_core.compare(_summary_arg(reference), _summary_arg(candidate), tolerance=tolerance,
                                    alpha=alpha, policies=list(policies)))


def gate(reference: Union[PathLike, Results], candidate: Union[PathLike, Results], *,
         roles: Union[Sequence[str], Mapping[str, str]] = (), tolerance: float = 0.05,
         alpha: float = 0.05) -> GateResult:
    """``gecco-bench gate``: checkpoint B's run against checkpoint A's summary, paired by role.
    ``roles``: ``{"candidate_name": "reference_name"}`` or ``["CAND=REF", ...]`` (``--role``)."""
    if isinstance(roles, Mapping):
        roles = [f"{k}={v}" for k, v in roles.items()]
    return GateResult(_core.gate(_summary_arg(reference), _summary_arg(candidate), roles=list(roles),
                                 tolerance=tolerance, alpha=alpha))


def trace(suite: Suite, *, terrain: str, policy: str, seed: int = 0, trial: int = 0,
          time_limit: Optional[float] = None, csv: Optional[PathLike] = None) -> Dict[str, Any]:
    """``gecco-bench trace``: one trial re-run alone, its state at every policy step as arrays.

    Returns a dict of arrays over the steps (``time``, ``progress``, ``p_WB`` (T, 3), ``q_WB``
    (T, 4, w x y z), ``q`` / ``q_des`` (T, joints, policy order), ``foot_p_W`` (T, feet, 3), ...),
    ``joint_names``, ``foot_names``, ``record`` (the trial's trials.jsonl record) and ``csv`` (the
    CLI's CSV text, also written to ``csv`` when given).
    """
    d = _core.trace(suite, terrain=terrain, policy=policy, seed=seed, trial=trial, time_limit=time_limit)
    if csv is not None:
        with open(csv, "w") as f:
            f.write(d["csv"])
    return d


def policy_walk(policy: Union[PathLike, Policy], *, seconds: float = 10.0,
                command: Sequence[float] = (1.0, 0.0, 0.0), yaw_deg: float = 0.0, decimation: int = 4,
                robot: PathLike = "robots/anymal_c/robot.yaml", engine: str = "bullet") -> Dict[str, Any]:
    """``gecco-bench policy walk``: a velocity policy (file or :class:`Policy`) on flat ground and
    Newton's acceptance (``accepted``, ``verdict``: the CLI's line; ``failures``: each rule broken),
    with the per-step samples, on ``engine`` (``"bullet"`` or ``"mujoco"``)."""
    p = policy if isinstance(policy, Policy) else _os.fspath(policy)
    return _core.policy_walk(p, seconds=seconds, command=list(command), yaw_deg=yaw_deg,
                             decimation=decimation, robot=_os.fspath(robot), engine=engine)


def policy_check(policy: Union[PathLike, Policy], *, reference: Optional[PathLike] = None,
                 tolerance: float = 1e-5, robot: PathLike = "robots/anymal_c/robot.yaml") -> Dict[str, Any]:
    """``gecco-bench policy check``: the observation at reset on flat ground (spawn pose, at rest,
    zero command: the one ``policy contract`` lists) through the policy (file or :class:`Policy`),
    and the observation / action pairs of ``reference`` (default: the reference_io.json beside the
    file's checkpoint) compared with the actions recorded there. Returns ``observation``, ``action``, ``q_des``, ``cases`` (name,
    max_abs_diff), ``worst``, ``ok`` (finite, and every case within ``tolerance``) and ``errors``
    (a callable that failed). A callable is checked against the trainer's pairs this way too."""
    p = policy if isinstance(policy, Policy) else _os.fspath(policy)
    return _core.policy_check(p, reference=None if reference is None else _os.fspath(reference),
                              tolerance=tolerance, robot=_os.fspath(robot))
