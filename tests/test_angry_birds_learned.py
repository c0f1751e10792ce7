"""The learned Angry Birds player: shipped weights load and play; training writes weights
that load back (skipped without torch)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("torch")

from coop_sa.play.episode import run_episode  # noqa: E402
from games.angry_birds import env as make_env  # noqa: E402
from games.angry_birds.env import scene_from_observation  # noqa: E402
from games.angry_birds.physics import World  # noqa: E402
from operators.angry_birds import RandomPlayer  # noqa: E402
from operators.angry_birds_learned import (  # noqa: E402
    N_FEATURES,
    WEIGHTS,
    LearnedPlayer,
    ShotScorer,
    candidate_shots,
    features,
    train,
)
from planners.baselines import AlwaysArbiter  # noqa: E402


def test_shipped_weights_play_a_game():
    assert WEIGHTS.exists()
    meta = ShotScorer.load().meta
    assert meta["samples"] > 1000 and meta["val_mse"] < meta["val_mse_constant"]
    e = make_env()
    result = run_episode(e, AlwaysArbiter(0), {"known_0": LearnedPlayer(),
                                               "unknown_0": RandomPlayer()}, seed=3)
    shots = result.info["shots"]
    assert 1 <= len(shots) <= 5 and all(s["agent"] == "known_0" for s in shots)
    assert result.total_reward == sum(s["kills"] for s in shots)   # the team reward is pigs
    assert all(-20 <= s["angle"] <= 89 and 0 <= s["power"] <= 1 for s in result.info["shots"])


def test_numpy_scorer_matches_torch_network(tmp_path):
    import torch

    out = tmp_path / "w.pt"
    meta = train(levels=2, per_state=3, epochs=2, hidden=8, seed=1, out=out)
    assert meta["samples"] > 0
    scorer = ShotScorer.load(out)
    e = make_env()
    e.reset(seed=0)
    obs = e.observe("known_0")
    world = World(*scene_from_observation(obs))
    x = features(obs, world, candidate_shots(obs, world))
    assert x.shape[1] == N_FEATURES
    blob = torch.load(out, weights_only=True)
    net = torch.nn.Sequential(torch.nn.Linear(N_FEATURES, 8), torch.nn.ReLU(),
                              torch.nn.Linear(8, 8), torch.nn.ReLU(), torch.nn.Linear(8, 1))
    net.load_state_dict(blob["state_dict"])
    with torch.no_grad():
        expected = net(torch.tensor((x - blob["mean"].numpy()) / blob["std"].numpy(),
                                    dtype=torch.float32))[:, 0].numpy()
    np.testing.assert_allclose(scorer(x), expected, rtol=1e-4, atol=1e-5)
