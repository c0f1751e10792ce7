"""The arbiter's view of a coop-sa AEC game as a single-agent Gymnasium environment.

The arbiter is the learning agent; the operators are fixed policies played inside the
environment, each turn played by the episode loop's ``play_turn``. PettingZoo and SuperSuit
convert AEC games to parallel or vectorised *multi*-agent forms (all agents learning), not
to one learner among fixed policies, so this is a small ``gymnasium.Env``: each
``step(choice)`` plays the arbiter's choice, then the chosen operator's turn, and returns
the arbiter's next observation and the team reward of the round.

The observation is the game's own arbiter observation (``observe("arbiter_0")["observation"]``:
for UAV the position, photo flags and what just happened; for Angry Birds birds, pigs, last
kills and last shooter), encoded for a network by ``ObservationEncoder``. Episodes and
operator draws are seeded as ``coop_sa.play.episode.run_episode`` seeds them: the episode seed
comes from the generator ``reset(seed=)`` seeds, and every agent's generator from the
episode seed.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from coop_sa.errors import ParameterError
from coop_sa.play.contract import ARBITER, EpisodeInfo, offers
from coop_sa.play.episode import operator_decides, play_turn, policy_rngs, reset_operators
from coop_sa.play.players import draw_players


def arbiter_box(space: spaces.Space) -> spaces.Box:
    """The game's arbiter observation space (``space``, or the ``observation`` entry of its
    Dict)."""
    if isinstance(space, spaces.Dict):
        space = space["observation"]
    if not isinstance(space, spaces.Box) or not np.all(np.isfinite(space.low)) \
            or not np.all(np.isfinite(space.high)):
        raise ParameterError(f"the arbiter's observation space {space} is not a bounded Box; "
                             "a learned arbiter needs one")
    return space


def encoded_size(box: spaces.Box) -> int:
    """Length of ``encode_observation``'s vector for observations of ``box``."""
    if np.issubdtype(box.dtype, np.integer):
        return int(np.sum(box.high.astype(np.int64) - box.low.astype(np.int64) + 1))
    return int(np.prod(box.shape))


class ObservationEncoder:
    """The arbiter observation of ``box`` as a network input (float32): an integer observation
    (UAV: cells, flags, last operator and action) one-hot per entry, as Gymnasium flattens a
    MultiDiscrete space; a float one (Angry Birds' counts) rescaled to [0, 1] by its bounds.
    What depends only on ``box`` is computed once, here; calling it encodes one observation
    (it runs on every arbiter decision)."""

    def __init__(self, box: spaces.Box):
        low, high = box.low.ravel(), box.high.ravel()
        self.integer = bool(np.issubdtype(box.dtype, np.integer))
        if self.integer:
            self.low = low.astype(np.int64)
            self.nvec = high.astype(np.int64) - self.low + 1
            spaces.MultiDiscrete(self.nvec)   # Gymnasium's check that every count is positive
            self.top = self.nvec - 1
            self.offsets = np.cumsum(self.nvec) - self.nvec   # where each entry's one-hot starts
            self.size = int(self.nvec.sum())
        else:
            self.low = low.astype(np.float64)
            hi = high.astype(np.float64)
            self.span = np.where(hi > self.low, hi - self.low, 1.0)

    def __call__(self, obs: Any) -> np.ndarray:
        if isinstance(obs, dict):
            obs = obs["observation"]
        x = np.asarray(obs).ravel()
        if self.integer:
            code = np.clip(x.astype(np.int64) - self.low, 0, self.top)
            onehot = np.zeros(self.size, dtype=np.float32)
            onehot[self.offsets + code] = 1.0
            return onehot
        return np.clip((x.astype(np.float64) - self.low) / self.span, 0.0, 1.0).astype(
            np.float32)


def encode_observation(obs: Any, box: spaces.Box) -> np.ndarray:
    """One observation encoded by ``ObservationEncoder(box)`` (build the encoder once to
    encode many)."""
    return ObservationEncoder(box)(obs)


class ArbiterEnv(gymnasium.Env):
    """One coop-sa AEC game seen by its arbiter; ``operators`` maps each operator agent to a
    policy, or to a list of policies of which one is drawn per episode (a hidden identity)."""

    metadata = {"render_modes": []}

    def __init__(self, game: Any, operators: dict[str, Any], names: dict[str, list[str]]
                 | None = None):
        self.game = game
        self.base = game.unwrapped
        agents = list(game.possible_agents)
        if agents[0] != ARBITER:
            raise ParameterError(f"a coop-sa game's first agent must be {ARBITER!r}, "
                                 f"got {agents[0]!r}")
        self.agents = agents
        self.pools = {a: list(p) if isinstance(p, list | tuple) else [p]
                      for a, p in operators.items()}
        missing = [a for a in agents[1:] if a not in self.pools]
        if missing:
            raise ParameterError(f"no operator policy for agents {missing}")
        self.names = names or {a: [getattr(p, "name", type(p).__name__) for p in pool]
                               for a, pool in self.pools.items()}
        self.box = arbiter_box(game.observation_space(ARBITER))
        self.encode = ObservationEncoder(self.box)
        self.observation_space = spaces.Box(0.0, 1.0, shape=(encoded_size(self.box),),
                                            dtype=np.float32)
        self.action_space = spaces.Discrete(int(game.action_space(ARBITER).n))
        self.operators: dict[str, Any] = {}
        self.decide: dict[str, Any] = {}
        self.episode_seed: int | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.episode_seed = int(self.np_random.integers(2 ** 31 - 1))
        lineup = draw_players({a: self.pools[a] for a in self.agents[1:]}, self.names,
                              self.np_random)
        self.operators, players = dict(lineup.operators), lineup.players
        self.game.reset(seed=self.episode_seed, options=lineup.options(options))
        reset_operators(self.game, self.operators, self.agents[1:],
                        policy_rngs(self.episode_seed, self.agents))
        self.decide = {a: operator_decides(a, p) for a, p in self.operators.items()}
        obs, _, term, trunc, _ = self.game.last()
        if term or trunc or self.game.agent_selection != ARBITER:
            raise ParameterError("the game must start with the arbiter's turn")
        return self.encode(obs), {"players": players}

    def step(self, action):
        choice = int(action)
        if not 0 <= choice < self.action_space.n:
            raise ParameterError(f"arbiter action must be in 0..{self.action_space.n - 1}, "
                                 f"got {action}")
        game, base = self.game, self.base
        reward = play_turn(game, base, ARBITER, None, lambda state, obs: choice).rewards.get(
            ARBITER, 0.0)
        while game.agent_selection != ARBITER:    # the chosen operator's turn(s)
            agent = game.agent_selection
            obs, _, term, trunc, _ = game.last()
            if term or trunc:
                break
            reward += play_turn(game, base, agent, obs, self.decide[agent]).rewards.get(
                ARBITER, 0.0)
        obs, _, term, trunc, _ = game.last()
        info = {}
        if (term or trunc) and offers(base, EpisodeInfo):
            info = dict(base.episode_info())
        return self.encode(obs), reward, bool(term), bool(trunc and not term), info
