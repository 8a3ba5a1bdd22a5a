"""optimizer=scbo_gp, SCBO on wbopt's own GPs: the joint posterior draw against the posterior
computed directly, SCBO's candidates and improvement rule, the margin screen and its adaptive
conformal step, known optima."""

import numpy as np
import pytest

from tests.conftest import ask_tell
from wbopt.errors import ConfigError
from wbopt.optim import SCBOOnGP, minimize
from wbopt.optim.gp import GaussianProcess, _scaled_distances, matern52
from wbopt.optim.problems import PROBLEMS
from wbopt.optim.trust_region import beats, perturbed_candidates


def posterior_directly(gp, X, y, Xq):
    """Mean and covariance at Xq by the textbook formulas (explicit inverse), in y's units."""
    U, Uq = gp.unit(X), gp.unit(Xq)
    K = matern52(U, U, gp.lengths, gp.signal) + gp.noise * np.eye(len(U))
    Kq = matern52(Uq, U, gp.lengths, gp.signal)
    Kqq = matern52(Uq, Uq, gp.lengths, gp.signal)
    Kinv = np.linalg.inv(K)
    m, s = y.mean(), y.std()
    return m + s * Kq @ Kinv @ ((y - m) / s), s**2 * (Kqq - Kq @ Kinv @ Kq.T)


def test_scaled_distances_equal_the_direct_ones():
    rng = np.random.default_rng(1)
    A, B, lengths = rng.random((7, 3)), rng.random((5, 3)), np.array([0.2, 1.0, 3.0])
    direct = np.linalg.norm((A[:, None, :] - B[None, :, :]) / lengths, axis=2)
    np.testing.assert_allclose(_scaled_distances(A, B, lengths), direct, rtol=1e-10, atol=1e-12)


def test_the_joint_draw_has_the_posterior_mean_and_covariance():
    rng = np.random.default_rng(2)
    X = rng.uniform(0, 1, (8, 2))
    y = np.sin(3 * X[:, 0]) + X[:, 1]
    copies = 20000  # identical columns: each gets its own normals, so one call gives 20000 draws
    gp = GaussianProcess(np.zeros(2), np.ones(2)).fit(X, np.repeat(y[:, None], copies, axis=1), optimize=False)
    Xq = np.array([[0.5, 0.5], [0.55, 0.5], [0.9, 0.1], X[0]])
    mean, cov = posterior_directly(gp, X, y, Xq)
    draws = gp.draw(Xq, np.random.default_rng(3))  # (4, copies)
    sd = np.sqrt(np.diag(cov))
    np.testing.assert_allclose(draws.mean(axis=1), mean, atol=5 * sd.max() / np.sqrt(copies) + 1e-6)
    np.testing.assert_allclose(np.cov(draws), cov, atol=0.05 * cov[:3, :3].max())
    assert np.corrcoef(draws[:2])[0, 1] == pytest.approx(cov[0, 1] / (sd[0] * sd[1]), abs=0.02)  # near points agree
    assert np.abs(draws[3] - y[0]).max() < 1e-2  # at a data point the draw is the datum (noise 1e-6)


def test_perturbed_candidates_change_at_least_one_coordinate_and_keep_the_others():
    rng = np.random.default_rng(4)
    centre, points = np.zeros(40), np.ones((500, 40))
    C = perturbed_candidates(centre, points, rng)
    changed = C == 1
    assert changed.any(axis=1).all() and np.all((C == 0) | changed)
    assert changed.mean() == pytest.approx(0.5, abs=0.02)  # min(20/n, 1) with n = 40
    assert np.array_equal(perturbed_candidates(np.zeros(5), np.ones((3, 5)), rng), np.ones((3, 5)))  # n ≤ 20: all


@pytest.mark.parametrize("new,best,expected", [
    ((1.0, 0.5), (2.0, 1.0), True),     # less violation while both violate
    ((1.0, 1.5), (2.0, 1.0), False),
    ((5.0, 0.0), (2.0, 1.0), True),     # the first feasible point beats any violating one
    ((1.0, 0.1), (2.0, 0.0), False),    # a violating point never beats a feasible one
    ((0.998, 0.0), (1.0, 0.0), True),   # 1e-3 relative (TuRBO's)
    ((0.9995, 0.0), (1.0, 0.0), False),
])
def test_beats_is_turbos_improvement(new, best, expected):
    assert beats(*new, *best) is expected


