"""The game contract (coop_sa.play.contract): what each shipped game offers, and what a game
that lacks a part is told."""

from __future__ import annotations

import pytest

from coop_sa.play import contract, registry
from coop_sa.play.contract import (
    AbstractState,
    EpisodeInfo,
    FoxgloveScene,
    LiveView,
    ModelSystem,
    Profiles,
    Scene,
    Score,
)

OFFERED = {
    "uav": {AbstractState, EpisodeInfo, Profiles, Score, Scene, LiveView, FoxgloveScene},
    "angry-birds": {AbstractState, EpisodeInfo, Profiles, Score, Scene, LiveView,
                    FoxgloveScene},
    "model": {AbstractState, EpisodeInfo, Profiles, ModelSystem},
}


@pytest.mark.parametrize("game", sorted(OFFERED))
def test_each_shipped_game_offers_its_parts(game):
    env = registry.build("games", game)
    assert {p for p in contract.CONTRACT if contract.offers(env, p)} == OFFERED[game]
    # offers() is isinstance() on the Protocol, made cheap
    assert {p for p in contract.CONTRACT if isinstance(env.unwrapped, p)} == OFFERED[game]
    env.reset(seed=0)
    assert isinstance(env.unwrapped.abstract_state(), str)
    assert env.possible_agents[0] == contract.ARBITER


def test_a_missing_part_is_named():
    class Half:
        def scene_frame(self):
            return None

    assert not contract.offers(Half(), Scene)
    assert contract.missing(Half(), Scene) == ["step_frames"]
    assert contract.missing(Half(), ModelSystem) == ["system"]
    assert contract.missing(registry.build("games", "uav"), Scene) == []
