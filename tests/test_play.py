"""``coop-sa play`` on the model game: it records every episode by default (--record DIR),
passes --arbiter-arg to the arbiter, and its mean matches the exact value of the policy."""

from __future__ import annotations

import json

import pytest

from coop_sa.cli import main
from coop_sa.recording.reader import read_logs


@pytest.fixture
def spec(tmp_path, capsys):
    path = tmp_path / "simple.toml"
    assert main(["spec", "simple", "--k", "2"]) == 0
    path.write_text(capsys.readouterr().out)
    return path


def play(spec, *extra):
    return ["play", "model", "--game-arg", f"spec={spec}", "--op", "human_0=model-operator",
            "--op", "robot_0=model-operator", "--no-progress", "--json", *extra]


def test_play_records_each_episode(spec, tmp_path, capsys):
    logs = tmp_path / "logs"
    assert main(play(spec, "--arbiter", "alternate", "--games", "5", "--record",
                     str(logs))) == 0
    summary = json.loads(capsys.readouterr().out)
    episodes = read_logs([logs])
    assert len(episodes) == 5 and summary["games"] == 5
    assert sorted(e.header["seed"] for e in episodes) == [0, 1, 2, 3, 4]
    assert sorted(e.total_reward for e in episodes) == sorted(summary["rewards"])
    # --no-record writes nothing
    assert main(play(spec, "--arbiter", "alternate", "--games", "2", "--no-record",
                     "--record", str(tmp_path / "none"))) == 0
    assert not (tmp_path / "none").exists()


def test_arbiter_args_reach_the_arbiter(spec, capsys):
    """AlwaysArbiter(index=1) puts the robot in control: the expected return is
    -5 * 0.3 - 20 * 0.35 = -8.5, and each game is -0, -5, -20 or -25."""
    assert main(play(spec, "--arbiter", "planners.baselines:AlwaysArbiter", "--arbiter-arg",
                     "index=1", "--games", "400", "--no-record")) == 0
    summary = json.loads(capsys.readouterr().out)
    assert set(summary["rewards"]) <= {0.0, -5.0, -20.0, -25.0}
    se = summary["ci95"] / 1.966   # t quantile for 399 degrees of freedom
    assert abs(summary["mean_reward"] + 8.5) < 4 * se
    assert main(play(spec, "--arbiter", "planners.baselines:AlwaysArbiter", "--arbiter-arg",
                     "colour=1", "--games", "1", "--no-record")) == 2
    assert "rejected its arguments ['colour']" in capsys.readouterr().err
