"""Arbiters that need no model: always one operator, random, alternate.

The model-based arbiters are ``planners.belief_arbiter.BeliefArbiter`` built by the factories
of ``planners.model_arbiters`` (and of each game); all share ``coop_sa.play.agents.Arbiter``.
"""

from __future__ import annotations

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.play.agents import Arbiter


def _allowed(mask: np.ndarray | None, n: int) -> np.ndarray:
    return np.flatnonzero(mask) if mask is not None else np.arange(n)


class AlwaysArbiter(Arbiter):
    """Always puts operator ``index`` in control (or the first allowed one if masked out)."""

    def __init__(self, index: int = 0):
        if isinstance(index, bool) or not isinstance(index, int) or index < 0:
            raise ParameterError(f"operator index must be an integer >= 0, got {index!r}")
        self.index = index
        self.name = f"always-{index}"

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        if self.index >= n_operators:
            raise ParameterError(f"{self.name}: the game has only {n_operators} operators")

    def act(self, state, mask=None) -> int:
        allowed = _allowed(mask, self.n_operators)
        return self.index if self.index in allowed else int(allowed[0])


class RandomArbiter(Arbiter):
    """Picks an allowed operator uniformly at random."""

    name = "random"

    def act(self, state, mask=None) -> int:
        allowed = _allowed(mask, self.n_operators)
        return int(self.rng.choice(allowed))


class AlternateArbiter(Arbiter):
    """Takes the operators in turn, starting with operator 0."""

    name = "alternate"

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        self.turn = 0

    def act(self, state, mask=None) -> int:
        allowed = _allowed(mask, self.n_operators)
        choice = self.turn % self.n_operators
        self.turn += 1
        return choice if choice in allowed else int(allowed[0])


def always_first() -> AlwaysArbiter:
    """Always the first operator (the known player in Angry Birds)."""
    return AlwaysArbiter(0)


def always_second() -> AlwaysArbiter:
    """Always the second operator (the unknown player in Angry Birds)."""
    return AlwaysArbiter(1)
