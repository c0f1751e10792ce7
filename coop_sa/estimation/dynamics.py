"""An operator's estimated profile chain: initial distribution, active and dormant matrices.

Why its own module: the profile chain (Defs 5-6) is what makes a profile *change* (the UAV
human's fatigue hazard per human-controlled step), and it is estimated two ways that must give
the same object: from the privileged per-step profile labels of a simulation (Dirichlet
counts, as for the performance chains), or by EM when the log has no labels
(``coop_sa.estimation.latent``, bootstrap intervals). The active matrix is estimated
state-independent (pooled over the states the operator acted in).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import stats

MODES = ("active", "dormant")


@dataclass
class ProfileDynamics:
    """Point estimates with ``level`` intervals; ``counts`` are observed (labels) or expected
    (EM) numbers of profile transitions."""

    operator: str
    profiles: tuple[str, ...]
    method: str                    # "labels" (counts) or "em" (latent)
    initial: np.ndarray            # (K,)
    initial_lo: np.ndarray
    initial_hi: np.ndarray
    matrices: dict[str, np.ndarray]    # mode -> (K, K) mean
    lower: dict[str, np.ndarray]
    upper: dict[str, np.ndarray]
    counts: dict[str, np.ndarray]
    interval: str
    loglik: float | None = None
    fit: dict[str, Any] = field(default_factory=dict)

    @property
    def active(self) -> np.ndarray:
        return self.matrices["active"]

    @property
    def dormant(self) -> np.ndarray:
        return self.matrices["dormant"]

    def to_json(self) -> dict[str, Any]:
        prof = list(self.profiles)

        def table(mode: str) -> dict[str, Any]:
            return {"matrix": self.matrices[mode].tolist(),
                    "ci95_low": self.lower[mode].tolist(),
                    "ci95_high": self.upper[mode].tolist(),
                    "counts": self.counts[mode].tolist(),
                    "rows": prof, "columns": prof}

        out: dict[str, Any] = {
            "profiles": prof, "method": self.method, "interval": self.interval,
            "initial": {"p": self.initial.tolist(), "ci95_low": self.initial_lo.tolist(),
                        "ci95_high": self.initial_hi.tolist()},
            "active": table("active"), "dormant": table("dormant")}
        if self.loglik is not None:
            out["loglik"] = self.loglik
        if self.fit:
            out["fit"] = self.fit
        return out


def dirichlet_rows(counts: np.ndarray, support: np.ndarray, prior: float, level: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Posterior mean and equal-tailed ``level`` intervals of each row of ``counts`` under a
    symmetric Dirichlet(prior) over the row's ``support`` (rows without support stay 0)."""
    counts = np.asarray(counts, dtype=float)
    alpha = np.where(support, prior, 0.0)
    mean, lo, hi = (np.zeros_like(counts) for _ in range(3))
    tail = (1 - level) / 2
    for i in range(counts.shape[0]):
        a = counts[i] + alpha[i]
        total = a.sum()
        if total == 0:
            continue
        mean[i] = a / total
        live = a > 0
        lo[i, live] = stats.beta.ppf(tail, a[live], total - a[live])
        hi[i, live] = stats.beta.ppf(1 - tail, a[live], total - a[live])
        # Boundary fix (as for the Jeffreys interval): an entry never seen has lower bound 0,
        # an entry that took every transition of its row has upper bound 1; a lone
        # successor has probability exactly 1.
        n = counts[i].sum()
        lo[i, counts[i] == 0] = 0.0
        if n > 0:
            hi[i, counts[i] == n] = 1.0
        lo[i, live & (a == total)] = 1.0
        hi[i, live & (a == total)] = 1.0
    return mean, lo, hi


def from_labels(operator: str, profiles: list[str], moves: Counter, initial: Counter,
                support: str, prior: float, level: float, interval: str) -> ProfileDynamics:
    """Dirichlet posterior of each profile row from the logged (mode, before, after) counts.
    A row with no data (a profile never seen in that mode) is the identity (the profile
    stays, the spec's default) with the uninformative interval [0, 1]."""
    K = len(profiles)
    idx = {p: i for i, p in enumerate(profiles)}
    means, los, his, cnts = {}, {}, {}, {}
    for mode in MODES:
        c = np.zeros((K, K))
        for (m, a, b), n in moves.items():
            if m == mode and a in idx and b in idx:
                c[idx[a], idx[b]] += n
        sup = (c > 0) if support == "observed" else np.ones((K, K), dtype=bool)
        mean, lo, hi = dirichlet_rows(c, sup, prior, level)
        empty = c.sum(axis=1) == 0
        mean[empty] = np.eye(K)[empty]
        lo[empty], hi[empty] = 0.0, 1.0
        means[mode], los[mode], his[mode], cnts[mode] = mean, lo, hi, c
    c0 = np.array([initial.get(p, 0) for p in profiles], dtype=float)
    mean0, lo0, hi0 = dirichlet_rows(c0[None], (c0 > 0)[None], prior, level)
    if c0.sum() == 0:
        mean0 = np.full((1, K), 1 / K)
    return ProfileDynamics(operator=operator, profiles=tuple(profiles), method="labels",
                           initial=mean0[0], initial_lo=lo0[0], initial_hi=hi0[0],
                           matrices=means, lower=los, upper=his, counts=cnts, interval=interval)
