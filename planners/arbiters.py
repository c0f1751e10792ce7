"""Model-based arbiters for the UAV game: MOMDP-POMCP, MDP value iteration, exact, oracle.

Each is a ``coop_sa.agents.Arbiter`` built from the game's parameters (``game_params``, what a
tournament passes) so that it plans on the same world the game simulates; models and value
iteration are built once per parameter set and process (``games.uav_model``'s caches).
Observations are the game's abstract-state labels, i.e. the MOMDP's observable-state labels.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from coop_sa.agents import Arbiter
from coop_sa.arbiters import AlwaysArbiter, RandomArbiter
from coop_sa.belief import update_belief
from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.momdp import TabularMOMDP
from games.uav import raw_env
from games.uav_model import (
    HUMAN,
    UAVParams,
    cached_counter_mdp,
    cached_momdp,
    counter_label,
    params_of,
)
from operators.uav import PHOTO
from planners.pomcp import POMCP
from planners.rollout import TableRollout, oracle_rollout
from planners.value_iteration import VIResult, value_iteration


class OracleOutOfSync(CoopSAError):
    """The oracle's copy of the world disagrees with what the game showed."""


def _check_choices(n_operators: int, name: str) -> None:
    if n_operators != 2:
        raise ParameterError(f"{name}: the UAV models have 2 operators (human, auto), the game "
                             f"has {n_operators}")


def _seed(rng: np.random.Generator) -> int:
    return int(rng.integers(2 ** 63 - 1))


@lru_cache(maxsize=64)
def solved_counter_mdp(params: UAVParams) -> tuple[TabularMOMDP, VIResult]:
    model = cached_counter_mdp(params)
    return model, value_iteration(model)


@lru_cache(maxsize=64)
def solved_oracle_mdp(params: UAVParams) -> tuple[TabularMOMDP, VIResult]:
    model = cached_momdp(params).with_initial_hidden(0).fully_observable()
    return model, value_iteration(model)


class MDPVIArbiter(Arbiter):
    """Feng et al.'s policy: value iteration on the counter SA-MDP; the arbiter counts its own
    human choices c and acts on (x, min(c, n_f))."""

    name = "uav-mdp-vi"

    def __init__(self, game_params: dict | UAVParams | None = None, **params: Any):
        self.params = params_of({**dict(game_params or {}), **params}
                                if not isinstance(game_params, UAVParams) else game_params)
        self.model, self.solution = solved_counter_mdp(self.params)
        self.n_f = int(self.params.n_f)

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        _check_choices(n_operators, self.name)
        self.count = 0

    def act(self, observation, mask=None) -> int:
        x = self.model.obs_index(counter_label(str(observation), min(self.count, self.n_f)))
        return int(self.solution.policy[x])

    def observe(self, action, observation):
        if action == HUMAN:
            self.count += 1


