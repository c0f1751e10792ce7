"""``coop-sa tournament`` end to end: SIGKILL in the middle, restart, the same table as an
uninterrupted run; a bad config is one line on stderr and exit status 2."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from coop_sa.cli import main

ROOT = Path(__file__).resolve().parent.parent
FX = "tests.tournament_fixture"
EPISODES = 150
CELLS, ARBITERS = 2, 2

CONFIG = f"""
name = "kill-test"
game = "{FX}:env"

[game_params]
robot = 0.6
sleep = 0.002          # per operator step, so that the run lasts a few seconds

[sweep]
k = [2, 3]

[operators]
human_0 = {{ name = "{FX}:Sloppy" }}
robot_0 = "{FX}:Careful"

[arbiters]
robot = {{ name = "planners.baselines:AlwaysArbiter", index = 1 }}
random = {{ name = "planners.baselines:RandomArbiter" }}

[run]
episodes = {EPISODES}
seed = 3
metric = "return"
baseline = "robot"
batch = 10
"""


def cli(config: Path, out: Path, *extra: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen(
        [sys.executable, "-c", "import sys; from coop_sa.cli import main; sys.exit(main())",
         "tournament", str(config), "--out", str(out), "--workers", "2", "--no-progress",
         "--record", str(out / "logs"), *extra],
        cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        start_new_session=True)   # its own process group: the kill takes the workers too


def lines(path: Path) -> int:
    return len(path.read_text().splitlines()) if path.exists() else 0


def test_sigkill_then_restart_gives_the_uninterrupted_table(tmp_path):
    config = tmp_path / "kill.toml"
    config.write_text(CONFIG)
    total = CELLS * ARBITERS * EPISODES

    reference = cli(config, tmp_path / "ref")
    out, err = reference.communicate(timeout=300)
    assert reference.returncode == 0, err.decode()
    assert lines(tmp_path / "ref" / "episodes.jsonl") == 1 + total

    victim_out = tmp_path / "killed"
    victim = cli(config, victim_out)
    store = victim_out / "episodes.jsonl"
    deadline = time.monotonic() + 240
    while lines(store) < 1 + total // 4 and time.monotonic() < deadline:
        assert victim.poll() is None, victim.communicate()[1].decode()
        time.sleep(0.05)
    os.killpg(victim.pid, signal.SIGKILL)
    victim.wait(timeout=60)
    assert victim.returncode == -signal.SIGKILL
    played = lines(store) - 1
    assert 0 < played < total, played                  # killed in the middle
    assert not (victim_out / "summary.json").exists()

    again = cli(config, victim_out)
    out, err = again.communicate(timeout=300)
    assert again.returncode == 0, err.decode()
    assert lines(store) == 1 + total                   # only the missing episodes were played
    for name in ("summary.json", "summary.csv"):
        assert (victim_out / name).read_text() == (tmp_path / "ref" / name).read_text(), name
    rows = json.loads((victim_out / "summary.json").read_text())
    assert [(r["k"], r["arbiter"], r["runs"]) for r in rows] == [
        (k, a, EPISODES) for k in (2, 3) for a in ("robot", "random")]
    assert (victim_out / "return_vs_k.png").read_bytes()[:4] == b"\x89PNG"
    assert "diff vs baseline" in out.decode()


def test_bad_config_is_one_line_and_status_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(CONFIG.replace('baseline = "robot"', 'baseline = "oracle"'))
    assert main(["tournament", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "baseline 'oracle' is not among the arbiters" in err[0]
    assert main(["tournament", str(tmp_path / "absent.toml")]) == 2
    good = tmp_path / "good.toml"
    good.write_text(CONFIG)
    assert main(["tournament", str(good), "--episodes", "0"]) == 2
    assert "--episodes must be >= 1" in capsys.readouterr().err


def test_episodes_option_and_in_process_run(tmp_path, capsys):
    config = tmp_path / "small.toml"
    config.write_text(CONFIG.replace("sleep = 0.002", "sleep = 0.0"))
    out = tmp_path / "o"
    assert main(["tournament", str(config), "--out", str(out), "--workers", "1",
                 "--episodes", "12", "--no-progress", "--record", str(tmp_path / "logs")]) == 0
    rows = json.loads((out / "summary.json").read_text())
    assert all(r["runs"] == 12 for r in rows) and len(rows) == 4
    # every episode played was recorded, with its cell and arbiter, in per-batch files
    from coop_sa.recording.reader import read_logs

    episodes = read_logs([tmp_path / "logs"])
    assert len(episodes) == 48
    labels = sorted({(json.dumps(e.header["meta"]["cell"], sort_keys=True),
                      e.header["meta"]["arbiter_label"]) for e in episodes})
    assert len(labels) == 4
    timing = json.loads((out / "timing.json").read_text())
    assert timing["robot"]["episodes"] == 24
    assert "planning" in capsys.readouterr().out
