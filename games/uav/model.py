"""The UAV surveillance models, composed through ``SASystem`` (Defs 4-8): the SA-MOMDP with the
human's hidden fatigue, and Feng et al.'s SA-MDP with a counter of human steps.

Environment state s = (cell, photo flags), labelled ``"W1|0000"`` or ``"r2c3|1000"`` (flags
for W1..Wn in order): the same label ``games.uav.env`` reports as ``abstract_state()``. Operators
``human`` and ``auto`` (action 0 = the human controls the next step, 1 = the autonomy); each
flies its policy (the built-in ones: shortest path to the lowest-numbered unphotographed
waypoint, photo when on one), so each profile's performance MC T_j(s, s') is that policy with
the profile's good-photo probability. The human has two hidden profiles, ``normal`` and
``fatigued``: its active profile transition is the fatigue hazard of one human-controlled step,
its dormant one the recovery of one autonomy step; b0 = normal. The autonomy has one profile
(``nominal``). Rewards are transition rewards: minus the petrol of a move or a photo attempt.
The hidden labels are therefore ``human=normal`` / ``human=fatigued``.

Feng et al.'s SA-MDP replaces the hidden fatigue by a visible counter c of human-controlled
steps (capped at n_f): the human's profiles are ``c=0..c=n_f``, normal below n_f and
fatigued at n_f, and each human step moves c up by one. Its states are (s, c), labelled
``"W1|0000|c=2"``; it is fully observable and solved by value iteration.
"""

from __future__ import annotations

