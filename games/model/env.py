"""A coop-sa AEC game that plays any ``SASystem`` by sampling its own model (Eq 2).

Why: it turns a model spec into a game, so that recordings, estimators and arbiters can be
checked against a system whose true chains are known. Agents are ``arbiter_0`` and one agent
``f"{operator}_0"`` per operator. Each round the arbiter picks an operator (Discrete over
operators, all allowed); then only that operator acts, with the single action 0 ("go"), and
the env samples the next environment state from the operator's current profile MC, the
operator's next profile from its active dynamics and every other operator's from its dormant
MC. The team reward R(s, a) + R_enter(s') goes to every agent. The episode ends on entering a
terminal state, or is truncated after ``max_rounds`` rounds (default: the system's horizon,
else 10 000).
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import AECEnv

from coop_sa.errors import ParameterError
from coop_sa.formalism.sa_system import SASystem
from coop_sa.play.agents import OperatorPolicy

ARBITER = "arbiter_0"
GO = 0
DEFAULT_MAX_ROUNDS = 10_000


def _row_sampler(row: np.ndarray) -> int | np.ndarray:
    """A row as what ``_draw`` needs: the index of a certain successor (no draw is spent),
    else the cumulative probabilities."""
    nz = np.flatnonzero(row)
    if len(nz) == 1:
        return int(nz[0])
    return np.cumsum(row)


def _draw(sampler: int | np.ndarray, rng: np.random.Generator) -> int:
    if isinstance(sampler, int):
        return sampler
    i = int(np.searchsorted(sampler, rng.random() * sampler[-1], side="right"))
    return min(i, len(sampler) - 1)


def _load_system(system: SASystem | None, spec: str | None) -> SASystem:
    if system is not None and spec is not None:
        raise ParameterError("give either a system or a spec path, not both")
    if system is not None:
        return system
    if spec is not None:
        from coop_sa.formalism.spec import load_spec
        return load_spec(spec)
    from games.simple.model import build
    return build()


class ModelGame(AECEnv):
    """Plays ``system`` (or the spec file ``spec``; default: the simple 2-task example)."""

    metadata = {"name": "coop_sa_model_v0", "render_modes": ["ansi"], "is_parallelizable": False}

    def __init__(self, system: SASystem | None = None, spec: str | None = None,
                 max_rounds: int | None = None, render_mode: str | None = None):
        super().__init__()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ParameterError(f"render_mode {render_mode!r} is not one of "
                                 f"{self.metadata['render_modes']}")
        self.system = _load_system(system, spec)
        self.render_mode = render_mode
        self.momdp = self.system.to_momdp()
        horizon = self.system.horizon
        self.max_rounds = int(max_rounds if max_rounds is not None
                              else horizon if horizon is not None else DEFAULT_MAX_ROUNDS)
        if self.max_rounds < 1:
            raise ParameterError(f"max_rounds must be >= 1, got {self.max_rounds}")
        ops = self.system.operators
        self.operator_agents = [f"{op.name}_0" for op in ops]
        self.possible_agents = [ARBITER] + self.operator_agents
        self._op_index = {a: i for i, a in enumerate(self.operator_agents)}
        # Visible operators' profiles are part of the observable state (Eq 5), in the
        # mixed-radix order SASystem.to_momdp uses.
        self._visible = [i for i, op in enumerate(ops) if not op.hidden]
        self._vis_index = {c: k for k, c in enumerate(itertools.product(
            *[range(ops[i].n_profiles) for i in self._visible]))}
        n_obs, n_ops = self.momdp.n_obs, len(ops)
        self._action_spaces = {ARBITER: spaces.Discrete(n_ops)}
        self._action_spaces.update({a: spaces.Discrete(1) for a in self.operator_agents})
        self._observation_spaces = {
            a: spaces.Dict({"observation": spaces.Discrete(n_obs),
                            "action_mask": spaces.Box(0, 1, (self._action_spaces[a].n,),
                                                      dtype=np.int8)})
            for a in self.possible_agents}
        # Sampling tables: for each row, its one certain successor, or its cumulative sums.
        self._perf = [[[_row_sampler(r) for r in t] for t in op.performance] for op in ops]
        self._active = [[[_row_sampler(r) for r in t] for t in op.active_profile] for op in ops]
        self._dormant = [[_row_sampler(r) for r in op.dormant] for op in ops]
        self.np_random: np.random.Generator | None = None
        self.np_random_seed: int | None = None
        self.env_state = self.system.initial_env
        self.profiles = np.zeros(n_ops, dtype=np.int64)
        self.initial_profiles = self.profiles.copy()
        self.rounds = 0
        self.chosen: int | None = None

    # spaces ------------------------------------------------------------------------------
    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self._action_spaces[agent]

    # state -------------------------------------------------------------------------------
    def observable_index(self) -> int:
        """The SA-MOMDP observable state x (environment state and visible profiles)."""
        vis = tuple(int(self.profiles[i]) for i in self._visible)
        return self.env_state * len(self._vis_index) + self._vis_index[vis]

    def abstract_state(self) -> str:
        return self.momdp.obs_labels[self.observable_index()]

    def current_profiles(self) -> dict[str, str]:
        """Every operator's true profile now (hidden ones included): what the recorder logs."""
        return {op.name: op.profiles[int(p)]
                for op, p in zip(self.system.operators, self.profiles, strict=True)}

    def episode_info(self) -> dict[str, Any]:
        ops = self.system.operators
        return {
            "system": self.system.name,
            "profiles": {op.name: op.profiles[int(p)]
                         for op, p in zip(ops, self.initial_profiles, strict=True)},
            "final_profiles": self.current_profiles(),
            "hidden": [op.name for op in ops if op.hidden],
            "env_state": self.system.env_states[self.env_state],
            "rounds": self.rounds,
        }

    def observe(self, agent: str) -> dict[str, Any]:
        n = self._action_spaces[agent].n
        if agent == ARBITER:
            mask = np.ones(n, dtype=np.int8)
        else:
            mask = np.array([int(self._op_index[agent] == self.chosen)], dtype=np.int8)
        return {"observation": np.int64(self.observable_index()), "action_mask": mask}

    # episode -----------------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None) -> None:
        if seed is not None or self.np_random is None:
            self.np_random, self.np_random_seed = seeding.np_random(seed)
        self.agents = list(self.possible_agents)
        self.rewards = {a: 0.0 for a in self.agents}
        self._cumulative_rewards = {a: 0.0 for a in self.agents}
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self.infos = {a: {} for a in self.agents}
        self.agent_selection = ARBITER
        self._skip_agent_selection = None
        self.env_state = self.system.initial_env
        self.rounds = 0
        self.chosen = None
        fixed = dict((options or {}).get("profiles", {}) or {})
        ops = self.system.operators
        unknown = sorted(set(fixed) - {op.name for op in ops})
        if unknown:
            raise ParameterError(f"reset option profiles names unknown operator(s) {unknown}; "
                                 f"operators are {[op.name for op in ops]}")
        for i, op in enumerate(ops):
            if op.name in fixed:
                if fixed[op.name] not in op.profiles:
                    raise ParameterError(f"operator {op.name!r} has no profile "
                                         f"{fixed[op.name]!r}; profiles are {list(op.profiles)}")
                self.profiles[i] = op.profiles.index(fixed[op.name])
            else:
                self.profiles[i] = int(self.np_random.choice(op.n_profiles, p=op.initial))
        self.initial_profiles = self.profiles.copy()

    def step(self, action: Any) -> None:
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        space = self._action_spaces[agent]
        if action is None or not space.contains(np.int64(action)):
            raise ParameterError(f"{agent}: action {action!r} is not in {space}")
        self._cumulative_rewards[agent] = 0.0
        self._clear_rewards()
        if agent == ARBITER:
            self.chosen = int(action)
            self.agent_selection = self.operator_agents[self.chosen]
        else:
            self._operator_step(self._op_index[agent])
            self.agent_selection = ARBITER
        self._accumulate_rewards()

    def _operator_step(self, a: int) -> None:
        """Eq 2: the acting operator moves the env and its profile; the others stay dormant."""
        rng = self.np_random
        s, x = self.env_state, int(self.profiles[a])
        s2 = _draw(self._perf[a][x][s], rng)
        new = self.profiles.copy()
        new[a] = _draw(self._active[a][s][x], rng)
        for k in range(len(new)):
            if k != a:
                new[k] = _draw(self._dormant[k][int(self.profiles[k])], rng)
        reward = float(self.system.action_reward[s, a] + self.system.enter_reward[s2]
                       + self.system.transition_reward[s, s2])
        self.env_state, self.profiles = s2, new
        self.rounds += 1
        self.chosen = None
        for ag in self.agents:
            self.rewards[ag] = reward
        if self.system.terminal[s2]:
            self.terminations = {ag: True for ag in self.agents}
        elif self.rounds >= self.max_rounds:
            self.truncations = {ag: True for ag in self.agents}

    def render(self) -> str | None:
        if self.render_mode != "ansi":
            return None
        return (f"round {self.rounds}: state {self.abstract_state()} "
                f"profiles {self.current_profiles()}")

    def close(self) -> None:
        pass


def env(**kwargs) -> ModelGame:
    """PettingZoo-style constructor."""
    return ModelGame(**kwargs)


class ModelOperator(OperatorPolicy):
    """The operator policy of the model game: its one action, "go" (0)."""

    name = "model-operator"

    def act(self, observation: Any) -> int:
        return GO
