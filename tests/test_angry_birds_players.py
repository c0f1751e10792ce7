"""Angry Birds players and plugins: ballistics against pymunk, the known player's clear-shot
rule, the random player's indifference to obstacles, noise, the registry and the CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pymunk
import pytest

from coop_sa.errors import ParameterError, PluginError
from coop_sa.play import registry
from games.angry_birds import env as make_env
from games.angry_birds.ballistics import aim, flight
from games.angry_birds.levels import parse_level
from games.angry_birds.physics import DAMPING, DT, GRAVITY, PIG, V_MAX, World
from games.angry_birds.pieces import BLOCK_TYPE_NAMES as BLOCK_NAMES
from operators.angry_birds import KnownPlayer, RandomPlayer, Shot, first_hit, shots_at

ROOT = Path(__file__).resolve().parents[1]

# One pig behind a stone wall, one in the open on a platform.
WALLED = """<Level>
<Birds><Bird type="BirdRed"/><Bird type="BirdRed"/></Birds>
<Slingshot x="-8" y="-2.5"/>
<GameObjects>
<Block type="SquareHole" material="stone" x="3.0" y="-3.078" rotation="0"/>
<Block type="SquareHole" material="stone" x="3.0" y="-2.236" rotation="0"/>
<Block type="SquareHole" material="stone" x="3.0" y="-1.394" rotation="0"/>
<Pig type="BasicSmall" x="3.8" y="-3.268"/>
<Platform type="Platform" x="6" y="1.0" scaleX="2" scaleY="1"/>
<Pig type="BasicSmall" x="6" y="1.542"/>
</GameObjects>
</Level>"""


def test_flight_matches_pymunk_integration():
    space = pymunk.Space()
    space.gravity, space.damping = (0, GRAVITY), DAMPING
    body = pymunk.Body(1, 1)
    body.position = (-8, -2.5)
    a = math.radians(37.0)
    body.velocity = (0.9 * V_MAX * math.cos(a), 0.9 * V_MAX * math.sin(a))
    space.add(body)
    path = []
    for _ in range(150):
        space.step(DT)
        path.append(tuple(body.position))
    np.testing.assert_allclose(flight((-8, -2.5), 37.0, 0.9, 150), path, atol=1e-9)


def test_aim_passes_through_the_target_on_both_arcs():
    sling, target = (-8.0, -2.5), (5.0, -1.0)
    angles = aim(sling, target, 1.0)
    assert len(angles) == 2 and angles[0] < 45 < angles[1]
    for angle in angles:
        path = flight(sling, angle, 1.0, 400)
        y_at_target = np.interp(target[0], path[:, 0], path[:, 1])
        assert abs(y_at_target - target[1]) < 0.02
    assert aim(sling, (40.0, -3.0), 0.3) == []


def _obs(level_text: str) -> dict:
    e = make_env(level=parse_level(level_text, source="walled.xml"))
    e.reset(seed=0)
    return e.observe("known_0")


def test_first_hit_sees_the_wall():
    obs = _obs(WALLED)
    from games.angry_birds.env import scene_from_observation

    world = World(*scene_from_observation(obs))
    low = shots_at(world.slingshot, (3.8, -3.268), (1.0,))[0]
    shape, _ = first_hit(world, low, world.slingshot)
    assert world.pieces[shape].kind != PIG  # the low arc meets the stone wall
    open_pig = shots_at(world.slingshot, (6.0, 1.542), (1.0,))[0]
    shape, _ = first_hit(world, open_pig, world.slingshot)
    assert world.pieces[shape].kind == PIG
    assert isinstance(low, Shot)


def test_known_takes_only_clear_shots_and_random_does_not_care():
    obs = _obs(WALLED)
    from games.angry_birds.env import scene_from_observation

    known = KnownPlayer(angle_noise=0, power_noise=0)
    rand = RandomPlayer(angle_noise=0, power_noise=0)
    known.reset(np.random.default_rng(1))
    rand.reset(np.random.default_rng(1))
    world = World(*scene_from_observation(obs))
    known_hits, random_hits = [], []
    for _ in range(40):
        for player, hits in ((known, known_hits), (rand, random_hits)):
            angle, power = player.act(obs)
            shot = Shot(float(angle), float(power), (8.5, 0), "low")
            shape, _ = first_hit(world, shot, world.slingshot)
            hits.append(shape is not None and world.pieces.get(shape) is not None
                        and world.pieces[shape].kind == PIG)
    assert all(known_hits)
    # the random player picks the walled pig about half the time, low or high arc;
    # P(no blocked shot in 40) is about 0.75**40 < 1e-4
    assert not all(random_hits)


def test_noise_is_seeded_and_bounded():
    obs = _obs(WALLED)
    a, b = RandomPlayer(angle_noise=2.0, power_noise=0.1), RandomPlayer(2.0, 0.1)
    a.reset(np.random.default_rng(5))
    b.reset(np.random.default_rng(5))
    shots_a = np.array([a.act(obs) for _ in range(50)])
    shots_b = np.array([b.act(obs) for _ in range(50)])
    np.testing.assert_array_equal(shots_a, shots_b)
    assert np.all(shots_a[:, 1] <= 1.0) and np.all(shots_a[:, 0] >= -20)
    exact = RandomPlayer(0, 0)
    exact.reset(np.random.default_rng(5))
    powers = np.array([exact.act(obs)[1] for _ in range(20)])
    assert np.all(powers == 1.0) and np.std(shots_a[:, 1]) > 0
    with pytest.raises(ParameterError):
        RandomPlayer(angle_noise=-1)


def test_registry_names():
    for name in ("known", "random", "greedy"):
        assert callable(registry.resolve("operators", name))
    assert registry.resolve("arbiters", "always-unknown")().index == 1
    assert registry.resolve("arbiters", "always-known")().index == 0
    assert callable(registry.resolve("games", "angry-birds"))
    cls = registry.resolve("operators", "operators.angry_birds:RandomPlayer")
    assert cls is RandomPlayer
    with pytest.raises(PluginError, match="unknown operator 'no-such-player'"):
        registry.resolve("operators", "no-such-player")


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "coop_sa.cli", *args], capture_output=True,
                          text=True, timeout=120, cwd=ROOT)


def test_play_json_summary():
    proc = _cli("play", "angry-birds", "--known", "known", "--unknown", "random",
                "--arbiter", "alternate", "--games", "3", "--seed", "4", "--json",
                "--no-progress")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary["games"] == 3
    assert summary["ci95"] >= 0 and summary["mean_pigs"] == summary["mean_reward"]
    again = json.loads(_cli("play", "angry-birds", "--known", "known", "--unknown", "random",
                            "--arbiter", "alternate", "--games", "3", "--seed", "4", "--json",
                            "--no-progress").stdout)
    assert again == summary


def test_play_by_module_path_and_clear_plugin_errors():
    proc = _cli("play", "angry-birds", "--known", "operators.angry_birds:KnownPlayer",
                "--unknown", "random", "--games", "1", "--json", "--no-progress")
    assert proc.returncode == 0, proc.stderr
    for bad, words in (("no-such-player", "unknown operator 'no-such-player'"),
                       ("collections:OrderedDict", "does not fit"),
                       ("nosuchmodule:X", "cannot import module 'nosuchmodule'")):
        proc = _cli("play", "angry-birds", "--known", bad, "--unknown", "random",
                    "--games", "1")
        lines = proc.stderr.strip().splitlines()
        assert proc.returncode == 2 and len(lines) == 1 and words in lines[0], proc.stderr


def test_example_plugin_package_by_path(tmp_path):
    """The examples/ player plays from the CLI (by module path; installed, by its entry point
    name ``lowest-pig``, see docs/angry_birds.md)."""
    import os

    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(ROOT / "examples" / "angry_birds_player" / "src")]
        + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    proc = subprocess.run([sys.executable, "-m", "coop_sa.cli", "play", "angry-birds",
                           "--known", "ab_example_player.player:LowestPigPlayer",
                           "--unknown", "random", "--games", "2", "--json", "--no-progress"],
                          capture_output=True, text=True, timeout=120, cwd=ROOT, env=env)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["games"] == 2


def test_example_plugin_by_entry_point_when_installed():
    from importlib.metadata import entry_points

    if not any(ep.name == "lowest-pig" for ep in entry_points(group="coop_sa.operators")):
        pytest.skip("examples/angry_birds_player is not installed (pip install -e it)")
    proc = _cli("play", "angry-birds", "--known", "lowest-pig", "--unknown", "random",
                "--arbiter", "always-known", "--games", "2", "--json", "--no-progress")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["operators"]["known_0"] == ["lowest-pig"]


def _competition_observation(index: int = 0):
    from games.angry_birds.levels import shipped_level_paths

    e = make_env(level=shipped_level_paths("competition")[index])
    e.reset(seed=0)
    e.step(0)
    return e.observe("known_0")


def test_greedy_shortlist_takes_each_strategy_in_turn():
    from games.angry_birds.env import scene_from_observation
    from operators.angry_birds import GreedyPlayer

    obs = _competition_observation(0)   # level-01 has a TNT box near pigs
    world = World(*scene_from_observation(obs))
    player = GreedyPlayer(simulate=8)
    scored = player.candidates(obs, world)
    kinds = {shot.kind for _, shot in scored}
    assert {"pig", "support", "tnt"} <= kinds
    short = player.shortlist(scored)
    assert len(short) == 8
    first = [shot.kind for shot in short[:len(kinds)]]
    assert set(first) == kinds                      # one of every strategy before seconds
    for kind in kinds:                              # and the best-ranked of each
        best = next(shot for _, shot in scored if shot.kind == kind)
        assert best in short


def test_greedy_weak_points_are_under_pigs_columns_and_tops():
    from operators.angry_birds import GreedyPlayer

    obs = _competition_observation(1)
    blocks = np.asarray(obs["blocks"])[np.asarray(obs["block_mask"]) > 0]
    pigs = np.asarray(obs["pigs"])[np.asarray(obs["pig_mask"]) > 0]
    points = GreedyPlayer.weak_points(blocks, pigs)
    xy = {(round(x, 6), round(y, 6)) for x, y in points}
    standing = [r for r in blocks if abs(abs(math.sin(r[4])) - 1) < 0.1 and r[0] ==
                list(BLOCK_NAMES).index("RectSmall")]
    assert standing
    for r in standing:   # the upper third of every column
        assert (round(r[2], 6), round(r[3] + 0.85 / 6, 6)) in xy
    assert (round(blocks[np.argmax(blocks[:, 3]), 2], 6),
            round(blocks[np.argmax(blocks[:, 3]), 3], 6)) in xy   # the highest block


def test_greedy_takes_the_shot_that_simulates_best():
    """Without noise and without the robustness stage, the chosen shot is the shortlisted
    one with the most simulated kills (first of equals)."""
    from games.angry_birds.env import scene_from_observation
    from operators.angry_birds import GreedyPlayer

    obs = _competition_observation(2)
    level, scene = scene_from_observation(obs)
    player = GreedyPlayer(angle_noise=0, power_noise=0, simulate=6, robust=0)
    player.reset(np.random.default_rng(0))
    angle, power = player.act(obs)
    short = player.shortlist(player.candidates(obs, World(level, scene)))
    outcomes = [player._outcome(level, scene, s.angle, s.power) for s in short]
    best = short[max(range(len(short)), key=lambda i: (outcomes[i], -i))]
    assert (angle, power) == (best.angle, best.power)


def test_greedy_rejects_bad_budgets():
    from operators.angry_birds import GreedyPlayer

    for kwargs in ({"simulate": -1}, {"robust": -1}, {"sim_time": 0}):
        with pytest.raises(ParameterError):
            GreedyPlayer(**kwargs)


@pytest.mark.slow
def test_greedy_beats_known_on_competition_levels():
    """Paired by seed (same level, same noise stream): greedy kills more pigs than known;
    the lower end of the paired 95% t interval is above 0 (30 games)."""
    from scipy import stats

    from coop_sa.play.episode import run_episode
    from operators.angry_birds import GreedyPlayer
    from planners.baselines import AlwaysArbiter

    e = make_env(level_set="competition")
    diffs = []
    for seed in range(2000, 2030):
        totals = []
        for player in (GreedyPlayer(), KnownPlayer()):
            r = run_episode(e, AlwaysArbiter(0), {"known_0": player,
                                                  "unknown_0": RandomPlayer()}, seed=seed)
            totals.append(r.total_reward)
        diffs.append(totals[0] - totals[1])
    d = np.array(diffs)
    low = d.mean() - stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / math.sqrt(len(d))
    assert low > 0, (d.mean(), low)
