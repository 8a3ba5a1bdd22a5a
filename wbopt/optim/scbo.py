"""Scalable constrained BO (SCBO, Eriksson & Poloczek 2021) on BoTorch, for comparison with cbo,
bocma and optuna_gp (the optional `bo` extra: botorch and torch; not in the default install).

A trust region in the unit cube, centred at the best point so far (the best feasible one, or
the least violating one while none is feasible), its side `length` scaled per coordinate by
the cost GP's length scales (TuRBO's). Each ask draws `candidates` points in it (scrambled
Sobol; each changes a random subset of the centre's coordinates, on average min(20, n) of
them) and returns the one BoTorch's `ConstrainedMaxPosteriorSampling` picks: one joint
posterior draw of the cost and the constraints, the best-cost candidate among those the draw
calls feasible, the least violating one if it calls none feasible. `success_tolerance`
improvements in a row double the length (up to `length_max`), `failure_tolerance` steps
without one halve it; below `length_min` it starts again at `length_init` around the same
centre (the paper ends the run there; here the budget decides). The GPs (Matérn 5/2 ARD, one
per output, outputs standardized) get their hyperparameters by maximum likelihood every
`refit_every` asks and keep them in between (a fit that fails on near-duplicate points keeps
the last one; a joint draw that fails falls back to a random candidate of the region; both are
counted, `failed_fits` and `failed_draws`). The first `initial_points` asks are cbo's Sobol
design at the same seed. Non-finite values are told as the largest finite ones seen (as in
optuna_gp). Posterior draws come from torch's generator, seeded per ask from the run seed
inside `torch.random.fork_rng`, so the run is reproducible and the global stream untouched.
"""

from __future__ import annotations

import importlib.util
import warnings

import numpy as np

from wbopt.errors import ConfigError
from wbopt.nonfinite import fill_non_finite, running_max
from wbopt.optim.base import Optimizer, derive_seed
from wbopt.optim.cbo import check_box, initial_design
from wbopt.optim.trust_region import TrustRegion, beats, perturbed_candidates

INSTALL = "needs the bo extra: pip install 'wbopt[bo]' (botorch with torch)"


