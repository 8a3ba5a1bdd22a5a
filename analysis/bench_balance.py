"""Benchmark: the floating-base iCub balancing on MuJoCo, next to its floor, in one run.

    python analysis/bench_balance.py [--steps 300] [--repeats 5] [--substeps 10]

The iCub stands in the thesis' q_st on both soles under MomentumBalance, control at 10 ms
over `substeps` MuJoCo steps. Prints JSON lines: per_step_us (median cost of one control step:
the controller plus the physics steps), floor_per_step_us (the same number of mj_step calls plus
the pinocchio terms the controller needs — computeAllTerms (centroidal momentum included), the contact Jacobians and
J̇ν — alone, in the same run), their ratio; then the wrench QP's median solve time per solver
on the QPs of that run; and the machine.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import qpsolvers
import yaml

from wbopt.controllers.momentum_balance import FlatContact, MomentumBalance
from wbopt.robots import load_floating_urdf_robot
from wbopt.sim.mujoco_plant import MujocoPlant

ROOT = Path(__file__).resolve().parents[1]
STANDING = dict(torso_pitch=-10, l_shoulder_pitch=-20, l_shoulder_roll=30, l_elbow=45, r_shoulder_pitch=-20,
                r_shoulder_roll=30, r_elbow=45, l_hip_pitch=25.5, l_knee=-18.5, l_ankle_pitch=-5.5,
                r_hip_pitch=25.5, r_knee=-18.5, r_ankle_pitch=-5.5)  # thesis Table 4.1, deg
FEET = [FlatContact("l_sole", 0.07, 0.03), FlatContact("r_sole", 0.07, 0.03)]


def floor_step(robot, plant, q, v, fids, substeps: int) -> None:
    model, data = robot.model, robot.data
    pin.computeAllTerms(model, data, q, v)  # also the centroidal momentum and the kinematics at q̈ = 0
    for fid in fids:
        pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    plant.step(np.zeros(robot.nv - 6), substeps)


def record_wrench_qps(ctrl, limit: int) -> list:
    """Wrap ctrl's wrench QP so that its first `limit` problems are kept (for print_solver_times)."""
    qps, solve = [], ctrl._wrenches

    def recording(*qp):
        if len(qps) < limit:
            qps.append(qp)
        return solve(*qp)

    ctrl._wrenches = recording
    return qps


def machine() -> str:
    return f"{platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}"


def print_solver_times(qps, reg: float) -> None:
    """One JSON line per solver: the median time of the recorded wrench QPs."""
    for solver in ("daqp", "proxqp", "quadprog", "osqp"):
        times = []
        for tau_model, Sigma, A, b, C, d in qps:
            P = Sigma.T @ Sigma + reg * np.eye(Sigma.shape[1])
            t0 = time.perf_counter()
            qpsolvers.solve_qp(P, Sigma.T @ tau_model, C, d, A, b, solver=solver)
            times.append(time.perf_counter() - t0)
        print(json.dumps({"solver": solver, "wrench_qp_us": round(statistics.median(times) * 1e6, 1),
                          "qps": len(times)}))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--substeps", type=int, default=10)
    args = ap.parse_args(argv)
    cfg = yaml.safe_load((ROOT / "conf" / "robot" / "icub_floating.yaml").read_text())
    robot = load_floating_urdf_robot(**{k: v for k, v in cfg.items() if k != "_target_"})
    qj = np.radians([STANDING.get(n, 0.0) for n in robot.joint_names])
    q0 = robot.placed_on(robot.neutral(qj), "l_sole")
    boxes = [{"frame": c.frame, "half_size": [c.half_x, c.half_y, 0.005]} for c in FEET]
    plant = MujocoPlant(robot, timestep=0.01 / args.substeps, floor=True, contact_boxes=boxes)
    ctrl = MomentumBalance(robot, FEET)
    ref = (robot.com(q0), np.zeros(3), np.zeros(3))
    fids = [robot.model.getFrameId(c.frame) for c in FEET]
    qps, per_step, floor = record_wrench_qps(ctrl, args.steps), [], []  # the first repeat's QPs
    for _ in range(args.repeats):  # interleaved, so both see the same machine load
        plant.set_state(q0, np.zeros(robot.nv))
        t0 = time.perf_counter()
        for _ in range(args.steps):
            q, v = plant.state()
            plant.step(ctrl.torque(q, v, ref, qj), args.substeps)
        per_step.append((time.perf_counter() - t0) / args.steps)
        plant.set_state(q0, np.zeros(robot.nv))
        t0 = time.perf_counter()
        for _ in range(args.steps):
            q, v = plant.state()
            floor_step(robot, plant, q, v, fids, args.substeps)
        floor.append((time.perf_counter() - t0) / args.steps)
    us, fl = statistics.median(per_step) * 1e6, statistics.median(floor) * 1e6
    print(json.dumps({"robot": "icub_floating", "steps": args.steps, "substeps": args.substeps,
                      "per_step_us": round(us, 1), "floor_per_step_us": round(fl, 1), "ratio": round(us / fl, 2),
                      "machine": machine()}))
    print_solver_times(qps, ctrl.reg)

if __name__ == "__main__":
    main()
