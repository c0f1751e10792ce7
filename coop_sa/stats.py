"""The project's statistics: a mean with its 95 % Student-t interval, and paired differences.

One module, used by ``play``, ``replay``, tournaments, training and the experiments, so that
every "mean +- 95% CI" the project prints means the same thing: half-width
t_{0.975, n-1} * s / sqrt(n), and no interval at all (nan) below two values, which
``mean_text`` prints as "no interval", never as a zero-width one.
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


def mean_se_ci(values) -> dict[str, float]:
    """``n``, ``mean``, standard error ``se``, the t 95% half-width ``ci95`` and the interval
    ``lo``, ``hi`` (all nan but ``n`` and ``mean`` below 2 values; everything nan for none)."""
    n = len(values)
    mean, std, half = mean_ci(values)
    se = std / math.sqrt(n) if n > 1 else math.nan
    return {"n": n, "mean": mean, "se": se, "ci95": half, "lo": mean - half, "hi": mean + half}


def paired_p_value(diffs) -> float:
    """Two-sided paired t-test p-value of ``diffs`` (nan if undefined: < 2 pairs or no
    spread)."""
    diffs = np.asarray(diffs, dtype=np.float64)
    if len(diffs) < 2 or float(np.std(diffs)) == 0.0:
        return math.nan
    return float(stats.ttest_1samp(diffs, 0.0).pvalue)


def mean_text(mean: float, half: float, n: int, what: str = "game", fmt: str = ".3f",
              half_fmt: str | None = None) -> str:
    """``3.450 ± 0.635``; below two values ``4.000 (no interval: 1 game)``: one value has no
    spread to measure, and a zero-width interval would claim certainty. ``half`` may be any
    spread (a CI half-width, a standard error)."""
    if n < 2 or not math.isfinite(half):
        return f"{mean:{fmt}} (no interval: {n} {what}{'' if n == 1 else 's'})"
    return f"{mean:{fmt}} ± {half:{half_fmt or fmt}}"