def make(seed=1, budget=60, **kw):
    p = PROBLEMS["tr2"]  # min ‖x‖² s.t. x1 + x2 ≥ 2: f* = 2 at (1, 1)
    return p, SCBOOnGP(2, p.x0, 0.1, (p.lower, p.upper), seed, budget, **kw)


def test_it_is_deterministic_at_a_seed_and_asks_inside_its_region():
    runs = [ask_tell(make(seed)[1], make(seed)[0], 20) for seed in (3, 3, 4)]
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0][5:], runs[2][5:])
    p, opt = make(3)
    ask_tell(opt, p, 5)  # the design
    for _ in range(20):
        x = opt.ask()[0]
        s = opt.surrogate
        centre = (s.X[s.incumbent()] - opt.lower) / (opt.upper - opt.lower)
        lo, hi = opt.region.bounds(centre, s.f_model.lengths)
        u = (x - opt.lower) / (opt.upper - opt.lower)
        assert np.all(u >= lo - 1e-12) and np.all(u <= hi + 1e-12)
        opt.tell(x[None, :], *map(lambda v: [v], p(x)))


def test_the_screen_rolls_out_only_candidates_inside_the_margin():
    p, opt = make(5, margin_sd=2.0, initial_points=1)
    passed = 0
    for _ in range(40):
        before = opt.unscreened
        x = opt.ask()
        if opt.surrogate.columns.size and opt.unscreened == before and len(opt.surrogate.X) > 1:
            assert opt._margin(x)[0] <= 0  # μ_j + 2σ_j ≤ 0 for every modelled constraint
            passed += 1
        f, g = p(x[0])
        opt.tell(x, [f], [g])
    assert passed >= 30  # the screen spoke for most asks, not only before the first violation


def test_the_margin_takes_adaptive_conformal_steps():
    p, opt = make(6, margin_sd=1.0, target_infeasible=0.1, margin_step=0.5, initial_points=1)
    x = opt.ask()
    opt.tell(x, [p(x[0])[0]], [p(x[0])[1]])  # the design: no step
    assert opt.margin == 1.0
    for feasible, expected in [(False, 1.45), (False, 1.9), (True, 1.85), (True, 1.8)]:
        x = opt.ask()
        opt.tell(x, [1.0], [[-1.0 if feasible else 1.0]])
        assert opt.margin == pytest.approx(expected, abs=1e-12)
    _, opt = make(6, margin_sd=0.02, target_infeasible=0.1, margin_step=0.5, initial_points=1)
    x = opt.ask()
    opt.tell(x, [1.0], [[-1.0]])
    x = opt.ask()
    opt.tell(x, [1.0], [[-1.0]])
    assert opt.margin == 0.0  # never below 0


def test_spending_the_allowance_targets_the_share_of_the_rollouts_left():
    p, opt = make(6, budget=11, margin_sd=1.0, target_infeasible=0.2, margin_step=1.0, initial_points=1,
                  spend_allowance=True)
    x = opt.ask()
    opt.tell(x, [1.0], [[1.0]])  # the design, infeasible: 1 of the 0.2·11 = 2.2 allowed
    opt.tell(opt.ask(), [1.0], [[-1.0]])  # the first feasible rollout, asked without a screen: no step
    assert opt.margin == 1.0
    # each step's α: (2.2 − infeasible before it) / rollouts left before it, in [0, 1]
    for feasible, alpha in [(True, 1.2 / 9), (False, 1.2 / 8), (False, 0.2 / 7), (True, 0.0)]:
        before = opt.margin
        x = opt.ask()
        opt.tell(x, [1.0], [[-1.0 if feasible else 1.0]])
        assert opt.margin == pytest.approx(max(0.0, before + (0.0 if feasible else 1.0) - alpha), abs=1e-12)


