"""cca then pycma's AL: the switch point, what is handed over, and a best that is always feasible."""

import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.optim import CCAThenAL, OnePlusOneCCA, PycmaAugmentedLagrangian

N = 10
BOX = (np.full(N, -5.0), np.full(N, 5.0))


def sphere_with_halfspace(X):
    X = np.atleast_2d(X)
    return np.sum(X**2, axis=1), (1.0 - X[:, 0])[:, None]


def test_cca_runs_its_share_then_the_al_starts_from_its_best_with_its_spread():
    opt = CCAThenAL(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=1000, cca_fraction=0.2)
    stages, handed = [], None
    while not opt.stop():
        before = opt.inner
        X = opt.ask()
        if opt.inner is not before:  # the switch happened in this ask
            assert isinstance(before, OnePlusOneCCA) and isinstance(opt.inner, PycmaAugmentedLagrangian)
            assert opt.evaluations == 200 and before.result.feasible
            np.testing.assert_array_equal(opt.inner.x0, before.result.x)
            spread = before.sigma * np.linalg.norm(before.A, axis=1) / 10.0  # box width 10
            assert opt.inner.sigma0 == pytest.approx(np.sqrt(np.mean(spread**2)), rel=1e-12)
            handed = opt.evaluations
        stages += [opt.stage] * len(X)
        opt.tell(X, *sphere_with_halfspace(X))
        assert opt.result.feasible  # from a feasible start the result is feasible throughout
    assert handed == 200 and stages[:200] == [0] * 200 and set(stages[200:]) == {1}
    assert opt.evaluations == 1000 and 1.0 <= opt.result.cost < 1.0 + 1e-3


def test_a_better_point_of_the_cca_stage_stays_the_result_through_the_al_stage():
    """Every candidate after the switch costs 100 more: the best must be cca's, not the AL's own."""
    opt = CCAThenAL(N, np.full(N, 2.0), 0.1, BOX, seed=1, budget=300, cca_fraction=0.5)
    stage0 = []
    while not opt.stop():
        X = opt.ask()
        f, g = sphere_with_halfspace(X)
        if opt.stage == 1:
            f = f + 100.0
        else:
            stage0 += [c for c, v in zip(f, g[:, 0]) if v <= 0]
        opt.tell(X, f, g)
    assert opt.stage == 1 and opt.result.cost == min(stage0)
    assert opt.inner.result.cost > 100 > opt.result.cost  # the AL's own best is worse


@pytest.mark.parametrize("fraction", [0, 1, -0.1, True, "half"])
def test_a_fraction_outside_zero_one_is_refused(fraction):
    with pytest.raises(ConfigError, match=r"^optimizer\.make\.cca_fraction=.*: must be in \(0, 1\) \(share of the budget\)$"):
        CCAThenAL(N, np.zeros(N), 0.1, BOX, seed=1, budget=100, cca_fraction=fraction)


def test_with_al_ipop_the_second_stage_restarts_from_the_runs_sigma0():
    from wbopt.optim import PycmaALIPOP

    # 3000 evaluations: the first AL converges and stalls, so one restart happens (1000 gave none)
    opt = CCAThenAL(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=3000, cca_fraction=0.2, al_ipop=True)
    first_sigma0 = None
    while not opt.stop():
        X = opt.ask()
        if opt.stage == 1:
            if not isinstance(opt.inner, PycmaALIPOP):
                raise AssertionError("the AL stage is not pycma_al_ipop")
            first_sigma0 = opt.inner.inner.sigma0 if first_sigma0 is None else first_sigma0
        opt.tell(X, *sphere_with_halfspace(X))
    assert first_sigma0 < 0.1  # the first ES starts from cca's (shrunk) spread
    assert opt.inner.restart >= 1 and opt.inner.inner.sigma0 == 0.1  # a restart starts from the run's σ0
    assert opt.result.feasible and 1.0 <= opt.result.cost < 1.0 + 1e-3  # as without restarts (first test)


@pytest.mark.parametrize("value", ["yes", 1, None])
def test_al_ipop_must_be_a_boolean(value):
    with pytest.raises(ConfigError) as err:
        CCAThenAL(N, np.zeros(N), 0.1, BOX, seed=1, budget=100, al_ipop=value)
    assert str(err.value) == f"optimizer.make.al_ipop={value!r}: must be true or false"


def test_the_polish_starts_from_the_best_feasible_point_once_the_al_is_narrow_and_the_al_resumes():
    from wbopt.optim import SLSQPBaseline

    opt = CCAThenAL(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=1500, cca_fraction=0.2, polish_below=1e-3)
    stages, al_before, spread_before = [], None, None
    while not opt.stop():
        best, stage, inner = opt.result.x, opt.stage, opt.inner  # result.x: a new array on each improvement
        spread = opt.al_spread()
        X = opt.ask()
        assert len(X) > 0  # a polish that finished while asked hands over in the same ask, no empty batch
        if opt.stage == 2 and stage == 1:  # the polish started in this ask
            assert isinstance(opt.inner, SLSQPBaseline) and spread < 1e-3 <= spread_before
            np.testing.assert_array_equal(opt.inner.x0, best)
            al_before = inner
        if opt.stage == 1 and stage == 2:  # the polish converged: the same AL goes on
            assert opt.inner is al_before
        spread_before = spread if opt.stage == 1 else spread_before
        stages += [opt.stage] * len(X)
        opt.tell(X, *sphere_with_halfspace(X))
        assert opt.result.feasible
    blocks = [s for i, s in enumerate(stages) if i == 0 or s != stages[i - 1]]
    assert blocks == [0, 1, 2, 1] and opt.polishes == 1
    # f* = 1 at x = (1, 0, …): the polish ends 2·margin (1e-9) inside; without it 5.5e-6 (measured)
    assert 0 < opt.result.cost - 1.0 <= 3e-9


def test_closing_during_the_polish_ends_slsqps_thread_and_the_al_ipop_polish_runs_too():
    for al_ipop in (False, True):
        opt = CCAThenAL(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=1500, cca_fraction=0.2, polish_below=1e-3,
                        al_ipop=al_ipop)
        while opt.stage != 2 and not opt.stop():
            X = opt.ask()
            opt.tell(X, *sphere_with_halfspace(X))
        assert opt.stage == 2  # the polish started
        X = opt.ask()  # SLSQP's thread now waits for this evaluation
        thread = opt.inner._thread
        assert thread.is_alive()
        opt.close()
        thread.join(timeout=10)
        assert not thread.is_alive()
