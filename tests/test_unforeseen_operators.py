"""Operators the model did not foresee (docs/uav.md): the docs' own pilot, a plugin named
``tour_pilot:TourPilot``, flies W1 -> W4 -> W2 -> W3 with random moves. Under every
model-based UAV arbiter that runs on the default map, 50 episodes finish and the mismatches
are counted and printed; a tournament over it finishes and prints its table."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

from coop_sa.cli import main
from coop_sa.recording.reader import read_logs

DOC = (Path(__file__).resolve().parents[1] / "docs" / "uav.md").read_text()
SECTION = DOC[DOC.index("## Operators the model did not foresee"):
              DOC.index("## Reproducing Figure 6")]
# uav-exact's belief tree does not fit the default map (docs/uav.md): it has its own test
ARBITERS = {"uav-pomcp": ["--arbiter-arg", "sims=30"], "uav-qmdp": [], "uav-mdp-vi": [],
            "uav-momdp-dp": [], "uav-oracle": []}


@pytest.fixture
def pilot_dir(tmp_path, monkeypatch):
    (tmp_path / "tour_pilot.py").write_text(re.findall(r"```python\n(.*?)```", SECTION,
                                                       re.S)[0])
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [*sys.path, str(tmp_path)])
    sys.modules.pop("tour_pilot", None)
    return tmp_path


def play(capsys, arbiter: str, *extra: str, slot: str = "human_0") -> dict:
    other = "auto_0=uav-auto" if slot == "human_0" else "human_0=uav-human"
    assert main(["play", "uav", "--op", f"{slot}=tour_pilot:TourPilot", "--op", other,
                 "--arbiter", arbiter, *extra, "--games", "50", "--no-record",
                 "--no-progress", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("arbiter", sorted(ARBITERS))
def test_every_model_based_uav_arbiter_survives_the_pilot(pilot_dir, capsys, arbiter):
    summary = play(capsys, arbiter, *ARBITERS[arbiter])
    counts = summary["model_mismatches"]
    assert summary["games"] == 50 and len(counts) == 50
    if arbiter == "uav-oracle":         # it reads the truth: nothing to mismatch
        assert set(counts) == {0}
    else:                               # the pilot leaves the model's path in every episode
        assert min(counts) >= 1


def test_pilot_as_the_autonomy_printed_and_recorded(pilot_dir, capsys):
    """The count is printed and is in every episode's MCAP record; the logs carry the true
    profiles (human=normal/fatigued in the belief, {"human": ...} per step)."""
    logs = pilot_dir / "logs"
    assert main(["play", "uav", "--op", "human_0=uav-human", "--op",
                 "auto_0=tour_pilot:TourPilot", "--arbiter", "uav-qmdp", "--arbiter-arg",
                 "on_mismatch=keep", "--games", "50", "--record", str(logs),
                 "--no-progress"]) == 0
    out = capsys.readouterr().out
    hit = re.search(r"model mismatches: (\d+) of 50 episodes had any \((\d+) ", out)
    assert hit and int(hit.group(1)) >= 1, out
    episodes = read_logs([logs])
    counts = [e.end["info"]["model_mismatches"] for e in episodes]
    assert len(counts) == 50 and all(e.complete for e in episodes)
    assert sum(c > 0 for c in counts) == int(hit.group(1)) and sum(counts) == int(hit.group(2))
    first = episodes[0]
    assert set(first.beliefs[0]["belief"]) == {"human=normal", "human=fatigued"}
    assert first.true_profiles(first.steps[0])[0] == {"human": "normal", "auto": "nominal"}


def test_tournament_over_the_pilot_prints_its_table(pilot_dir, capsys):
    config = re.findall(r"```toml\n(.*?)```", SECTION, re.S)[0]
    fast = config.replace('name = "uav-pomcp" }', 'name = "uav-pomcp", sims = 30 }')
    assert fast != config
    (pilot_dir / "tour.toml").write_text(fast)
    assert main(["tournament", str(pilot_dir / "tour.toml"), "--episodes", "6", "--workers",
                 "1", "--out", str(pilot_dir / "out"), "--no-record", "--no-progress"]) == 0
    out = capsys.readouterr().out
    for label in ("mdp", "qmdp", "momdp", "momdp-exact", "oracle"):
        assert re.search(rf"^\s*{re.escape(label)}\b", out, re.M), (label, out)
    assert re.search(r"^momdp: model mismatches: 6 of 6 episodes had any", out, re.M), out
    rows = json.loads((pilot_dir / "out" / "summary.json").read_text())
    assert {r["runs"] for r in rows} == {6} and len(rows) == 5


def test_exact_arbiter_survives_the_pilot_on_a_small_map(pilot_dir, capsys):
    """W1 . W2, the pilot photographing W2 first: at least 2 + 1 + 2 + 1 steps, so every
    episode outlasts horizon 3 and goes on with a receding horizon."""
    (pilot_dir / "tiny.txt").write_text("start: W1\n1.2\n")
    assert main(["play", "uav", "--game-arg", "map=tiny.txt", "--op",
                 "human_0=tour_pilot:TourPilot", "--op-arg", "human_0.order=[2, 1]", "--op",
                 "auto_0=uav-auto", "--arbiter", "uav-exact", "--arbiter-arg", "horizon=3",
                 "--games", "50", "--no-record", "--no-progress", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["games"] == 50 and sum(c > 0 for c in summary["model_mismatches"]) >= 1