class OracleArbiter(Arbiter):
    """An upper bound: the optimal policy of the MDP over (x, fatigue) that sees the true
    fatigue. It reads the truth from the game if ``attach(env)`` was called; otherwise from a
    shadow copy of the world seeded like the game (its generator's seed is the episode seed,
    as ``run_episode`` derives it), stepped with the operator action read off each observed
    transition and checked against every observation (``OracleOutOfSync`` if they differ)."""

    name = "uav-oracle"

    def __init__(self, game_params: dict | UAVParams | None = None, **params: Any):
        self.game_params = ({**dict(game_params or {}), **params}
                            if not isinstance(game_params, UAVParams) else vars(game_params))
        self.params = params_of(self.game_params)
        self.model, self.solution = solved_oracle_mdp(self.params)
        self._attached = None
        self._shadow = None

    def attach(self, env) -> None:
        """Read the true fatigue straight from this game (its unwrapped env)."""
        self._attached = env.unwrapped

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        _check_choices(n_operators, self.name)
        if self._attached is None:
            if self._shadow is None:
                self._shadow = raw_env(**{k: v for k, v in vars(self.params).items()})
            seed = rng.bit_generator.seed_seq.entropy
            self._shadow.reset(seed=int(seed))
        self._choice = None

    def _world(self):
        return self._attached if self._attached is not None else self._shadow

    def act(self, observation, mask=None) -> int:
        world = self._world()
        if world.abstract_state() != str(observation):
            raise OracleOutOfSync(f"oracle: its world is at {world.abstract_state()!r}, the game "
                                  f"at {observation!r}")
        x = self.model.obs_index(f"{observation}|{world.hidden_label()}")
        self._choice = int(self.solution.policy[x])
        return self._choice

    def observe(self, action, observation):
        if self._attached is not None:
            return
        w = self._shadow
        before = w.cell
        label = str(observation)
        cell_name = label.split("|", 1)[0]
        target = None
        for move, nxt in w.map.neighbours(before):
            if w.map.cell_name(nxt) == cell_name:
                target = move
        act = PHOTO if w.map.cell_name(before) == cell_name else target
        if act is None:
            raise OracleOutOfSync(f"oracle: no single step leads from {w.abstract_state()!r} "
                                  f"to {label!r}")
        w._apply(int(action), act)
        if w.abstract_state() != label:
            raise OracleOutOfSync(f"oracle: its world reached {w.abstract_state()!r}, the game "
                                  f"showed {label!r} (was the game reset with the episode seed?)")

    @property
    def belief(self) -> dict[str, float] | None:
        world = self._world()
        if world is None:
            return None
        f = world.true_fatigue()
        return {"normal": float(f == 0), "fatigued": float(f == 1)}


class _MOMDPArbiter(Arbiter):
    """Shared bookkeeping of the arbiters that plan on the UAV SA-MOMDP."""

    def __init__(self, game_params: dict | UAVParams | None, params: dict, reachable: bool):
        self.params = params_of({**dict(game_params or {}), **params}
                                if not isinstance(game_params, UAVParams) else game_params)
        self.model = cached_momdp(self.params, reachable)

    def _x(self, observation) -> int:
        return self.model.obs_index(str(observation))


ROLLOUTS = ("random", "auto", "photo-human", "oracle")


def rollout_table(model: TabularMOMDP, rollout: Any) -> Any:
    """A rollout by name: ``random`` (uniform, Silver & Veness's default), ``auto`` (always the
    autonomy), ``photo-human`` (the human for photo attempts, the autonomy for moves) or
    ``oracle`` (the optimal policy of the MDP that sees the simulated fatigue: a full-state
    rollout, see ``planners.rollout``); any other value is passed to POMCP as is."""
    if rollout is None or not isinstance(rollout, str):
        return rollout
    if rollout not in ROLLOUTS:
        raise ParameterError(f"unknown rollout {rollout!r}; choose one of {ROLLOUTS}")
    if rollout == "random":
        return None
    if rollout == "oracle":
        return oracle_rollout(model)
    if rollout == "auto":
        return TableRollout(np.full(model.n_obs, 1 - HUMAN, dtype=np.int64))
    photo = np.zeros(model.n_obs, dtype=bool)
    for x in range(model.n_obs):     # a photo attempt is the step that can stay in place
        if not model.terminal[x]:
            s = model.entries(1 - HUMAN, x, 0)
            photo[x] = bool(np.any(model.next_x[s] == x))
    return TableRollout(np.where(photo, HUMAN, 1 - HUMAN).astype(np.int64))