import dataclasses
from collections import deque
from dataclasses import asdict, dataclass, fields
from functools import lru_cache

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.play.models import parse_params
from games.uav.grid import MOVES, UAVMap, load_map
from games.uav.world import (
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
AUTO_PROFILE = "nominal"          # the autonomy's one profile
HIDDEN_LABELS = tuple(f"{ACTION_LABELS[HUMAN]}={p}" for p in FATIGUE_LABELS)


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


Policies = tuple[ShortestPathPolicy, ShortestPathPolicy]


class _World:
    """The environment states of one map and the operators' performance MCs over them."""

    def __init__(self, params: UAVParams, reachable: bool, policies: Policies | None):
        self.p = params
        self.map = params.load_map()
        self.policies = policies or (ShortestPathPolicy(self.map), ShortestPathPolicy(self.map))
        self.n = self.map.n_waypoints
        self.full = 2 ** self.n - 1
        self.states = self._enumerate(reachable)
        self.index = {s: i for i, s in enumerate(self.states)}

    def outcomes(self, cell, mask: int, a: int, q_good: float):
        """[(next cell, next mask, prob)] of operator a's step with good-photo prob q_good."""
        act = self.policies[a].plan(cell, tuple(mask >> i & 1 for i in range(self.n)))
        if act == PHOTO:
            w = self.map.waypoint_at(cell)
            return [(cell, mask | (1 << w), q_good), (cell, mask, 1.0 - q_good)]
        return [((cell[0] + MOVES[act][1], cell[1] + MOVES[act][2]), mask, 1.0)]

    def _enumerate(self, reachable: bool) -> list[tuple[tuple[int, int], int]]:
        """(cell, mask) for every free cell and mask, or those reachable from the start."""
        if not reachable:
            return [(cell, mask) for cell in self.map.cells() for mask in range(2 ** self.n)]
        start = (self.map.start, 0)
        seen, queue = {start}, deque([start])
        while queue:
            cell, mask = queue.popleft()
            if mask == self.full:
                continue
            for a in (HUMAN, AUTO):
                for c2, m2, _ in self.outcomes(cell, mask, a, 0.5):
                    if (c2, m2) not in seen:
                        seen.add((c2, m2))
                        queue.append((c2, m2))
        return sorted(seen)

    def performance(self, a: int, q_good: float) -> np.ndarray:
        """T(s, s') of operator a flying its policy with good-photo probability q_good."""
        t = np.zeros((len(self.states), len(self.states)))
        for i, (cell, mask) in enumerate(self.states):
            if mask != self.full:
                for c2, m2, p in self.outcomes(cell, mask, a, q_good):
                    t[i, self.index[(c2, m2)]] += p
        return t

    def system(self, human: OperatorModel, name: str) -> SASystem:
        """The SA system of this world with the given human model and the one-profile
        autonomy; a step that stays in its cell is a photo attempt, any other a move."""
        cells = [c for c, _ in self.states]
        same_cell = np.array([[c == d for d in cells] for c in cells])
        auto = OperatorModel(name=ACTION_LABELS[AUTO], profiles=(AUTO_PROFILE,),
                             performance=self.performance(AUTO, self.p.p_good_auto)[None],
                             initial=np.ones(1))
        return SASystem(
            env_states=tuple(state_label(self.map, c, m) for c, m in self.states),
            initial_env=self.index[(self.map.start, 0)], operators=[human, auto],
            terminal=np.array([m == self.full for _, m in self.states]),
            transition_reward=np.where(same_cell, -self.p.photo_cost, -self.p.move_cost),
            name=name, meta={"uav_params": asdict(self.p)})


def build_system(params: UAVParams | dict | None = None, *, reachable: bool = False,
                 policies: Policies | None = None) -> SASystem:
    """The UAV SA system with the human's fatigue as its hidden profile (Eqs 1-5)."""
    params = params_of(params)
    world = _World(params, reachable, policies)
    skill = params.human_skill()
    f, r = skill.fatigue_rate, skill.recovery
    n_env = len(world.states)
    human = OperatorModel(
        name=ACTION_LABELS[HUMAN], profiles=FATIGUE_LABELS, hidden=True,
        performance=np.stack([world.performance(HUMAN, skill.p_good(j))
                              for j in (NORMAL, FATIGUED)]),
        initial=np.array([1.0, 0.0]),
        active_profile=np.broadcast_to(np.array([[1.0 - f, f], [0.0, 1.0]]),
                                       (n_env, 2, 2)).copy(),
        dormant=np.array([[1.0, 0.0], [r, 1.0 - r]]))
    return world.system(human, f"uav-momdp[{world.map.name},n_f={params.n_f}]")


def build_momdp(params: UAVParams | dict | None = None, *, reachable: bool = False,
                policies: Policies | None = None) -> TabularMOMDP:
    """The UAV SA-MOMDP: X = cells x 2^n flags (or only the reachable ones), hidden
    ``human=normal`` / ``human=fatigued``."""
    return build_system(params, reachable=reachable, policies=policies).to_momdp()


def counter_label(label: str, c: int) -> str:
    return f"{label}|c={c}"


def build_counter_system(params: UAVParams | dict | None = None, *, reachable: bool = False,
                         policies: Policies | None = None) -> SASystem:
    """Feng et al.'s SA system: the human's visible profile is the counter c = 0..n_f."""
    params = params_of(params)
    if float(params.n_f) != int(params.n_f) or params.n_f < 1:
        raise ParameterError(f"the counter MDP needs an integer n_f >= 1, got {params.n_f}")
    n_f = int(params.n_f)
    world = _World(params, reachable, policies)
    skill = params.human_skill()
    tables = {j: world.performance(HUMAN, skill.p_good(j)) for j in (NORMAL, FATIGUED)}
    step = np.zeros((n_f + 1, n_f + 1))
    step[np.arange(n_f + 1), np.minimum(np.arange(n_f + 1) + 1, n_f)] = 1.0
    initial = np.zeros(n_f + 1)
    initial[0] = 1.0
    human = OperatorModel(
        name=ACTION_LABELS[HUMAN], profiles=tuple(f"c={c}" for c in range(n_f + 1)),
        performance=np.stack([tables[NORMAL if c < n_f else FATIGUED]
                              for c in range(n_f + 1)]),
        initial=initial,
        active_profile=np.broadcast_to(step, (len(world.states), n_f + 1, n_f + 1)).copy())
    return world.system(human, f"uav-mdp[{world.map.name},n_f={n_f}]")


def build_counter_mdp(params: UAVParams | dict | None = None, *, reachable: bool = False,
                      policies: Policies | None = None) -> TabularMOMDP:
    """Feng et al.'s SA-MDP over (x, c), c = human-controlled steps capped at n_f, with the
    labels ``"W1|0000|c=2"``; the human is normal while c < n_f, fatigued from then on."""
    system = build_counter_system(params, reachable=reachable, policies=policies)
    mdp = system.to_mdp()
    human = system.operators[HUMAN]
    labels = tuple(counter_label(s, c) for s in system.env_states
                   for c in range(human.n_profiles))
    return dataclasses.replace(mdp, obs_labels=labels, _obs_index={})


@lru_cache(maxsize=64)
def cached_system(params: UAVParams, reachable: bool = False) -> SASystem:
    """``build_system`` once per parameter set in a process (tournament workers reuse it)."""
    return build_system(params, reachable=reachable)


@lru_cache(maxsize=64)
def cached_momdp(params: UAVParams, reachable: bool = False) -> TabularMOMDP:
    """The composed SA-MOMDP of ``cached_system``, once per parameter set and process."""
    return cached_system(params, reachable).to_momdp()


@lru_cache(maxsize=64)
def cached_counter_mdp(params: UAVParams, reachable: bool = False) -> TabularMOMDP:
    return build_counter_mdp(params, reachable=reachable)


def from_cli(k: int | None = None, params: list[str] | None = None) -> SASystem:
    """The model ``uav`` of ``coop-sa solve/spec/policy/analyze``: ``--param NAME=VALUE``
    overrides of ``UAVParams`` (``map`` keeps its text), over the observable states the game
    can reach, labelled as its ``abstract_state()``."""
    if k is not None:
        raise ParameterError("--k applies to model 'simple' only")
    return build_system(UAVParams.from_kwargs(**parse_params(params, ("map",))), reachable=True)
