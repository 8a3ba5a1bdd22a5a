"""Every optimizer on every small analytic problem, from the thesis' start, 3000 evaluations (60
for the model-based methods: tests/optimizer_tolerances.py):
the best feasible f is within a stated relative distance of f* (and never below it)."""

import numpy as np
import pytest

from tests.optimizer_tolerances import analytic_budget
from wbopt.optim import REGISTRY, minimize
from wbopt.optim.problems import PROBLEMS

# Relative error (f − f*)/|f*| allowed at seed 1. Another CPU rounds differently, and a few ulps early on send
# the search down another path: seed 1 there is in effect another seed. So a bound must hold for any seed, not
# for the seed-1 path of the machine it was set on. The derivative-free methods' bounds are about 3× the worst
# of seeds 1-10 on one CPU (1-30 for the wide ones: cmaes and oneplusone on hb and schwefel240, cmaes_ac on
# schwefel240), and below the start's own error (tr2 8, g06 0.20, hb 0.094, schwefel240 0.22) so that a search
# that makes no progress fails; where both cannot be had (oneplusone on hb and schwefel240, whose seeds spread
# little), between the two. bootstrap_cca from these feasible starts is cca after one bootstrap evaluation (the
# cca bound holds). None: no per-seed bound holds below the start (see RATES).
TOL = {
    # seeds 1-10: cmaes_vc ≤ 3.4e-5, cmaes_ac ≤ 8.9e-7; the rest ≤ 1e-7 (slsqp, cobyqa), ≤ 6e-11 otherwise
    "tr2": {"cca": 1e-9, "cmaes": 1e-9, "cmaes_vc": 3e-4, "cmaes_ac": 1e-5, "oneplusone": 1e-9, "slsqp": 1e-6,
            "pycma_al": 1e-9},
    # cmaes_vc seeds 1-10: 4.8e-3 to 3.4e-2. oneplusone: 96 of seeds 1-100 reach 1e-6, two stall at 6.8e-5 and
    # 1.2e-2; cmaes_ac: 19 of seeds 1-20 end below 5e-6, one stalls at 0.39 (above the start's error). cmaes:
    # see test_method_on_problem
    "g06": {"cca": 1e-9, "cmaes_vc": 0.1, "cmaes_ac": None, "oneplusone": 5e-2, "slsqp": 1e-6, "pycma_al": 1e-9},
    # seeds 1-30: cmaes 1.9e-11 to 3.2e-5, oneplusone 7.7e-5 to 3.8e-2; seeds 1-10: cmaes_ac ≤ 1.5e-7,
    # cmaes_vc ≤ 3.3e-3, cca and pycma_al ≤ 1.5e-10
    "hb": {"cca": 1e-9, "cmaes": 1e-4, "cmaes_vc": 1e-2, "cmaes_ac": 1e-6, "oneplusone": 0.08, "slsqp": 1e-6,
           "pycma_al": 1e-9},
    # seeds 1-30: cmaes 4.4e-4 to 5.8e-2 (median 2.0e-3), cmaes_ac 6.5e-5 to 4.7e-3, oneplusone 4.8e-2 to 0.13;
    # seeds 1-10: cmaes_vc ≤ 3.7e-3, pycma_al ≤ 1.8e-3
    "schwefel240": {"cca": 1e-9, "cmaes": 0.18, "cmaes_vc": 2e-2, "cmaes_ac": 2e-2, "oneplusone": 0.2,
                    "slsqp": 0.1, "pycma_al": 1e-2},
}
for tol in TOL.values():
    tol["bootstrap_cca"] = tol["cca"]
# cca_al (150 cca evaluations, then the AL), seeds 1-10: tr2 ≤ 5.5e-14, g06 2.4e-11, hb ≤ 1.4e-10, schwefel240
# 1.0e-4 to 1.2e-3 (its last 2850 evaluations are the AL's)
for problem, cca_al in [("tr2", 1e-9), ("g06", 1e-9), ("hb", 1e-9), ("schwefel240", 5e-3)]:
    TOL[problem]["cca_al"] = cca_al
# cca_al_sqp, seeds 1-10: cca_al's values on tr2, g06 and hb (the polish adds nothing there), schwefel240 2.2e-13
# (the polish finishes what the AL approaches linearly)
for problem in TOL:
    TOL[problem]["cca_al_sqp"] = 1e-9
# pycma_al_ipop, seeds 1-10: tr2 ≤ 3.9e-11 (it restarts there once the AL's best stops improving by 1e-12
# relative), g06 ≤ 3.5e-11, hb ≤ 1.5e-10, schwefel240 pycma_al's own (no restart)
for problem, ipop in [("tr2", 1e-9), ("g06", 1e-9), ("hb", 1e-9), ("schwefel240", 1e-2)]:
    TOL[problem]["pycma_al_ipop"] = ipop
# cobyqa (deterministic: the seed does not enter), seeds 1-10 alike: ≤ 1e-7
for problem, cobyqa in [("tr2", 1e-6), ("g06", 1e-6), ("hb", 1e-6), ("schwefel240", 1e-9)]:
    TOL[problem]["cobyqa"] = cobyqa
