"""The UAV AEC game: PettingZoo API and seeding, rules, rendering, common random numbers."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, seed_test

from coop_sa.errors import ParameterError
from coop_sa.play import registry
from coop_sa.play.episode import run_episode
from games.uav.env import env, raw_env
from games.uav.world import PHOTO, fatigue_probability
from operators.uav import UAVAuto, UAVHuman
from planners.baselines import AlwaysArbiter


def operators(params=None):
    return {"human_0": UAVHuman(game_params=params), "auto_0": UAVAuto(game_params=params)}


def test_api_and_seed_tests_pass():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        api_test(env(), num_cycles=1000)
        api_test(raw_env(n_f=2, max_steps=20), num_cycles=300)   # truncation at the cap
        seed_test(lambda: env(n_f=3), num_cycles=500)


def test_registry_names():
    assert registry.resolve("games", "uav") is raw_env
    assert registry.resolve("operators", "uav-human") is UAVHuman
    for name in ("uav-pomcp", "uav-mdp-vi", "uav-oracle", "uav-exact", "uav-momdp-dp",
                 "uav-always-human", "uav-always-auto", "uav-random"):
        assert callable(registry.resolve("arbiters", name))


def test_fatigue_probability_halves_after_n_f_steps():
    for n_f in (1, 2, 5, 13):
        p = fatigue_probability(n_f)
        assert (1 - p) ** n_f == pytest.approx(0.5)


def test_always_auto_episode_by_hand():
    """The autonomy alone: 18 moves of 60 and one 20-petrol attempt per try at each waypoint."""
    e = raw_env(n_f=3)
    r = run_episode(e, AlwaysArbiter(1), operators(), seed=7)
    info = r.info
    assert info["completed"] and info["good_photos"] == 4
    assert info["steps"] == 18 + info["photos"]
    assert info["petrol"] == 60 * 18 + 20 * info["photos"] == -r.total_reward
    assert info["human_steps"] == 0 and info["fatigued_at_step"] is None
    assert info["fatigue_trajectory"] == "N" * info["steps"]
    assert r.steps[-1].state_after == "W4|1111" and e.abstract_state() == "W4|1111"


def test_fatigue_trajectory_and_step_of_fatigue():
    e = raw_env(n_f=1)
    for seed in range(20):
        info = run_episode(e, AlwaysArbiter(0), operators(), seed=seed).info
        traj = info["fatigue_trajectory"]
        assert len(traj) == info["steps"] == info["human_steps"]
        assert traj[0] == "N"                               # b0 = normal
        k = info["fatigued_at_step"]
        if k is None:
            assert set(traj) == {"N"} and info["final_fatigue"] == "normal"
        else:   # fatigued by step k, never recovers (recovery = 0)
            assert traj == "N" * (k + 1) + "F" * (len(traj) - k - 1)
            assert info["fatigued_after_human_steps"] == k + 1


def test_illegal_operator_action_is_rejected():
    e = raw_env()
    e.reset(seed=0)
    e.step(0)                                  # the human is in control
    mask = e.observe("human_0")["action_mask"]
    assert mask[PHOTO] == 1 and mask[0] == 0   # at W1 (top-left): photo yes, north no
    with pytest.raises(ParameterError, match="illegal action"):
        e.step(0)


def test_step_cap_truncates():
    e = raw_env(max_steps=5)
    r = run_episode(e, AlwaysArbiter(1), operators(), seed=0)
    assert r.info["steps"] == 5 and not r.info["completed"]
    assert all(e.truncations.get(a, True) for a in e.possible_agents)


def test_common_random_numbers():
    """Same seed: same choices give the same outcomes; photo draws are shared by attempt, so
    a normal human (0.9) succeeds wherever the autonomy (0.6) did on the same attempt."""
    e = raw_env(n_f=4)
    for seed in range(30):
        a = run_episode(e, AlwaysArbiter(1), operators(), seed=seed)
        b = run_episode(e, AlwaysArbiter(1), operators(), seed=seed)
        assert [s.state_after for s in a.steps] == [s.state_after for s in b.steps]
        auto_first = a.steps[1].state_after == "W1|1000"      # first attempt at W1
        human = run_episode(e, AlwaysArbiter(0), operators(), seed=seed)
        if auto_first:
            assert human.steps[1].state_after == "W1|1000"


def test_render_modes():
    e = raw_env(render_mode="ansi")
    e.reset(seed=0)
    text = e.render()
    assert text.splitlines()[0] == "U.X2" and "W1|0000" in text
    e = raw_env(render_mode="rgb_array")
    e.reset(seed=0)
    img = e.render()
    assert img.shape == (4 * 32, 4 * 32, 3) and img.dtype == np.uint8
    assert tuple(img[16, 16]) == (220, 40, 40)        # the UAV on W1
    assert tuple(img[16, 2 * 32 + 16]) == (60, 60, 60)  # no-fly cell
    with pytest.raises(ParameterError):
        raw_env(render_mode="hologram")


def test_unknown_parameter_is_a_user_error():
    with pytest.raises(ParameterError, match="unknown UAV parameter"):
        raw_env(nf=3)
    with pytest.raises(ParameterError, match="n_f"):
        raw_env(n_f=0)
