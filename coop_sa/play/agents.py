"""The two kinds of player a game needs: operator policies and arbiters.

Both are small objects behind one interface, so that a user's own operator or arbiter can
replace any built-in one (see ``coop_sa.play.registry``). Every random draw comes from the
``numpy.random.Generator`` handed over at ``reset``.
"""

from __future__ import annotations

import functools
import re
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

_AGENT_SUFFIX = re.compile(r"_\d+$")


@functools.lru_cache(maxsize=4096)
def operator_of(agent: str) -> str:
    """The operator name of an agent: ``human_0`` -> ``human``."""
    return _AGENT_SUFFIX.sub("", agent)


class OperatorPolicy(ABC):
    """An operator: given the observation its game gives it, return an action.

    ``profile`` is the operator's true (possibly hidden) profile name, recorded in logs.
    """

    name: str = "operator"
    profile: str | None = None

    def reset(self, rng: np.random.Generator) -> None:  # noqa: B027 - optional hook
        """Start of an episode; keep ``rng`` for every draw."""
        self.rng = rng

    @abstractmethod
    def act(self, observation: Any) -> Any:
        """The operator's action for this observation."""


class Arbiter(ABC):
    """Decides, each round, which operator controls the next step.

    ``observation`` is the game's abstract observable state (a label such as ``"t1"`` or
    ``(birds, pigs)``); ``n_operators`` the number of choices. After the chosen operator
    acts, ``observe`` gets the action and the next abstract state. A model-based arbiter may
    also count ``model_mismatches`` (observations its model gives probability 0), which
    ``run_episode`` copies into the episode's info.
    """

    name: str = "arbiter"

    def reset(self, rng: np.random.Generator, n_operators: int) -> None:  # noqa: B027
        self.rng = rng
        self.n_operators = n_operators

    @abstractmethod
    def act(self, observation: Any, mask: np.ndarray | None = None) -> int:
        """Index of the operator to put in control."""

    def observe(self, action: int, observation: Any) -> None:  # noqa: B027 - optional hook
        """What happened after ``action``: the new abstract observable state."""

    @property
    def belief(self) -> dict[str, float] | None:
        """The arbiter's belief over hidden profiles, if it keeps one (recorded in logs)."""
        return None
