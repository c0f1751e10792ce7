"""The one draw of an episode's players (``coop_sa.play.players``): the seeded stream every
command used, the reset options it makes, and its callers (play, train-arbiter's evaluation,
the arbiter's Gymnasium env)."""

from __future__ import annotations

import json

import numpy as np

from coop_sa.cli import main
from coop_sa.play.players import PLAYER_SALT, Lineup, draw_players, player_rng


class Named:
    def __init__(self, name, profile=None):
        self.name, self.profile = name, profile


def test_the_draw_is_the_salted_stream_of_the_first_seed():
    pools = {"known_0": [Named("k")], "unknown_0": [Named("r"), Named("g")]}
    names = {"known_0": ["known"], "unknown_0": ["random", "greedy"]}
    rng = player_rng(12)
    drawn = [draw_players(pools, names, rng).players["unknown_0"] for _ in range(200)]
    # by hand: SeedSequence([seed, 7919]), one integers(2) per episode; known_0 draws nothing
    truth = np.random.default_rng(np.random.SeedSequence([12, 7919])).integers(2, size=200)
    assert PLAYER_SALT == 7919
    assert drawn == [names["unknown_0"][k] for k in truth]
    assert 60 < drawn.count("greedy") < 140


def test_options_tell_the_game_who_plays_and_the_caller_wins():
    lineup = Lineup({"known_0": Named("k"), "unknown_0": Named("u", profile="greedy")},
                    {"known_0": "known", "unknown_0": "games.x:unknown_player"})
    assert lineup.options() == {"players": {"known_0": "known",
                                            "unknown_0": "games.x:unknown_player"},
                                "unknown_identity": "greedy"}
    assert lineup.options({"unknown_identity": "random"})["unknown_identity"] == "random"
    no_unknown = Lineup({"human_0": Named("h")}, {"human_0": "uav-human"})
    assert no_unknown.options() == {"players": {"human_0": "uav-human"}}


def test_play_draws_the_same_identities_as_the_stream(capsys):
    """``play --unknown random,greedy``: game i's unknown is the i-th draw of the stream of
    ``--seed`` (the recorded runs' draws), and the game is told it."""
    assert main(["play", "angry-birds", "--known", "known", "--unknown", "random,greedy",
                 "--arbiter", "always-known", "--games", "6", "--seed", "3", "--no-record",
                 "--no-progress", "--json", "--game-arg", "max_shot_time=2"]) == 0
    summary = json.loads(capsys.readouterr().out)
    truth = np.random.default_rng(np.random.SeedSequence([3, 7919])).integers(2, size=6)
    counts = {f"known_0=known,unknown_0={n}": int(sum(truth == k))
              for k, n in enumerate(["random", "greedy"]) if sum(truth == k)}
    assert {k: v["games"] for k, v in summary["by_players"].items()} == counts


def test_the_arbiter_env_draws_through_it():
    from coop_sa.play import registry
    from coop_sa.play.arbiter_env import ArbiterEnv

    game = registry.build("games", "uav", {})
    a, b = (registry.build("operators", "uav-human", {}, {}) for _ in range(2))
    env = ArbiterEnv(game, {"human_0": [a, b], "auto_0": registry.build("operators",
                                                                        "uav-auto", {}, {})},
                     names={"human_0": ["first", "second"], "auto_0": ["auto"]})
    env.reset(seed=5)
    seen = []
    for _ in range(30):
        _, info = env.reset()
        seen.append(info["players"]["human_0"])
        assert env.operators["human_0"] is (a if seen[-1] == "first" else b)
        assert info["players"]["auto_0"] == "auto"
    assert set(seen) == {"first", "second"}
    env.reset(seed=5)   # the same env seed, the same draws
    assert [env.reset()[1]["players"]["human_0"] for _ in range(30)] == seen
