"""The UAV surveillance models: the SA-MOMDP (hidden fatigue) and Feng et al.'s SA-MDP.

Observable state x = (cell, photo flags), labelled ``"W1|0000"`` or ``"r2c3|1000"`` (flags for
W1..Wn in order): the same label ``games.uav`` reports as ``abstract_state()``. Actions:
0 = the human controls the next step, 1 = the autonomy does; either flies its policy (the
built-in ones: shortest path to the lowest-numbered unphotographed waypoint, photo when on
one). Hidden state: the human's fatigue (normal, fatigued); b0 = normal.

Feng et al.'s SA-MDP replaces the hidden fatigue by a counter c of human-controlled steps
(capped at n_f): the human counts as fatigued once c >= n_f. Its states are (x, c), labelled
``"W1|0000|c=2"``; it is fully observable and solved by value iteration.
"""

from __future__ import annotations

from collections import deque
from dataclasses import asdict, dataclass, fields
from functools import lru_cache

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.momdp import TabularMOMDP
from games.uav_map import MOVES, UAVMap, load_map
from operators.uav import (
    FATIGUE_LABELS,
    FATIGUED,
    NORMAL,
    PHOTO,
    AutoSkill,
    HumanSkill,
    ShortestPathPolicy,
)

HUMAN, AUTO = 0, 1
ACTION_LABELS = ("human", "auto")


@dataclass(frozen=True)
class UAVParams:
    """Everything that defines one UAV world (the game's keyword parameters)."""

    map: str = "default"
    n_f: float = 5
    p_good_normal: float = 0.9
    p_good_fatigued: float = 0.3
    p_good_auto: float = 0.6
    recovery: float = 0.0
    p_fatigue: float | None = None
    move_cost: float = 60.0
    photo_cost: float = 20.0
    max_steps: int = 500

    def __post_init__(self) -> None:
        self.human_skill()
        self.auto_skill()
        if self.max_steps < 1:
            raise ParameterError(f"max_steps must be >= 1, got {self.max_steps}")
        if self.move_cost < 0 or self.photo_cost < 0:
            raise ParameterError("move_cost and photo_cost must be >= 0 (they are petrol)")

    @classmethod
    def from_kwargs(cls, **kwargs) -> UAVParams:
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(kwargs) - known)
        if unknown:
            raise ParameterError(f"unknown UAV parameter(s) {unknown}; known: {sorted(known)}")
        return cls(**{k: (str(v) if k == "map" else v) for k, v in kwargs.items()})

    def human_skill(self) -> HumanSkill:
        return HumanSkill(n_f=self.n_f, p_good_normal=self.p_good_normal,
                          p_good_fatigued=self.p_good_fatigued, recovery=self.recovery,
                          p_fatigue=self.p_fatigue)

    def auto_skill(self) -> AutoSkill:
        return AutoSkill(p_good=self.p_good_auto)

    def load_map(self) -> UAVMap:
        return load_map(self.map)


def params_of(game_params: dict | UAVParams | None) -> UAVParams:
    if isinstance(game_params, UAVParams):
        return game_params
    return UAVParams.from_kwargs(**(game_params or {}))


@lru_cache(maxsize=65536)
def state_label(the_map: UAVMap, cell: tuple[int, int], mask: int) -> str:
    flags = "".join("1" if mask >> i & 1 else "0" for i in range(the_map.n_waypoints))
    return f"{the_map.cell_name(cell)}|{flags}"


def _flags(mask: int, n: int) -> tuple[int, ...]:
    return tuple(mask >> i & 1 for i in range(n))


class _Dynamics:
    """One step of the UAV world from (cell, mask, fatigue) under an operator choice."""

    def __init__(self, params: UAVParams, policies: tuple[ShortestPathPolicy, ...]):
        self.p = params
        self.map = params.load_map()
        self.human = params.human_skill()
        self.auto = params.auto_skill()
        self.policies = policies

    def outcomes(self, cell, mask, a: int, q_human: float):
        """[(next cell, next mask, prob, reward)] for the environment part of the step."""
        n = self.map.n_waypoints
        act = self.policies[a].plan(cell, _flags(mask, n))
        if act is None:
            raise ParameterError("no action in a finished state")
        if act == PHOTO:
            w = self.map.waypoint_at(cell)
            q = q_human if a == HUMAN else self.auto.p_good
            return [(cell, mask | (1 << w), q, -self.p.photo_cost),
                    (cell, mask, 1.0 - q, -self.p.photo_cost)]
        dr, dc = MOVES[act][1], MOVES[act][2]
        return [((cell[0] + dr, cell[1] + dc), mask, 1.0, -self.p.move_cost)]

    def fatigue_next(self, h: int, a: int) -> list[tuple[int, float]]:
        if a == HUMAN:
            if h == NORMAL:
                f = self.human.fatigue_rate
                return [(NORMAL, 1.0 - f), (FATIGUED, f)]
            return [(FATIGUED, 1.0)]
        if h == FATIGUED:
            r = self.human.recovery
            return [(NORMAL, r), (FATIGUED, 1.0 - r)]
        return [(NORMAL, 1.0)]


def _default_policies(the_map: UAVMap) -> tuple[ShortestPathPolicy, ShortestPathPolicy]:
    return ShortestPathPolicy(the_map), ShortestPathPolicy(the_map)


def _enumerate(the_map: UAVMap, reachable: bool, succ) -> list[tuple[tuple[int, int], int]]:
    """Observable states (cell, mask): all of them, or those reachable from the start."""
    n = the_map.n_waypoints
    if not reachable:
        return [(cell, mask) for cell in the_map.cells() for mask in range(2 ** n)]
    start = (the_map.start, 0)
    seen = {start}
    queue = deque([start])
    while queue:
        s = queue.popleft()
        if s[1] == 2 ** n - 1:
            continue
        for nxt in succ(s):
            if nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    return sorted(seen)


