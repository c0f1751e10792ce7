"""Estimate an SA system from recorded episodes: counts where profiles are labelled, EM where
they are hidden (``coop_sa.estimation.latent``)."""

from __future__ import annotations

from collections.abc import Sequence

from coop_sa.errors import ParameterError
from coop_sa.estimation.counts import (
    DEFAULT_LEVEL,
    DEFAULT_PRIOR,
    Estimate,
    TransitionCounts,
    count_transitions,
    estimate_counts,
)
from coop_sa.estimation.latent import estimate_latent
from coop_sa.recording.reader import EpisodeLog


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


def estimate_episodes(episodes: Sequence[EpisodeLog], prior: float = DEFAULT_PRIOR,
                      level: float = DEFAULT_LEVEL, support: str = "observed",
                      include_incomplete: bool = False) -> Estimate:
    """``estimate(count_transitions(episodes))`` in one call."""
    return estimate(count_transitions(episodes, include_incomplete), prior=prior, level=level,
                    support=support)
