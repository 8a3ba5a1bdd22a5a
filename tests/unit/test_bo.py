"""The GP layer against scikit-learn, the acquisitions against closed forms, the maximizer on
known maxima, cbo and cobyqa on known optima, and bocma's state machine (thesis §3.7)."""

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import log_ndtr
from scipy.stats import norm

from wbopt.errors import ConfigError
from wbopt.optim import BOCMA, COBYQABaseline, ConstrainedBO, minimize
from wbopt.optim.acquisition import (Region, log_cv, log_eci, log_eci_with_gradient, log_ei, log_h, log_mcd, log_pf,
                                    log_pf_with_gradient, log_pi, maximize)
from wbopt.optim.gp import GaussianProcess
from wbopt.optim.problems import PROBLEMS

sklearn_gp = pytest.importorskip("sklearn.gaussian_process")


@pytest.fixture(autouse=True)
def one_blas_thread():
    """As the runner: small GP algebra is faster on one BLAS thread than on two contending ones."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        yield

kernels = pytest.importorskip("sklearn.gaussian_process.kernels")


def data(k=40, n=3, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-2, 3, (k, n))
    return X, np.sin(X @ np.array([1.0, 2.0, 0.5])[:n]) + X[:, 0] ** 2, rng


def test_gp_predictions_and_likelihood_equal_scikit_learn():
    X, y, rng = data()
    gp = GaussianProcess([-2.0] * 3, [3.0] * 3)
    gp.theta = np.log([0.4, 0.7, 1.3, 1.7, 1e-4])  # ℓ (unit-box widths), signal, noise
    gp.fit(X, y[:, None], optimize=False)
    reference = sklearn_gp.GaussianProcessRegressor(
        kernels.ConstantKernel(1.7) * kernels.Matern([0.4, 0.7, 1.3], nu=2.5), alpha=1e-4, optimizer=None,
        normalize_y=True).fit((X + 2) / 5, y)
    Xq = rng.uniform(-2, 3, (9, 3))
    mu, sd = gp.predict(Xq)
    mu_ref, sd_ref = reference.predict((Xq + 2) / 5, return_std=True)
    np.testing.assert_allclose(mu[:, 0], mu_ref, atol=1e-10)
    np.testing.assert_allclose(sd[:, 0], sd_ref, atol=1e-10)
    assert gp.log_marginal_likelihood() == pytest.approx(reference.log_marginal_likelihood_value_, abs=1e-8)


def test_gp_with_a_fixed_prior_mean_equals_scikit_learn_on_the_scaled_outputs_and_reverts_to_it():
    """fixed_mean = 0.5: sklearn's zero-mean GP on (y − 0.5)/s, s the rms of y − 0.5 (normalize_y off)."""
    X, y, rng = data()
    gp = GaussianProcess([-2.0] * 3, [3.0] * 3, fixed_mean=0.5)
    gp.theta = np.log([0.4, 0.7, 1.3, 1.7, 1e-4])
    gp.fit(X, y[:, None], optimize=False)
    s = np.sqrt(np.mean((y - 0.5) ** 2))
    reference = sklearn_gp.GaussianProcessRegressor(
        kernels.ConstantKernel(1.7) * kernels.Matern([0.4, 0.7, 1.3], nu=2.5), alpha=1e-4, optimizer=None,
        normalize_y=False).fit((X + 2) / 5, (y - 0.5) / s)
    Xq = rng.uniform(-2, 3, (9, 3))
    mu, sd = gp.predict(Xq)
    mu_ref, sd_ref = reference.predict((Xq + 2) / 5, return_std=True)
    np.testing.assert_allclose(mu[:, 0], mu_ref * s + 0.5, atol=1e-10)
    np.testing.assert_allclose(sd[:, 0], sd_ref * s, atol=1e-10)
    far = np.full((1, 3), 300.0)  # hundreds of length scales away: the prior
    assert gp.predict(far)[0][0, 0] == pytest.approx(0.5, abs=1e-9)
    assert GaussianProcess([-2.0] * 3, [3.0] * 3).fit(X, y[:, None], optimize=False).predict(far)[0][0, 0] == \
        pytest.approx(y.mean(), abs=1e-9)  # the default: the data's mean


