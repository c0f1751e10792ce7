"""Recording overhead: wall time of an episode played with and without the MCAP recorder.

Target (issue 6): recording costs under 10% of an episode's wall time. For each game the
same seeds are played alternately plain and recorded (to a temporary folder), so both see
the same episodes and the same machine load. Prints one JSON line per game::

    .venv/bin/python benchmarks/recording_overhead.py --episodes 200 --ab-games 10

``model`` (the simple 2-task example sampled by the model game) is nearly free to step, so
there the recorder's fixed cost per file (open, header, summary, footer, rename: ~0.2 ms)
dominates; ``uav`` and ``angry-birds`` are the games people record (with a random arbiter);
``uav-pomcp`` plays the UAV game with the MOMDP-POMCP arbiter of the Figure 6 experiment.
``--per run`` measures the one-file-per-run mode, which has no per-file cost. Results and
where the cost goes: docs/recording.md, "Cost".
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

import numpy as np

from coop_sa.play.episode import run_episode
from coop_sa.recording.recorder import EpisodeRecorder
from planners.baselines import RandomArbiter

TARGET = 0.10


def uav_pomcp_case():
    """The UAV game as the Figure 6 experiment plays it: the MOMDP-POMCP arbiter (300 sims)."""
    from games.uav.arbiters import uav_pomcp_arbiter
    from games.uav.env import env
    from operators.uav import UAVAuto, UAVHuman

    arbiter = uav_pomcp_arbiter({"n_f": 5}, sims=300, c=300.0, rollout="photo-human")
    return ("uav-pomcp", env(n_f=5), lambda: {"human_0": UAVHuman(), "auto_0": UAVAuto()},
            lambda: arbiter)


def model_case():
    from games.model.env import ModelGame, ModelOperator
    game = ModelGame()
    return "model", game, lambda: {a: ModelOperator() for a in game.operator_agents}, None


def uav_case():
    from games.uav.env import env
    from operators.uav import UAVAuto, UAVHuman
    return "uav", env(), lambda: {"human_0": UAVHuman(), "auto_0": UAVAuto()}, None


def angry_birds_case():
    from games.angry_birds.env import raw_env
    from operators.angry_birds import KnownPlayer, RandomPlayer
    return "angry-birds", raw_env(), lambda: {"known_0": KnownPlayer(),
                                              "unknown_0": RandomPlayer()}, None


def _timed(play, *args, **kwargs) -> tuple[float, float, int]:
    """(wall seconds, CPU seconds of this process, steps played) of one episode."""
    t, c = time.perf_counter(), time.process_time()
    result = play(*args, **kwargs)
    return time.perf_counter() - t, time.process_time() - c, len(result.steps)


def measure(name, game, operators, arbiter, episodes: int, seed: int, per: str,
            repeats: int = 3) -> dict:
    """``arbiter``: a factory of the arbiter to play with (None: a random arbiter).

    Each seed is played ``repeats`` times plain and ``repeats`` times recorded, interleaved,
    and each side keeps its fastest time (as ``timeit`` does): on a loaded machine the
    slowest runs measure the other jobs, the fastest the code. The players are built before
    the clock starts, so the times are the episodes' own. The CPU time of the process
    (``time.process_time``, user + system) is kept too: it leaves out the time spent waiting
    for a core, which on a shared machine is most of the noise (a write to the page cache is
    system time and counts)."""
    plain, recorded, cpu_plain, cpu_rec, steps, sizes = [], [], [], [], 0, []
    make_arbiter = arbiter or RandomArbiter
    with tempfile.TemporaryDirectory() as tmp:
        rec = EpisodeRecorder(tmp, game=name, run="bench", per=per)
        run_episode(game, make_arbiter(), operators(), seed=seed)  # warm-up (imports, JIT)
        rec.run_episode(game, make_arbiter(), operators(), seed=seed)
        for i in range(episodes):
            s = seed + 1 + i
            arb, ops = make_arbiter(), operators()
            runs_plain, runs_rec = [], []
            for _ in range(repeats):
                runs_plain.append(_timed(run_episode, game, arb, ops, seed=s))
                runs_rec.append(_timed(rec.run_episode, game, arb, ops, seed=s))
                if per == "episode":
                    sizes.append(rec.last_path.stat().st_size)
            plain.append(min(w for w, _, _ in runs_plain))
            recorded.append(min(w for w, _, _ in runs_rec))
            cpu_plain.append(min(c for _, c, _ in runs_plain))
            cpu_rec.append(min(c for _, c, _ in runs_rec))
            steps += runs_plain[-1][2]
        rec.close()
        if per == "run":
            sizes.append(rec.last_path.stat().st_size / (repeats * episodes + 1))
    p, q = np.array(plain), np.array(recorded)
    overhead = float(q.sum() / p.sum() - 1)
    cpu = float(np.sum(cpu_rec) / np.sum(cpu_plain) - 1)
    return {"benchmark": "recording_overhead", "game": name, "per": per, "episodes": episodes,
            "repeats": repeats,
            "steps_per_episode": steps / episodes, "plain_ms": 1e3 * float(p.mean()),
            "recorded_ms": 1e3 * float(q.mean()),
            "cost_ms_per_episode": 1e3 * float(q.mean() - p.mean()),
            "overhead_fraction": overhead, "file_bytes": float(np.mean(sizes)),
            "cpu_plain_ms": 1e3 * float(np.mean(cpu_plain)),
            "cpu_recorded_ms": 1e3 * float(np.mean(cpu_rec)), "cpu_overhead_fraction": cpu,
            "target_fraction": TARGET, "meets_target": overhead < TARGET,
            "load_average_1min": os.getloadavg()[0],
            "note": "fastest of the repeats per seed, on a shared 2-core machine"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=200, help="episodes of model and uav")
    ap.add_argument("--ab-games", type=int, default=10, help="Angry Birds games")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeats", type=int, default=3, help="runs per seed and side (fastest kept)")
    ap.add_argument("--games", nargs="+",
                    default=["model", "uav", "uav-pomcp", "angry-birds"])
    ap.add_argument("--per", nargs="+", default=["episode", "run"], choices=["episode", "run"],
                    help="recorder file modes to measure")
    args = ap.parse_args()
    cases = {"model": model_case, "uav": uav_case, "uav-pomcp": uav_pomcp_case,
             "angry-birds": angry_birds_case}
    for name in args.games:
        n = args.ab_games if name == "angry-birds" else args.episodes
        for per in args.per:
            print(json.dumps(measure(*cases[name](), n, args.seed, per, args.repeats)),
                  flush=True)


if __name__ == "__main__":
    main()
