"""A log folder is a shared pool: two tournaments recorded into one folder, or a run killed
and resumed, record some episodes twice. ``replay`` drops the copies by episode id, says how
many, and its statistics equal one clean run's."""

from __future__ import annotations

import json
import shutil

from coop_sa.cli import main
from coop_sa.recording.reader import read_logs
from tests.test_tournament_cli import CONFIG


def _summary(capsys, *logs) -> dict:
    assert main(["replay", *map(str, logs), "--summary", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _tournament(config, out, record) -> None:
    assert main(["tournament", str(config), "--out", str(out), "--workers", "1",
                 "--episodes", "10", "--no-progress", "--record", str(record)]) == 0


def test_two_tournaments_into_one_folder_count_once(tmp_path, capsys):
    config = tmp_path / "t.toml"
    config.write_text(CONFIG.replace("sleep = 0.002", "sleep = 0.0"))
    _tournament(config, tmp_path / "clean", tmp_path / "clean-logs")
    _tournament(config, tmp_path / "a", tmp_path / "shared")
    _tournament(config, tmp_path / "b", tmp_path / "shared")
    capsys.readouterr()
    clean = _summary(capsys, tmp_path / "clean-logs")
    shared = _summary(capsys, tmp_path / "shared")
    assert len(read_logs([tmp_path / "shared"])) == 2 * clean["episodes"] == 80
    assert shared["duplicates_dropped"] == 40 and clean["duplicates_dropped"] == 0
    for key in ("episodes", "complete", "steps", "mean_return", "se_return", "arbiters",
                "players"):
        assert shared[key] == clean[key], key
    assert set(shared["arbiters"]) == {"robot", "random"}     # the configured labels
    assert main(["replay", str(tmp_path / "shared"), "--summary"]) == 0
    printed = capsys.readouterr()
    assert "episodes 40 unique (40 complete, 40 duplicate(s) dropped)" in printed.out
    assert "dropped 40 duplicate recording(s)" in printed.err


def test_kill_and_resume_counts_each_episode_once(tmp_path, capsys):
    """A resumed run re-records the episodes that were finished but not stored when the run
    was killed: the salvaged recording of the killed run plus the resumed one hold copies."""
    config = tmp_path / "t.toml"
    config.write_text(CONFIG.replace("sleep = 0.002", "sleep = 0.0"))
    _tournament(config, tmp_path / "clean", tmp_path / "clean-logs")
    _tournament(config, tmp_path / "run", tmp_path / "logs")
    # what the killed run left: a copy of part of its recordings (as if salvaged from .part
    # files by `coop-sa logs recover`) next to the resumed run's own
    files = sorted((tmp_path / "logs").rglob("*.mcap"))
    (tmp_path / "logs" / "salvaged").mkdir()
    for f in files[: len(files) // 2]:
        shutil.copy(f, tmp_path / "logs" / "salvaged" / f.name)
    capsys.readouterr()
    clean = _summary(capsys, tmp_path / "clean-logs")
    resumed = _summary(capsys, tmp_path / "logs")
    assert resumed["duplicates_dropped"] > 0
    for key in ("episodes", "mean_return", "se_return", "arbiters"):
        assert resumed[key] == clean[key], key
    out = tmp_path / "est.toml"
    assert main(["replay", str(tmp_path / "logs"), "--estimate", str(out)]) == 0
    assert f"{resumed['duplicates_dropped']} duplicates" in capsys.readouterr().out


def test_players_are_logged_under_the_names_they_were_built_from(tmp_path, capsys):
    """Two arbiters that build the same class (always the first operator) stay apart, and an
    operator given as module:Class is logged under that name with its keyword arguments."""
    for arbiter in ("uav-always-human", "always-known"):
        assert main(["play", "uav", "--op", "human_0=operators.uav:UAVHuman",
                     "--op", "auto_0=uav-auto", "--op-arg", "auto_0.map=\"default\"",
                     "--arbiter", arbiter, "--games", "3", "--record", str(tmp_path),
                     "--no-progress", "--json"]) == 0
    capsys.readouterr()
    s = _summary(capsys, tmp_path)
    assert set(s["arbiters"]) == {"uav-always-human", "always-known"}
    assert s["episodes"] == 6 and s["duplicates_dropped"] == 0
    ops = read_logs([tmp_path])[0].header["operators"]
    assert ops[0]["source"] == {"name": "operators.uav:UAVHuman", "kwargs": {}}
    assert ops[1]["source"] == {"name": "uav-auto", "kwargs": {"map": "default"}}
