"""The two kinds of player a game needs: operator policies and arbiters.

Both are small objects behind one interface, so that a user's own operator or arbiter can
replace any built-in one (see ``coop_sa.play.registry``). Every random draw comes from the
``numpy.random.Generator`` handed over at ``reset``.
"""

from __future__ import annotations

import functools
import re
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np

_AGENT_SUFFIX = re.compile(r"_\d+$")


@functools.lru_cache(maxsize=4096)
def operator_of(agent: str) -> str:
    """The operator name of an agent: ``human_0`` -> ``human``."""
    return _AGENT_SUFFIX.sub("", agent)


@dataclass(frozen=True)
class GameFacts:
    """What every arbiter may know of the game it plays, before an episode (``Arbiter.setup``):
    nothing of the world's hidden state."""

    operators: tuple[str, ...]       # the operator agents; the arbiter's action i is operators[i]
    observation_space: Any = None    # the arbiter's PettingZoo observation space
    system: Any = None               # the SASystem the game simulates, if it offers one


class OperatorPolicy(ABC):
    """An operator: given the observation its game gives it, return an action.

    ``profile`` is the operator's true (possibly hidden) profile name, recorded in logs. A
    person-operator, who plays in the game's window, also has ``attach_window(env)``: it is
    handed the game after each reset (``coop_sa.play.episode.run_episode`` does so).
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

    ``act`` gets ``state``, the game's abstract observable state (the label its
    ``abstract_state()`` gives, such as ``"t1"`` or ``"b5p6"``), and the action ``mask``; an
    arbiter class that sets ``reads_observation = True`` also gets the game's own PettingZoo
    observation of the arbiter (``act(state, mask, observation=obs)``: what a learned policy
    reads). ``n_operators`` is the number of choices. After the chosen operator acts,
    ``observe`` gets the choice and the next abstract state. Before each episode ``setup``
    gets the game's ``GameFacts``. An arbiter that reads the world itself (an oracle reading
    the true profiles) also has ``attach_privileged(env)``, which is handed the game after
    each reset. A model-based arbiter may count ``model_mismatches`` (observations its model
    gives probability 0), which ``run_episode`` copies into the episode's info.
    """

    name: str = "arbiter"
    reads_observation: bool = False

    def setup(self, game: GameFacts) -> None:  # noqa: B027 - optional hook
        """Before an episode (before ``reset``): what the game tells every arbiter."""

    def reset(self, rng: np.random.Generator, n_operators: int) -> None:  # noqa: B027
        self.rng = rng
        self.n_operators = n_operators

    @abstractmethod
    def act(self, state: Any, mask: np.ndarray | None = None) -> int:
        """Index of the operator to put in control."""

    def observe(self, action: int, state: Any) -> None:  # noqa: B027 - optional hook
        """What happened after ``action``: the new abstract observable state."""

    @property
    def belief(self) -> dict[str, float] | None:
        """The arbiter's belief over hidden profiles, if it keeps one (recorded in logs, shown
        in the window and in films). It may change only at ``reset`` and ``observe``."""
        return None