def test_a_boundary_constraint_mean_reads_unexplored_points_as_even_odds():
    from wbopt.optim.surrogate import Surrogate

    X = np.random.default_rng(0).uniform(0, 0.2, (12, 2))
    G = np.column_stack([X[:, 0] - 0.15, -np.ones(12)])  # column 0 violated at some points
    for mean, expected in (("data", np.mean(G[:, 0])), ("boundary", 0.0)):
        s = Surrogate([0.0, 0.0], [10.0, 10.0], constraint_mean=mean)
        s.add(X, np.zeros(12), G)
        s.update()
        s.g_model.theta = np.log([0.05, 0.05, 1.0, 1e-4])  # short length scales: (9.9, 9.9) is far from all
        s.g_model.fit(s.X, s.G[:, s.columns], optimize=False)
        for near in (None, np.arange(12)):  # the global model and a local one with its hyperparameters
            assert s.predict(np.array([[9.9, 9.9]]), near)[2][0, 0] == pytest.approx(expected, abs=1e-9)
    with pytest.raises(ConfigError, match=r"^optimizer.make.constraint_mean='zero': expected one of \['data', 'boundary'\]$"):
        Surrogate([0.0], [1.0], constraint_mean="zero")


def test_gp_likelihood_gradient_equals_finite_differences_and_the_fit_raises_it():
    X, y, _ = data()
    Y = np.column_stack([y, np.cos(X[:, 1])])  # two columns, one shared kernel
    gp = GaussianProcess([-2.0] * 3, [3.0] * 3).fit(X, Y, optimize=False)
    gp.theta = np.log([0.4, 0.7, 1.3, 1.7, 1e-3])
    value, grad = gp.log_marginal_likelihood(gradient=True)
    e = 1e-6
    fd = [(gp.log_marginal_likelihood(gp.theta + e * d) - gp.log_marginal_likelihood(gp.theta - e * d)) / (2 * e)
          for d in np.eye(5)]
    np.testing.assert_allclose(grad, fd, rtol=1e-5, atol=1e-5)
    gp.fit(X, Y, optimize=True)
    assert gp.log_marginal_likelihood() > value + 1.0


def test_gp_interpolates_and_survives_non_finite_outputs():
    X, _, _ = data(k=20)
    y = X[:, 0] ** 2 + 0.5 * X[:, 1]  # smooth enough for 20 points in 3-D
    gp = GaussianProcess([-2.0] * 3, [3.0] * 3).fit(X, y[:, None])
    np.testing.assert_allclose(gp.predict(X)[0][:, 0], y, atol=2e-2 * np.ptp(y))  # the fit interpolates
    y[3] = np.inf  # a failed rollout: read as the column's worst finite value
    mu, sd = GaussianProcess([-2.0] * 3, [3.0] * 3).fit(X, y[:, None]).predict(X)
    assert np.all(np.isfinite(mu)) and np.all(sd >= 0)
    assert mu[3, 0] > np.quantile(y[np.isfinite(y)], 0.9)  # the failed point is predicted among the worst


def central_differences(fun, x, e=1e-6):
    return np.array([(fun(x + e * d) - fun(x - e * d)) / (2 * e) for d in np.eye(len(x))])


