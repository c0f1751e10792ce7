"""Who plays an episode: one operator per agent, drawn from that agent's pool of players.

``coop-sa play --unknown random,greedy``, the evaluation of ``coop-sa train-arbiter`` and the
arbiter's Gymnasium env (``coop_sa.play.arbiter_env``) give an agent a pool of named players
of which each episode draws one, uniformly (a hidden identity). ``draw_players`` is that
draw, written once: it also makes the episode's reset options, ``players`` (agent -> the name
drawn) and the true identity of an ``unknown_0`` (``identity_options``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

# The salt of the player draws of a run whose episodes have seeds SEED, SEED+1, ...: the
# draws come from SeedSequence([SEED, PLAYER_SALT]), a stream of their own, so drawing the
# players never shifts any episode's own randomness (each episode seed seeds the game and
# the agents), and the same first seed draws the same players in every command. Any fixed
# number would do; this one (the 1000th prime) is what the recorded runs used.
PLAYER_SALT = 7919


def identity_options(operators: Mapping[str, Any], players: Mapping[str, str]) -> dict[str, Any]:
    """The reset option telling a game (Angry Birds) the true identity of its ``unknown_0``:
    that policy's ``profile`` if it has one, else the name it was drawn as; none for a game
    without that agent."""
    if "unknown_0" not in players:
        return {}
    return {"unknown_identity": getattr(operators["unknown_0"], "profile", None)
            or players["unknown_0"]}


@dataclass(frozen=True)
class Lineup:
    """One episode's players: the operator of each agent and the name it was drawn as."""

    operators: dict[str, Any]
    players: dict[str, str]

    def options(self, given: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The reset options that tell the game who plays: ``players`` and the true identity
        of ``unknown_0`` (``identity_options``); keys in ``given`` win."""
        out = {"players": dict(self.players), **(given or {})}
        for key, value in identity_options(self.operators, self.players).items():
            out.setdefault(key, value)
        return out


def player_rng(seed: int) -> np.random.Generator:
    """The generator of the player draws of a run whose first episode seed is ``seed``."""
    return np.random.default_rng(np.random.SeedSequence([seed, PLAYER_SALT]))


def draw_players(pools: Mapping[str, Sequence[Any]], names: Mapping[str, Sequence[str]],
                 rng: np.random.Generator) -> Lineup:
    """One episode's players: for each agent (in ``pools`` order) one of its pool, uniformly
    from ``rng`` (an agent with one player draws nothing); ``names[agent][k]`` names
    ``pools[agent][k]``."""
    operators, players = {}, {}
    for agent, pool in pools.items():
        k = int(rng.integers(len(pool))) if len(pool) > 1 else 0
        operators[agent] = pool[k]
        players[agent] = names[agent][k]
    return Lineup(operators, players)
