"""The UAV world's vocabulary and skills: actions, fatigue, photo success, the shortest route.

A policy decides *what* to do (move N/E/S/W or attempt a photo); a skill says *how well* it
turns out (good-photo probability, and the human's hidden fatigue). The skill is part of the
simulated world (``games.uav.env`` draws every outcome from the episode seed, indexed by attempt
and by human step), so arbiters that make the same choices see the same outcomes and a
privileged oracle can be shown the true fatigue. The shortest-path route is the one the UAV
model assumes both operators fly (``games.uav.model``); the players that fly it are in
``operators.uav``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.play.agents import OperatorPolicy
from games.uav.grid import MOVES, UAVMap, load_map

PHOTO = len(MOVES)                     # operator action 4; 0..3 are the moves N, E, S, W
ACTION_NAMES = tuple(m[0] for m in MOVES) + ("photo",)
NORMAL, FATIGUED = 0, 1
FATIGUE_LABELS = ("normal", "fatigued")


MAX_N_F = 1000   # Feng et al.'s MDP counts human steps up to n_f: (n_f + 1)^2 tables


def fatigue_probability(n_f: float) -> float:
    """p = 1 - 0.5^(1/n_f): after n_f human steps the human is fatigued with probability 0.5.
    ``n_f`` must be a number in (0, MAX_N_F] (not a bool, not NaN or infinite)."""
    if isinstance(n_f, bool) or not isinstance(n_f, int | float) or not 0 < n_f <= MAX_N_F:
        raise ParameterError(f"n_f must be a number in (0, {MAX_N_F}], got {n_f!r}")
    return 1.0 - 0.5 ** (1.0 / n_f)


def _probability(name: str, value: float) -> float:
    if not 0.0 <= value <= 1.0:
        raise ParameterError(f"{name} must be a probability in [0, 1], got {value}")
    return float(value)


@dataclass(frozen=True)
class HumanSkill:
    """The human: normal or fatigued (hidden). Each human-controlled step a normal human
    becomes fatigued with probability ``p_fatigue`` (default 1 - 0.5^(1/n_f)); each step the
    autonomy controls, a fatigued human recovers with probability ``recovery`` (default 0).
    A photo attempt is good with ``p_good_normal`` / ``p_good_fatigued`` (the profile before
    the step's fatigue transition)."""

    n_f: float = 5
    p_good_normal: float = 0.9
    p_good_fatigued: float = 0.3
    recovery: float = 0.0
    p_fatigue: float | None = None

    def __post_init__(self) -> None:
        fatigue_probability(self.n_f)
        _probability("p_good_normal", self.p_good_normal)
        _probability("p_good_fatigued", self.p_good_fatigued)
        _probability("recovery", self.recovery)
        if self.p_fatigue is not None:
            _probability("p_fatigue", self.p_fatigue)

    @property
    def fatigue_rate(self) -> float:
        return fatigue_probability(self.n_f) if self.p_fatigue is None else self.p_fatigue

    def p_good(self, fatigue: int) -> float:
        return self.p_good_fatigued if fatigue == FATIGUED else self.p_good_normal


@dataclass(frozen=True)
class AutoSkill:
    """The autonomy: one profile, good photo with probability ``p_good``."""

    p_good: float = 0.6

    def __post_init__(self) -> None:
        _probability("p_good", self.p_good)


class ShortestPathPolicy(OperatorPolicy):
    """Photograph an unphotographed waypoint when on one; otherwise fly a shortest path to the
    lowest-numbered unphotographed waypoint (ties between moves go N, E, S, W)."""

    name = "uav-shortest-path"

    def __init__(self, map: str | UAVMap = "default", game_params: dict | None = None):
        if game_params and "map" in game_params and map == "default":
            map = game_params["map"]
        self.map = load_map(map)
        self._plans: dict = {}

    @cached_property
    def _distances(self) -> list[dict[tuple[int, int], int]]:
        return [self.map.distances_to(w) for w in self.map.waypoints]

    def plan(self, cell: tuple[int, int], flags: tuple[int, ...]) -> int | None:
        """The action at ``cell`` with photo ``flags`` (None when every photo is taken)."""
        key = (cell, flags)
        if key not in self._plans:
            self._plans[key] = self._plan(cell, flags)
        return self._plans[key]

    def _plan(self, cell: tuple[int, int], flags: tuple[int, ...]) -> int | None:
        here = self.map.waypoint_at(cell)
        if here is not None and not flags[here]:
            return PHOTO
        todo = [i for i, f in enumerate(flags) if not f]
        if not todo:
            return None
        dist = self._distances[todo[0]]
        best = min((dist[nxt], m) for m, nxt in self.map.neighbours(cell) if nxt in dist)
        return best[1]

    def act(self, observation) -> int:
        obs = observation["observation"] if isinstance(observation, dict) else observation
        row = obs.tolist() if isinstance(obs, np.ndarray) else list(obs)
        n = self.map.n_waypoints
        action = self.plan((row[0], row[1]), tuple(row[2:2 + n]))
        return PHOTO if action is None else action
