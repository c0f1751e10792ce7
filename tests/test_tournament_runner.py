"""The tournament runner: common random numbers, exact expectations, caching, resuming, errors,
and the same records from one process as from a pool of spawned workers."""

from __future__ import annotations

import json
import math

import pytest

from coop_sa.errors import CoopSAError, PluginError
from coop_sa.tournament import load_config, run_tournament, summarize
from tests.tournament_fixture import LastToRobot

FX = "tests.tournament_fixture"
ALWAYS = "planners.baselines:AlwaysArbiter"
TIMING = ("plan_seconds", "sim_seconds")


def cfg_dict(**run) -> dict:
    return {
        "name": "unit", "game": f"{FX}:env", "game_params": {"robot": 0.6},
        "sweep": {"k": [1, 2]},
        "operators": {"human_0": f"{FX}:Careful", "robot_0": f"{FX}:Careful"},
        "arbiters": {"human": {"name": ALWAYS, "index": 0},
                     "robot": {"name": ALWAYS, "index": 1},
                     "last": {"name": f"{FX}:LastToRobot"}},
        "run": {"episodes": 40, "metric": "return", "baseline": "robot", **run},
    }


def strip(records):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in records]


def by_seed(records, k, arbiter):
    return {r["seed"]: r for r in records if r["cell"]["k"] == k and r["arbiter"] == arbiter}


def test_records_have_the_contract_fields_and_order(tmp_path):
    cfg = load_config(cfg_dict(episodes=5, seed=10))
    recs = run_tournament(cfg, tmp_path / "s.jsonl", workers=1, progress=False)
    assert len(recs) == 2 * 3 * 5
    assert [(r["cell"]["k"], r["arbiter"], r["seed"]) for r in recs[:6]] == [
        (1, "human", s) for s in range(10, 15)] + [(1, "robot", 10)]
    r = recs[0]
    assert set(r) >= {"cell", "arbiter", "seed", "metric", "return", "info", *TIMING}
    assert r["metric"] == r["return"] and r["plan_seconds"] >= 0 and r["sim_seconds"] >= 0
    assert r["info"]["draws"] == 1                        # numpy ints stored as plain JSON
    assert json.loads(json.dumps(recs)) == recs


def test_common_random_numbers(tmp_path):
    recs = run_tournament(load_config(cfg_dict(episodes=200)), tmp_path / "s.jsonl",
                          workers=1, progress=False)
    human, robot, last = (by_seed(recs, 1, a) for a in ("human", "robot", "last"))
    # the same hidden human for every arbiter, seed by seed
    for k in (1, 2):
        profiles = [{r["info"]["human_profile"] for r in (by_seed(recs, k, a)[s]
                                                          for a in ("human", "robot", "last"))}
                    for s in range(200)]
        assert all(len(p) == 1 for p in profiles)
    # k = 1: LastToRobot hands task 1 to the robot, so it is the robot arbiter, draw for draw
    assert all(last[s]["metric"] == robot[s]["metric"] for s in range(200))
    # the same uniform decides whoever acts: an expert human (0.9) fails only where the robot
    # (0.6) fails too, and the robot succeeds wherever a novice (0.5) does
    for s in range(200):
        h_fail, r_fail = human[s]["info"]["failures"], robot[s]["info"]["failures"]
        if human[s]["info"]["human_profile"] == "expert":
            assert h_fail <= r_fail
        else:
            assert r_fail <= h_fail
    rows = summarize(recs, load_config(cfg_dict(episodes=200)))
    last_k1 = next(r for r in rows if r["k"] == 1 and r["arbiter"] == "last")
    assert last_k1["diff_mean"] == 0.0 and last_k1["diff_ci95"] == 0.0


def test_means_match_the_exact_expectations(tmp_path):
    """k = 2, robot 0.6, human 0.5/0.9 (prior 0.5, so 0.7 on average); fail -5, last -20.
    E[return]: robot -5*0.4 - 20*0.4 = -10; human -5*0.3 - 20*0.3 = -7.5;
    last-to-robot -5*0.3 - 20*0.4 = -9.5. Tolerance: 4 standard errors of the exact sd."""
    n = 600
    recs = run_tournament(load_config(cfg_dict(episodes=n)), tmp_path / "s.jsonl",
                          workers=1, progress=False)
    rows = {r["arbiter"]: r for r in summarize(recs, load_config(cfg_dict(episodes=n)))
            if r["k"] == 2}
    exact = {"robot": (-10.0, 25 * 0.24 + 400 * 0.24),
             "human": (-7.5, 25 * 0.21 + 400 * 0.21),
             "last": (-9.5, 25 * 0.21 + 400 * 0.24)}
    for label, (mean, var) in exact.items():
        assert abs(rows[label]["mean"] - mean) < 4 * math.sqrt(var / n), label
        assert rows[label]["runs"] == n


