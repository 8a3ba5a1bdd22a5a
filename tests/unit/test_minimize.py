"""The Python API on the analytic problems: known optima, feasibility, equalities, determinism."""

import numpy as np
import pytest

from wbopt.optim import minimize
from wbopt.optim.problems import PROBLEMS


@pytest.mark.parametrize("name,method,budget,rtol", [
    ("g06", "cca", 3000, 1e-4), ("g07", "cca", 5000, 2e-2), ("g09", "cca", 5000, 1e-3),
    ("tr2", "cca", 1000, 1e-6), ("schwefel240", "cca", 3000, 1e-6), ("hb", "cca", 3000, 1e-4),
    ("tr2", "cmaes", 1000, 1e-6),
])  # (1+1)-CMA-ES reaches g06's f* from most seeds, not all: a rate over seeds, in test_problem_matrix
def test_reaches_f_star_from_the_thesis_start(name, method, budget, rtol):
    p = PROBLEMS[name]
    kw = {"death_cost": 1e9} if method == "cmaes" else {}
    res = minimize(p, p.x0, method=method, sigma0=0.1, budget=budget, seed=1, bounds=(p.lower, p.upper), **kw)
    assert res.feasible and np.all(res.g <= 0) and res.evaluations == budget
    assert res.f >= p.f_star - 1e-6 * abs(p.f_star)  # cannot beat the optimum while feasible
    assert res.f == pytest.approx(p.f_star, rel=rtol)


def test_history_columns_and_monotone_best():
    p = PROBLEMS["g06"]
    res = minimize(p, p.x0, method="cca", budget=300, bounds=(p.lower, p.upper))
    assert list(res.history.columns) == ["eval", "f", "max_violation", "feasible", "best_f"]
    assert res.history["best_f"].is_monotonic_decreasing and len(res.history) == 300


def test_equality_constraints_are_honoured_within_eps():
    # min x² + y² s.t. x + y = 1  →  (0.5, 0.5), f* = 0.5
    res = minimize(lambda x: (float(x @ x), np.zeros(0), np.array([x[0] + x[1] - 1.0])), [2.0, -1.0],
                   method="cca", sigma0=0.5, budget=3000, seed=2, eps_eq=1e-3)
    assert res.feasible and abs(res.h[0]) <= 1e-3
    assert res.f == pytest.approx(0.5, abs=2e-3)


def test_unbounded_and_seeded():
    fun = lambda x: (float(np.sum((x - 3) ** 2)), np.array([x[0] - 2.0]))  # noqa: E731 - x0 ≤ 2
    a = minimize(fun, np.zeros(3), method="cca", sigma0=1.0, budget=800, seed=4)
    b = minimize(fun, np.zeros(3), method="cca", sigma0=1.0, budget=800, seed=4)
    assert a.f == pytest.approx(1.0, abs=1e-6) and a.x[0] <= 2.0
    assert a.history.equals(b.history)
    c = minimize(fun, np.zeros(3), method="cmaes", sigma0=1.0, budget=800, seed=4, death_cost=1e9)
    assert c.feasible and c.f == pytest.approx(1.0, abs=1e-4)