def build_momdp(params: UAVParams | dict | None = None, *, reachable: bool = False,
                policies: tuple[ShortestPathPolicy, ShortestPathPolicy] | None = None
                ) -> TabularMOMDP:
    """The UAV SA-MOMDP: X = cells x 2^n flags (or only the reachable ones), H = fatigue."""
    params = params_of(params)
    the_map = params.load_map()
    dyn = _Dynamics(params, policies or _default_policies(the_map))
    n = the_map.n_waypoints
    full = 2 ** n - 1

    def succ(s):
        cell, mask = s
        return {(c2, m2) for a in (HUMAN, AUTO) for q in (0.5,)
                for c2, m2, _, _ in dyn.outcomes(cell, mask, a, q)}

    states = _enumerate(the_map, reachable, succ)
    index = {s: i for i, s in enumerate(states)}
    labels = tuple(state_label(the_map, c, m) for c, m in states)
    ptr, nx, nh, pr, rw = [0], [], [], [], []
    for a in (HUMAN, AUTO):
        for cell, mask in states:
            for h in (NORMAL, FATIGUED):
                if mask != full:
                    q_h = dyn.human.p_good(h)
                    merged: dict[tuple[int, int], list[float]] = {}
                    for c2, m2, p_env, r in dyn.outcomes(cell, mask, a, q_h):
                        for h2, p_h in dyn.fatigue_next(h, a):
                            p = p_env * p_h
                            if p > 0:
                                key = (index[(c2, m2)], h2)
                                merged.setdefault(key, [0.0, r])[0] += p
                    for (x2, h2), (p, r) in sorted(merged.items()):
                        nx.append(x2)
                        nh.append(h2)
                        pr.append(p)
                        rw.append(r)
                ptr.append(len(nx))
    return TabularMOMDP(
        obs_labels=labels, hidden_labels=FATIGUE_LABELS, action_labels=ACTION_LABELS,
        x0=index[(the_map.start, 0)], b0=np.array([1.0, 0.0]), ptr=np.array(ptr),
        next_x=np.array(nx, dtype=np.int64), next_h=np.array(nh, dtype=np.int64),
        prob=np.array(pr), reward=np.array(rw),
        terminal=np.array([m == full for _, m in states]), discount=1.0, horizon=None,
        name=f"uav-momdp[{the_map.name},n_f={params.n_f}]")


def counter_label(label: str, c: int) -> str:
    return f"{label}|c={c}"


def build_counter_mdp(params: UAVParams | dict | None = None, *, reachable: bool = False,
                      policies: tuple[ShortestPathPolicy, ShortestPathPolicy] | None = None
                      ) -> TabularMOMDP:
    """Feng et al.'s SA-MDP: states (x, c), c = human-controlled steps capped at n_f; the
    human is normal while c < n_f and fatigued from then on (no recovery)."""
    params = params_of(params)
    if float(params.n_f) != int(params.n_f) or params.n_f < 1:
        raise ParameterError(f"the counter MDP needs an integer n_f >= 1, got {params.n_f}")
    n_f = int(params.n_f)
    the_map = params.load_map()
    dyn = _Dynamics(params, policies or _default_policies(the_map))
    full = 2 ** the_map.n_waypoints - 1

    def succ(s):
        cell, mask = s
        return {(c2, m2) for a in (HUMAN, AUTO)
                for c2, m2, _, _ in dyn.outcomes(cell, mask, a, 0.5)}

    base = _enumerate(the_map, reachable, succ)
    states = [(cell, mask, c) for cell, mask in base for c in range(n_f + 1)]
    index = {s: i for i, s in enumerate(states)}
    ptr, nx, pr, rw = [0], [], [], []
    for a in (HUMAN, AUTO):
        for cell, mask, c in states:
            if mask != full:
                q_h = dyn.human.p_good(NORMAL if c < n_f else FATIGUED)
                c2 = min(c + 1, n_f) if a == HUMAN else c
                for cell2, m2, p, r in dyn.outcomes(cell, mask, a, q_h):
                    if p > 0:
                        nx.append(index[(cell2, m2, c2)])
                        pr.append(p)
                        rw.append(r)
            ptr.append(len(nx))
    return TabularMOMDP(
        obs_labels=tuple(counter_label(state_label(the_map, cl, m), c) for cl, m, c in states),
        hidden_labels=("-",), action_labels=ACTION_LABELS, x0=index[(the_map.start, 0, 0)],
        b0=np.ones(1), ptr=np.array(ptr), next_x=np.array(nx, dtype=np.int64),
        next_h=np.zeros(len(nx), dtype=np.int64), prob=np.array(pr), reward=np.array(rw),
        terminal=np.array([m == full for _, m, _ in states]), discount=1.0, horizon=None,
        name=f"uav-mdp[{the_map.name},n_f={n_f}]")


@lru_cache(maxsize=64)
def cached_momdp(params: UAVParams, reachable: bool = False) -> TabularMOMDP:
    """``build_momdp`` once per parameter set in a process (tournament workers reuse it)."""
    return build_momdp(params, reachable=reachable)


@lru_cache(maxsize=64)
def cached_counter_mdp(params: UAVParams, reachable: bool = False) -> TabularMOMDP:
    return build_counter_mdp(params, reachable=reachable)


def describe(params: UAVParams) -> dict:
    return asdict(params)
