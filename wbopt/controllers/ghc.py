"""Generalized Hierarchical Control (Liu, Tan & Padois, Autonomous Robots 2016), thesis §4.1.4.

Each task i owns its own joint acceleration q̈_i; the applied acceleration is

    q̈ = Σ_i P_i q̈_i,    P_i = I − Bᵢᵀ Aᵢ Bᵢ,

where Bᵢ orthonormalizes (Gram–Schmidt, tolerance `gram_schmidt_tol`) the Jacobians of the
other tasks j taken in decreasing priority α_ij, and Aᵢ = diag of the matching α_ij. α_ij = 1
puts task i strictly below task j (P_i is j's null-space projector), α_ij = 0 leaves i free of
j. One QP per control step, through qpsolvers, over χ = [τ; q̈_1 … q̈_k]:

    min Σ_j ‖J_j q̈_j + J̇_j q̇ − ẍ*_j‖² + λ‖χ‖²   (λ_τ ‖τ‖² + λ Σ_j ‖q̈_j‖²)
    s.t. τ = M Σ_i P_i q̈_i + C q̇ + g,   −τ_max ≤ τ ≤ τ_max,
         |q̇ + h Σ_i P_i q̈_i| ≤ q̇_max   (only when `velocity_horizon` h is set).

`torque_regularization` λ_τ defaults to λ (the paper's λ‖χ‖²). The top task's q̈_1 has a
component in its own null space that only the regularization fixes; λ_τ ≪ λ makes it the
minimum-norm one, so that 0/1 priorities give exactly q̈ = J_1⁺b_1 + N_1 q̈_2 (tests).

The k(k − 1) priorities α_ij(t) are the controller's inputs; `priority_names` lists them in
the order the parametrization must produce them (α_12, α_13, …, α_21, …).
"""

from __future__ import annotations

import numpy as np
import qpsolvers

from wbopt.controllers.base import Controller
from wbopt.controllers.ghc_kernel import generalized_projectors, ghc_qp
from wbopt.errors import ConfigError, NumericalFailure

SOLVERS = ("daqp", "proxqp", "quadprog", "osqp")


class QPFailure(NumericalFailure):
    """The GHC QP had no solution at this state (the rollout records it as failed)."""


class GHC(Controller):
    """τ from the GHC QP for the given tasks; `priority_matrix(α)` maps the k(k−1) inputs to α_ij."""

    def __init__(self, robot, tasks, regularization: float = 0.01, gram_schmidt_tol: float = 0.002,
                 solver: str = "daqp", velocity_horizon: float | None = None,
                 torque_regularization: float | None = None):
        super().__init__(robot, tasks)
        if len(self.tasks) < 2:
            raise ConfigError("tasks", [t.name for t in self.tasks], "the GHC needs at least two tasks")
        if not (np.isfinite(regularization) and regularization > 0):
            raise ConfigError("controller.regularization", regularization, "λ must be finite and > 0")
        reg_tau = regularization if torque_regularization is None else torque_regularization
        if not (np.isfinite(reg_tau) and reg_tau > 0):
            raise ConfigError("controller.torque_regularization", torque_regularization, "λ_τ must be finite and > 0")
        self.reg_tau = float(reg_tau)
        if not (np.isfinite(gram_schmidt_tol) and gram_schmidt_tol >= 0):
            raise ConfigError("controller.gram_schmidt_tol", gram_schmidt_tol, "must be finite and >= 0")
        if solver not in SOLVERS:
            raise ConfigError("controller.solver", solver, f"expected one of {list(SOLVERS)}")
        if velocity_horizon is not None and not (np.isfinite(velocity_horizon) and velocity_horizon > 0):
            raise ConfigError("controller.velocity_horizon", velocity_horizon, "must be null or > 0 (s)")
        self.reg, self.tol, self.solver = float(regularization), float(gram_schmidt_tol), solver
        self.velocity_horizon = None if velocity_horizon is None else float(velocity_horizon)
        k, n = len(self.tasks), robot.nv
        self._pairs = [(i, j) for i in range(k) for j in range(k) if j != i]
        self._alpha = np.zeros((k, k))
        self.lb = np.concatenate([-robot.effort, np.full(n * k, -np.inf)])
        self.ub = np.concatenate([robot.effort, np.full(n * k, np.inf)])
        self.last_solution = None  # qpsolvers Solution of the latest step (tests read its duals)

    @property
    def priority_names(self) -> list[str]:
        """α_ij as '<task i>_under_<task j>': how far task i is projected into j's null space."""
        return [f"{self.tasks[i].name}_under_{self.tasks[j].name}" for i, j in self._pairs]

    @property
    def idle_priorities(self) -> np.ndarray:
        """All α_ij = 1: every task projected into every other's null space, so none moves the
        robot where the others do not allow it (α = 0 would instead add all tasks at once)."""
        return np.ones(len(self._pairs))

    def priority_matrix(self, alpha) -> np.ndarray:
        a = np.asarray(alpha, dtype=float).reshape(-1)
        if a.size != len(self._pairs):
            raise ValueError(f"expected {len(self._pairs)} priorities {self.priority_names}, got {a.size}")
        for (i, j), value in zip(self._pairs, a):
            self._alpha[i, j] = value
        return self._alpha

    def problem(self, q: np.ndarray, v: np.ndarray, t: float, alpha) -> tuple[qpsolvers.Problem, np.ndarray]:
        """The QP at state (q, v) and the projectors P (k, n, n); kinematics updated here."""
        A, b, rows = self.stacked(q, v, t)
        return self._qp(v, alpha, A, b, rows)

    def _qp(self, v, alpha, A, b, rows) -> tuple[qpsolvers.Problem, np.ndarray]:
        robot = self.robot
        P = generalized_projectors(A, rows, self.priority_matrix(alpha), self.tol)
        H, g, E, e = ghc_qp(robot.data.M, robot.data.nle, A, b, rows, P, self.reg, self.reg_tau)
        G = h = None
        if self.velocity_horizon is not None:
            Gv = np.zeros((robot.nv, H.shape[0]))
            Gv[:, robot.nv:] = self.velocity_horizon * np.concatenate(list(P), axis=1)
            G = np.vstack([Gv, -Gv])
            h = np.concatenate([robot.velocity - v, robot.velocity + v])
        return qpsolvers.Problem(H, g, G, h, E, e, self.lb, self.ub), P

    def _torque(self, q, v, t, alpha, A, b, rows) -> np.ndarray:
        problem, _ = self._qp(v, alpha, A, b, rows)
        solution = qpsolvers.solve_problem(problem, solver=self.solver)
        self.last_solution = solution
        if not solution.found:
            raise QPFailure(f"GHC QP ({self.solver}) found no solution")
        return solution.x[:self.robot.nv].copy()
