"""What ``play`` and ``replay`` print: the game's metric (UAV petrol, as tournaments score it),
and no interval for one game (never a zero-width one posing as a CI)."""

from __future__ import annotations

import json
import math

import pytest

from coop_sa.cli import main
from coop_sa.stats import mean_ci, mean_se_ci, mean_text

UAV = ["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto", "--arbiter",
       "uav-random", "--no-progress"]


def test_play_uav_reports_petrol_as_the_tournament_scores_it(tmp_path, capsys):
    assert main([*UAV, "--games", "4", "--json", "--no-record"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["metric"] == "petrol" and s["metric_name"] == "petrol"
    # petrol is minus the team reward, game by game
    assert s["values"] == [-r for r in s["rewards"]] and all(v > 0 for v in s["values"])
    assert s["mean_petrol"] == pytest.approx(-s["mean_reward"])
    assert s["ci95"] == pytest.approx(mean_ci(s["values"])[2])
    # the same games in a tournament with metric = "petrol": the same numbers
    config = tmp_path / "t.toml"
    config.write_text('name = "p"\ngame = "uav"\n[operators]\nhuman_0 = "uav-human"\n'
                      'auto_0 = "uav-auto"\n[arbiters]\nr = "uav-random"\n'
                      '[run]\nepisodes = 4\nmetric = "petrol"\n')
    assert main(["tournament", str(config), "--out", str(tmp_path / "out"), "--workers", "1",
                 "--no-progress", "--no-record"]) == 0
    capsys.readouterr()
    store = (tmp_path / "out" / "episodes.jsonl").read_text().splitlines()
    recs = sorted((json.loads(line) for line in store if '"metric"' in line),
                  key=lambda r: r["seed"])
    assert [r["metric"] for r in recs] == s["values"]
    assert main([*UAV, "--games", "3", "--no-record"]) == 0
    out = capsys.readouterr().out
    assert "mean petrol " in out and "mean reward" not in out
    assert main([*UAV, "--games", "3", "--no-record", "--metric", "return"]) == 0
    assert "mean reward -" in capsys.readouterr().out
    assert main([*UAV, "--games", "1", "--no-record", "--metric", "fuel"]) == 2
    assert "metric 'fuel' is not a key" in capsys.readouterr().err


def test_one_game_has_no_interval(capsys):
    assert main([*UAV, "--games", "1", "--no-record"]) == 0
    out = capsys.readouterr().out
    assert "(no interval: 1 game)" in out and "±" not in out and "95% CI" not in out
    assert main([*UAV, "--games", "1", "--no-record", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["ci95"] is None and s["ci95_low"] is None and s["games"] == 1


def test_replay_summary_of_one_episode_has_no_standard_error(tmp_path, capsys):
    assert main([*UAV, "--games", "1", "--record", str(tmp_path)]) == 0
    capsys.readouterr()
    assert main(["replay", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "(no interval: 1 episode) over 1 complete episode\n" in out and "nan" not in out
    assert main(["replay", str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["se_return"] is None


def test_mean_text_and_the_standard_error_by_hand():
    assert mean_text(3.45, 0.635, 20) == "3.450 ± 0.635"
    assert mean_text(4.0, math.nan, 1) == "4.000 (no interval: 1 game)"
    assert mean_text(-20.0, math.nan, 1, "episode", ".4g") == "-20 (no interval: 1 episode)"
    # 1, 2, 3, 4: s = sqrt(5/3), SE = s / 2, half-width t(0.975, 3) = 3.18245 times the SE
    s = mean_se_ci([1.0, 2.0, 3.0, 4.0])
    assert s["n"] == 4 and s["mean"] == 2.5
    assert s["se"] == pytest.approx(math.sqrt(5 / 3) / 2, rel=1e-12)
    assert s["ci95"] == pytest.approx(3.18245 * s["se"], rel=1e-5)
    assert (s["lo"], s["hi"]) == (2.5 - s["ci95"], 2.5 + s["ci95"])
    one = mean_se_ci([7.0])
    assert one["mean"] == 7.0 and all(math.isnan(one[k]) for k in ("se", "ci95", "lo", "hi"))
