"""scipy's SLSQP on the black box with finite-difference gradients (the thesis' fmincon-SQP analogue).

scipy drives its own loop; to fit the ask/tell contract it runs in a worker thread that
hands each point it wants evaluated to ask() and waits for tell(): strictly one at a
time, so runs are deterministic. Every function value scipy asks for, finite-difference
steps included, is one evaluation of the budget. SLSQP is restarted from where it stopped
until it reports convergence (or stops moving); then stop() turns true.
"""

from __future__ import annotations

import queue
import threading

import numpy as np
from scipy.optimize import minimize as scipy_minimize

from wbopt.optim.base import Optimizer


class _BudgetSpent(Exception):
    pass


class SLSQPBaseline(Optimizer):
    """`fd_step`: the finite-difference step in x's units (None: scipy's default, √ε_machine).

    SLSQP meets constraints only to its own tolerance, so its iterates on an active
    constraint land at g ≈ +1e-10, infeasible under g ≤ 0: scipy is given g + `margin` ≤ 0.
    """

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, fd_step: float | None = None,
                 ftol: float = 1e-10, maxiter: int = 10**6, margin: float = 1e-7):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        self.fd_step = None if fd_step is None else float(fd_step)
        self.ftol, self.maxiter = float(ftol), int(maxiter)
        self.margin = float(margin)
        self._requests: queue.Queue = queue.Queue()
        self._replies: queue.Queue = queue.Queue()
        self._cache: dict[bytes, tuple[float, np.ndarray]] = {}
        self._thread: threading.Thread | None = None
        self._finished = False
        self.message = ""
        self.restarts = 0

    # -- the scipy side (worker thread) ------------------------------------------------------
    def _evaluate(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        x = np.asarray(x, dtype=float)
        if not np.all(np.isfinite(x)):  # scipy's step from non-finite values: nothing left to try
            raise _BudgetSpent
        key = x.tobytes()
        if key not in self._cache:
            if self.evaluations + self._requests.qsize() >= self.budget:
                raise _BudgetSpent
            self._requests.put(x)
            reply = self._replies.get()
            if reply is None:
                raise _BudgetSpent
            self._cache[key] = reply
        return self._cache[key]

    def _run(self) -> None:
        bounds = [(a if np.isfinite(a) else None, b if np.isfinite(b) else None)
                  for a, b in zip(self.lower, self.upper)]
        u = self.x0.copy()
        options = {"ftol": self.ftol, "maxiter": self.maxiter}
        if self.fd_step is not None:
            options["eps"] = self.fd_step
        try:
            # SLSQP on finite differences often stops early ("Positive directional derivative
            # for linesearch"): it is restarted from where it stopped while budget remains.
            while True:
                res = scipy_minimize(lambda u: self._evaluate(u)[0], u, method="SLSQP", bounds=bounds,
                                     constraints=[{"type": "ineq",
                                                   "fun": lambda u: -(self._evaluate(u)[1] + self.margin)}],
                                     options=options)
                self.message = str(res.message)
                self.restarts += 1
                if res.success or np.array_equal(res.x, u):
                    break
                u = res.x
        except _BudgetSpent:
            self.message = "budget spent"
        finally:
            self._finished = True
            self._requests.put(None)

    # -- the ask/tell side --------------------------------------------------------------------
    def ask(self) -> np.ndarray:
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        x = self._requests.get()
        if x is None:
            return np.empty((0, self.n))
        return x[None, :]

    def _tell(self, X, costs, G) -> None:
        if len(X):
            self._replies.put((float(costs[0]), np.asarray(G[0], dtype=float)))

    def stop(self) -> bool:
        return super().stop() or self._finished

    def close(self) -> None:
        """Ends scipy's thread, also when the caller stopped telling (an evaluation raised)."""
        if self._thread is not None and self._thread.is_alive():
            self._replies.put(None)  # a waiting _evaluate raises _BudgetSpent and the thread ends
            self._thread.join(timeout=10)
