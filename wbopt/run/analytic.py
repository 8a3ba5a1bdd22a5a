"""An analytic test problem as the runner's black box (the BlackBox protocol, as RolloutProblem)."""

from __future__ import annotations

import numpy as np

from wbopt.objectives import BestRecord, Evaluation


class AnalyticBlackBox:
    """x ↦ (fitness = −f, cost = f, g); `final_error` is the distance ‖x − x*‖."""

    def __init__(self, problem):
        self.problem = problem
        _, g = problem(problem.x0)
        self.constraint_names = [f"g{j + 1}" for j in range(len(g))]

    @property
    def dimension(self) -> int:
        return self.problem.dimension

    @property
    def bounds(self):
        return self.problem.lower, self.problem.upper

    @property
    def start(self) -> np.ndarray:
        return self.problem.x0.copy()

    def report(self, ev: Evaluation) -> dict:
        """The known optimum, for the thesis' §3.8.1 metrics."""
        return {"f": ev.cost, "x_star": self.problem.x_star.tolist(), "f_star": self.problem.f_star,
                "distance_to_x_star": ev.final_error}

    def parameter_names(self) -> list[str]:
        return [f"x{i + 1}" for i in range(self.dimension)]

    def evaluate(self, x) -> Evaluation:
        f, g = self.problem(x)
        return Evaluation(-f, f, g, bool(np.all(g <= 0)), "ok", "",
                          float(np.linalg.norm(np.asarray(x) - self.problem.x_star)))

    def record(self, x) -> BestRecord:
        ev = self.evaluate(x)
        return BestRecord(ev, self.report(ev))