def test_models_are_built_once_per_worker_and_cell(tmp_path):
    LastToRobot.built.clear()
    cfg = load_config(cfg_dict(episodes=30, batch=4))    # 8 batches per (cell, arbiter)
    run_tournament(cfg, tmp_path / "s.jsonl", workers=1, progress=False)
    assert sorted(p["k"] for p in LastToRobot.built) == [1, 2]
    assert all(p["robot"] == 0.6 for p in LastToRobot.built)   # got the cell's game_params


def test_pool_of_spawned_workers_gives_the_same_records(tmp_path):
    cfg = load_config(cfg_dict(episodes=25, batch=6))
    serial = run_tournament(cfg, tmp_path / "a.jsonl", workers=1, progress=False)
    pooled = run_tournament(cfg, tmp_path / "b.jsonl", workers=2, progress=False)
    assert strip(pooled) == strip(serial)
    assert summarize(pooled, cfg) == summarize(serial, cfg)


def test_resume_cuts_a_partial_line_and_plays_only_what_is_missing(tmp_path):
    store = tmp_path / "s.jsonl"
    run_tournament(load_config(cfg_dict(episodes=10)), store, workers=1, progress=False)
    lines = store.read_text().splitlines()
    assert len(lines) == 1 + 2 * 3 * 10 and json.loads(lines[0])["coop_sa_tournament"] == 1
    with store.open("a") as fh:                           # a kill in the middle of a write
        fh.write(lines[5][: len(lines[5]) // 2])
    LastToRobot.built.clear()
    cfg = load_config(cfg_dict(episodes=20))
    resumed = run_tournament(cfg, store, workers=1, progress=False)
    fresh = run_tournament(cfg, tmp_path / "fresh.jsonl", workers=1, progress=False)
    assert strip(resumed) == strip(fresh)
    assert len(store.read_text().splitlines()) == 1 + 2 * 3 * 20   # nothing played twice
    # fewer episodes than stored: only those seeds come back
    fewer = run_tournament(load_config(cfg_dict(episodes=3)), store, workers=1, progress=False)
    assert len(fewer) == 2 * 3 * 3 and max(r["seed"] for r in fewer) == 2


def test_store_of_another_config_is_refused(tmp_path):
    store = tmp_path / "s.jsonl"
    run_tournament(load_config(cfg_dict(episodes=2)), store, workers=1, progress=False)
    other = cfg_dict(episodes=2)
    other["arbiters"]["human"]["index"] = 1
    with pytest.raises(CoopSAError, match="another config"):
        run_tournament(load_config(other), store, workers=1, progress=False)
    store.write_text("not json\n")
    with pytest.raises(CoopSAError, match="not a coop-sa tournament store"):
        run_tournament(load_config(cfg_dict(episodes=2)), store, workers=1, progress=False)


@pytest.mark.parametrize("change, words", [
    ({"run": {"episodes": 2, "metric": "petrol"}}, ["'petrol'", "failures", "episode_info"]),
    ({"operators": {"human_0": f"{FX}:Careful"}}, ["robot_0", "missing"]),
    ({"operators": {"human_0": f"{FX}:Careful", "robot_0": f"{FX}:Careful",
                    "ghost_0": f"{FX}:Careful"}}, ["ghost_0", "unknown"]),
    ({"arbiters": {"bad": {"name": f"{FX}:Broken"}}}, ["broken arbiter", "seed 0", "'bad'"]),
    ({"arbiters": {"bad": {"name": ALWAYS, "speed": 3}}}, ["rejected", "speed"]),
    ({"game_params": {"colour": "red"}}, ["game", "rejected", "colour"]),
    ({"run": {"episodes": 2, "metric": "human_profile"}}, ["not a number"]),
])
def test_errors_inside_episodes_are_user_errors(tmp_path, change, words):
    raw = cfg_dict(episodes=2)
    raw.update(change)
    if "arbiters" in change:
        raw["run"]["baseline"] = "bad"
    with pytest.raises(PluginError) as info:
        run_tournament(load_config(raw), tmp_path / "s.jsonl", workers=1, progress=False)
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_worker_errors_cross_the_process_pool(tmp_path):
    raw = cfg_dict(episodes=2, metric="petrol")
    with pytest.raises(PluginError, match="'petrol'"):
        run_tournament(load_config(raw), tmp_path / "s.jsonl", workers=2, progress=False)


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_the_fixture_is_a_valid_pettingzoo_game():
    from pettingzoo.test import api_test, seed_test

    from tests.tournament_fixture import env

    api_test(env(k=3), num_cycles=30)
    seed_test(lambda: env(k=3), num_cycles=10)
