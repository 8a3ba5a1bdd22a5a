"""The comparison tables' statistics against values known in closed form (wbopt.run.stats)."""

from math import comb

import numpy as np
import pytest

from wbopt.run.stats import holm, median_ci, pairwise_tests


def test_holm_step_down_by_hand():
    # sorted 0.01, 0.03, 0.04 → 3·0.01, 2·0.03, max(0.06, 1·0.04): returned in the input order
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])  # capped at 1
    assert holm([0.2]) == pytest.approx([0.2])


def test_two_separated_samples_have_the_exact_permutation_p_values():
    """10 against 10 with no overlap: of the C(20, 10) equally likely splits two are this extreme,
    so both exact two-sided tests give p = 2 / C(20, 10)."""
    tab = pairwise_tests({"a": np.arange(10.0), "b": np.arange(10.0) + 100, "c": np.arange(10.0) + 0.5})
    ab = tab[(tab["a"] == "a") & (tab["b"] == "b")].iloc[0]
    assert ab["mannwhitney_p"] == pytest.approx(2 / comb(20, 10), rel=1e-9)
    assert ab["ks_p"] == pytest.approx(2 / comb(20, 10), rel=1e-9)
    ac = tab[(tab["a"] == "a") & (tab["b"] == "c")].iloc[0]
    assert ac["ks_p"] > 0.99 and ac["mannwhitney_p"] > 0.5  # interleaved samples: nothing to detect
    assert list(tab["mannwhitney_p_holm"]) == pytest.approx(list(holm(tab["mannwhitney_p"])))


def test_median_ci_brackets_the_median_and_repeats():
    x = np.random.default_rng(3).normal(size=41)
    lo, hi = median_ci(x)
    assert lo < np.median(x) < hi and x.min() <= lo and hi <= x.max()
    assert median_ci(x) == (lo, hi)  # its own seeded stream: the same table every time
    assert median_ci([2.0, 2.0, 2.0]) == (2.0, 2.0) and np.isnan(median_ci([1.0])[0])
    # a normal sample's median has standard error ≈ 1.2533 σ/√n: the 95 % interval spans about 2·1.96 of it
    assert 0.5 * 3.92 * 1.2533 / np.sqrt(41) < hi - lo < 2.0 * 3.92 * 1.2533 / np.sqrt(41)