class POMCPArbiter(_MOMDPArbiter):
    """MOMDP-POMCP: a search from the current (x, belief) at each act; after each step the
    planner keeps the subtree of what happened (tree reuse) and updates the belief exactly."""

    name = "uav-pomcp"

    def __init__(self, game_params: dict | UAVParams | None = None, sims: int | None = 500,
                 seconds: float | None = None, c: float | None = None,
                 depth: int | None = None, rollout: Any = None, particles: int | None = None,
                 reuse: bool = True, **params: Any):
        super().__init__(game_params, params, reachable=False)
        self.options = dict(sims=sims, seconds=seconds, c=c, depth=depth,
                            rollout=rollout_table(self.model, rollout),
                            particles=particles, reuse=reuse)
        self.planner = None

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        _check_choices(n_operators, self.name)
        seed = np.random.default_rng(_seed(rng))
        if self.planner is None:
            self.planner = POMCP(self.model, seed=seed, **self.options)
        else:
            self.planner.rng = seed
            self.planner.reset()
        self.x = self.model.x0

    def act(self, observation, mask=None) -> int:
        x = self._x(observation)
        if x != self.x:
            raise ParameterError(f"{self.name}: the game is at {observation!r}, the planner's "
                                 f"root at {self.model.obs_labels[self.x]!r}")
        return int(self.planner.search())

    def observe(self, action, observation):
        self.x = self._x(observation)
        if not self.model.terminal[self.x]:
            self.planner.update(int(action), self.x)

    @property
    def belief(self) -> dict[str, float] | None:
        if self.planner is None:
            return None
        b = np.asarray(self.planner.belief, dtype=float)
        return {lab: float(p) for lab, p in zip(self.model.hidden_labels, b, strict=True)}


@lru_cache(maxsize=16)
def solved_exact(params: UAVParams, horizon: int, max_nodes: int):
    from planners.exact import solve_exact

    model = cached_momdp(params, True)
    return model, solve_exact(model, horizon=horizon, max_nodes=max_nodes)


class ExactArbiter(_MOMDPArbiter):
    """The exact MOMDP policy (``planners.exact`` belief tree) with a finite ``horizon`` of
    steps; the observable graph has cycles (failed photos), so a horizon is needed, and it
    must exceed the steps an episode takes. It runs on small maps only (see docs/uav.md)."""

    name = "uav-exact"

    def __init__(self, game_params: dict | UAVParams | None = None, horizon: int = 30,
                 max_nodes: int = 2_000_000, **params: Any):
        super().__init__(game_params, params, reachable=True)
        self.horizon = int(horizon)
        self.model, self.solution = solved_exact(self.params, self.horizon, int(max_nodes))

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        _check_choices(n_operators, self.name)
        self.x = self.model.x0
        self.b = self.model.b0.copy()
        self.steps = 0

    def act(self, observation, mask=None) -> int:
        self.x = self._x(observation)
        if self.steps >= self.horizon:
            raise ParameterError(f"{self.name}: the episode outlasted the horizon "
                                 f"{self.horizon}; raise horizon")
        return self.solution.action(self.x, self.b, self.steps)

    def observe(self, action, observation):
        x2 = self._x(observation)
        self.b, _ = update_belief(self.model, self.b, self.x, int(action), x2)
        self.x = x2
        self.steps += 1

    @property
    def belief(self) -> dict[str, float]:
        return {lab: float(p) for lab, p in zip(self.model.hidden_labels, self.b, strict=True)}


def always_human(game_params: dict | None = None) -> Arbiter:
    """Always the human (operator 0)."""
    return AlwaysArbiter(HUMAN)


def always_auto(game_params: dict | None = None) -> Arbiter:
    """Always the autonomy (operator 1)."""
    return AlwaysArbiter(1 - HUMAN)


def random_arbiter(game_params: dict | None = None) -> Arbiter:
    """Human or autonomy uniformly at random."""
    return RandomArbiter()


