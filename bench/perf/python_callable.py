#!/usr/bin/env python3
"""Trials per second through a Python callable against the ONNX path, same process, same run.

    PYTHONPATH=build/python /usr/bin/python3 bench/perf/python_callable.py [--repeats 2] [--threads 2]

Both paths run the smoke suite for the shipped IsaacLab checkpoint: the CLI's path (the policy
file's ONNX network inside the library) and gb.Policy(file, act=gb.OnnxNetwork(checkpoint)), the
same network called from Python once per policy step per batch. Runs alternate, best of each is
kept, by wall time and by the process's CPU time (user + system over all threads: what the trials
cost, less disturbed by other jobs on a shared machine). With --torch, the same network as the TorchScript file beside the checkpoint (Debian's
python3-torch, eval mode, no_grad) runs once more, and the share of trials whose outcome equals the
ONNX path's is printed: two inference libraries round differently, and a trial amplifies it.
"""
import argparse
import os
import pathlib
import resource

import gecco_bench as gb

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED = pathlib.Path(os.environ.get("GECCO_SHARED_DIR", ROOT.parent / "shared"))
FILE = "policies/isaaclab_anymal_c_flat.yaml"
CKPT = SHARED / "checkpoints" / "isaaclab_anymal_c_flat" / "physx_anymal.onnx"


def timed_run(s, threads, policies=None):
    """The run and its CPU seconds (every thread of this process)."""
    def cpu():
        u = resource.getrusage(resource.RUSAGE_SELF)
        return u.ru_utime + u.ru_stime
    c0 = cpu()
    r = gb.run(s, threads=threads, policies=policies)
    return r, cpu() - c0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=None, help="default: the suite's")
    ap.add_argument("--trials", type=int, default=None, help="default: the suite's")
    ap.add_argument("--torch", action="store_true", help="also the TorchScript network: outcome agreement")
    a = ap.parse_args()
    s = gb.load_suite(ROOT / "bench/smoke.yaml", policies={"isaaclab_flat": FILE}, only=["isaaclab_flat"],
                      seeds=a.seeds, trials=a.trials)
    python = {"isaaclab_flat": gb.Policy(FILE, act=gb.OnnxNetwork(CKPT))}
    best = {"onnx": 0.0, "python": 0.0}
    cpu_rate = {"onnx": 0.0, "python": 0.0}
    same = None
    for i in range(a.repeats):
        r_onnx, c_onnx = timed_run(s, a.threads)
        r_py, c_py = timed_run(s, a.threads, python)
        best["onnx"] = max(best["onnx"], r_onnx.trials_per_second)
        best["python"] = max(best["python"], r_py.trials_per_second)
        cpu_rate["onnx"] = max(cpu_rate["onnx"], len(r_onnx.trials) / c_onnx)
        cpu_rate["python"] = max(cpu_rate["python"], len(r_py.trials) / c_py)
        same = r_onnx.trials.tolist() == r_py.trials.tolist()
        print(f"round {i}: onnx {r_onnx.trials_per_second:.2f} trials/s ({r_onnx.wall_seconds:.1f} s wall, "
              f"{c_onnx:.1f} s CPU), python {r_py.trials_per_second:.2f} trials/s ({r_py.wall_seconds:.1f} s wall, "
              f"{c_py:.1f} s CPU)", flush=True)
    print(f"{s.total_trials} trials, {a.threads} threads, best of {a.repeats}: ONNX path {best['onnx']:.2f} trials/s "
          f"({cpu_rate['onnx']:.2f} per CPU s), Python callable {best['python']:.2f} trials/s "
          f"({cpu_rate['python']:.2f} per CPU s): {100 * (best['python'] / best['onnx'] - 1):+.1f} % wall, "
          f"{100 * (cpu_rate['python'] / cpu_rate['onnx'] - 1):+.1f} % CPU; records identical: {same}")

    if a.torch:
        import numpy as np
        import torch
        torch.set_num_threads(1)
        module = torch.jit.load(str(CKPT.with_suffix(".pt")), map_location="cpu").eval()

        def act(obs):
            with torch.no_grad():
                return module(torch.from_numpy(obs)).numpy()

        r_t = gb.run(s, threads=a.threads, policies={"isaaclab_flat": gb.Policy(FILE, act=act)})
        same_outcome = np.mean(r_t.trials["outcome"] == r_onnx.trials["outcome"])
        same_record = np.mean([x.tobytes() == y.tobytes() for x, y in zip(r_t.trials, r_onnx.trials)])
        print(f"torch module: {r_t.trials_per_second:.2f} trials/s; same outcome as ONNX in {100 * same_outcome:.1f} % "
              f"of {len(r_t.trials)} trials, identical record in {100 * same_record:.1f} %; success ONNX "
              f"{r_onnx.trials['success'].sum()}, torch {r_t.trials['success'].sum()}")


if __name__ == "__main__":
    main()