def test_gp_gradients_at_a_point_equal_finite_differences_of_its_predictions():
    X, y, rng = data()
    gp = GaussianProcess([-2.0] * 3, [3.0] * 3)
    gp.theta = np.log([0.4, 0.7, 1.3, 1.7, 1e-3])
    gp.fit(X, np.column_stack([y, np.cos(X[:, 1])]), optimize=False)  # two columns, one kernel
    for x in rng.uniform(-2, 3, (4, 3)):
        mu, sd, dmu, dsd = gp.predict_with_gradient(x)
        mu_ref, sd_ref = gp.predict(x[None])
        np.testing.assert_allclose(mu, mu_ref[0], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(sd, sd_ref[0], rtol=1e-12, atol=1e-12)
        for j in range(2):
            np.testing.assert_allclose(dmu[:, j], central_differences(lambda z: gp.predict(z[None])[0][0, j], x), rtol=1e-6, atol=1e-8)
            np.testing.assert_allclose(dsd[:, j], central_differences(lambda z: gp.predict(z[None])[1][0, j], x), rtol=1e-6, atol=1e-8)


def test_eci_and_pf_gradients_equal_finite_differences_of_the_batch_acquisitions():
    from wbopt.optim.surrogate import Surrogate

    X, y, rng = data(k=25)
    G = np.column_stack([X[:, 1] - 1.0, X[:, 0] * X[:, 2] - 1.0])
    s = Surrogate([-2.0] * 3, [3.0] * 3)
    s.add(X, y, G)
    s.update()
    for model in (s.f_model, s.g_model):  # moderate noise: the predictive σ stays clear of its round-off
        model.theta[-1] = np.log(1e-3)
        model.fit(model.X, model.Ys * model.scale + model.mean, optimize=False)
    best = float(y[np.all(G <= 0, axis=1)].min())
    for x in rng.uniform(-2, 3, (4, 3)):
        value, grad = log_eci_with_gradient(s.predict_with_gradient(x), best)
        eci = lambda z: log_eci(*s.predict(z[None])[:2], best, *s.predict(z[None])[2:])[0]  # noqa: E731
        assert value == pytest.approx(eci(x), rel=1e-10)
        np.testing.assert_allclose(grad, central_differences(eci, x, 1e-4), rtol=1e-5, atol=1e-6)  # log values of 10²-10⁴: a wider step
        _, _, mu_g, sd_g, _, _, dmu_g, dsd_g = s.predict_with_gradient(x)
        value, grad = log_pf_with_gradient(mu_g, sd_g, dmu_g, dsd_g)
        pf = lambda z: log_pf(*s.predict(z[None])[2:])[0]  # noqa: E731
        assert value == pytest.approx(pf(x), rel=1e-10)
        np.testing.assert_allclose(grad, central_differences(pf, x, 1e-4), rtol=1e-5, atol=1e-6)


def test_expected_improvement_is_the_closed_form_and_stable_far_in_the_tail():
    mu, sd, best = np.array([0.3, 1.0, -2.0]), np.array([0.5, 0.2, 1.5]), 0.5
    z = (best - mu) / sd
    ei = (best - mu) * norm.cdf(z) + sd * norm.pdf(z)  # Jones et al. 1998
    np.testing.assert_allclose(np.exp(log_ei(mu, sd, best)), ei, rtol=1e-12)
    # h(z) = zΦ(z) + φ(z) = ∫_{-∞}^z Φ(t) dt, integrated scaled by φ(z) so that nothing underflows
    for z in (-0.5, -1.5, -6.0, -12.0, -40.0, -300.0):
        scaled, _ = quad(lambda s: np.exp(log_ndtr(z - s) - norm.logpdf(z)), 0, np.inf, epsabs=0, epsrel=1e-12)
        assert log_h(np.array([z]))[0] == pytest.approx(norm.logpdf(z) + np.log(scaled), rel=1e-9, abs=1e-9)
    np.testing.assert_allclose(np.exp(log_pi(mu, sd, best)), norm.cdf((best - mu) / sd), rtol=1e-12)


def test_constrained_acquisitions_are_their_products():
    mu, sd = np.array([0.0, 1.0]), np.array([1.0, 2.0])
    mu_g, sd_g = np.array([[-1.0, 0.5], [0.2, -0.3]]), np.array([[0.5, 1.0], [1.0, 0.1]])
    pf = norm.cdf(-mu_g / sd_g).prod(axis=1)  # Eq. 3.79
    np.testing.assert_allclose(np.exp(log_pf(mu_g, sd_g)), pf, rtol=1e-12)
    np.testing.assert_allclose(np.exp(log_eci(mu, sd, 0.5, mu_g, sd_g)), pf * np.exp(log_ei(mu, sd, 0.5)), rtol=1e-12)
    np.testing.assert_allclose(np.exp(log_cv(sd, mu_g, sd_g)), pf * sd, rtol=1e-12)  # Eq. 3.90
    X, particles = np.array([[0.0, 0.0], [3.0, 4.0]]), [np.array([0.0, 0.0]), np.array([3.0, 0.0])]
    np.testing.assert_allclose(np.exp(log_mcd(X, particles, mu_g, sd_g)), pf * np.array([3.0, 9.0]), rtol=1e-12)
    assert log_pf(np.zeros((2, 0)), np.zeros((2, 0))).tolist() == [0.0, 0.0]  # no modelled constraint


def test_maximizer_finds_known_maxima_in_the_box_and_in_a_rotated_box():
    rng = np.random.default_rng(1)
    c = np.array([0.3, -1.2, 2.0])
    x = maximize(lambda X: -np.sum((X - c) ** 2, axis=1), Region([-3.0] * 3, [3.0] * 3), rng)
    np.testing.assert_allclose(x, c, atol=1e-4)
    x = maximize(lambda X: X[:, 0], Region([-3.0] * 3, [3.0] * 3), rng)  # linear: on the bound
    assert x[0] == 3.0
    R = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    region = Region([-3.0] * 3, [3.0] * 3, center=np.zeros(3), rotation=R, half_widths=[0.5, 0.2, 0.1])
    x = maximize(lambda X: X @ R.sum(axis=1), region, rng)  # Σ u_i: the rotated box's corner
    np.testing.assert_allclose(x, R @ [0.5, 0.2, 0.1], atol=1e-6)


def test_maximizer_with_an_analytic_gradient_finds_the_known_maximum_and_keeps_to_the_box():
    rng = np.random.default_rng(1)
    c = np.array([0.3, -1.2, 2.0])
    box = Region([-3.0] * 3, [3.0] * 3)
    calls = []

    def with_gradient(x):
        calls.append(x)
        return -float(np.sum((x - c) ** 2)), -2 * (x - c)

    x = maximize(lambda X: -np.sum((X - c) ** 2, axis=1), box, rng, with_gradient=with_gradient)
    np.testing.assert_allclose(x, c, atol=1e-6)
    assert calls  # the polish used it
    region = Region([-3.0] * 3, [3.0] * 3, center=np.zeros(3), rotation=np.eye(3), half_widths=[0.5] * 3)
    with pytest.raises(ValueError, match="^an analytic gradient is only taken over the box"):
        maximize(lambda X: X[:, 0], region, rng, with_gradient=with_gradient)


def test_cbo_reaches_the_constrained_optimum_and_shares_its_design_with_bocma():
    p = PROBLEMS["tr2"]
    # seeds 1-3: 6.6e-4 to 1.1e-3 above f* after 20 evaluations, 3.0e-4 to 3.9e-4 after 30
    res = minimize(p, p.x0, method="cbo", budget=25, seed=2, bounds=(p.lower, p.upper))
    assert res.feasible and res.f - p.f_star < 1e-2  # min ‖x‖² s.t. x1 + x2 ≥ 2: f* = 2
    firsts = []
    for cls in (ConstrainedBO, BOCMA):
        opt = cls(2, p.x0, 0.1, (p.lower, p.upper), 2, 10, use_x0=False)
        xs = [opt.ask()[0] for _ in range(1)]
        firsts.append(xs[0])
    np.testing.assert_array_equal(firsts[0], firsts[1])
    opt = ConstrainedBO(2, p.x0, 0.1, (p.lower, p.upper), 2, 10)
    np.testing.assert_array_equal(opt.ask()[0], p.x0)  # use_x0: the design starts at x0


def test_cbo_with_the_exact_gradient_reaches_the_optimum_and_the_option_is_checked():
    p = PROBLEMS["tr2"]
    res = minimize(p, p.x0, method="cbo", budget=25, seed=2, bounds=(p.lower, p.upper), analytic_gradient=True)
    assert res.feasible and res.f - p.f_star < 1e-2  # seeds 1-3: 4.1e-4 to 5.2e-4
    with pytest.raises(ConfigError, match=r"^optimizer.make.analytic_gradient='yes': must be true or false$"):
        ConstrainedBO(2, p.x0, 0.1, (p.lower, p.upper), 1, 10, analytic_gradient="yes")


def test_predictions_with_gradient_without_modelled_constraints_have_empty_constraint_columns():
    from wbopt.optim.surrogate import Surrogate

    X, y, _ = data(k=12)
    s = Surrogate([-2.0] * 3, [3.0] * 3)
    s.add(X, y, -np.ones((12, 2)))  # never violated: no constraint is modelled
    s.update()
    mu, sd, mu_g, sd_g, dmu, dsd, dmu_g, dsd_g = s.predict_with_gradient(X[0] + 0.1)
    assert mu_g.shape == sd_g.shape == (0,) and dmu_g.shape == dsd_g.shape == (3, 0) and dmu.shape == (3,)
    value, grad = log_pf_with_gradient(mu_g, sd_g, dmu_g, dsd_g)
    assert value == 0.0 and grad.tolist() == [0.0, 0.0, 0.0]


def test_model_based_methods_refuse_an_unbounded_box():
    with pytest.raises(ConfigError, match=r"^optimizer.bounds='unbounded': a model-based method needs finite"):
        ConstrainedBO(2, np.zeros(2), 0.1, None, 1, 10)


def test_cobyqa_starts_at_x0_near_a_bound_and_reaches_g06():
    p = PROBLEMS["g06"]  # x0 lies 1.6 from x1's lower bound (box width 87)
    opt = COBYQABaseline(2, p.x0, 0.1, (p.lower, p.upper), 1, 300)
    np.testing.assert_array_equal(opt.ask()[0], p.x0)
    opt.close()
    res = minimize(p, p.x0, method="cobyqa", budget=300, seed=1, bounds=(p.lower, p.upper))
    assert res.feasible and (res.f - p.f_star) / abs(p.f_star) < 1e-6 and res.evaluations < 100


def test_a_second_open_cobyqa_run_is_refused_not_deadlocked():
    p = PROBLEMS["hb"]
    first = COBYQABaseline(5, p.x0, 0.1, (p.lower, p.upper), 1, 50)
    first.ask()  # its thread now holds scipy's COBYQA lock, waiting for the evaluation
    second = COBYQABaseline(5, p.x0, 0.1, (p.lower, p.upper), 1, 50)
    with pytest.raises(RuntimeError, match="^cobyqa: another COBYQA run of this process is still open; close"):
        second.ask()
    first.close()
    np.testing.assert_array_equal(second.ask()[0], p.x0)
    second.close()


# -- bocma's state machine (Fig. 3.15) -------------------------------------------------------------
def run(opt, fun):
    while not opt.stop():
        X = opt.ask()
        f, g = fun(X[0])
        opt.tell(X, [f], [g])
    return opt


def sphere_in_halfspace(x):
    return float(x @ x), np.array([1.0 - x[0]])


def small_disk(x):  # feasible only within 0.3 of (2, 2): no point of a 5-point design hits it
    return float(np.sum((x - 2.2) ** 2)), np.array([np.linalg.norm(x - 2.0) - 0.3])


def test_bocma_deploys_from_initialization_then_optimizes_in_rounds():
    opt = run(BOCMA(2, np.full(2, 3.0), 0.1, ([-5.0] * 2, [5.0] * 2), 1, 80, particles=2, steps_per_round=3), sphere_in_halfspace)
    phases = [a for a in opt.actions]
    assert phases[0] == ("initialization", "design") and opt.from_init
    deploy = [a for ph, a in phases if ph == "deploy"]
    assert set(deploy) <= {"global_cv"}
    opt_actions = [a for ph, a in phases if ph == "optimization"]
    k = len(opt.live)
    assert opt_actions[: 3 * 2] == ["particle_step"] * 6 and opt_actions[6:8] == ["local_eci"] * 2
    assert opt_actions[8] == "global_eci" and 1 <= k <= 2
    assert opt.result.feasible and opt.result.cost < 1.05


def test_bocma_bootstraps_when_the_feasible_region_is_narrow():
    opt = run(BOCMA(2, np.full(2, -4.0), 0.1, ([-5.0] * 2, [5.0] * 2), 3, 150, bootstrap_after=4,
                    bootstrap_bo_every=5, use_x0=True), small_disk)
    phases = [ph for ph, _ in opt.actions]
    i = phases.index("bootstrapping")
    assert phases[5:i] == ["initialization"] * 4  # the design, then bootstrap_after CV steps
    boot = [a for ph, a in opt.actions if ph == "bootstrapping"]
    assert boot[:5] == ["bootstrap_step"] * 5 and boot[5] in ("global_pcs", "local_pcs")
    deploy = [a for ph, a in opt.actions if ph == "deploy"]
    assert not opt.from_init and deploy[:2] == ["bootstrap_step", "local_mcd"]
    assert opt.result.feasible and np.linalg.norm(opt.result.x - 2.0) <= 0.3


def test_bocma_death_rules_never_kill_the_last_particle_and_birth_adds_one():
    opt = BOCMA(2, np.zeros(2), 0.1, ([-5.0] * 2, [5.0] * 2), 1, 100, particles=3, stagnation_limit=4,
                death_distance=0.01)
    opt._add_particle(np.array([1.0, 0.0]), 1.0, np.array([-1.0]))
    opt._add_particle(np.array([1.0, 0.02]), 0.9, np.array([-1.0]))  # 0.002 apart in unit-box units
    opt._prune()
    assert len(opt.live) == 1 and opt.live[0].f == 0.9  # the worse of the close pair died
    opt.live[0].stagnation = 99
    opt._prune()
    assert len(opt.live) == 1  # never the last one
    opt.live[0].stagnation = 0
    opt._add_particle(np.array([-3.0, 0.0]), 9.0, np.array([-1.0]))
    opt.live[1].stagnation = 5
    opt._prune()
    assert [p.f for p in opt.live] == [0.9]  # stagnated beyond 4 steps: dead
    opt.phase, opt._pending = "optimization", ("global_eci", None)
    opt._design.clear()
    opt.tell(np.array([[1.0, 0.5]]), [0.5], [[-1.0]])  # a feasible global sample better than every particle
    assert sorted(p.f for p in opt.live) == [0.5, 0.9]


def test_study_382_reports_targets_infeasible_share_and_method_time(monkeypatch, capsys, tmp_path):
    """The sweep and the script run in-process (run_wbopt, the script's main)."""
    import importlib

    import pandas as pd

    from tests.conftest import run_wbopt

    sweep = tmp_path / "study"
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=hb", "optimizer=cobyqa,cbo", "seed=1",
                             "budget=20", f"hydra.sweep.dir={sweep}")
    assert code == 0, err[-2000:]
    monkeypatch.syspath_prepend(str(Path(__file__).resolve().parents[2] / "analysis"))
    assert importlib.import_module("study_382").main([str(sweep), "--out", str(tmp_path)]) == 0
    s = pd.read_csv(tmp_path / "study_382.csv").set_index("method")
    # COBYQA from hb's start is within 1e-2·|f*| after 15 evaluations (measured, 10 seeds: always 15)
    assert s.loc["cobyqa", "reached_0.01"] == 1.0 and s.loc["cobyqa", "evals_0.01_median"] <= 20
    assert (s["infeasible_frac_median"].between(0, 1)).all() and (s["method_s_median"] > 0).all()
    assert s.loc["cbo", "method_s_median"] > s.loc["cobyqa", "method_s_median"]  # the GP is the expensive part
    assert (tmp_path / "study_382.png").stat().st_size > 0 and "### hb" in (tmp_path / "study_382.md").read_text()


