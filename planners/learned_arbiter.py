"""``learned-arbiter``: an arbiter that plays a policy trained by ``coop-sa train-arbiter``.

A policy folder holds ``policy.pt`` (the weights of a Stable-Baselines3 / sb3-contrib policy
network) and ``arbiter.json`` (the algorithm, the game and game arguments it was trained on,
and the network's shape); it is opened without unpickling anything
(``planners.policy_files``). The arbiter
sees what the policy saw in training: the game's own arbiter observation, encoded as
``coop_sa.play.arbiter_env`` does. It sets ``reads_observation``, so ``run_episode`` (and so
``play`` and tournaments) passes that observation to ``act`` beside the abstract-state label;
the encoding is made at ``setup`` from the game's arbiter observation space. A recurrent
policy keeps its LSTM state through the episode (its memory of the history, which the
belief depends on).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.play.agents import Arbiter, GameFacts
from coop_sa.play.arbiter_env import ObservationEncoder, arbiter_box, encoded_size
from planners.policy_files import POLICY_FILE, load_policy, rl_import

RECURRENT = {"recurrent-ppo"}


def algorithm_class(algo: str):
    """The library's algorithm class behind an ``--algo`` name."""
    if algo == "recurrent-ppo":
        return rl_import("sb3_contrib").RecurrentPPO
    sb3 = rl_import("stable_baselines3")
    classes = {"ppo": sb3.PPO, "dqn": sb3.DQN}
    if algo not in classes:
        raise ParameterError(f"unknown algorithm {algo!r}; choose recurrent-ppo, ppo or dqn")
    return classes[algo]


class GreedyNet:
    """The policy network played one episode at a time: the action scores (logits, or DQN's
    Q-values) of each observation, carrying the LSTM state of a recurrent policy. A direct
    forward pass (no batching, no distribution object) is several times faster than
    ``predict`` per call, which matters over 5000-episode tournaments."""

    def __init__(self, policy: Any, algo: str):
        self.policy, self.algo = policy, algo
        self.state = None

    def start(self) -> None:
        self.state = None

    def scores(self, obs: np.ndarray) -> np.ndarray:
        import torch

        p = self.policy
        with torch.no_grad():
            x = torch.as_tensor(np.asarray(obs, dtype=np.float32)[None])
            if self.algo == "dqn":
                return p.q_net(x)[0].numpy()
            features = p.pi_features_extractor(x)
            if self.algo in RECURRENT:
                out, self.state = p.lstm_actor(features[None], self.state)
                features = out[0]
            return p.action_net(p.mlp_extractor.forward_actor(features))[0].numpy()

    def sequence(self, observations: np.ndarray) -> np.ndarray:
        """Scores of a sequence of observations played as one episode."""
        self.start()
        return np.stack([self.scores(o) for o in observations])


class LearnedArbiter(Arbiter):
    """Plays the saved policy in ``path`` (a folder written by ``coop-sa train-arbiter``),
    greedily: the most probable choice, so the arbiter itself draws nothing at random. The
    UAV's shipped policy is ``uav-learned`` (``games.uav.arbiters``)."""

    name = "learned-arbiter"
    reads_observation = True

    def __init__(self, path: str | None = None, game_params: dict | None = None):
        # game_params: given by play and tournaments to every factory that takes it; the
        # policy learns its game's observation space at setup instead
        if not path:
            raise ParameterError(f"{self.name} needs path=DIR, a policy folder written by "
                                 "coop-sa train-arbiter (--arbiter-arg path=DIR); the UAV's "
                                 "shipped policy is the arbiter uav-learned")
        folder = Path(path)
        policy = folder / POLICY_FILE
        self.path = str(folder)
        self.policy, self.meta = load_policy(self.path, policy.stat().st_mtime
                                             if policy.exists() else 0.0)
        self.algo = self.meta["algo"]
        self.net = GreedyNet(self.policy, self.algo)
        self._encode: ObservationEncoder | None = None

    def setup(self, game: GameFacts) -> None:
        """The encoding of the game's arbiter observations, checked against the policy's."""
        box = arbiter_box(game.observation_space)
        want = self.policy.observation_space.shape
        if (encoded_size(box),) != want:
            raise ParameterError(f"{self.name}: the policy in {self.path} was trained on "
                                 f"inputs of shape {want} (game {self.meta.get('game')!r}); "
                                 f"this game's are ({encoded_size(box)},)")
        self._encode = ObservationEncoder(box)

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        if self._encode is None:
            raise ParameterError(f"{self.name} reads the game's arbiter observation: its "
                                 "host must call setup(game) first (run_episode does)")
        if n_operators != self.policy.action_space.n:
            raise ParameterError(f"{self.name}: the policy chooses among "
                                 f"{self.policy.action_space.n} operators, the game has "
                                 f"{n_operators}")
        self.net.start()

    def act(self, state, mask=None, observation=None) -> int:
        if observation is None:
            raise ParameterError(f"{self.name} reads the game's arbiter observation: its host "
                                 "must pass act(state, mask, observation=...) (run_episode "
                                 "does, as reads_observation asks)")
        scores = self.net.scores(self._encode(observation))
        if mask is not None and np.any(mask):
            scores = np.where(np.asarray(mask) > 0, scores, -np.inf)
        return int(np.argmax(scores))
