"""Angry Birds speed: wall time per 5-bird game for each player, and physics steps per second.

Targets: a game with the random player under 0.2 s; with greedy under 3 s on the
competition set (issue 13; 5 s on the easy set, issue 5). Prints one JSON line per
measurement, with the load average::

    .venv/bin/python benchmarks/angry_birds_speed.py --games 20 --level-set competition
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from coop_sa.play.episode import run_episode
from games.angry_birds.env import raw_env
from games.angry_birds.levels import EXPERIMENT_LEVEL_SET, LEVEL_SETS, shipped_levels
from games.angry_birds.physics import World
from operators.angry_birds import GreedyPlayer, KnownPlayer, RandomPlayer
from planners.baselines import AlwaysArbiter

TARGETS = {"random": 0.2, "greedy": 3.0}


def players(include_learned: bool) -> dict:
    out = {"random": RandomPlayer, "known": KnownPlayer, "greedy": GreedyPlayer}
    if include_learned:
        from operators.angry_birds_learned import LearnedPlayer

        out["learned"] = LearnedPlayer
    return out


def game_times(name: str, cls, games: int, seed: int, level_set: str) -> dict:
    env = raw_env(level_set=level_set)
    times, shots, steps = [], 0, 0
    for i in range(games):
        ops = {"known_0": cls(), "unknown_0": RandomPlayer()}
        t = time.perf_counter()
        result = run_episode(env, AlwaysArbiter(0), ops, seed=seed + i)
        times.append(time.perf_counter() - t)
        shots += len(result.info["shots"])
        steps += sum(s["steps"] for s in result.info["shots"])
    t = np.array(times)
    return {"benchmark": "angry_birds_game", "player": name, "games": games,
            "level_set": level_set, "load_average_1min": os.getloadavg()[0],
            "mean_s": float(t.mean()), "median_s": float(np.median(t)), "max_s": float(t.max()),
            "shots_per_game": shots / games, "physics_steps_per_game": steps / games,
            "target_s": TARGETS.get(name), "meets_target":
                None if name not in TARGETS else bool(t.mean() < TARGETS[name])}


def physics_rate(shots: int, seed: int, level_set: str) -> dict:
    """Steps per second of World.shoot (callbacks, damage and settling included)."""
    rng = np.random.default_rng(seed)
    levels = shipped_levels(level_set)
    steps, seconds = 0, 0.0
    for _ in range(shots):
        level = levels[int(rng.integers(len(levels)))]
        world = World(level)
        angle, power = float(rng.uniform(5, 70)), float(rng.uniform(0.6, 1.0))
        t = time.perf_counter()
        result = world.shoot(angle, power, record=False)
        seconds += time.perf_counter() - t
        steps += result.steps
    return {"benchmark": "angry_birds_physics", "level_set": level_set,
            "load_average_1min": os.getloadavg()[0], "shots": shots, "steps": steps,
            "steps_per_s": steps / seconds, "ms_per_shot": 1000 * seconds / shots}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--games", type=int, default=20, help="games per player (20)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--shots", type=int, default=200, help="shots for the physics rate")
    parser.add_argument("--learned", action="store_true", help="also time the learned player")
    parser.add_argument("--level-set", choices=LEVEL_SETS, default=EXPERIMENT_LEVEL_SET,
                        help=f"shipped level set ({EXPERIMENT_LEVEL_SET})")
    parser.add_argument("--players", default=None,
                        help="comma list of players to time (default: all)")
    args = parser.parse_args()
    print(json.dumps(physics_rate(args.shots, args.seed, args.level_set)), flush=True)
    chosen = args.players.split(",") if args.players else None
    for name, cls in players(args.learned).items():
        if chosen is None or name in chosen:
            print(json.dumps(game_times(name, cls, args.games, args.seed, args.level_set)),
                  flush=True)


if __name__ == "__main__":
    main()
