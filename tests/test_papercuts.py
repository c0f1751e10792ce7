"""Small things issue 12 met on the way: help texts, bounded intervals, play's import path."""

from __future__ import annotations

import json

import pytest

from coop_sa.cli import build_parser, main
from coop_sa.cli.play import bounded


def test_help_texts_say_what_is_true(capsys):
    for command in ("play", "tournament"):
        with pytest.raises(SystemExit):
            build_parser().parse_args([command, "--help"])
        text = capsys.readouterr().out
        assert "%%" not in text and "one file per episode (default)" not in text
    with pytest.raises(SystemExit):
        build_parser().parse_args(["play", "--help"])
    assert "default for this command: run" in " ".join(capsys.readouterr().out.split())


def test_interval_respects_the_metric_bounds():
    assert bounded(2.0, 4.303, (0, 6)) == (0.0, 6.0)
    assert bounded(-8.0, 1.0, None) == (-9.0, -7.0)


def test_play_finds_a_plugin_in_the_current_folder(tmp_path, monkeypatch, capsys):
    (tmp_path / "here_arbiter.py").write_text(
        "from planners.baselines import AlwaysArbiter\n\n"
        "class Robot(AlwaysArbiter):\n    def __init__(self):\n        super().__init__(1)\n")
    monkeypatch.chdir(tmp_path)
    assert main(["play", "model", "--op", "human_0=model-operator", "--op",
                 "robot_0=model-operator", "--arbiter", "here_arbiter:Robot", "--games", "2",
                 "--no-record", "--no-progress", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["games"] == 2
