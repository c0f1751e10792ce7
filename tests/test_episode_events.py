"""The episode loop's events (coop_sa.play.episode): what each subscriber hears and when, what
each arbiter receives, and one line for a plugin written for the old ``attach(env)``."""

from __future__ import annotations

import numpy as np
import pytest

from coop_sa.cli import main
from coop_sa.errors import PluginError
from coop_sa.play.agents import Arbiter, GameFacts
from coop_sa.play.episode import EpisodeResult, EpisodeStart, Step, run_episode
from games.model.env import ModelGame, ModelOperator
from games.uav.env import raw_env
from operators.uav import UAVAuto, UAVHuman
from planners.baselines import AlwaysArbiter, RandomArbiter
from planners.model_arbiters import exact_arbiter, oracle_arbiter


class Log:
    """A subscriber that keeps every event it hears."""

    def __init__(self, wants_profiles: bool = False):
        self.wants_profiles = wants_profiles
        self.events: list[tuple] = []

    def on_reset(self, start: EpisodeStart) -> None:
        self.events.append(("reset", start))

    def on_step(self, step: Step) -> None:
        self.events.append(("step", step))

    def on_end(self, result: EpisodeResult, error: BaseException | None) -> None:
        self.events.append(("end", result, error))


def ops_for(game):
    return {a: ModelOperator() for a in game.operator_agents}


def test_events_carry_the_belief_and_the_profiles_after_each_step():
    """Hand-derived beliefs of the simple example (b0 = 0.5/0.5): after the human succeeds
    at t1, P(expert) = 0.8 * 0.5 / (0.8 * 0.5 + 0.6 * 0.5) = 4/7, after a failure 1/3."""
    game = ModelGame()
    seen = set()
    for seed in range(20):
        log, quiet = Log(wants_profiles=True), Log()
        result = run_episode(game, exact_arbiter(), ops_for(game), seed,
                             subscribers=[log, quiet])
        kinds = [e[0] for e in log.events]
        assert kinds == ["reset"] + ["step"] * len(result.steps) + ["end"]
        assert [e[0] for e in quiet.events] == kinds
        start = log.events[0][1]
        assert start.seed == seed and start.state == "t1" and start.env is game
        assert start.belief == {"human=novice": 0.5, "human=expert": 0.5}
        assert start.profiles == {"human": start.profiles["human"], "robot": "default"}
        steps = [e[1] for e in log.events[1:-1]]
        assert steps == result.steps
        assert log.events[-1][1:] == (result, None)
        assert result.steps[0].agent == "arbiter_0"
        assert result.steps[0].belief == start.belief   # the arbiter's choice changes none
        first = result.steps[1]
        if first.agent == "human_0" and first.state_before == "t1":
            expert = 4 / 7 if first.state_after == "s1" else 1 / 3
            assert first.belief["human=expert"] == pytest.approx(expert, abs=1e-12)
            seen.add(first.state_after)
        for step in result.steps:   # the truth after every step: profiles do not change here
            assert step.profiles == start.profiles and step.profiles is not start.profiles
    assert seen == {"s1", "f1"}


def test_no_subscriber_no_reads():
    """Without subscribers the loop reads neither the belief nor the true profiles; without
    a subscriber asking for them, no profiles."""
    game = ModelGame()
    calls = []
    real = game.current_profiles
    game.current_profiles = lambda: calls.append(1) or real()
    plain = run_episode(game, exact_arbiter(), ops_for(game), 3)
    assert all(s.belief is None and s.profiles is None for s in plain.steps)
    own = len(calls)   # the game's own calls (its episode_info)
    calls.clear()
    quiet = run_episode(game, exact_arbiter(), ops_for(game), 3, subscribers=[Log()])
    assert all(s.profiles is None for s in quiet.steps) and len(calls) == own
    assert quiet.steps[-1].belief is not None
    assert [s.state_after for s in quiet.steps] == [s.state_after for s in plain.steps]
    calls.clear()
    asks = run_episode(game, exact_arbiter(), ops_for(game), 3, subscribers=[Log(True)])
    assert len(calls) == own + 1 + len(asks.steps)   # once at the reset, once a step


def test_an_episode_that_fails_ends_with_the_error_and_the_steps_so_far():
    class Boom(ModelOperator):
        def act(self, observation):
            raise RuntimeError("boom")

    game = ModelGame()
    log = Log()
    with pytest.raises(PluginError, match="act raised RuntimeError: boom"):
        run_episode(game, AlwaysArbiter(0), {a: Boom() for a in game.operator_agents}, 0,
                    subscribers=[log])
    kind, result, error = log.events[-1]
    assert kind == "end" and isinstance(error, PluginError)
    assert [s.agent for s in result.steps] == ["arbiter_0"]   # the choice, then the failure


def test_an_arbiter_reading_the_observation_gets_the_games():
    """``reads_observation``: ``act(state, mask, observation=obs)`` with the PettingZoo
    observation of the arbiter; ``setup`` gets the game's facts first."""
    class Reader(Arbiter):
        reads_observation = True

        def setup(self, game):
            self.facts = game

        def act(self, state, mask=None, observation=None):
            self.seen.append((state, observation["observation"].copy(), mask.copy()))
            return 0

        def reset(self, rng, n_operators):
            super().reset(rng, n_operators)
            self.seen = []

    game = raw_env()
    arbiter = Reader()
    result = run_episode(game, arbiter, {"human_0": UAVHuman(), "auto_0": UAVAuto()}, 4)
    assert arbiter.facts == GameFacts(operators=("human_0", "auto_0"),
                                      observation_space=game.observation_space("arbiter_0"))
    choices = [s for s in result.steps if s.agent == "arbiter_0"]
    assert len(arbiter.seen) == len(choices)
    assert [s for s, _, _ in arbiter.seen] == [s.state_before for s in choices]
    state, first, mask = arbiter.seen[0]
    assert state == "W1|0000" and list(mask) == [1, 1]
    game.reset(seed=4)   # the game's own observation at the first choice
    assert np.array_equal(first, game.observe("arbiter_0")["observation"])


def test_only_the_oracle_reads_the_world():
    assert hasattr(oracle_arbiter(spec=None, system=ModelGame().system), "attach_privileged")
    assert not hasattr(exact_arbiter(system=ModelGame().system), "attach_privileged")
    assert not hasattr(RandomArbiter(), "attach_privileged")


class OldArbiter(RandomArbiter):
    def attach(self, env):
        self.env = env


class OldPilot(ModelOperator):
    def attach(self, env):
        self.env = env


def test_a_plugin_written_for_attach_is_one_line(capsys):
    game = ModelGame()
    with pytest.raises(PluginError, match=r"arbiter_0 \(.*OldArbiter\) has attach\(env\), "
                                          r"which coop-sa no longer calls: .*"
                                          r"attach_privileged\(env\)"):
        run_episode(game, OldArbiter(), ops_for(game), 0)
    with pytest.raises(PluginError, match=r"human_0 \(.*OldPilot\) has attach\(env\), .*"
                                          r"attach_window\(env\)"):
        run_episode(game, RandomArbiter(), {**ops_for(game), "human_0": OldPilot()}, 0)
    assert main(["play", "model", "--op", "human_0=model-operator", "--op",
                 "robot_0=model-operator", "--arbiter", f"{__name__}:OldArbiter",
                 "--no-record", "--no-progress", "--games", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "attach_privileged(env)" in err[0], err
