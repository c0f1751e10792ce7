"""The UAV game's model-based arbiters: thin factories of a ``BeliefArbiter`` on the UAV
SA-MOMDP (``games.uav.model``, built from the game's parameters), plus what is truly UAV
specific: Feng et al.'s counter-MDP policy, the exact belief DP and the UAV rollouts; and
``uav-learned``, the learned arbiter with the policy shipped in ``games/uav/learned_policy/``.

Every factory takes the game's parameters (``game_params``, what ``play`` and tournaments
pass) so that it plans on the world the game simulates; models and solutions are built once
per parameter set and process. Its own keyword arguments are the arbiter's (``on_mismatch``;
for ``uav-pomcp`` every ``planners.pomcp.POMCP`` option).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.belief import successors
from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.play.agents import Arbiter
from games.uav.model import (
    HUMAN,
    UAVParams,
    cached_counter_mdp,
    cached_momdp,
    counter_label,
    params_of,
)
from planners.baselines import AlwaysArbiter, RandomArbiter
from planners.belief_arbiter import BeliefArbiter, OracleArbiter, bayes
from planners.learned_arbiter import LearnedArbiter
from planners.policies import ExactPolicy, Policy, POMCPPolicy, QMDPPolicy
from planners.rollout import TableRollout, oracle_rollout
from planners.value_iteration import VIResult, fully_observable_values, value_iteration


# Feng et al.'s MDP ------------------------------------------------------------------------
@lru_cache(maxsize=64)
def solved_counter_mdp(params: UAVParams) -> tuple[TabularMOMDP, VIResult]:
    """Feng et al.'s counter SA-MDP and its value iteration, once per parameter set."""
    model = cached_counter_mdp(params)
    return model, value_iteration(model)


class CounterMDPPolicy(Policy):
    """Feng et al.'s policy: value iteration on the counter SA-MDP; it counts its own human
    choices c and acts on (x, min(c, n_f)), whatever the belief."""

    name = "uav-mdp-vi"

    def __init__(self, params: UAVParams):
        self.n_f = int(params.n_f)
        self.mdp, self.solution = solved_counter_mdp(params)

    def reset(self, x, belief, rng):
        self.count = 0

    def act(self, x, belief, t):
        label = counter_label(self.model.obs_labels[x], min(self.count, self.n_f))
        q = self.solution.Q[:, self.mdp.obs_index(label)]
        return int(self.solution.policy[self.mdp.obs_index(label)]), q

    def observe(self, a, x2, belief, mismatch):
        if a == HUMAN:
            self.count += 1


# the exact belief DP ----------------------------------------------------------------------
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
        s = successors(m, b, x, HUMAN)
        q[HUMAN] = s.reward + sum(p * self._solve(int(x2), float(post[0]))[0]
                                  for x2, p, post in zip(s.xs, s.probs, s.posteriors,
                                                         strict=True))
        s = successors(m, b, x, 1 - HUMAN)
        loop, rest = 0.0, s.reward
        for x2, p, post in zip(s.xs, s.probs, s.posteriors, strict=True):
            if x2 == x and abs(post[0] - normal) < 1e-12:
                loop += p
            else:
                rest += p * self._solve(int(x2), float(post[0]))[0]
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
    values = fully_observable_values(model)
    return BeliefDP(model, values.V[0].reshape(model.n_obs, model.n_hidden)[:, 1])


class BeliefDPPolicy(Policy):
    """The exact optimal MOMDP policy: the action maximising the belief DP's Q(x, b)."""

    name = "uav-momdp-dp"

    def __init__(self, params: UAVParams):
        self.dp = solved_belief_dp(params)

    def act(self, x, belief, t):
        return self.dp.action(x, float(belief[0])), self.dp.q(x, float(belief[0]))


# rollouts ---------------------------------------------------------------------------------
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


# the factories (registry names uav-*) -----------------------------------------------------
def _uav(name: str, game_params, policy: Policy, updater=None) -> BeliefArbiter:
    model = cached_momdp(params_of(game_params))
    return BeliefArbiter(model, policy, updater, name=name)