def test_from_an_infeasible_start_there_is_no_screen_and_no_step_until_a_feasible_point():
    p, opt = make(12, margin_sd=1.0, target_infeasible=0.1, margin_step=0.5, initial_points=1)
    opt.tell(opt.ask(), [1.0], [[0.5]])  # the design, infeasible
    for k in range(3):
        x = opt.ask()
        assert opt._margin(x)[0] == -np.inf and opt.shrinks == 0 and opt.unscreened == 0
        opt.tell(x, [1.0], [[0.4 - 0.1 * k]])  # still infeasible: β stays
        assert opt.margin == 1.0
    opt.tell(opt.ask(), [1.0], [[-0.1]])  # the first feasible point: asked unscreened, no step
    assert opt.margin == 1.0
    x = opt.ask()
    assert np.isfinite(opt._margin(x)[0])  # the screen speaks from now on
    opt.tell(x, [1.0], [[0.2]])
    assert opt.margin == pytest.approx(1.45)


def test_the_screened_preset_finds_a_feasible_point_from_an_infeasible_start():
    p = PROBLEMS["tr2"]  # feasible: x1 + x2 ≥ 2
    start = np.array([-3.0, -3.0])
    assert p(start)[1][0] > 0
    opt = SCBOOnGP(2, start, 0.1, (p.lower, p.upper), 13, 40, margin_sd=1.0, target_infeasible=0.1,
                   margin_step=0.5, initial_points=1)
    ask_tell(opt, p, 40)
    s = opt.surrogate
    assert s.feasible.any() and s.best_cost() < 8.0  # f = 18 at the start, 2 at the optimum


def test_the_designs_last_point_is_the_searchs_first_as_in_scbo():
    p, opt = make(7, margin_sd=1.0, target_infeasible=0.1, margin_step=0.5, initial_points=3)
    for feasible in (True, True):
        opt.tell(opt.ask(), [1.0], [[-1.0]])
    assert opt.margin == 1.0 and opt.region.successes == 0  # the first two design points: no step
    opt.tell(opt.ask(), [0.5], [[-1.0]])  # the last one: one step, one success
    assert opt.margin == pytest.approx(1.0 - 0.05) and opt.region.successes == 1


def test_a_batch_is_one_success_of_the_region_if_any_point_beats_the_best_before_it():
    p, opt = make(8, initial_points=1, success_tolerance=3)
    opt.tell(opt.ask(), [10.0], [[-1.0]])
    X = np.array([[2.0, 2.0], [2.1, 2.1], [2.2, 2.2]])
    opt.tell(X, [5.0, 6.0, 7.0], [[-1.0]] * 3)  # each beats 10, none the one before it
    assert opt.region.successes == 1 and opt.region.length == 0.8
    opt.tell(X, [20.0, 30.0, 40.0], [[-1.0]] * 3)
    assert opt.region.successes == 0 and opt.region.failures == 1


def test_a_crashed_rollout_is_never_the_centre():
    p, opt = make(9, initial_points=1)
    opt.tell(opt.ask(), [3.0], [[0.5]])
    opt.tell(np.array([[1.0, 1.0]]), [np.nan], [[-1.0]])  # no cost: infinitely violating, whatever g says
    s = opt.surrogate
    assert s.incumbent() == 0 and s.violation[1] == np.inf
    assert opt.region.failures == 1  # not an improvement either


def test_all_columns_model_every_constraint_that_ever_changed():
    p, opt = make(10, initial_points=1, constraint_columns="all")
    for k in range(3):
        x = opt.ask()
        opt.tell(x, [1.0], [[-1.0 - k, 0.0, -5.0 + k]])  # never violated, but the first and last change
    opt.surrogate.update()
    assert opt.surrogate.columns.tolist() == [0, 2]


def test_when_nothing_passes_the_smallest_region_is_tried_then_the_nearest_to_passing_rolled_out():
    p, opt = make(11, initial_points=1, margin_sd=1e6, max_shrinks=3)
    opt.tell(opt.ask(), [1.0], [[-0.1]])
    opt.tell(np.array([[3.0, 3.0]]), [2.0], [[0.5]])  # a violation: the constraint is modelled
    x = opt.ask()
    assert opt.shrinks == 3 and opt.unscreened == 1
    s = opt.surrogate
    centre = (s.X[s.incumbent()] - opt.lower) / (opt.upper - opt.lower)
    lo, hi = opt.region.bounds(centre, s.f_model.lengths)
    u = (x[0] - opt.lower) / (opt.upper - opt.lower)
    assert np.all(np.abs(u - centre) <= (hi - lo) / 2 / 2**3 + 1e-12)  # inside the region halved three times