class BeliefDP:
    """Exact optimal values of the UAV SA-MOMDP over (x, b): a memoised recursion on the belief
    MDP that uses the model's structure instead of a step horizon. A failed photo under the
    autonomy returns to the same (x, b) (solved in closed form: V = max(Q_human,
    A / (1 - P_loop))); every other step either moves x along the acyclic flight graph or is
    a human step, after which P(normal) is strictly lower at the same x; below ``eps`` the
    human counts as fatigued (the fatigued MDP's exact value; error <= eps * the value range).
    Needs recovery = 0 (then an autonomy step leaves the belief unchanged)."""

    def __init__(self, model: TabularMOMDP, fatigued_values: np.ndarray, eps: float = 1e-9,
                 decimals: int = 5):
        self.m = model
        self.V_fat = fatigued_values
        self.eps = eps
        self.decimals = decimals
        self.memo: dict[tuple[int, float], tuple[float, np.ndarray]] = {}

    def _succ(self, x: int, b: np.ndarray, a: int) -> tuple[float, dict[int, np.ndarray]]:
        m, r, succ = self.m, 0.0, {}
        for h in np.flatnonzero(b > 0):
            s = m.entries(a, x, int(h))
            for x2, h2, p, rew in zip(m.next_x[s], m.next_h[s], m.prob[s], m.reward[s],
                                      strict=True):
                w = b[h] * p
                r += w * rew
                succ.setdefault(int(x2), np.zeros(m.n_hidden))[h2] += w
        return r, succ

    def q(self, x: int, normal: float) -> np.ndarray:
        """Q(x, b) of both actions, b = (normal, 1 - normal)."""
        return self._solve(x, normal)[1]

    def value(self, x: int, normal: float) -> float:
        return self._solve(x, normal)[0]

    def _solve(self, x: int, normal: float) -> tuple[float, np.ndarray]:
        m = self.m
        if m.terminal[x]:
            return 0.0, np.zeros(m.n_actions)
        if normal < self.eps:
            v = float(self.V_fat[x])
            return v, np.array([v, v])
        key = (x, round(normal, self.decimals))
        hit = self.memo.get(key)
        if hit is not None:
            return hit
        b = np.array([normal, 1.0 - normal])
        q = np.zeros(2)
        r, succ = self._succ(x, b, HUMAN)
        q[HUMAN] = r + sum(w.sum() * self._solve(x2, float(w[0] / w.sum()))[0]
                           for x2, w in succ.items() if w.sum() > 0)
        r, succ = self._succ(x, b, 1 - HUMAN)
        loop, rest = 0.0, r
        for x2, w in succ.items():
            p = w.sum()
            if p <= 0:
                continue
            if x2 == x and abs(w[0] / p - normal) < 1e-12:
                loop += p
            else:
                rest += p * self._solve(x2, float(w[0] / p))[0]
        v = max(q[HUMAN], rest / (1.0 - loop))
        q[1 - HUMAN] = rest + loop * v
        self.memo[key] = (v, q)
        return v, q

    def action(self, x: int, normal: float) -> int:
        """The optimal choice; ties (within 1e-9) go to the autonomy (no fatigue risk)."""
        q = self.q(x, normal)
        return HUMAN if q[HUMAN] > q[1 - HUMAN] + 1e-9 else 1 - HUMAN


@lru_cache(maxsize=64)
def solved_belief_dp(params: UAVParams) -> BeliefDP:
    if params.recovery != 0:
        raise ParameterError("uav-momdp-dp needs recovery = 0 (with recovery an autonomy step "
                             "changes the belief, and the recursion would not end)")
    model = cached_momdp(params)
    _, oracle = solved_oracle_mdp(params)
    return BeliefDP(model, oracle.V.reshape(model.n_obs, model.n_hidden)[:, 1])


class BeliefDPArbiter(_MOMDPArbiter):
    """The exact optimal MOMDP policy (``BeliefDP``): the exact Bayes belief after each step,
    and the action maximising the exact Q(x, b). Its value at the start is the expected petrol
    every MOMDP planner is measured against."""

    name = "uav-momdp-dp"

    def __init__(self, game_params: dict | UAVParams | None = None, **params: Any):
        super().__init__(game_params, params, reachable=False)
        self.dp = solved_belief_dp(self.params)

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        _check_choices(n_operators, self.name)
        self.x = self.model.x0
        self.b = self.model.b0.copy()

    def act(self, observation, mask=None) -> int:
        self.x = self._x(observation)
        return self.dp.action(self.x, float(self.b[0]))

    def observe(self, action, observation):
        x2 = self._x(observation)
        self.b, _ = update_belief(self.model, self.b, self.x, int(action), x2)
        self.x = x2

    @property
    def belief(self) -> dict[str, float]:
        return {lab: float(p) for lab, p in zip(self.model.hidden_labels, self.b, strict=True)}
