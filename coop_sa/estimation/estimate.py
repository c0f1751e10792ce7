"""Estimate an SA system from transition counts: posterior means where profiles are labelled,
EM where they are hidden (``coop_sa.estimation.latent``). From episodes to a spec and its
report: ``coop_sa.estimation.pipeline.estimate_model``."""

from __future__ import annotations

from coop_sa.errors import ParameterError
from coop_sa.estimation.counts import (
    DEFAULT_LEVEL,
    DEFAULT_PRIOR,
    Estimate,
    TransitionCounts,
    estimate_counts,
)
from coop_sa.estimation.latent import estimate_latent


def estimate(counts: TransitionCounts, prior: float = DEFAULT_PRIOR,
             level: float = DEFAULT_LEVEL, support: str = "observed",
             latent: dict[str, list[str]] | None = None, em: dict | None = None) -> Estimate:
    """Posterior means and intervals of every (operator, profile) chain in ``counts``, each
    operator's profile chain from the per-step labels, and rewards from the step rewards.
    Operators in ``latent`` (name -> profile labels) are learnt by EM instead, ignoring any
    labels (``em``: keyword arguments of ``coop_sa.estimation.latent.estimate_latent``)."""
    est, mask = estimate_counts(counts, prior=prior, level=level, support=support)
    for op, labels in (latent or {}).items():
        if op not in est.operators():
            raise ParameterError(f"--latent {op}: no such operator in the logs; operators "
                                 f"are {sorted(est.operators())}")
        estimate_latent(est, counts, op, labels, mask, **(em or {}))
    return est