def uav_pomcp_arbiter(game_params: dict | UAVParams | None = None, *, sims: int | None = 300,
                      rollout: Any = None, on_mismatch: str = "predict",
                      **options: Any) -> BeliefArbiter:
    """MOMDP-POMCP on the UAV SA-MOMDP: ``sims`` (300) per decision, the ``qmdp-dp`` search
    with c = 3 unless told otherwise (docs/pomcp.md: what each ingredient does), ``rollout``
    by name (``ROLLOUTS``); every other keyword goes to ``planners.pomcp.POMCP``."""
    if "c" not in options and "c_scale" not in options:
        options["c"] = 3.0
    model = cached_momdp(params_of(game_params))
    policy = POMCPPolicy(sims=sims, rollout=rollout_table(model, rollout), **options)
    return _uav("uav-pomcp", game_params, policy, bayes(on_mismatch))


def uav_qmdp_arbiter(game_params: dict | UAVParams | None = None, *,
                     on_mismatch: str = "predict") -> BeliefArbiter:
    """QMDP on the exact belief over the human's fatigue."""
    return _uav("uav-qmdp", game_params, QMDPPolicy(), bayes(on_mismatch))


def uav_mdp_vi_arbiter(game_params: dict | UAVParams | None = None, *,
                       on_mismatch: str = "predict") -> BeliefArbiter:
    """Feng et al.'s counter-MDP policy (the belief is kept only to record it)."""
    return _uav("uav-mdp-vi", game_params, CounterMDPPolicy(params_of(game_params)),
                bayes(on_mismatch))


def uav_momdp_dp_arbiter(game_params: dict | UAVParams | None = None, *,
                         on_mismatch: str = "predict") -> BeliefArbiter:
    """The exact optimal MOMDP policy (``BeliefDP``); needs recovery = 0."""
    return _uav("uav-momdp-dp", game_params, BeliefDPPolicy(params_of(game_params)),
                bayes(on_mismatch))


def uav_exact_arbiter(game_params: dict | UAVParams | None = None, *, horizon: int = 30,
                      max_nodes: int = 2_000_000,
                      on_mismatch: str = "predict") -> BeliefArbiter:
    """The ``planners.exact`` belief tree with a step ``horizon``; small maps only."""
    return _uav("uav-exact", game_params, ExactPolicy(int(horizon), int(max_nodes)),
                bayes(on_mismatch))


def uav_oracle_arbiter(game_params: dict | UAVParams | None = None) -> OracleArbiter:
    """An upper bound: the true fatigue (``current_profiles()`` of the game handed over by
    ``attach_privileged``) and the optimal policy of the MDP over (x, fatigue)."""
    return OracleArbiter(cached_momdp(params_of(game_params)), QMDPPolicy(), name="uav-oracle")


# The shipped learned policy: RecurrentPPO on the default map at n_f = 5 (docs/learned_arbiter.md).
LEARNED_POLICY = Path(__file__).with_name("learned_policy")


def uav_learned_arbiter(game_params: dict | None = None, *,
                        path: str | Path = LEARNED_POLICY) -> LearnedArbiter:
    """The learned (RL) arbiter with the UAV policy shipped for n_f = 5.

    ``path``: another policy folder written by ``coop-sa train-arbiter``."""
    arbiter = LearnedArbiter(path=str(path), game_params=game_params)
    arbiter.name = "uav-learned"
    return arbiter


def always_human(game_params: dict | None = None) -> Arbiter:
    """Always the human (operator 0)."""
    return AlwaysArbiter(HUMAN)


def always_auto(game_params: dict | None = None) -> Arbiter:
    """Always the autonomy (operator 1)."""
    return AlwaysArbiter(1 - HUMAN)


def random_arbiter(game_params: dict | None = None) -> Arbiter:
    """Human or autonomy uniformly at random."""
    return RandomArbiter()