def infeasible_evaluations(opt, problem, parent_stays_feasible: bool = False) -> int:
    """Runs `opt` on `problem` to the end of its budget; how many evaluations were infeasible."""
    infeasible = 0
    while not opt.stop():
        X = opt.ask()
        f, g = problem(X[0])
        infeasible += bool(g.max() > 0)
        opt.tell(X, [f], [g])
        assert not parent_stays_feasible or opt.incumbent[2]
    return infeasible


def test_cca_gp_spends_fewer_infeasible_rollouts_than_cca_and_its_incumbent_stays_feasible():
    from wbopt.optim import OnePlusOneCCA, SurrogateScreenedCCA

    p = PROBLEMS["hb"]
    out = {}
    for cls in (OnePlusOneCCA, SurrogateScreenedCCA):
        opt = cls(p.dimension, p.x0, 0.1, (p.lower, p.upper), 1, 100)
        infeasible = infeasible_evaluations(opt, p, parent_stays_feasible=True)  # hb's start is feasible
        out[cls.__name__] = (infeasible, (opt.result.cost - p.f_star) / abs(p.f_star), opt)
    screened = out["SurrogateScreenedCCA"][2]
    assert screened.screened > 0 and screened.eci_steps > 0
    # seeds 1-10, the same seed for both: 7-13 infeasible against 41-69, never more than 0.26 of cca's
    assert out["SurrogateScreenedCCA"][0] < out["OnePlusOneCCA"][0] / 2
    # seeds 1-10: cca_gp ends 9e-8 to 1.7e-4 above f* (relative), cca 2.0e-2 to 4.1e-2 (the best of 100 uniform
    # draws: 5e-2 to 7e-2)
    assert out["SurrogateScreenedCCA"][1] < 1e-3 < out["OnePlusOneCCA"][1]


