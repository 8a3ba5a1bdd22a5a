import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.params import RBFPriority


def test_centres_and_default_width():
    p = RBFPriority(n_tasks=3, duration=20.0)
    np.testing.assert_allclose(p.centres, [0, 5, 10, 15, 20])
    assert p.width == pytest.approx(2.5)  # T / (2 (n_r − 1)), the framework's T/8
    assert p.dimension == 15
    lo, hi = p.bounds
    np.testing.assert_array_equal(lo, 0.0)
    np.testing.assert_array_equal(hi, 12.0)


def test_basis_is_normalized_and_peaks_at_centres():
    p = RBFPriority(n_tasks=1, duration=20.0)
    t = np.linspace(0, 20, 401)
    B = p.basis(t)
    np.testing.assert_allclose(B.sum(axis=1), 1.0)
    for k, c in enumerate(p.centres):
        assert np.argmax(B[:, k]) == np.argmin(np.abs(t - c))


def test_range_and_exact_end_points():
    p = RBFPriority(n_tasks=2, duration=10.0, n_rbf=4)
    t = np.linspace(0, 10, 101)
    np.testing.assert_array_equal(p.values(np.zeros(8), t), 0.0)  # all-zero priorities reachable
    np.testing.assert_allclose(p.values(np.full(8, 12.0), t), 1.0, atol=1e-15)
    a = p.values(np.random.default_rng(0).uniform(0, 12, 8), t)
    assert a.shape == (101, 2) and a.min() >= 0 and a.max() <= 1


def test_sigmoid_is_framework_shape():
    """Within the box, S is the logistic sig(x − 6) rescaled to hit 0 and 1 at the box ends."""
    p = RBFPriority(n_tasks=1, duration=1.0)
    z = np.linspace(0, 12, 7)
    sig = 1 / (1 + np.exp(-(z - 6)))
    expected = (sig - sig[0]) / (sig[-1] - sig[0])
    np.testing.assert_allclose(p.squash(z), expected)
    assert p.squash(6.0) == pytest.approx(0.5)


def test_constant_weights_give_constant_priority():
    p = RBFPriority(n_tasks=1, duration=20.0)
    a = p.values(np.full(5, 8.0), np.linspace(0, 20, 50))
    np.testing.assert_allclose(a, a[0, 0])


def test_task_order_in_parameters():
    p = RBFPriority(n_tasks=2, duration=20.0, task_names=["ee", "posture"])
    x = np.concatenate([np.zeros(5), np.full(5, 12.0)])
    a = p.values(x, [0.0, 10.0])
    np.testing.assert_allclose(a, [[0, 1], [0, 1]], atol=1e-15)
    assert p.parameter_names()[:2] == ["ee_w0", "ee_w1"]


def test_bad_values():
    with pytest.raises(ConfigError) as err:
        RBFPriority(n_tasks=1, duration=-2.0)
    assert str(err.value) == "sim.duration=-2.0: must be > 0"
    with pytest.raises(ConfigError) as err:
        RBFPriority(n_tasks=1, duration=2.0, lower=3, upper=1)
    assert str(err.value) == "parametrization.upper=1: must be > lower (3)"


def test_constant_inverts_the_squash_and_is_exact_at_the_bounds():
    p = RBFPriority(n_tasks=4, duration=10.0, scale=0.7, lower=-2.0, upper=9.0)
    alpha = np.array([0.0, 0.25, 0.9, 1.0])
    theta = p.constant(alpha)
    assert theta.shape == (20,)
    np.testing.assert_array_equal(theta[:5], -2.0)
    np.testing.assert_array_equal(theta[15:], 9.0)
    np.testing.assert_allclose(p.values(theta, np.linspace(0, 10, 41)), np.tile(alpha, (41, 1)), atol=1e-12)
    with pytest.raises(ValueError, match=r"expected 4 priorities in \[0, 1\]"):
        p.constant([0.0, 0.5, 1.2, 0.0])
