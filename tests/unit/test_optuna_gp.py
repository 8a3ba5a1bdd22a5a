"""optimizer=optuna_gp, Optuna's GPSampler with constraints (the optional bo extra): refused with one
line where the extra is missing (as in CI; scbo's refusal too), and on known optima where it is installed."""

import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import ask_tell
from wbopt.errors import ConfigError
from wbopt.optim import REGISTRY, SCBO, OptunaGP, minimize
from wbopt.optim.problems import PROBLEMS

INSTALLED = OptunaGP.missing() is None
needs_extra = pytest.mark.skipif(not INSTALLED, reason="optuna_gp needs the bo extra")


# classes, not names: conftest skips a test parametrized by the name of a method that is not installed
@pytest.mark.parametrize("cls,needs", [(OptunaGP, "optuna >= 5 with torch"), (SCBO, "botorch with torch")])
def test_without_the_extra_the_config_is_refused_in_one_line_before_any_rollout(tmp_path, cls, needs):
    if cls.missing() is None:
        pytest.skip("the bo extra is installed")
    (method,) = [name for name, entry in REGISTRY.items() if entry.cls is cls]
    message = f"optimizer.name='{method}': needs the bo extra: pip install 'wbopt[bo]' ({needs})"
    with pytest.raises(ConfigError) as err:
        minimize(PROBLEMS["g06"], PROBLEMS["g06"].x0, method=method, budget=3)
    assert str(err.value) == message
    res = subprocess.run([sys.executable, "-m", "wbopt.run.app", "experiment=jaco_wall", f"optimizer={method}",
                          f"hydra.run.dir={tmp_path / 'run'}"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and res.stderr.strip() == f"wbopt: error: {message}" and not (tmp_path / "run").exists()
    res = subprocess.run([sys.executable, "-m", "wbopt.run.coco", "--methods", f"cca,{method}", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and res.stderr.strip() == (f"wbopt.run.coco: error: --methods='{method}': needs the bo "
                                                          f"extra: pip install 'wbopt[bo]' ({needs})")
    assert not (tmp_path / "exdata").exists()  # refused before cca ran


@needs_extra
def test_optuna_gp_starts_with_cbos_design_at_x0_and_reaches_tr2():
    from wbopt.optim.cbo import initial_design

    p = PROBLEMS["tr2"]  # min ‖x‖² s.t. x1 + x2 ≥ 2: f* = 2 at (1, 1)
    opt = OptunaGP(2, p.x0, 0.1, (p.lower, p.upper), 2, 40, startup=5)
    asked = ask_tell(opt, p, 5)
    np.testing.assert_allclose(asked, initial_design(2, 5, p.lower, p.upper, 2, p.x0), rtol=0, atol=1e-12)
    res = minimize(p, p.x0, method="optuna_gp", budget=40, seed=2, bounds=(p.lower, p.upper))
    assert res.feasible and res.f - p.f_star < 1e-2


@needs_extra
def test_optuna_gp_is_deterministic_at_a_seed_and_tells_non_finite_values_as_the_largest_seen():
    p = PROBLEMS["tr2"]
    runs = [ask_tell(OptunaGP(2, p.x0, 0.1, (p.lower, p.upper), seed, 12), p, 12, corrupt={6}) for seed in (3, 3, 4)]
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0][5:], runs[2][5:])
    opt = OptunaGP(2, p.x0, 0.1, (p.lower, p.upper), 3, 12)
    ask_tell(opt, p, 8, corrupt={6})
    trials = opt.study.trials
    seen = [t.value for t in trials[:6]]
    assert trials[6].value == max(seen)  # the NaN cost, told as the largest finite one before it
    g_seen = max(t.constraints["g000"] for t in trials[:6])
    assert trials[6].constraints["g000"] == g_seen and len(trials[6].constraints) == 1
    assert opt.result.feasible and np.isfinite(opt.result.cost)


@needs_extra
def test_optuna_gp_refuses_an_unbounded_box_and_a_startup_below_one():
    with pytest.raises(ConfigError, match=r"^optimizer.bounds='unbounded': a model-based method needs finite"):
        OptunaGP(2, np.zeros(2), 0.1, None, 1, 10)
    with pytest.raises(ConfigError, match=r"^optimizer.make.startup=0: must be >= 1 trial$"):
        OptunaGP(2, np.zeros(2), 0.1, (np.full(2, -1.0), np.full(2, 1.0)), 1, 10, startup=0)