class _OneConstraintModel:
    """A stand-in surrogate: g(y) ~ N(y₀ + 1, 0.5²), so P(g ≤ 0) ≤ ½ in the box [−1, 1]²; records the points asked."""

    columns = np.array([0])
    G = np.zeros((1, 1))
    asked: list

    def predict(self, Y, near=None):
        Y = np.atleast_2d(Y)
        self.asked.extend(Y.copy())
        mu_g = (Y[:, 0] + 1.0)[:, None]
        return np.zeros(len(Y)), np.ones(len(Y)), mu_g, np.full_like(mu_g, 0.5)


def test_cca_gp_rolls_out_the_most_probably_feasible_draw_when_all_are_screened_out():
    from wbopt.optim import OnePlusOneCCA, SurrogateScreenedCCA

    for rule in ("last", "most_feasible"):
        opt = SurrogateScreenedCCA(2, np.zeros(2), 0.3, (-np.ones(2), np.ones(2)), 3, 50, screen_below=0.9999,
                                   max_screened=6, when_all_screened=rule)
        opt.tell(opt.ask(), [0.0], [[-1.0]])  # the start, feasible
        model = opt.surrogate = _OneConstraintModel()
        model.asked = []
        y = opt.screen.draw(opt, lambda: OnePlusOneCCA.ask(opt), model)[0]
        drawn = np.array(model.asked)
        assert len(drawn) == 6 and opt.screened == 6  # every draw is below the screen
        expected = drawn[np.argmin(drawn[:, 0])] if rule == "most_feasible" else drawn[-1]
        np.testing.assert_array_equal(y, expected)
        np.testing.assert_allclose(opt.x + opt.sigma * opt.A @ opt._z, y, atol=1e-12)  # CCA is told y's own z


