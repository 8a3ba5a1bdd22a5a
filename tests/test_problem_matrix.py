"""Every optimizer on every small analytic problem, from the thesis' start, 3000 evaluations (150
for the model-based methods, their registry's test_budget):
the best feasible f is within a stated relative distance of f* (and never below it)."""

import numpy as np
import pytest

from wbopt.optim import REGISTRY, minimize
from wbopt.optim.problems import PROBLEMS

# relative error (f − f*)/|f*| allowed, seed 1; measured values are 3-100× smaller. bootstrap_cca
# from these feasible starts is cca after one bootstrap evaluation (the cca bound holds).
TOL = {
    "tr2": {"cca": 1e-9, "cmaes": 1e-9, "cmaes_vc": 1e-4, "cmaes_ac": 1e-5, "oneplusone": 1e-9, "slsqp": 1e-6,
            "pycma_al": 1e-9},
    "g06": {"cca": 1e-9, "cmaes_vc": 0.1, "cmaes_ac": 1e-4, "oneplusone": 1e-6, "slsqp": 1e-6, "pycma_al": 1e-9},
    "hb": {"cca": 1e-9, "cmaes": 1e-6, "cmaes_vc": 1e-2, "cmaes_ac": 1e-6, "oneplusone": 0.1, "slsqp": 1e-6,
           "pycma_al": 1e-9},
    "schwefel240": {"cca": 1e-9, "cmaes": 5e-3, "cmaes_vc": 2e-2, "cmaes_ac": 5e-3, "oneplusone": 0.3,
                    "slsqp": 0.1, "pycma_al": 5e-3},
}
for tol in TOL.values():
    tol["bootstrap_cca"] = tol["cca"]
# cca_al (150 cca evaluations, then the AL) measured at seed 1: tr2 6.7e-16, g06 1.8e-11, hb 1.9e-11, schwefel240
# 4.2e-4 (the AL's own 3.5e-4 there: its last 2850 evaluations are the AL's)
for problem, cca_al in [("tr2", 1e-9), ("g06", 1e-9), ("hb", 1e-9), ("schwefel240", 5e-3)]:
    TOL[problem]["cca_al"] = cca_al
# cca_al_sqp, seed 1: cca_al's values on tr2, g06 and hb (the polish adds nothing there), schwefel240 2.2e-13 (the
# polish finishes what the AL approaches linearly: cca_al 4.2e-4)
for problem in TOL:
    TOL[problem]["cca_al_sqp"] = 1e-9
# pycma_al_ipop, seed 1: tr2 5.4e-13 (it restarts there once the AL's best stops improving by 1e-12 relative; the
# AL alone goes on to 4e-15), g06 1.4e-13 and schwefel240 3.5e-4 (no restart: pycma_al's own), hb 8.8e-11
for problem, ipop in [("tr2", 1e-9), ("g06", 1e-9), ("hb", 1e-9), ("schwefel240", 5e-3)]:
    TOL[problem]["pycma_al_ipop"] = ipop
# measured at seed 1 (tr2, g06, hb, schwefel240): cobyqa ≤ 4e-8; cbo 3.2e-5, 3.0e-4, 4.7e-6, 0; bocma 3.1e-6,
# 7.8e-3, 5.8e-7, 0; cca_gp 7.9e-6, 3.6e-5, 2.0e-7, 0 (the GP methods' margins are wider: BLAS threads change them;
# with the suite's one BLAS thread cbo ends 8.3e-3 above g06's f*, a different path of its GP fits)
for problem, cobyqa, cbo, bocma, cca_gp in [("tr2", 1e-6, 1e-3, 1e-4, 1e-4), ("g06", 1e-6, 2e-2, 5e-2, 1e-3),
                                            ("hb", 1e-6, 1e-4, 3e-4, 1e-5), ("schwefel240", 1e-9, 1e-9, 1e-9, 1e-9)]:
    TOL[problem].update(cobyqa=cobyqa, cbo=cbo, bocma=bocma, cca_gp=cca_gp)
# optuna_gp (the bo extra; skipped without it; startup 10), measured at seed 1 with one BLAS thread: tr2 2.1e-4, g06 1.8e-2,
# hb 7.6e-7, schwefel240 2.6e-5
for problem, optuna_gp in [("tr2", 1e-3), ("g06", 5e-2), ("hb", 1e-5), ("schwefel240", 1e-4)]:
    TOL[problem]["optuna_gp"] = optuna_gp
# scbo_gp (SCBO on wbopt's GPs, 150 evaluations), measured at seed 1 with one BLAS thread: tr2 2.8e-4, g06 5.4e-2
# (Thompson draws rarely land in g06's thin feasible crescent), hb 1.8e-4, schwefel240 1.3e-3
for problem, scbo_gp in [("tr2", 1e-3), ("g06", 0.2), ("hb", 1e-3), ("schwefel240", 5e-3)]:
    TOL[problem]["scbo_gp"] = scbo_gp
CASES = [(p, m) for p in TOL for m in REGISTRY.methods()]


@pytest.mark.parametrize("problem,method", CASES)
def test_method_on_problem(problem, method):
    p = PROBLEMS[problem]
    res = minimize(p, p.x0, method=method, budget=REGISTRY[method].test_budget, seed=1, bounds=(p.lower, p.upper))
    if method not in TOL[problem]:
        # documented limitation: the death-penalty CMA-ES samples nothing feasible in g06's
        # thin feasible crescent around the start, so it has no feasible solution at all
        assert (problem, method) == ("g06", "cmaes") and not res.feasible
        return
    assert res.feasible and np.all(res.g <= 0)
    rel = (res.f - p.f_star) / abs(p.f_star)
    assert -1e-12 <= rel <= TOL[problem][method], rel