# The model-based methods (60 evaluations; their GP fits are slow, so fewer seeds), seeds 1-3, bounds about 3×
# the worst or more and below the start's error: tr2 cbo ≤ 7.8e-5, bocma 5.9e-5 to 1.2e-3, cca_gp ≤ 4.3e-5
# (≤ 5.5e-4 at 50), scbo_gp 3.7e-5 to 5.0e-3; g06 cbo 4.0e-3 to 1.3e-2, cca_gp 6.4e-4 to 1.6e-2; hb cbo ≤ 2.1e-5,
# bocma 3.0e-5 to 8.5e-5 (≤ 4.1e-3 at 50), cca_gp 2.0e-5 to 2.5e-4, scbo_gp 1.2e-4 to 2.0e-3; schwefel240 cbo 0
# (from 20 on), bocma 0 to 1.0e-3, cca_gp 0 (from 50 on; ≤ 1.2e-2 at 40), scbo_gp 2.5e-3 to 3.8e-3.
# g06's thin feasible crescent: scbo_gp 5.4e-2 to 0.12 (Thompson draws rarely land in it; the bound lies between 3×
# that and the start's 0.197, as oneplusone's on hb), bocma at 150 evaluations (analytic_budget) ≤ 9.5e-3.
# Their paths also change with the BLAS kernel, as every method's does (docs/determinism.md).
for problem, cbo, bocma, cca_gp, scbo_gp in [("tr2", 1e-3, 5e-3, 1e-3, 2e-2), ("g06", 5e-2, 5e-2, 5e-2, 0.18),
                                             ("hb", 1e-4, 1e-3, 1e-3, 6e-3),
                                             ("schwefel240", 1e-9, 5e-3, 2e-2, 1e-2)]:
    TOL[problem].update(cbo=cbo, bocma=bocma, cca_gp=cca_gp, scbo_gp=scbo_gp)
# optuna_gp (the bo extra; skipped without it; startup 10, 150 evaluations), measured at seed 1 with one BLAS
# thread: tr2 2.1e-4, g06 1.8e-2, hb 7.6e-7, schwefel240 2.6e-5
for problem, optuna_gp in [("tr2", 1e-3), ("g06", 5e-2), ("hb", 1e-5), ("schwefel240", 1e-4)]:
    TOL[problem]["optuna_gp"] = optuna_gp
# scbo (the bo extra: SCBO on BoTorch's GPs; skipped without it, 150 evaluations): not measured here. The bounds
# are scbo_gp's at 150 evaluations (the same method on wbopt's GPs), seeds 1-3: g06 8.7e-3 to 5.4e-2, hb 1.2e-4
# to 2.5e-4; seed 1: tr2 2.8e-4, schwefel240 1.3e-3
for problem, scbo in [("tr2", 1e-3), ("g06", 0.2), ("hb", 1e-3), ("schwefel240", 5e-3)]:
    TOL[problem]["scbo"] = scbo
CASES = [(p, m) for p in TOL for m in REGISTRY.methods()]
# Per seed these end either at f* or stalled far from it on g06's thin feasible crescent, which seeds stall
# depending on the CPU's rounding: their precision is a rate over seeds. (problem, method): relative error.
RATES = {("g06", "oneplusone"): 1e-6, ("g06", "cmaes_ac"): 1e-4}


@pytest.mark.parametrize("problem,method", CASES)
def test_method_on_problem(problem, method):
    p = PROBLEMS[problem]
    res = minimize(p, p.x0, method=method, budget=analytic_budget(method, problem), seed=1, bounds=(p.lower, p.upper))
    rel = (res.f - p.f_star) / abs(p.f_star)
    if method not in TOL[problem]:
        # documented limitation: the death-penalty CMA-ES rarely samples g06's thin feasible crescent around the
        # start (6 of seeds 1-10 found no feasible point, 2 reached f*), so whether seed 1 does is the CPU's luck
        assert (problem, method) == ("g06", "cmaes")
        assert not res.feasible or (np.all(res.g <= 0) and rel >= -1e-12)
        return
    assert res.feasible and np.all(res.g <= 0)
    tol = TOL[problem][method]
    assert -1e-12 <= rel <= (np.inf if tol is None else tol), rel


@pytest.mark.parametrize("problem,method", list(RATES))
def test_heavy_tailed_methods_reach_f_star_from_most_seeds(problem, method):
    """At least 15 of seeds 1-20 within RATES' error in the test budget (measured on one CPU: g06 oneplusone
    96 of seeds 1-100, at most 2400 evaluations; cmaes_ac 19 of seeds 1-20, at most 1740). A miss rate of 10 % per
    seed fails this 1 % of the time (5 %: 3e-4); a method that gets there from half the seeds passes 2 %."""
    p = PROBLEMS[problem]
    target = p.f_star + RATES[(problem, method)] * abs(p.f_star)
    reached = 0
    for seed in range(1, 21):
        res = until_below(p, target, method=method, budget=analytic_budget(method, problem), seed=seed,
                          bounds=(p.lower, p.upper))
        assert res.feasible and np.all(res.g <= 0) and res.f >= p.f_star - 1e-12 * abs(p.f_star)
        reached += res.f <= target
    assert reached >= 15, reached


def until_below(p, target, **kw):
    """minimize(p, p.x0, **kw), stopped once a feasible f ≤ target was evaluated: a seed that gets there costs
    its evaluations to it, not the whole budget."""
    best = [np.inf]

    def problem(x):
        f, g = p(x)
        if np.all(g <= 0):
            best[0] = min(best[0], f)
        return f, g

    return minimize(problem, p.x0, stop=lambda: best[0] <= target, **kw)
