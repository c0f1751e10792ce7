"""The Angry Birds AEC game: PettingZoo API, seeding, determinism, turn protocol, bad
actions, and the coop-sa episode runner."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import api_test, seed_test

from coop_sa.errors import ParameterError
from coop_sa.play.episode import run_episode
from games.angry_birds import env as make_env
from games.angry_birds import raw_env
from games.angry_birds.env import scene_from_observation
from games.angry_birds.levels import shipped_levels
from games.angry_birds.physics import World
from operators.angry_birds import GreedyPlayer, KnownPlayer, RandomPlayer
from planners.baselines import AlternateArbiter, AlwaysArbiter


def test_api_test():
    api_test(make_env(), num_cycles=60)


def test_seed_test():
    seed_test(lambda: make_env(), num_cycles=40)


def test_spaces_and_first_observations():
    e = make_env()
    e.reset(seed=3)
    assert e.possible_agents == ["arbiter_0", "known_0", "unknown_0"]
    assert e.agent_selection == "arbiter_0"
    obs = e.observe("arbiter_0")
    assert obs["action_mask"].tolist() == [1, 1]
    assert obs["observation"].tolist() == [5, 6, 0, -1]
    assert e.unwrapped.abstract_state() == "b5p6"
    p = e.observe("known_0")
    assert e.observation_space("known_0").contains(p)
    assert int(p["pig_mask"].sum()) == 6


def test_turn_protocol_and_rewards():
    e = make_env()
    e.reset(seed=1)
    base = e.unwrapped
    e.step(1)
    assert e.agent_selection == "unknown_0"
    pigs_before = base.pigs_left
    e.step(np.array([30.0, 1.0]))
    kills = pigs_before - base.pigs_left
    assert e.agent_selection == "arbiter_0"
    assert all(e.rewards[a] == kills for a in e.agents)
    assert base.abstract_state() == f"b4p{base.pigs_left}"
    assert e.observe("arbiter_0")["observation"].tolist() == [4, base.pigs_left, kills, 1]


@pytest.mark.parametrize("action, match", [
    (np.array([np.nan, 1.0]), "not finite"),
    (np.array([30.0, np.inf]), "not finite"),
    (np.array([30.0, 1.5]), "power 1.5 is outside"),
    (np.array([120.0, 0.5]), "angle 120.0 is outside"),
    (np.array([30.0]), "must be \\(angle, power\\)"),
    ("fire", "must be"),
])
def test_bad_launch_is_rejected_clearly(action, match):
    e = make_env()
    e.reset(seed=0)
    e.step(0)
    with pytest.raises(ParameterError, match=match):
        e.step(action)
    e.step(np.array([30.0, 1.0]))  # the game is intact and goes on
    assert e.unwrapped.birds_left == 4


@pytest.mark.parametrize("action", [2, -1, 0.5, "known"])
def test_bad_arbiter_action_is_rejected(action):
    e = make_env()
    e.reset(seed=0)
    with pytest.raises(ParameterError, match="0 \\(known\\) or 1 \\(unknown\\)"):
        e.step(action)


def _play(seed: int, level_index: int | None = None) -> tuple[float, list, bytes]:
    e = raw_env()
    ops = {"known_0": KnownPlayer(), "unknown_0": RandomPlayer()}
    opts = None if level_index is None else {"level_index": level_index}
    result = run_episode(e, AlternateArbiter(), ops, seed=seed, options=opts)
    return result.total_reward, [s.state_after for s in result.steps], \
        e.scene.blocks.tobytes() + e.scene.pigs.tobytes()


def test_same_seed_same_game_bit_for_bit():
    assert _play(11) == _play(11)
    assert _play(11, level_index=2) == _play(11, level_index=2)


def test_run_episode_plays_to_the_end():
    e = make_env()
    result = run_episode(e, AlwaysArbiter(1), {"known_0": KnownPlayer(),
                                               "unknown_0": RandomPlayer()}, seed=5,
                         options={"players": {"known_0": "known", "unknown_0": "random"},
                                  "unknown_identity": "random"})
    assert result.choices and set(result.choices) == {1}
    states = [s.state_after for s in result.steps]
    last = states[-1]
    birds, pigs = int(last[1:last.index("p")]), int(last[last.index("p") + 1:])
    assert birds == 0 or pigs == 0
    assert result.total_reward == 6 - pigs
    info = result.info
    assert info["players"] == {"known_0": "known", "unknown_0": "random"}
    assert info["unknown_identity"] == "random" and info["seed"] == 5
    assert info["level"].startswith("level-")
    assert sum(s["kills"] for s in info["shots"]) == result.total_reward
    assert all(s["agent"] == "unknown_0" for s in info["shots"])


def test_observation_rebuilds_the_game_world_exactly():
    """A player's World(*scene_from_observation(obs)) gives the game's own shot outcome."""
    e = make_env()
    e.reset(seed=2)
    for angle in (15.0, 35.0, 60.0):
        obs = e.observe("known_0")
        world = World(*scene_from_observation(obs))
        predicted = world.shoot(angle, 0.95)
        e.step(0)
        e.step(np.array([angle, 0.95]))
        assert e.unwrapped.last_shot.kills == predicted.kills
        np.testing.assert_array_equal(e.unwrapped.scene.pigs, world.scene().pigs)
        np.testing.assert_array_equal(e.unwrapped.scene.blocks, world.scene().blocks)


def test_greedy_without_noise_predicts_its_outcome():
    level = shipped_levels()[0]
    e = make_env(level=level)
    e.reset(seed=0)
    e.step(0)
    player = GreedyPlayer(angle_noise=0, power_noise=0, simulate=6)
    player.reset(np.random.default_rng(0))
    obs = e.observe("known_0")
    angle, power = player.act(obs)
    expected = World(*scene_from_observation(obs)).shoot(angle, power)
    e.step(np.array([angle, power]))
    assert e.unwrapped.last_shot.kills == expected.kills


def test_rgb_render_draws_the_scene():
    e = make_env(render_mode="rgb_array")
    e.reset(seed=0)
    frame = e.render()
    assert frame.shape == (360, 640, 3) and frame.dtype == np.uint8
    e.step(0)
    e.step(np.array([30.0, 1.0]))
    after = e.render()
    assert after.shape == frame.shape and not np.array_equal(after, frame)  # trajectory drawn


_TRACE = """
import hashlib
from planners.baselines import AlternateArbiter
from coop_sa.play.episode import run_episode
from games.angry_birds.env import raw_env
from operators.angry_birds import GreedyPlayer, RandomPlayer
e = raw_env()
run_episode(e, AlternateArbiter(), {"known_0": GreedyPlayer(simulate=4),
                                    "unknown_0": RandomPlayer()}, seed=21)
print(hashlib.sha256(e.scene.blocks.tobytes() + e.scene.pigs.tobytes()
                     + repr(e.shots).encode()).hexdigest())
"""


def test_same_seed_same_game_across_processes():
    import subprocess
    import sys

    runs = {subprocess.run([sys.executable, "-c", _TRACE], capture_output=True, text=True,
                           timeout=120, check=True).stdout for _ in range(2)}
    assert len(runs) == 1


def test_human_render_without_pygame_is_a_clear_error():
    import importlib.util

    from coop_sa.errors import PluginError

    if importlib.util.find_spec("pygame") is not None:
        pytest.skip("pygame is installed")
    e = make_env(render_mode="human")
    with pytest.raises(PluginError, match="needs pygame"):
        e.reset(seed=0)
    with pytest.raises(ParameterError, match="render_mode"):
        make_env(render_mode="ascii")
