#!/usr/bin/env python3
"""Evaluate a torch actor on the benchmark while it trains, without an ONNX export.

    PYTHONPATH=build/python /usr/bin/python3 examples/eval_during_training.py [--iterations 1500 --every 500]

The training is a stand-in with the shape of a real loop (an actor, an optimiser, iterations):
the actor learns to imitate the shipped IsaacLab ANYmal C policy (the teacher, its ONNX network
through gecco_bench.OnnxNetwork) on the observations of one teacher run and those the actor itself
met in its evaluations (DAgger). Every --every iterations the current actor, in eval mode under no_grad, runs the smoke
suite's flat and slope_down terrains, and the success table is printed. The trial keys are the
suite's, so the numbers are comparable with `gecco-bench run bench/smoke.yaml` and the CI gate's.
Needs Debian's python3-torch.
"""
import argparse
import os
import pathlib

import numpy as np
import torch

import gecco_bench as gb

ROOT = pathlib.Path(__file__).resolve().parents[1]
SHARED = pathlib.Path(os.environ.get("GECCO_SHARED_DIR", ROOT.parent / "shared"))
POLICY_FILE = ROOT / "policies" / "isaaclab_anymal_c_flat.yaml"
TEACHER = SHARED / "checkpoints" / "isaaclab_anymal_c_flat" / "physx_anymal.onnx"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=1500)
    ap.add_argument("--every", type=int, default=500, help="evaluate every N iterations")
    ap.add_argument("--trials", type=int, default=4, help="trials per seed per terrain")
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()

    torch.manual_seed(0)
    torch.set_num_threads(1)  # the benchmark's worker threads call the actor; one torch thread each call
    actor = torch.nn.Sequential(torch.nn.Linear(48, 128), torch.nn.ELU(), torch.nn.Linear(128, 128),
                                torch.nn.ELU(), torch.nn.Linear(128, 12))
    opt = torch.optim.Adam(actor.parameters(), lr=1e-3)
    teacher = gb.OnnxNetwork(TEACHER)
    seen = []  # observations the actor met while evaluated (DAgger), after the teacher's

    def act(obs):
        seen.append(obs.copy())
        with torch.no_grad():
            return actor(torch.from_numpy(obs)).numpy()

    suite = gb.load_suite(ROOT / "bench" / "smoke.yaml", terrains=["flat", "slope_down"], trials=a.trials,
                          seeds=a.seeds, policies={"actor": gb.Policy(POLICY_FILE, act=act)}, only=["actor"])

    def evaluate(iteration):
        actor.eval()
        r = gb.run(suite, threads=a.threads)
        actor.train()
        print(f"\niteration {iteration}: {len(r.trials)} trials in {r.wall_seconds:.1f} s, "
              f"mean distance {r.trials['distance'].mean():.2f} m")
        print(r.success_table())
        return r

    # The teacher on the same trials, its observations recorded: the same suite, its policy replaced
    # for this run only (run's overrides add to the suite's).
    teacher_obs = []

    def teacher_act(obs):
        teacher_obs.append(obs.copy())
        return teacher(obs)

    t = gb.run(suite, policies={"actor": gb.Policy(POLICY_FILE, act=teacher_act)}, threads=a.threads)
    print("teacher (the shipped checkpoint through Python):")
    print(t.success_table())
    teacher_data = np.concatenate(teacher_obs)

    evaluate(0)
    for it in range(1, a.iterations + 1):
        data = np.concatenate([teacher_data] + seen[-2000:])
        batch = torch.from_numpy(data[np.random.default_rng(it).integers(0, len(data), 256)])
        target = torch.from_numpy(teacher(batch.numpy()))
        loss = torch.nn.functional.mse_loss(actor(batch), target)
        opt.zero_grad()
        loss.backward()
        opt.step()
        if it % a.every == 0:
            print(f"iteration {it}: imitation loss {loss.item():.4f}")
            evaluate(it)


if __name__ == "__main__":
    main()
