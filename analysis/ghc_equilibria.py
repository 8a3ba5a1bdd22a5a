"""Where can the GHC hold the hand at its goal? Every rest pose of a hand task with a posture task under it.

    python analysis/ghc_equilibria.py [--starts 300] [--goals 20] [--tolerance 0.02] [--seed 1] OVERRIDES...

With the hand task exactly strictly above the posture (α_posture_under_hand = 1, which the GHC's
priorities can at most reach: a full-rank posture task is never projected out; exact only with
λ_τ ≪ λ, controller.torque_regularization), the GHC's joint acceleration is
q̈ = J⁺b_hand + N_hand(K_p(q* − q) − K_d q̇). The arm can rest with the flange at its goal p only
where q is a stationary point of ‖q − q*‖² on the self-motion manifold {q : fk(q) = p}
(N_hand (q* − q) = 0, a necessary condition), stable where that point is a local minimum. The
minima are searched by SLSQP from `--starts` uniform draws q* ± π (not exhaustive), for p* and
for `--goals` random points on the sphere of radius `--tolerance` around it (treated as goals),
and each distinct one is checked against the experiment's own link-clearance constraint and the
robot's joint limits. Prints one line per distinct minimum at p* and a summary over all goals;
writes ghc_equilibria.csv in --out.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
from hydra import compose, initialize_config_module
from scipy.optimize import minimize

from wbopt.errors import ConfigError
from wbopt.objectives import LinkClearance
from wbopt.run.build import build_experiment
from wbopt.run.tables import atomic_write
from wbopt.tasks.frame_position import FramePositionTask
from wbopt.tasks.joint_posture import JointPostureTask


def build(overrides):
    with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
        cfg = compose(config_name="config", overrides=list(overrides))
    exp = build_experiment(cfg)
    tasks = exp.problem.controller.tasks
    hand = next((t for t in tasks if isinstance(t, FramePositionTask)), None)
    posture = next((t for t in tasks if isinstance(t, JointPostureTask)), None)
    clearance = [g for g in exp.problem.constraints.groups if isinstance(g, LinkClearance)]
    if hand is None or posture is None or not clearance:
        raise ConfigError("experiment", cfg.experiment_name,
                          "needs a frame position task, a joint posture task and a link-clearance constraint")
    return exp.robot, hand, posture, clearance


def hand_kinematics(robot, hand, q) -> tuple[np.ndarray, np.ndarray]:
    """The hand task's own point and Jacobian at rest at q (the compiled pass the controller uses)."""
    robot.points.update(q, np.zeros_like(q))
    return robot.points.position[hand.slot].copy(), hand.jacobian(robot, q).copy()


def rest_poses(robot, hand, goal, q_star, starts: int, rng) -> np.ndarray:
    """Distinct local minima of ‖q − q*‖² subject to fk(q) = goal (rad, one row each)."""

    def fk(q):
        return hand_kinematics(robot, hand, q)[0] - goal

    found = []
    for _ in range(starts):
        q0 = q_star + rng.uniform(-np.pi, np.pi, len(q_star))
        r = minimize(lambda q: np.sum((q - q_star) ** 2), q0, jac=lambda q: 2 * (q - q_star), method="SLSQP",
                     constraints=[{"type": "eq", "fun": fk}], options={"maxiter": 500, "ftol": 1e-12})
        if r.success and np.linalg.norm(fk(r.x)) < 1e-6 and not any(np.linalg.norm(r.x - f) < 1e-3 for f in found):
            found.append(r.x)
    return np.array(sorted(found, key=lambda q: np.sum((q - q_star) ** 2))).reshape(-1, len(q_star))


def null_space_residual(robot, hand, q, q_star) -> float:
    """‖N_hand (q* − q)‖: zero where the posture has nothing left to do in the hand's null space."""
    J = hand_kinematics(robot, hand, q)[1]
    return float(np.linalg.norm((np.eye(len(q)) - np.linalg.pinv(J) @ J) @ (q_star - q)))


def assess(robot, clearance, q) -> dict:
    """Largest link-clearance violation (m, ≤ 0 is clear) and largest joint-limit excess (deg)."""
    traj = SimpleNamespace(q=q[None, :], t=np.zeros(1))
    violation = max(float(np.max(g.values(traj))) for g in clearance)
    excess = float(np.rad2deg(np.max(np.maximum(robot.lower - q, q - robot.upper))))
    return {"max_violation_m": violation, "limit_excess_deg": excess}


def sphere_points(n: int, radius: float, rng) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    return radius * d / np.linalg.norm(d, axis=1, keepdims=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=300)
    ap.add_argument("--goals", type=int, default=20, help="extra goals on the tolerance sphere")
    ap.add_argument("--tolerance", type=float, default=0.02, help="m")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("runs/ghc_equilibria"))
    ap.add_argument("overrides", nargs="*", default=["experiment=lwr_table", "controller=ghc"])
    args = ap.parse_args(argv)
    try:
        robot, hand, posture, clearance = build(args.overrides)
    except ConfigError as exc:
        print(f"ghc_equilibria: error: {exc}", file=sys.stderr)
        return 2
    rng = np.random.default_rng(args.seed)
    goals = np.vstack([hand.goal, hand.goal + sphere_points(args.goals, args.tolerance, rng)])
    rows = []
    for k, goal in enumerate(goals):
        for q in rest_poses(robot, hand, goal, posture.goal, args.starts, rng):
            rows.append({"goal": k, "goal_offset_m": float(np.linalg.norm(goal - hand.goal)),
                         "cost_rad2": float(np.sum((q - posture.goal) ** 2)),
                         "null_space_residual": null_space_residual(robot, hand, q, posture.goal),
                         **assess(robot, clearance, q), **{f"q{i + 1}_deg": v for i, v in enumerate(np.rad2deg(q))}})
    table = pd.DataFrame(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    atomic_write(args.out / "ghc_equilibria.csv", lambda tmp: table.to_csv(tmp, index=False))
    if table.empty or not (table["goal"] == 0).any():
        print("ghc_equilibria: no rest pose found at p*; give more --starts", file=sys.stderr)
        return 1
    at_goal = table[table["goal"] == 0]
    for _, r in at_goal.iterrows():
        q = ", ".join(f"{r[f'q{i + 1}_deg']:.1f}" for i in range(robot.nv))
        print(f"q = [{q}] deg  ‖q − q*‖² {r.cost_rad2:.2f}  violation {r.max_violation_m:+.4f} m  "
              f"past a limit by {r.limit_excess_deg:.1f} deg")
    clear = table["max_violation_m"] <= 0
    inside = table["limit_excess_deg"] <= 0
    past = f"{table.loc[clear, 'limit_excess_deg'].min():.1f} deg" if clear.any() else "- (none is clear)"
    print(f"{len(goals)} goals ({args.goals} at {args.tolerance} m from p*), {len(table)} rest poses: "
          f"{int(clear.sum())} clear of the obstacle, {int(inside.sum())} within the joint limits, "
          f"{int((clear & inside).sum())} both; the nearest to the posture at p* violates by "
          f"{at_goal['max_violation_m'].iloc[0]:.4f} m; the clear ones are past a limit by at least {past}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
