"""The number an episode is scored by: its team return, or a key of the game's
``episode_info()`` (the UAV's ``petrol``).

A tournament names it in its config (``[run] metric``); ``coop-sa play`` uses the game's own
(``metadata["metric"]``, else the return). Both read it with ``episode_metric``, so that a
game's result means the same number everywhere; ``metric_name`` is what it is called in
print (``petrol``; for the return the game's ``metadata["reward_name"]``, e.g. ``pigs``).
"""

from __future__ import annotations

from typing import Any

from coop_sa.errors import PluginError

RETURN = "return"


def _metadata(env: Any) -> dict:
    return getattr(getattr(env, "unwrapped", env), "metadata", {})


def game_metric(env: Any) -> str:
    """The metric a game declares (``metadata["metric"]``: a key of its ``episode_info()``),
    else ``"return"``."""
    return str(_metadata(env).get("metric", RETURN))


def metric_name(env: Any, metric: str) -> str:
    """How ``metric`` is named in print: itself, or for the return the game's reward name."""
    if metric != RETURN:
        return metric
    return str(_metadata(env).get("reward_name", "reward"))


def episode_metric(result: Any, metric: str, game: str) -> float:
    """``metric`` of a finished episode (``coop_sa.play.episode.EpisodeResult``): its total
    reward for ``"return"``, else ``result.info[metric]`` as a number; a PluginError names
    the keys the game offers."""
    if metric == RETURN:
        return float(result.total_reward)
    if metric not in result.info:
        raise PluginError(f"metric {metric!r} is not a key of game {game!r}'s "
                          f"episode_info() (keys: {sorted(result.info)}) nor 'return'")
    value = result.info[metric]
    try:
        return float(value)
    except (TypeError, ValueError):
        raise PluginError(f"metric {metric!r} of game {game!r} is not a "
                          f"number: {value!r}") from None
