"""The model game plays any SASystem: PettingZoo API, seeding, labels, reset options, Eq 2."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, seed_test

from coop_sa.errors import ParameterError
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.play import registry
from coop_sa.play.episode import run_episode
from games.model.env import ModelGame, ModelOperator
from games.simple.model import build
from planners.baselines import AlwaysArbiter, RandomArbiter


def visible_profiles_system() -> SASystem:
    """A visible operator with two profiles that switch while it acts, and a hidden one."""
    states = ("a", "b", "end")
    fast = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    slow = np.array([[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.0, 0.0, 0.0]])
    switch = np.broadcast_to(np.array([[0.7, 0.3], [0.0, 1.0]]), (3, 2, 2)).copy()
    worker = OperatorModel(name="worker", profiles=("fresh", "tired"),
                           performance=np.stack([fast, slow]), initial=np.array([1.0, 0.0]),
                           active_profile=switch)
    ghost = OperatorModel(name="ghost", profiles=("good", "bad"), hidden=True,
                          performance=np.stack([fast, slow]), initial=np.array([0.5, 0.5]))
    return SASystem(env_states=states, initial_env=0, operators=[worker, ghost],
                    terminal=np.array([False, False, True]),
                    enter_reward=np.array([0.0, 1.0, 10.0]), name="visible")


def operators_for(game: ModelGame) -> dict:
    return {a: ModelOperator() for a in game.operator_agents}


@pytest.mark.parametrize("factory", [ModelGame, lambda: ModelGame(visible_profiles_system()),
                                     lambda: ModelGame(build(k=3), max_rounds=2)])
def test_pettingzoo_api_and_seed(factory):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "agents have different space sizes" is by design
        api_test(factory(), num_cycles=300)
        seed_test(factory, num_cycles=300)


def test_registered_names():
    assert registry.resolve("games", "model") is ModelGame
    assert registry.resolve("operators", "model-operator") is ModelOperator


def test_agents_and_labels():
    game = ModelGame(visible_profiles_system())
    assert game.possible_agents == ["arbiter_0", "worker_0", "ghost_0"]
    game.reset(seed=1)
    # The visible operator's profile is part of the observable label (Eq 5).
    assert game.abstract_state() == "a|worker=fresh"
    assert set(game.momdp.obs_labels) >= {"a|worker=fresh", "b|worker=tired"}
    result = run_episode(game, RandomArbiter(), operators_for(game), seed=5)
    for step in result.steps:
        assert step.state_before in game.momdp.obs_labels
        assert step.state_after in game.momdp.obs_labels
    assert result.steps[-1].state_after.startswith("end|")


def test_reset_options_fix_profiles():
    game = ModelGame()
    for seed in range(20):
        game.reset(seed=seed, options={"profiles": {"human": "expert"}})
        assert game.current_profiles()["human"] == "expert"
        assert game.episode_info()["profiles"] == {"human": "expert", "robot": "default"}
    with pytest.raises(ParameterError, match="no profile 'guru'"):
        game.reset(seed=0, options={"profiles": {"human": "guru"}})
    with pytest.raises(ParameterError, match="unknown operator"):
        game.reset(seed=0, options={"profiles": {"pilot": "expert"}})


def test_bad_action_is_a_user_error():
    game = ModelGame()
    game.reset(seed=0)
    with pytest.raises(ParameterError, match="arbiter_0"):
        game.step(7)


def test_simple_example_rewards_and_ending():
    game = ModelGame()
    for seed in range(50):
        r = run_episode(game, AlwaysArbiter(1), operators_for(game), seed=seed)
        assert r.n_rounds == 2
        assert r.total_reward in (0.0, -5.0, -20.0, -25.0)
        assert r.steps[-1].state_after in ("s2", "f2")


def test_initial_profile_and_first_transition_frequencies():
    """Eq 2 sampled right: P(expert) = 0.5 at reset; from t1 the human succeeds with 0.8
    (expert) or 0.6 (novice). 4000 episodes, 5-sigma binomial bounds."""
    game = ModelGame()
    n = 4000
    hits = {"expert": [0, 0], "novice": [0, 0]}
    experts = 0
    for seed in range(n):
        r = run_episode(game, AlwaysArbiter(0), operators_for(game), seed=seed)
        prof = r.info["profiles"]["human"]
        experts += prof == "expert"
        hits[prof][0] += r.steps[1].state_after == "s1"
        hits[prof][1] += 1
    assert abs(experts / n - 0.5) < 5 * np.sqrt(0.25 / n)
    for prof, p in (("expert", 0.8), ("novice", 0.6)):
        k, m = hits[prof]
        assert abs(k / m - p) < 5 * np.sqrt(p * (1 - p) / m)


def test_active_profile_dynamics_and_truncation():
    """The worker turns tired with probability 0.3 each time it acts while fresh."""
    game = ModelGame(visible_profiles_system())
    switched, n = 0, 3000
    for seed in range(n):
        game.reset(seed=seed)
        game.step(0)   # arbiter -> worker
        game.step(0)   # worker acts once from 'a' while fresh
        switched += game.current_profiles()["worker"] == "tired"
    assert abs(switched / n - 0.3) < 5 * np.sqrt(0.21 / n)
    short = ModelGame(visible_profiles_system(), max_rounds=1)
    short.reset(seed=3, options={"profiles": {"worker": "tired"}})
    short.step(0)
    short.step(0)
    assert (all(short.truncations.values()) or all(short.terminations.values()))
    assert short.rounds == 1
