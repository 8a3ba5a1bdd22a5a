"""scipy's SLSQP on the black box with finite-difference gradients (the thesis' fmincon-SQP analogue).

Runs through `ScipyBridge` (a worker thread, one evaluation at a time). SLSQP on finite
differences often stops early ("Positive directional derivative for linesearch"): it is
restarted from where it stopped while budget remains.
"""

from __future__ import annotations

from scipy.optimize import minimize as scipy_minimize

from wbopt.optim.scipy_bridge import ScipyBridge


class SLSQPBaseline(ScipyBridge):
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

    def _solve(self, u):
        options = {"ftol": self.ftol, "maxiter": self.maxiter}
        if self.fd_step is not None:
            options["eps"] = self.fd_step
        return scipy_minimize(lambda u: self.evaluate(u)[0], u, method="SLSQP", bounds=self.scipy_bounds(),
                              constraints=[{"type": "ineq", "fun": lambda u: -(self.evaluate(u)[1] + self.margin)}],
                              options=options)
