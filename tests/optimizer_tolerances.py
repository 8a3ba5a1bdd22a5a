"""What the tests give each registered optimizer: evaluations on the analytic problems, and the
half-space sphere's dimension, evaluations and tolerance. Test data, not the methods' own: the
registry says what a method is (model-based, deterministic, a baseline)."""

from wbopt.optim import REGISTRY

# The model-based methods fit GPs at every ask (a third of a second, not µs), so the tests give them 60
# evaluations, not 3000. optuna_gp and scbo (the bo extra, skipped where it is not installed) keep 150: their
# bounds were set at 150 and are not measured here.
# bocma on g06 keeps 150 too: its particles find g06's thin feasible crescent late (seeds 1-3 left the start's
# error at 60, 90 and more than 120 evaluations).
MODEL_BASED_BUDGET = 60
BUDGETS = {"optuna_gp": 150, "scbo": 150, ("g06", "bocma"): 150}


def analytic_budget(name: str, problem: str | None = None) -> int:
    """Evaluations the tests give `name` on the analytic problem `problem` (tests/unit/test_problem_matrix.py)."""
    default = MODEL_BASED_BUDGET if REGISTRY[name].model_based else 3000
    return BUDGETS.get((problem, name), BUDGETS.get(name, default))


# min ‖x‖² s.t. x_1 ≥ 1 from 2·1 (tests/unit/test_optim.py): name → (dimension, evaluations, f − f* allowed).
# 10-D, 3000 evaluations: the (1+1)-CMA-ES that only rejects infeasible candidates stalls on the active
# constraint (the failure Arnold & Hansen's CCA was made for). Penalty methods rank slightly infeasible points
# well, so their best *feasible* point lags; the adaptive penalty also penalizes g ∈ [−ε, 0].
HALFSPACE = {name: (10, 3000, 1e-6) for name in ("cca", "cmaes", "slsqp", "pycma_al", "bootstrap_cca", "cobyqa",
                                                 "cca_al", "pycma_al_ipop", "cca_al_sqp")}
HALFSPACE.update(cmaes_vc=(10, 3000, 5e-4), cmaes_ac=(10, 3000, 3e-3), oneplusone=(10, 3000, 2e-3))
# Model-based, 5-D and 60 evaluations (in 10-D cbo's EI does not leave the start before ~70 evaluations, and
# each ask costs the same in 5-D). Start 19 above f*. Seeds 1-3, at 60: cbo 1.0e-4 to 3.7e-4 (it leaves the
# start between 30 and 50), bocma 4.0e-3 to 3.7e-2, cca_gp 3.7e-3 to 9.0e-2, scbo_gp 1.3e-2 to 4.0e-2.
HALFSPACE.update(cbo=(5, 60, 0.03), bocma=(5, 60, 0.15), cca_gp=(5, 60, 0.3), scbo_gp=(5, 60, 0.15))
# optuna_gp and scbo (the bo extra): 10-D, 150 evaluations, as first stated; not measured here.
HALFSPACE.update(optuna_gp=(10, 150, 0.03), scbo=(10, 150, 0.03))