class _CostModel:
    """A stand-in surrogate with no modelled constraint and μ_f(y) = y₀, σ_f = 1: from a parent at
    cost 0, P(improvement) = Φ(−y₀); records the points asked."""

    columns = np.zeros(0, dtype=int)
    G = np.zeros((1, 1))
    asked: list

    def predict(self, Y, near=None):
        Y = np.atleast_2d(Y)
        self.asked.extend(Y.copy())
        return Y[:, 0].copy(), np.ones(len(Y)), np.zeros((len(Y), 0)), np.zeros((len(Y), 0))


def test_cca_gp_does_not_roll_out_what_the_cost_model_calls_worse_and_shrinks_its_step_without_learning_from_it():
    from wbopt.optim import OnePlusOneCCA, SurrogateScreenedCCA

    for rule in ("last", "most_feasible"):
        # σ0 = 0.05 of the width: no draw leaves the box (which would adapt A)
        opt = SurrogateScreenedCCA(2, np.zeros(2), 0.05, (-np.ones(2), np.ones(2)), 3, 50, improve_below=0.9999,
                                   max_screened=6, when_all_screened=rule)
        opt.tell(opt.ask(), [0.0], [[-1.0]])  # the start, feasible, cost 0
        model = opt.surrogate = _CostModel()
        model.asked = []
        A, sigma, p_succ = opt.A.copy(), opt.sigma, opt.p_succ
        y = opt.screen.draw(opt, lambda: OnePlusOneCCA.ask(opt), model)[0]
        drawn = np.array(model.asked)
        # Φ(−y₀) ≥ 0.9999 needs y₀ < −3.7, outside the box: every draw is rejected by the cost model
        assert len(drawn) == 6 and opt.screened == opt.screen.predicted_worse == 6
        expected = drawn[np.argmin(drawn[:, 0])] if rule == "most_feasible" else drawn[-1]
        np.testing.assert_array_equal(y, expected)
        np.testing.assert_array_equal(opt.A, A)  # no covariance update on a prediction
        q = p_succ
        for _ in range(6):  # six failures of the success rule
            q *= 1 - opt.c_p
            sigma *= np.exp((q - opt.p_target) / (opt.d * (1 - opt.p_target)))
        assert opt.p_succ == pytest.approx(q, rel=1e-12) and opt.sigma == pytest.approx(sigma, rel=1e-12)


