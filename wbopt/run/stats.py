"""Statistics for the comparison tables: a bootstrap CI of the median, pairwise rank and
distribution tests between methods, Holm's step-down correction for the many pairs.

Every bootstrap draws from one `numpy.random.Generator` seeded by `SEED`, so the same runs
give the same table.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pandas as pd
from scipy import stats

SEED = 20170101  # the analysis' own stream; the runs' seeds are not reused here
RESAMPLES = 9999


def median_ci(values, level: float = 0.95, rng: np.random.Generator | None = None) -> tuple[float, float]:
    """Percentile-bootstrap confidence interval of the median (NaN for fewer than 2 values)."""
    x = np.asarray(values, float)
    if x.size < 2:
        return np.nan, np.nan
    if np.all(x == x[0]):
        return float(x[0]), float(x[0])
    res = stats.bootstrap((x,), np.median, confidence_level=level, n_resamples=RESAMPLES, method="percentile",
                          rng=rng if rng is not None else np.random.default_rng(SEED))
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def holm(pvalues) -> np.ndarray:
    """Holm's step-down adjusted p-values (family-wise error), in the input order."""
    p = np.asarray(pvalues, float)
    order = np.argsort(p, kind="stable")
    m = p.size
    adjusted = np.minimum(1.0, np.maximum.accumulate((m - np.arange(m)) * p[order]))
    out = np.empty(m)
    out[order] = adjusted
    return out


def pairwise_tests(samples: dict[str, np.ndarray]) -> pd.DataFrame:
    """Every pair of methods: two-sided Mann–Whitney U (exact without ties up to 50 runs a side)
    and two-sample K-S p-values, each family Holm-corrected over the pairs. One row per pair (a, b),
    with both medians."""
    rows = []
    for a, b in combinations(sorted(samples), 2):
        x, y = np.asarray(samples[a], float), np.asarray(samples[b], float)
        if x.size < 2 or y.size < 2:
            continue
        identical = np.array_equal(np.unique(x), np.unique(y)) and x.min() == x.max()
        # the exact null distribution where it is cheap and valid (no ties), the normal approximation otherwise
        ties = np.unique(np.concatenate([x, y])).size < x.size + y.size
        method = "asymptotic" if ties or max(x.size, y.size) > 50 else "exact"
        mw = 1.0 if identical else stats.mannwhitneyu(x, y, alternative="two-sided", method=method).pvalue
        rows.append({"a": a, "b": b, "n_a": x.size, "n_b": y.size, "median_a": float(np.median(x)),
                     "median_b": float(np.median(y)), "mannwhitney_p": float(mw),
                     "ks_p": float(stats.ks_2samp(x, y).pvalue)})
    table = pd.DataFrame(rows, columns=["a", "b", "n_a", "n_b", "median_a", "median_b", "mannwhitney_p", "ks_p"])
    table["mannwhitney_p_holm"] = holm(table["mannwhitney_p"]) if len(table) else []
    table["ks_p_holm"] = holm(table["ks_p"]) if len(table) else []
    return table
