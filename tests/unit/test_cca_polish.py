"""cca's SLSQP polish (`polish_below`, on by default): when it starts, from where, that CCA resumes, its settings."""

import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.optim import CCAThenAL, OnePlusOneCCA, SLSQPBaseline

N = 10
BOX = (np.full(N, -5.0), np.full(N, 5.0))


def sphere_with_halfspace(X):
    """f = ‖x‖², g = 1 − x₀ ≤ 0: the optimum f* = 1 at (1, 0, …) lies on the constraint."""
    X = np.atleast_2d(X)
    return np.sum(X**2, axis=1), (1.0 - X[:, 0])[:, None]


def run(opt):
    stages = []
    while not opt.stop():
        best, before = opt.result.x, opt.stage
        spread = opt.spread()
        X = opt.ask()
        assert len(X) > 0  # a polish that finished while asked hands over in the same ask, no empty batch
        if opt.stage == 1 and before == 0 and opt.polishes == 1 and not stages.count(1):  # the polish started
            assert isinstance(opt.polisher, SLSQPBaseline) and spread < 1e-3
            np.testing.assert_array_equal(opt.polisher.x0, best)
        stages += [opt.stage] * len(X)
        assert opt.needs_infeasible_cost == (opt.stage == 1)  # SLSQP reads f at infeasible points, CCA never
        opt.tell(X, *sphere_with_halfspace(X))
        assert opt.result.feasible and opt.incumbent[2]  # x0 is feasible: the incumbent must stay so
    return stages


def test_the_polish_starts_from_the_best_feasible_point_once_cca_is_narrow_and_cca_resumes():
    opt = OnePlusOneCCA(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=1500, polish_below=1e-3)
    stages = run(opt)
    blocks = [s for i, s in enumerate(stages) if i == 0 or s != stages[i - 1]]
    assert blocks == [0, 1, 0] and opt.polishes == 1 and opt.polisher is None
    # when cca gets narrow depends on the seed's path, which changes with the CPU's rounding: seeds 1-20 start the
    # polish after 391 to 782 evaluations (it takes 34 in each), so the bounds leave that range wide room
    assert 200 < stages.index(1) < 1200 and 10 < stages.count(1) < 100
    # the polish ends 2·margin (1e-9) inside the constraint; plain cca, the same seed, stays above f* by 6.5e-6 to
    # 1.4e-4 (seeds 1-20)
    assert 0 < opt.result.cost - 1.0 <= 3e-9
    plain = OnePlusOneCCA(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=1500, polish_below=None)
    run(plain)
    assert plain.result.cost - 1.0 > 1e-6


def test_until_the_polish_starts_cca_is_the_same_search():
    """Without a polish (the threshold never reached) the run is bit-identical to plain cca."""
    runs = []
    for polish in (None, 1e-9):
        opt = OnePlusOneCCA(N, np.full(N, 2.0), 0.1, BOX, seed=2, budget=400, polish_below=polish)
        points = []
        while not opt.stop():
            X = opt.ask()
            points.append(X.copy())
            opt.tell(X, *sphere_with_halfspace(X))
        runs.append((np.vstack(points), opt.result.cost, opt.polishes))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1] and runs[1][2] == 0


def test_with_the_polish_the_run_is_plain_ccas_until_it_starts_and_repeats_itself():
    def points(polish):
        opt = OnePlusOneCCA(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=1500, polish_below=polish)
        out, stages = [], []
        while not opt.stop():
            X = opt.ask()
            out.append(X.copy())
            stages += [opt.stage] * len(X)
            opt.tell(X, *sphere_with_halfspace(X))
        return np.vstack(out), stages

    plain, _ = points(None)
    polished, stages = points(1e-3)
    start = stages.index(1)
    np.testing.assert_array_equal(polished[:start], plain[:start])
    assert not np.array_equal(polished[start], plain[start])  # from there on the polish asks
    np.testing.assert_array_equal(points(1e-3)[0], polished)  # the same seed, the same run


@pytest.mark.parametrize("budget", [572, 573, 581])  # the polish's first evaluation is the 572nd (seed 4)
def test_a_budget_that_ends_during_the_polish_is_spent_exactly(budget):
    opt = OnePlusOneCCA(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=budget, polish_below=1e-3)
    stages = run(opt)
    assert opt.evaluations == budget == len(stages) and opt.result.feasible
    assert stages.index(1) == 571 and stages[-1] == 1
    thread = opt.polisher._thread if opt.polisher is not None else None
    opt.close()
    if thread is not None:
        thread.join(timeout=10)
        assert not thread.is_alive()


def test_every_restart_of_cca_polishes_once():
    from functools import partial

    from wbopt.optim import Restarts

    opt = Restarts(N, np.full(N, 2.0), BOX, 1, 3000, partial(OnePlusOneCCA, sigma0=0.1), restarts=2, start="x0")
    polished = set()
    while not opt.stop():
        X = opt.ask()
        if opt.stage == 1:
            polished.add(opt.restart)
        opt.tell(X, *sphere_with_halfspace(X))
    opt.close()
    assert polished == {0, 1} and opt.evaluations == 3000
    assert 0 < opt.result.cost - 1.0 <= 3e-9


def test_closing_during_the_polish_ends_slsqps_thread():
    opt = OnePlusOneCCA(N, np.full(N, 2.0), 0.1, BOX, seed=4, budget=1500, polish_below=1e-3)
    while opt.stage != 1 and not opt.stop():
        X = opt.ask()
        opt.tell(X, *sphere_with_halfspace(X))
    assert opt.stage == 1  # the polish started
    opt.ask()  # SLSQP's thread now waits for this evaluation
    thread = opt.polisher._thread
    assert thread.is_alive()
    opt.close()
    thread.join(timeout=10)
    assert not thread.is_alive()


# cca and cca_al (whose polish follows its AL) share the settings' check
WITH_POLISH = [OnePlusOneCCA, CCAThenAL]


@pytest.mark.parametrize("cls", WITH_POLISH)
@pytest.mark.parametrize("value", [0, 1, True, "small"])
def test_polish_below_outside_zero_one_is_refused(cls, value):
    with pytest.raises(ConfigError) as err:
        cls(N, np.zeros(N), 0.1, BOX, seed=1, budget=100, polish_below=value)
    assert str(err.value) == f"optimizer.make.polish_below={value!r}: must be in (0, 1) (fraction of the box width) or null"


@pytest.mark.parametrize("cls", WITH_POLISH)
@pytest.mark.parametrize("value", [-1e-9, float("inf"), True, "tiny"])
def test_polish_margin_must_be_finite_and_non_negative(cls, value):
    with pytest.raises(ConfigError) as err:
        cls(N, np.zeros(N), 0.1, BOX, seed=1, budget=100, polish_below=1e-3, polish_margin=value)
    assert str(err.value) == f"optimizer.make.polish_margin={value!r}: must be a finite number >= 0"