def test_it_finds_hbs_optimum_and_the_screen_cuts_its_violations():
    """hb from its start (9.4e-2 above f*), 150 evaluations, seed 1. The seed's path changes with the CPU's
    rounding, so the bounds are those of any seed: over seeds 1-5 plain ended 1.2e-4 to 2.5e-4 above f*
    (relative) with 5.3-10 % of its evaluations infeasible, screened 8.0e-5 to 1.8e-4 with 2.0-3.3 %."""
    p = PROBLEMS["hb"]
    plain = minimize(p, p.x0, method="scbo_gp", budget=150, seed=1, bounds=(p.lower, p.upper))
    safe = minimize(p, p.x0, method="scbo_gp", budget=150, seed=1, bounds=(p.lower, p.upper), margin_sd=1.0,
                    target_infeasible=0.1, constraint_mean="boundary")
    for res in (plain, safe):
        assert res.feasible and 0 <= (res.f - p.f_star) / abs(p.f_star) < 1e-3
    # plain's share sits too near any fixed line (5.3 % at one seed) to hold it above one: compared, the same seed
    assert (~safe.history["feasible"]).mean() < min(0.05, (~plain.history["feasible"]).mean())


@pytest.mark.parametrize("kw,message", [
    ({"initial_points": 0}, "optimizer.make.initial_points=0: must be an integer >= 1"),
    ({"candidates": 2.5}, "optimizer.make.candidates=2.5: must be an integer >= 1"),
    ({"max_shrinks": -1}, "optimizer.make.max_shrinks=-1: must be an integer >= 0"),
    ({"margin_sd": -1.0}, "optimizer.make.margin_sd=-1.0: must be null or a number >= 0"),
    ({"target_infeasible": 0.1}, "optimizer.make.target_infeasible=0.1: must be null or in (0, 1), with margin_sd set"),
    ({"margin_sd": 1.0, "target_infeasible": 1.0},
     "optimizer.make.target_infeasible=1.0: must be null or in (0, 1), with margin_sd set"),
    ({"margin_step": 0.0}, "optimizer.make.margin_step=0.0: must be a finite number > 0"),
    ({"margin_step": "big"}, "optimizer.make.margin_step='big': must be a finite number > 0"),
    ({"margin_step": float("inf")}, "optimizer.make.margin_step=inf: must be a finite number > 0"),
    ({"candidates": 20000}, "optimizer.make.candidates=20000: must be at most 10000 (the draw is O(q²))"),
    ({"use_x0": "yes"}, "optimizer.make.use_x0='yes': must be true or false"),
    ({"length_init": "0.8"}, "optimizer.make.length_init='0.8': must satisfy 0 < length_min (0.0078125) < length_init "
                             "<= length_max (1.6)"),
    ({"spend_allowance": True},
     "optimizer.make.spend_allowance=True: must be true or false, and true only with target_infeasible set"),
    ({"margin_sd": "1"}, "optimizer.make.margin_sd='1': must be null or a number >= 0"),
    ({"margin_sd": 1.0, "target_infeasible": "0.1"},
     "optimizer.make.target_infeasible='0.1': must be null or in (0, 1), with margin_sd set"),
    ({"spend_allowance": 1},
     "optimizer.make.spend_allowance=1: must be true or false, and true only with target_infeasible set"),
    ({"constraint_columns": "some"}, "optimizer.make.constraint_columns='some': expected one of ['violated', 'all']"),
])
def test_bad_settings_are_refused_by_key(kw, message):
    with pytest.raises(ConfigError) as err:
        make(**kw)
    assert str(err.value) == message


def test_a_step_size_that_is_not_a_number_is_refused_by_key():
    with pytest.raises(ConfigError) as err:
        SCBOOnGP(2, np.zeros(2), None, (np.full(2, -1.0), np.ones(2)), 1, 10)
    assert str(err.value) == "optimizer.make.sigma0=None: must be > 0 (fraction of the box width)"
