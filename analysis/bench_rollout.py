"""Benchmark: an experiment's rollout next to the bare pinocchio floor, in one run.

    python analysis/bench_rollout.py [--repeats 15] [experiment=jaco_wall ...overrides]

The parameters are the experiment's hand-tuned `baseline` where it has one, else its
explicit optimizer start point (e.g. experiment=icub_two_hands: the posture task alone; for
icub_one_hand pass it: 'optimizer.x0=[0,0,0,0,0,0,0,0,0,0,12,12,12,12,12]'), else all
priorities at 0.5 (every weight in the middle of the box).

Prints one JSON line: steps (control steps), substeps (physics steps per control step,
sim.physics_dt), rollout_s (median), per_step_us (per control step), floor_per_step_us
(per control step: pinocchio's computeAllTerms once plus ABA once per physics step — the
dynamics any controller at that rate needs — alone, median, measured in the same run), ratio = per_step_us / floor_per_step_us, and the machine.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np
import pinocchio as pin
from hydra import compose, initialize_config_module

from wbopt.run.build import baseline_params, build_experiment, start_point


def floor_per_step(robot, steps: int, q0, substeps: int = 1) -> float:
    model, data = robot.model, robot.data
    q, v, tau = q0.copy(), np.zeros(model.nv), np.zeros(model.nv)
    t0 = time.perf_counter()
    for _ in range(steps):
        pin.computeAllTerms(model, data, q, v)
        for _ in range(substeps):  # ABA once per physics step, at the start state (which stays put)
            pin.aba(model, data, q, v, tau)
    return (time.perf_counter() - t0) / steps


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("overrides", nargs="*", default=["experiment=jaco_wall"])
    args = ap.parse_args()
    with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
        cfg = compose(config_name="config", overrides=args.overrides)
    exp = build_experiment(cfg)
    problem = exp.problem
    if cfg.get("baseline") is not None:
        x = baseline_params(cfg, problem)
    elif cfg.optimizer.x0 not in ("random", "lower", "center", "baseline", "start"):
        x = start_point(cfg, problem, np.random.default_rng(0))
    else:
        x = 0.5 * (problem.bounds[0] + problem.bounds[1])
    problem.evaluate(x)  # warm-up: compiles the numba kernels
    steps = problem.rollout.steps
    rollouts, floors = [], []
    for _ in range(args.repeats):  # interleaved, so both see the same machine load
        t0 = time.perf_counter()
        ev = problem.evaluate(x)
        rollouts.append(time.perf_counter() - t0)
        floors.append(floor_per_step(exp.robot, steps, problem.rollout.q0, problem.rollout.substeps))
    rollout_s = statistics.median(rollouts)
    floor_us = statistics.median(floors) * 1e6
    print(json.dumps({
        "experiment": cfg.experiment_name, "dof": exp.robot.nv, "tasks": len(problem.controller.tasks),
        "steps": steps, "substeps": problem.rollout.substeps,
        "rollout_s": round(rollout_s, 5), "per_step_us": round(rollout_s / steps * 1e6, 2),
        "floor_per_step_us": round(floor_us, 2), "ratio": round(rollout_s / steps * 1e6 / floor_us, 2),
        "rollout_status": ev.status, "repeats": args.repeats,
        "machine": f"{platform.machine()} {platform.processor() or ''} {os.cpu_count()} cores, "
                   f"Python {platform.python_version()}".replace("  ", " "),
    }))


if __name__ == "__main__":
    main()