class SCBO(Optimizer):
    @classmethod
    def missing(cls) -> str | None:
        found = all(importlib.util.find_spec(m) is not None for m in ("torch", "botorch", "gpytorch"))
        return None if found else INSTALL

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, initial_points: int = 5,
                 use_x0: bool = True, candidates: int | None = None, length_init: float = 0.8,
                 length_min: float = 0.5**7, length_max: float = 1.6, success_tolerance: int = 3,
                 failure_tolerance: int | None = None, refit_every: int = 1):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        if self.missing():
            raise ConfigError("optimizer.name", "scbo", INSTALL)
        check_box(self, "optimizer.bounds")
        for key, value in (("initial_points", initial_points), ("refit_every", refit_every),
                           ("candidates", 1 if candidates is None else candidates)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ConfigError(f"optimizer.make.{key}", value, "must be an integer >= 1")
        self.region = TrustRegion(length_init, length_min, length_max, success_tolerance,
                                  max(4, self.n) if failure_tolerance is None else failure_tolerance)
        self.candidates = candidates if candidates is not None else min(1000, 100 * self.n)
        self.refit_every = refit_every
        self._design = list(initial_design(self.n, initial_points, self.lower, self.upper, seed,
                                           self.x0 if use_x0 else None))
        self._U, self._cost, self._G = [], [], []  # every told point: unit-cube x, cost, g (finite)
        self._largest_cost, self._largest_g = None, None
        self._hyper, self._asks = None, 0  # fitted state dicts per output, reused between refits
        self.failed_fits, self.failed_draws = 0, 0  # numerical failures met and worked around

    # -- data -------------------------------------------------------------------------------
    def _best_index(self) -> int:
        """The best feasible point, else the least violating one."""
        G, cost = np.array(self._G), np.array(self._cost)
        violation = np.maximum(G, 0.0).sum(axis=1)
        feasible = violation <= 0
        return int(np.argmin(np.where(feasible, cost, np.inf))) if feasible.any() else int(np.argmin(violation))

    def _tell(self, X, costs, G) -> None:
        before = self._best_index() if self._U else None
        for x, c, g in zip(X, costs, G):
            self._largest_cost = running_max(self._largest_cost, np.array([c]))
            self._largest_g = running_max(self._largest_g, g)
            self._U.append((x - self.lower) / (self.upper - self.lower))
            self._cost.append(float(fill_non_finite(np.array([c]), self._largest_cost)[0]))
            self._G.append(fill_non_finite(np.asarray(g, float), self._largest_g))
        if before is not None and not self._design:
            self.region.update(self._improved(before))

    def _improved(self, before: int) -> bool:
        g_old, g_new = np.maximum(self._G[before], 0).sum(), np.maximum(self._G[-1], 0).sum()
        return beats(self._cost[-1], g_new, self._cost[before], g_old)

    # -- models -----------------------------------------------------------------------------
    def _models(self, torch):
        from botorch.exceptions.errors import ModelFittingError
        from botorch.fit import fit_gpytorch_mll
        from botorch.models import SingleTaskGP
        from botorch.models.transforms.outcome import Standardize
        from gpytorch.constraints import Interval
        from gpytorch.kernels import MaternKernel, ScaleKernel
        from gpytorch.likelihoods import GaussianLikelihood
        from gpytorch.mlls import ExactMarginalLogLikelihood

        U = torch.tensor(np.array(self._U), dtype=torch.double)
        outputs = [-np.array(self._cost)] + list(np.array(self._G).T)  # SCBO maximizes; c ≤ 0 is feasible
        if self._hyper is None:
            self._hyper = [None] * len(outputs)
        refit = self._asks % self.refit_every == 0
        models = []
        for k, y in enumerate(outputs):
            Y = torch.tensor(y, dtype=torch.double).reshape(-1, 1)
            kernel = ScaleKernel(MaternKernel(nu=2.5, ard_num_dims=self.n, lengthscale_constraint=Interval(0.005, 4.0)))
            likelihood = GaussianLikelihood(noise_constraint=Interval(1e-8, 1e-3))
            model = SingleTaskGP(U, Y, covar_module=kernel, likelihood=likelihood, outcome_transform=Standardize(m=1))
            if refit or self._hyper[k] is None:
                try:
                    with warnings.catch_warnings():  # an L-BFGS-B stop short of tolerance is not an error here
                        warnings.simplefilter("ignore")
                        fit_gpytorch_mll(ExactMarginalLogLikelihood(model.likelihood, model))
                    self._hyper[k] = model.state_dict()
                except ModelFittingError:  # near-duplicate points: keep the last fit (or the defaults)
                    self.failed_fits += 1
                    refit = False
            if not refit and self._hyper[k] is not None:
                # the last fit's hyperparameters; the outcome transform is refitted by the constructor
                model.load_state_dict({k2: v for k2, v in self._hyper[k].items() if "outcome_transform" not in k2},
                                      strict=False)
            model.eval()
            models.append(model)
        return models

    # -- ask --------------------------------------------------------------------------------
    def _candidates(self, torch, centre, lo, hi) -> np.ndarray:
        sobol = torch.quasirandom.SobolEngine(self.n, scramble=True, seed=derive_seed(self.seed, f"sobol{self._asks}"))
        pert = lo + (hi - lo) * sobol.draw(self.candidates, dtype=torch.double).numpy()
        return perturbed_candidates(centre, pert, np.random.default_rng(derive_seed(self.seed, f"mask{self._asks}")))

    def ask(self) -> np.ndarray:
        if self._design:
            return self._design.pop(0)[None, :]
        import torch
        from botorch.generation.sampling import ConstrainedMaxPosteriorSampling
        from botorch.models import ModelListGP
        from linear_operator.utils.errors import NotPSDError

        with torch.random.fork_rng():
            torch.manual_seed(derive_seed(self.seed, f"scbo{self._asks}"))
            models = self._models(torch)
            centre = np.array(self._U[self._best_index()])
            lengthscale = models[0].covar_module.base_kernel.lengthscale.detach().numpy().reshape(-1)
            lo, hi = self.region.bounds(centre, lengthscale)
            cand = torch.tensor(self._candidates(torch, centre, lo, hi), dtype=torch.double)
            pick = ConstrainedMaxPosteriorSampling(models[0], ModelListGP(*models[1:]), replacement=False)
            with torch.no_grad(), warnings.catch_warnings():
                warnings.simplefilter("ignore")  # linear_operator's jitter notes on near-duplicate candidates
                try:
                    u = pick(cand, num_samples=1).numpy().reshape(-1)
                except NotPSDError:  # no joint draw: a candidate of the region at random
                    self.failed_draws += 1
                    u = cand[np.random.default_rng(derive_seed(self.seed, f"draw{self._asks}")).integers(len(cand))].numpy()
        self._asks += 1
        return (self.lower + u * (self.upper - self.lower))[None, :]
