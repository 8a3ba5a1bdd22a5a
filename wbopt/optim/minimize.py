"""`minimize`: any registered optimizer on a Python function returning (f, g) or (f, g, h), or on
an objective and a separate constraint function (`constraints=`), which lets a method that
never looks at an infeasible point's cost skip computing it (COCO counts f and g calls apart)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from wbopt.optim.base import sanitize


@dataclass
class MinimizeResult:
    """Best feasible x (the least violating one if none was feasible) and the history."""

    x: np.ndarray
    f: float
    g: np.ndarray
    h: np.ndarray
    feasible: bool
    evaluations: int
    history: pd.DataFrame  # eval, f, max_violation, feasible, best_f


def _split(out) -> tuple[float, np.ndarray, np.ndarray]:
    if not isinstance(out, tuple) or len(out) not in (2, 3):
        raise ValueError("fun(x) must return (f, g) or (f, g, h)")
    f, g = float(out[0]), np.atleast_1d(np.asarray(out[1], dtype=float))
    h = np.atleast_1d(np.asarray(out[2], dtype=float)) if len(out) == 3 else np.zeros(0)
    return f, g, h


def minimize(fun, x0, *, method: str = "cca", sigma0: float = 0.1, budget: int = 1000, seed: int = 1,
             bounds=None, eps_eq: float = 1e-4, constraints=None, stop=None,
             **options) -> MinimizeResult:
    """Minimize f subject to g ≤ 0 (and |h| ≤ eps_eq for equalities) with `method`.

    `sigma0` is relative to the box width per coordinate when `bounds` = (lower, upper) is
    given, absolute otherwise. Equalities are handed to the optimizers as the inequalities
    |h_j| − eps_eq ≤ 0. `options` go to the optimizer's constructor. With `constraints`
    (x ↦ g or (g, h)), `fun` returns f alone and is called first on g: for an infeasible x
    only if the method reads infeasible costs (`needs_infeasible_cost`); otherwise its f is
    +inf, not computed. `stop()`, checked before each ask, ends the run early when true
    (COCO's budget counts f and g calls, not evaluations).
    """
    from wbopt.optim import REGISTRY

    entry = REGISTRY.method(method)
    x0 = np.asarray(x0, dtype=float).reshape(-1)
    opt = entry.make(x0.size, x0, sigma0, bounds, seed, budget, **options)
    rows, seen = [], []  # seen: (x, g, h) of every evaluation, to return the best one's g and h
    try:
        _loop(fun if constraints is None else _lazy(fun, constraints, opt, eps_eq), opt, eps_eq, rows, seen,
              stop or (lambda: False))
    finally:
        opt.close()  # also when fun raised: no thread is left waiting
    history = pd.DataFrame(rows)
    history["best_f"] = history["f"].where(history["feasible"]).cummin().ffill()  # NaN until feasible
    res = opt.result  # best feasible, or least violating: the optimizers keep it
    _, g, h = next(item for item in seen if np.array_equal(item[0], res.x))
    return MinimizeResult(res.x, res.cost, g, h, res.feasible, res.evaluations, history)


def _lazy(objective, constraints, opt, eps_eq: float):
    """(f, g, h) with f computed only when the optimizer will read it."""
    def fun(x):
        out = constraints(x)
        g, h = (out if isinstance(out, tuple) else (out, np.zeros(0)))
        g, h = np.atleast_1d(np.asarray(g, float)), np.atleast_1d(np.asarray(h, float))
        violated = bool(np.any(~(g <= 0))) or bool(np.any(~(np.abs(h) <= eps_eq)))
        f = float(objective(x)) if opt.needs_infeasible_cost or not violated else np.inf
        return f, g, h
    return fun


def _loop(fun, opt, eps_eq: float, rows: list, seen: list, stop) -> None:
    while not opt.stop() and not stop():
        X = np.atleast_2d(opt.ask())
        fs, G = [], []
        for x in X:
            f, g, h = _split(fun(x))
            (f,), (g_all,) = sanitize([f], np.concatenate([g, np.abs(h) - eps_eq])[None])  # as the optimizer sees them
            rows.append({"eval": len(rows) + 1, "f": f, "max_violation": float(max(0.0, g_all.max(initial=0.0))),
                         "feasible": bool(np.all(g_all <= 0) and np.isfinite(f))})
            seen.append((x.copy(), g, h))
            fs.append(f)
            G.append(g_all)
        opt.tell(X, np.asarray(fs), np.asarray(G))
