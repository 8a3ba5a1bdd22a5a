"""optim.Stages and bootstrap_cca (thesis §4.3): stages in order within one budget, each from the
previous one's result, the bootstrap on φ_bs without constraints, then CCA with them."""

from functools import partial

import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.optim import BootstrapCCA, OnePlusOneCMA, Stage, Stages, minimize
from wbopt.optim.stages import bootstrap_costs

N = 10


def sphere_above_one(x):
    """min ‖x‖² s.t. x_1 ≥ 1 (f* = 1 at e_1)."""
    return float(x @ x), np.array([1.0 - x[0]])


class Recorder(OnePlusOneCMA):
    """(1+1)-CMA-ES that keeps what it was told."""

    told: list = []

    def _tell(self, X, costs, G):
        Recorder.told.append((X.copy(), costs.copy(), G.copy()))
        super()._tell(X, costs, G)


def drive(opt, fun, terms_of=None):
    """The runner's loop: ask, evaluate, tell (with terms); returns the stage of each evaluation."""
    stages, first_x = [], {}
    while not opt.stop():
        X = np.atleast_2d(opt.ask())
        out = [fun(x) for x in X]
        for x in X:
            stages.append(opt.stage)
            first_x.setdefault(opt.stage, x.copy())
        terms = [terms_of(x) for x in X] if terms_of else None
        opt.tell(X, np.array([o[0] for o in out]), np.array([o[1] for o in out]), terms)
    return stages, first_x


def test_bootstrap_then_cca_from_an_infeasible_start_reaches_the_optimum():
    """From x = −3 (violated by 4): the bootstrap reduces the violation to 0 within its half, hands
    its first feasible point to CCA, which reaches f* = 1 as cca does (1e-6)."""
    opt = BootstrapCCA(N, np.full(N, -3.0), 0.1, (np.full(N, -5.0), np.full(N, 5.0)), 3, 3000)
    stages, first_x = drive(opt, sphere_above_one)
    assert len(stages) == 3000 and stages == sorted(stages) and set(stages) == {0, 1}
    bootstrap = opt.stage_results()[0]
    assert bootstrap.feasible and bootstrap.x[0] >= 1.0
    assert np.array_equal(first_x[1], bootstrap.x)  # CCA starts (and first evaluates) there
    assert stages.count(0) < 1500  # it stopped at φ_bs = 0; the rest went to CCA
    res = opt.result
    assert res.feasible and res.evaluations == 3000 and 0 <= res.cost - 1.0 < 1e-6


def test_minimize_runs_bootstrap_cca_like_any_registered_method():
    res = minimize(sphere_above_one, np.full(N, -3.0), method="bootstrap_cca", budget=2000, seed=2,
                   bounds=(np.full(N, -5.0), np.full(N, 5.0)))
    assert res.feasible and res.evaluations == 2000 and 0 <= res.f - 1.0 < 1e-4


def test_an_unconstrained_stage_sees_no_constraints_and_minimizes_the_problems_bootstrap_term():
    """The stage's optimizer gets g of width 0 and −phi_bs as its costs, where the evaluations
    carry a phi_bs term (here −|x_2|: it ignores the constraint and f entirely)."""
    Recorder.told = []
    stage = Stage(partial(Recorder, sigma0=0.2), 1.0, fitness="phi_bs", constrained=False)
    opt = Stages(2, [3.0, 3.0], (np.full(2, -5.0), np.full(2, 5.0)), 1, 40, [stage])
    drive(opt, lambda x: (float(x @ x), np.array([x[0] - 10.0])), terms_of=lambda x: {"phi_bs": -abs(x[1])})
    X, costs, G = (np.concatenate(a) for a in zip(*Recorder.told))
    assert G.shape == (40, 0) and np.allclose(costs, np.abs(X[:, 1]))
    assert opt.result.feasible and opt.result.x[1] == pytest.approx(X[np.argmin(np.abs(X[:, 1])), 1])


def test_the_result_of_an_unconstrained_stage_is_judged_by_the_true_constraints():
    stage = Stage(partial(OnePlusOneCMA, sigma0=0.1), 1.0, fitness="phi", constrained=False)
    opt = Stages(2, [0.0, 0.0], (np.full(2, -1.0), np.full(2, 1.0)), 1, 30, [stage])
    drive(opt, lambda x: (float(x @ x), np.array([0.5 - x[0]])))  # x_1 ≥ 0.5, never sought
    res = opt.result
    assert not res.feasible and res.g[0] > 0 and res.cost == pytest.approx(float(res.x @ res.x))


