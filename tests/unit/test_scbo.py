"""optimizer=scbo, SCBO on BoTorch (the optional bo extra): TuRBO's trust-region rules (always),
a one-line refusal where the extra is missing (in test_optuna_gp.py), known optima where it is installed."""

import numpy as np
import pytest

from tests.conftest import ask_tell
from wbopt.errors import ConfigError
from wbopt.optim import SCBO, minimize
from wbopt.optim.problems import PROBLEMS
from wbopt.optim.trust_region import TrustRegion

INSTALLED = SCBO.missing() is None
needs_extra = pytest.mark.skipif(not INSTALLED, reason="scbo needs the bo extra")


def test_the_side_doubles_after_successes_halves_after_failures_and_restarts_below_its_minimum():
    tr = TrustRegion(length_init=0.8, length_min=0.1, length_max=1.6, success_tolerance=3, failure_tolerance=2)
    for improved, length in [(True, 0.8), (True, 0.8), (True, 1.6), (True, 1.6), (True, 1.6), (True, 1.6),
                             (False, 1.6), (False, 0.8), (True, 0.8), (False, 0.8), (False, 0.4),
                             (False, 0.4), (False, 0.2), (False, 0.2)]:
        tr.update(improved)
        assert tr.length == length
    tr.update(False)  # 0.1 < length_min? no: 0.1 is the minimum itself
    assert tr.length == 0.1 and tr.restarts == 0
    tr.update(False), tr.update(False)  # 0.05 < 0.1: start again at length_init
    assert tr.length == 0.8 and tr.restarts == 1 and tr.failures == 0


def test_the_region_has_the_sides_volume_shaped_by_the_length_scales_and_stays_in_the_cube():
    tr = TrustRegion(length_init=0.4)
    lo, hi = tr.bounds(np.full(3, 0.5), np.array([1.0, 2.0, 4.0]))
    np.testing.assert_allclose(hi - lo, 0.4 * np.array([0.5, 1.0, 2.0]), rtol=1e-12)  # Π w = 1, w ∝ ℓ
    np.testing.assert_allclose((lo + hi) / 2, 0.5, rtol=1e-12)
    lo, hi = tr.bounds(np.array([0.0, 1.0, 0.9]), np.ones(3))
    np.testing.assert_allclose(lo, [0.0, 0.8, 0.7])
    np.testing.assert_allclose(hi, [0.2, 1.0, 1.0])


@pytest.mark.parametrize("kw,message", [
    ({"length_init": 2.0}, "optimizer.make.length_init=2.0: must satisfy 0 < length_min (0.0078125) < length_init "
                           "<= length_max (1.6)"),
    ({"length_min": 0.0}, "optimizer.make.length_init=0.8: must satisfy 0 < length_min (0.0) < length_init "
                          "<= length_max (1.6)"),
    ({"success_tolerance": 0}, "optimizer.make.success_tolerance=0: must be an integer >= 1"),
    ({"failure_tolerance": 1.5}, "optimizer.make.failure_tolerance=1.5: must be an integer >= 1"),
])
def test_bad_region_settings_are_refused_by_key(kw, message):
    with pytest.raises(ConfigError) as err:
        TrustRegion(**kw)
    assert str(err.value) == message


@needs_extra
def test_scbo_starts_with_cbos_design_then_samples_inside_its_region_and_reaches_tr2():
    from wbopt.optim.cbo import initial_design

    p = PROBLEMS["tr2"]  # min ‖x‖² s.t. x1 + x2 ≥ 2: f* = 2 at (1, 1)
    opt = SCBO(2, p.x0, 0.1, (p.lower, p.upper), 2, 40)
    asked = ask_tell(opt, p, 5)
    np.testing.assert_allclose(asked, initial_design(2, 5, p.lower, p.upper, 2, p.x0), rtol=0, atol=1e-12)
    res = minimize(p, p.x0, method="scbo", budget=40, seed=2, bounds=(p.lower, p.upper))
    assert res.feasible and res.f - p.f_star < 0.05  # measured: 0.020 (optuna_gp: < 1e-2)


@needs_extra
def test_scbo_is_deterministic_at_a_seed_and_tells_non_finite_values_as_the_largest_seen():
    import torch

    p = PROBLEMS["tr2"]
    state = torch.random.get_rng_state()
    runs = [ask_tell(SCBO(2, p.x0, 0.1, (p.lower, p.upper), seed, 12), p, 12, corrupt={6}) for seed in (3, 3, 4)]
    assert torch.equal(state, torch.random.get_rng_state())  # torch's global stream is left as it was
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0][5:], runs[2][5:])
    opt = SCBO(2, p.x0, 0.1, (p.lower, p.upper), 3, 12)
    ask_tell(opt, p, 8, corrupt={6})
    assert opt._cost[6] == max(opt._cost[:6]) and opt._G[6][0] == max(g[0] for g in opt._G[:6])
    assert opt.result.feasible and np.isfinite(opt.result.cost)


@needs_extra
def test_scbo_on_hb_within_150_evaluations_mostly_feasible():
    p = PROBLEMS["hb"]  # measured at seed 1: 2.2e-4 above f* relative, 6 % of the evaluations infeasible
    res = minimize(p, p.x0, method="scbo", budget=150, seed=1, bounds=(p.lower, p.upper), refit_every=10)
    assert res.feasible and 0 <= (res.f - p.f_star) / abs(p.f_star) < 1e-3
    assert (~res.history["feasible"]).mean() < 0.2


@needs_extra
def test_scbo_refuses_an_unbounded_box_and_bad_counts():
    with pytest.raises(ConfigError, match=r"^optimizer.bounds='unbounded': a model-based method needs finite"):
        SCBO(2, np.zeros(2), 0.1, None, 1, 10)
    box = (np.full(2, -1.0), np.full(2, 1.0))
    for key in ("initial_points", "refit_every", "candidates"):
        with pytest.raises(ConfigError, match=rf"^optimizer.make.{key}=0: must be an integer >= 1$"):
            SCBO(2, np.zeros(2), 0.1, box, 1, 10, **{key: 0})
