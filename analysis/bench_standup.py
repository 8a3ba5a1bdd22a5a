"""Benchmark: the hand-tuned iCub stand-up (experiment=icub_standup_handtuned), next to its floor.

    python analysis/bench_standup.py [--repeats 3] [--duration 12] [overrides ...]

Per control step (10 ms over 10 MuJoCo steps of 1 ms): per_step_us, the median over repeats
of a whole rollout's wall time over its steps (state machine, contact forces, controller,
physics, logging); floor_per_step_us, the same number of steps of mj_step × substeps plus the
pinocchio terms the controller needs (computeAllTerms, the four contact Jacobians and J̇ν), in
the same run; their ratio. Then the wrench QP's median solve time per solver on the QPs of the
rollout (four contacts seated, two standing), and the machine.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_balance import floor_step, machine, print_solver_times, record_wrench_qps  # noqa: E402


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=12.0)
    ap.add_argument("overrides", nargs="*")
    args = ap.parse_args(argv)
    from hydra import compose, initialize_config_module

    from wbopt.run.build import prepare

    with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
        cfg = compose("config", ["experiment=icub_standup_handtuned", f"sim.duration={args.duration}", *args.overrides])
    exp, _ = prepare(cfg)
    problem = exp.problem
    robot, plant, ctrl = problem.robot, problem.plant, problem.controller
    x = np.asarray(cfg.baseline, float)
    substeps = problem.rollout.substeps
    fids = [robot.model.getFrameId(f) for f in ctrl.active]
    qps, per_step, floor = record_wrench_qps(ctrl, problem.rollout.steps), [], []  # the first repeat's QPs
    status = ""
    for _ in range(args.repeats):  # interleaved, so both see the same machine load
        t0 = time.perf_counter()
        traj = problem.simulate(x)
        plan = traj.plan
        steps = len(traj.t)
        per_step.append((time.perf_counter() - t0) / steps)
        status = traj.status
        plant.set_state(problem.q0, np.zeros(robot.nv))
        t0 = time.perf_counter()
        for _ in range(steps):
            q, v = plant.state()
            floor_step(robot, plant, q, v, fids, substeps)
        floor.append((time.perf_counter() - t0) / steps)
    us, fl = statistics.median(per_step) * 1e6, statistics.median(floor) * 1e6
    print(json.dumps({"experiment": "icub_standup_handtuned", "steps": steps, "substeps": substeps, "status": status,
                      "t_switch_s": plan.t_switch, "per_step_us": round(us, 1), "floor_per_step_us": round(fl, 1),
                      "ratio": round(us / fl, 2), "machine": machine()}))
    print_solver_times(qps, ctrl.reg)

if __name__ == "__main__":
    main()
