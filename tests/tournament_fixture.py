"""A minimal coop-sa AEC game for the tournament tests: a chain of k tasks.

Agents ``arbiter_0``, ``human_0``, ``robot_0``. Each round the arbiter picks who does the next
task; that operator chooses ``0`` (careful) or ``1`` (sloppy, success 0.2 lower). The human's
skill (novice/expert) is drawn at reset from the env's generator, then one uniform per round
decides success, whoever acts: common random numbers line up draw for draw. Failing task
i < k pays ``fail_reward``, failing task k ``final_fail_reward``.
"""

from __future__ import annotations

import time

import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv

from coop_sa.play.agents import Arbiter, OperatorPolicy

SLOPPY_PENALTY = 0.2


class TaskChainEnv(AECEnv):
    metadata = {"name": "task_chain_v0", "is_parallelizable": False, "render_modes": []}

    def __init__(self, k: int = 2, robot: float = 0.7, novice: float = 0.5,
                 expert: float = 0.9, prior_expert: float = 0.5, fail_reward: float = -5.0,
                 final_fail_reward: float = -20.0, sleep: float = 0.0, render_mode=None):
        super().__init__()
        self.k, self.robot, self.novice, self.expert = k, robot, novice, expert
        self.prior_expert, self.sleep = prior_expert, sleep
        self.fail_reward, self.final_fail_reward = fail_reward, final_fail_reward
        self.render_mode = render_mode
        self.possible_agents = ["arbiter_0", "human_0", "robot_0"]
        mask = spaces.Box(0, 1, shape=(2,), dtype=np.int8)
        self._obs_spaces = {
            "arbiter_0": spaces.Dict({"observation": spaces.Discrete(k + 1),
                                      "action_mask": mask}),
            "human_0": spaces.Discrete(k + 1), "robot_0": spaces.Discrete(k + 1)}
        self._act_spaces = {a: spaces.Discrete(2) for a in self.possible_agents}

    def observation_space(self, agent):
        return self._obs_spaces[agent]

    def action_space(self, agent):
        return self._act_spaces[agent]

    def reset(self, seed=None, options=None):
        if seed is not None or not hasattr(self, "np_random"):
            self.np_random = np.random.default_rng(seed)
        self.agents = list(self.possible_agents)
        self.rewards = {a: 0.0 for a in self.agents}
        self._cumulative_rewards = {a: 0.0 for a in self.agents}
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self.infos = {a: {} for a in self.agents}
        self.profile = "expert" if self.np_random.random() < self.prior_expert else "novice"
        self.task, self.label, self.failures, self.human_steps = 1, "t1", 0, 0
        self.agent_selection = "arbiter_0"

    def observe(self, agent):
        if agent == "arbiter_0":
            return {"observation": np.int64(self.task - 1),
                    "action_mask": np.ones(2, dtype=np.int8)}
        return np.int64(self.task - 1)

    def abstract_state(self) -> str:
        return self.label

    def episode_info(self) -> dict:
        return {"failures": self.failures, "human_profile": self.profile,
                "human_steps": self.human_steps, "draws": np.int64(self.task - 1)}

    def step(self, action):
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        self._cumulative_rewards[agent] = 0.0
        self.rewards = {a: 0.0 for a in self.agents}
        if agent == "arbiter_0":
            self.agent_selection = self.possible_agents[1 + int(action)]
        else:
            if self.sleep:
                time.sleep(self.sleep)
            if agent == "human_0":
                p = self.expert if self.profile == "expert" else self.novice
                self.human_steps += 1
            else:
                p = self.robot
            p -= SLOPPY_PENALTY * int(action)
            ok = self.np_random.random() < p
            reward = 0.0
            if not ok:
                self.failures += 1
                reward = self.final_fail_reward if self.task == self.k else self.fail_reward
            self.label = f"{'s' if ok else 'f'}{self.task}"
            self.rewards = {a: reward for a in self.agents}
            if self.task == self.k:
                self.terminations = {a: True for a in self.agents}
            self.task += 1
            self.agent_selection = "arbiter_0"
        self._accumulate_rewards()


class Careful(OperatorPolicy):
    name = "careful"

    def __init__(self, game_params=None):
        self.game_params = game_params

    def act(self, observation):
        return 0


class Sloppy(OperatorPolicy):
    """Careless half the time, drawn from its own generator."""

    name = "sloppy"

    def act(self, observation):
        return int(self.rng.integers(2))


class LastToRobot(Arbiter):
    """Human on tasks 1..k-1, robot on task k: reads k from the cell's game_params."""

    name = "last-to-robot"
    built: list[dict] = []   # every construction, to test that workers build once per cell

    def __init__(self, game_params: dict, bias: int = 0):
        self.k = game_params["k"]
        self.bias = bias
        LastToRobot.built.append(dict(game_params))

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        self.task = 1

    def act(self, observation, mask=None) -> int:
        return 1 if self.task >= self.k else 0

    def observe(self, action, observation):
        self.task += 1


class Broken(Arbiter):
    def act(self, observation, mask=None) -> int:
        raise RuntimeError("broken arbiter")


class SlowRandom(Arbiter):
    """A random arbiter that takes ``sleep`` seconds per decision (runs that last a while)."""

    name = "slow-random"

    def __init__(self, sleep: float = 0.002, game_params=None):
        self.sleep = sleep

    def act(self, observation, mask=None) -> int:
        time.sleep(self.sleep)
        allowed = np.flatnonzero(mask) if mask is not None else np.arange(self.n_operators)
        return int(self.rng.choice(allowed))


def env(**kwargs):
    return TaskChainEnv(**kwargs)
