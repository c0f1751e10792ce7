"""A small tournament on a local Ray gives the same records as one played in this process."""

from __future__ import annotations

import pytest

from coop_sa.errors import PluginError
from coop_sa.tournament import load_config, run_tournament, summarize

ray = pytest.importorskip("ray")

FX = "tests.tournament_fixture"


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, logging_level="WARNING")
    yield
    ray.shutdown()


def test_ray_backend_matches_in_process(tmp_path, local_ray):
    cfg = load_config({
        "name": "ray-test", "game": f"{FX}:env", "sweep": {"k": [1, 3]},
        "operators": {"human_0": {"name": [f"{FX}:Careful", f"{FX}:Sloppy"]},
                      "robot_0": f"{FX}:Careful"},
        "arbiters": {"robot": {"name": "planners.baselines:AlwaysArbiter", "index": 1},
                     "random": "planners.baselines:RandomArbiter",
                     "last": f"{FX}:LastToRobot"},
        "run": {"episodes": 20, "batch": 7, "baseline": "robot", "metric": "failures"}})
    on_ray = run_tournament(cfg, tmp_path / "ray.jsonl", workers=2, backend="ray",
                            progress=False)
    here = run_tournament(cfg, tmp_path / "here.jsonl", workers=1, progress=False)
    timing = ("plan_seconds", "sim_seconds", "node")   # where and how fast it ran
    assert len(on_ray) == 4 * 3 * 20
    assert all(r["node"] for r in on_ray) and all(r["node"] is None for r in here)
    assert ([{k: v for k, v in r.items() if k not in timing} for r in on_ray]
            == [{k: v for k, v in r.items() if k not in timing} for r in here])
    assert summarize(on_ray, cfg) == summarize(here, cfg)
    assert ray.is_initialized()            # a Ray the caller started is left running


def test_ray_worker_errors_are_one_clear_line(tmp_path, local_ray):
    cfg = load_config({
        "game": f"{FX}:env", "operators": {"human_0": f"{FX}:Careful",
                                           "robot_0": f"{FX}:Careful"},
        "arbiters": {"robot": {"name": "planners.baselines:AlwaysArbiter", "index": 1}},
        "run": {"episodes": 3, "metric": "petrol"}})
    with pytest.raises(PluginError) as info:
        run_tournament(cfg, tmp_path / "s.jsonl", workers=2, backend="ray", progress=False)
    assert "'petrol'" in str(info.value) and "\n" not in str(info.value)