def test_cca_gp_rolls_out_a_draw_the_cost_model_expects_to_improve():
    from wbopt.optim import OnePlusOneCCA, SurrogateScreenedCCA

    # seed 2: the first five draws have y₀ ≥ 0 (μ_f ≥ f_parent), the sixth is the first below
    opt = SurrogateScreenedCCA(2, np.zeros(2), 0.3, (-np.ones(2), np.ones(2)), 2, 50, improve_below=0.5, max_screened=20)
    opt.tell(opt.ask(), [0.0], [[-1.0]])
    model = opt.surrogate = _CostModel()
    model.asked = []
    y = opt.screen.draw(opt, lambda: OnePlusOneCCA.ask(opt), model)[0]
    drawn = np.array(model.asked)
    assert len(drawn) == 6 and y[0] < 0 and np.all(drawn[:-1, 0] >= 0)  # Kayhani & Arnold's rule: μ_f < f_parent
    np.testing.assert_array_equal(y, drawn[-1])
    assert opt.screen.predicted_worse == opt.screened == 5


def test_cca_gp_rejects_an_improvement_threshold_outside_the_unit_interval():
    from wbopt.optim import SurrogateScreenedCCA

    with pytest.raises(ConfigError, match=r"^optimizer.make.improve_below=1.0: must be in \[0, 1\)$"):
        SurrogateScreenedCCA(2, np.zeros(2), 0.3, (-np.ones(2), np.ones(2)), 3, 50, improve_below=1.0)


