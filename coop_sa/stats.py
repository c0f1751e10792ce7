"""The project's statistics: a mean with its 95 % Student-t interval, and paired differences.

One module, used by ``play``, ``replay``, tournaments, training and the experiments, so that
every "mean +- 95% CI" the project prints means the same thing: half-width
t_{0.975, n-1} * s / sqrt(n), and no interval at all (nan) below two values.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats


def mean_ci(values) -> tuple[float, float, float]:
    """Mean, sample standard deviation and the t 95% CI half-width (nan below 2 runs)."""
    values = np.asarray(values, dtype=np.float64)
    n = len(values)
    if n == 0:
        return math.nan, math.nan, math.nan
    mean = float(np.mean(values))
    if n < 2:
        return mean, math.nan, math.nan
    std = float(np.std(values, ddof=1))
    half = float(stats.t.ppf(0.975, n - 1) * stats.sem(values)) if std > 0 else 0.0
    return mean, std, half


def paired_p_value(diffs) -> float:
    """Two-sided paired t-test p-value of ``diffs`` (nan if undefined: < 2 pairs or no
    spread)."""
    diffs = np.asarray(diffs, dtype=np.float64)
    if len(diffs) < 2 or float(np.std(diffs)) == 0.0:
        return math.nan
    return float(stats.ttest_1samp(diffs, 0.0).pvalue)


def paired_difference(a, b) -> tuple[float, float, float]:
    """The mean of ``a - b`` over pairs (same seeds), its t 95% half-width and p-value."""
    diffs = np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)
    mean, _, half = mean_ci(diffs)
    return mean, half, paired_p_value(diffs)