def test_bootstrap_costs_are_the_terms_or_the_summed_violation():
    G = np.array([[0.5, -1.0, 2.0], [-1.0, -2.0, 0.0]])
    assert bootstrap_costs(G, None).tolist() == [2.5, 0.0]
    assert bootstrap_costs(G, [{"phi_bs": -0.25}, {}]).tolist() == [0.25, 0.0]


def test_budgets_split_by_fraction_and_unspent_evaluations_move_on():
    lo, hi = np.full(2, -1.0), np.full(2, 1.0)
    make = partial(OnePlusOneCMA, sigma0=0.1)
    opt = Stages(2, [0.5, 0.5], (lo, hi), 1, 100, [Stage(make, 0.3), Stage(make, 0.2), Stage(make, 0.5)])
    stages, _ = drive(opt, lambda x: (float(x @ x), np.zeros(1)))
    assert [stages.count(i) for i in range(3)] == [30, 20, 50]
    early = Stages(2, [0.5, 0.5], (lo, hi), 1, 100, [Stage(make, 0.5, stop_fitness=-1.0), Stage(make, 0.5)])
    stages, _ = drive(early, lambda x: (float(x @ x), np.zeros(1)))  # φ = −‖x‖² ≥ −1 at once
    assert [stages.count(i) for i in range(2)] == [1, 99]


def test_bad_stage_settings_are_config_errors():
    lo, hi = np.zeros(2), np.ones(2)
    cases = [(lambda: Stages(2, [0, 0], (lo, hi), 1, 10, []), "optimizer.make.stages=[]: needs at least one stage"),
             (lambda: Stages(2, [0, 0], (lo, hi), 1, 10, [Stage(OnePlusOneCMA, 0.5, fitness="phi_uc")]),
              "optimizer.make.stages[0].fitness='phi_uc': expected one of ['phi', 'phi_bs']"),
             (lambda: Stages(2, [0, 0], (lo, hi), 1, 10, [Stage(OnePlusOneCMA, 0.0)]),
              "optimizer.make.stages[0].fraction=0.0: must be in (0, 1] (share of the budget)"),
             (lambda: Stages(2, [0, 0], (lo, hi), 1, 10, [Stage(OnePlusOneCMA, 0.5, restart_below_sigma=0.0)]),
              "optimizer.make.stages[0].restart_below_sigma=0.0: must be > 0 (fraction of the box width) or null"),
             (lambda: BootstrapCCA(2, [0, 0], 0.1, (lo, hi), 1, 10, bootstrap_fraction=1.0),
              "optimizer.make.bootstrap_fraction=1.0: must be in (0, 1)")]
    for build, text in cases:
        with pytest.raises(ConfigError) as err:
            build()
        assert str(err.value) == text


def test_a_stalled_stage_starts_again_from_a_random_point_and_keeps_its_best_start():
    """g = 0.5 + ‖x − c‖² is never met: the (1+1)-CMA-ES converges on c, its σ collapses, and the
    stage restarts from uniform points within its budget; every start's best is 0.5 + small, the
    stage's result the best of them; the same seed gives the same starts."""
    lo, hi = np.full(2, -1.0), np.full(2, 1.0)
    c = np.array([0.3, -0.2])

    def fun(x):
        return 0.0, np.array([0.5 + float((x - c) @ (x - c))])

    def run():
        stage = Stage(partial(OnePlusOneCMA, sigma0=0.2), 1.0, fitness="phi_bs", constrained=False,
                      stop_fitness=0.0, restart_below_sigma=1e-3)
        opt = Stages(2, [-0.9, 0.9], (lo, hi), 4, 600, [stage])
        drive(opt, fun)
        return opt

    opt = run()
    starts = opt.started[0]
    assert len(starts) >= 2 and sum(s.evaluations for s in starts) == 600
    assert all(s.sigma < 1e-3 for s in starts[:-1])  # each earlier start ended stalled
    best = min(s.result.cost for s in starts)
    res = opt.result
    assert not res.feasible and res.g[0] == pytest.approx(best) and 0.5 <= best < 0.5 + 1e-6
    assert [s.x0.tolist() for s in run().started[0]] == [s.x0.tolist() for s in starts]