def test_cca_gp_rejects_an_unknown_rule_for_all_screened():
    from wbopt.optim import SurrogateScreenedCCA

    with pytest.raises(ConfigError, match=r"^optimizer.make.when_all_screened='first': expected one of \['last', 'most_feasible'\]$"):
        SurrogateScreenedCCA(2, np.zeros(2), 0.3, (-np.ones(2), np.ones(2)), 3, 50, when_all_screened="first")


def test_cca_gp_with_a_held_eci_step_rolls_out_nothing_the_models_call_unlikely_feasible():
    """hb from its feasible start, screen_below 0.5: every rollout after the warm-up had a predicted
    P(feasible) ≥ 0.5 when asked, except where all max_screened draws were screened out."""
    from wbopt.optim import SurrogateScreenedCCA

    p = PROBLEMS["hb"]
    opt = SurrogateScreenedCCA(p.dimension, p.x0, 0.1, (p.lower, p.upper), 1, 100, screen_below=0.5, screen_eci=True,
                               when_all_screened="most_feasible")
    below, capped, infeasible = 0, 0, 0
    while not opt.stop():
        screened_before = opt.screened
        X = opt.ask()
        modelled = opt.evaluations >= opt.warmup and opt.parent_feasible and opt.surrogate.columns.size
        if modelled and log_pf(*opt.surrogate.predict(X)[2:])[0] < np.log(0.5):
            below += 1
            capped += opt.screened - screened_before == opt.max_screened
        f, g = p(X[0])
        infeasible += bool(g.max() > 0)
        opt.tell(X, [f], [g])
        assert opt.incumbent[2]
    assert below == capped  # a rollout below the screen only where every draw was screened out
    assert opt.eci_steps > 0 and infeasible <= 10  # seeds 1-10: 2-6 (the default settings: 7-13)
    # from 9.4e-2 at x0; seeds 1-10 end 1.8e-7 to 9.0e-5 above f* (the seed's path, and so where in that range it
    # ends, changes with the CPU's rounding)
    assert (opt.result.cost - p.f_star) / abs(p.f_star) < 1e-3


def test_bocma_held_to_the_screen_spends_few_infeasible_evaluations_and_still_reaches_hb():
    """The two presets as Hydra composes them (bocma_safe: bocma's YAML and its own) on hb from its
    feasible start, 100 evaluations. The bounds hold for any seed, not one seed's path (which changes with the
    CPU's rounding): over seeds 1-20 bocma_safe had 3-7 infeasible evaluations, screened 51-166 candidates
    and ended 3.5e-6 to 4.0e-4 above f* (relative); bocma, seeds 1-10: 44-58 infeasible, 1.4e-5 to 2.8e-4.
    From the start (9.4e-2 above) a screen that stalled the search, or the best of 100 uniform draws (5e-2
    to 7e-2), stay far above 2e-3."""
    from tests.conftest import compose_config

    p = PROBLEMS["hb"]
    counts = {}
    for name in ("bocma", "bocma_safe"):
        make = compose_config([f"optimizer={name}"]).optimizer.make
        kw = {k: v for k, v in make.items() if not k.startswith("_") and k != "sigma0"}
        opt = BOCMA(p.dimension, p.x0, make.sigma0, (p.lower, p.upper), 1, 100, **kw)
        infeasible = infeasible_evaluations(opt, p)
        counts[name] = (infeasible, (opt.result.cost - p.f_star) / abs(p.f_star), opt.screen.screened)
    assert counts["bocma"][2] == 0 and counts["bocma_safe"][2] > 0
    assert counts["bocma_safe"][0] <= 12 < 30 <= counts["bocma"][0]
    assert counts["bocma_safe"][1] < 2e-3 and counts["bocma"][1] < 2e-3
