"""Tournaments that survive kills and each other: workers die with their parent, a second run
on one store is refused while the first holds it, recordings of a killed and resumed run hold
each episode exactly once, and a store made by other code is refused."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from coop_sa.cli import main
from coop_sa.recording.reader import read_logs
from tests.procs import alive, children, kill

ROOT = Path(__file__).resolve().parent.parent
FX = "tests.tournament_fixture"
EPISODES = 120

CONFIG = f"""
name = "safety"
game = "{FX}:env"

[game_params]
sleep = 0.003

[sweep]
k = [2, 3]

[operators]
human_0 = "{FX}:Sloppy"
robot_0 = "{FX}:Careful"

[arbiters]
robot = {{ name = "planners.baselines:AlwaysArbiter", index = 1 }}
random = "planners.baselines:RandomArbiter"

[run]
episodes = {EPISODES}
batch = 6
"""
TOTAL = 2 * 2 * EPISODES


def start(config: Path, out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "coop_sa.cli", "tournament", str(config), "--out", str(out),
         "--workers", "2", "--no-progress", *extra],
        cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)}, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, start_new_session=True)


def stored(out: Path) -> int:
    store = out / "episodes.jsonl"
    return len(store.read_text().splitlines()) - 1 if store.exists() else 0


def wait_for(out: Path, n: int, proc: subprocess.Popen, seconds: float = 120) -> None:
    deadline = time.monotonic() + seconds
    while stored(out) < n:
        assert proc.poll() is None, proc.communicate()[1].decode()
        assert time.monotonic() < deadline, "the run made no progress"
        time.sleep(0.05)


@pytest.fixture
def config(tmp_path):
    path = tmp_path / "safety.toml"
    path.write_text(CONFIG)
    return path


@pytest.fixture
def started():
    """Every process a test starts, killed (with its group) at teardown."""
    procs: list[subprocess.Popen] = []
    yield procs
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def test_sigkill_of_the_parent_leaves_no_worker(tmp_path, config, started):
    out = tmp_path / "o"
    run = start(config, out)
    started.append(run)
    wait_for(out, 12, run)
    workers = children(run.pid)
    assert len(workers) >= 2, workers          # the pool's processes (and its helpers)
    os.kill(run.pid, signal.SIGKILL)           # the parent only, not its process group
    run.wait(timeout=30)
    time.sleep(5)
    left = [pid for pid in workers if alive(pid)]
    kill(left)
    assert left == []


def test_second_run_is_refused_and_a_resumed_run_records_each_episode_once(
        tmp_path, config, started, capsys):
    out = tmp_path / "o"
    first = start(config, out)
    started.append(first)
    wait_for(out, 12, first)
    assert main(["tournament", str(config), "--out", str(out), "--workers", "1",
                 "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"(pid {first.pid})" in err[0] and "--wait" in err[0], err
    os.kill(first.pid, signal.SIGKILL)
    first.wait(timeout=30)
    partial = stored(out)
    assert 0 < partial < TOTAL

    again = start(config, out)
    started.append(again)
    _, err_text = again.communicate(timeout=300)
    assert again.returncode == 0, err_text.decode()
    assert f"resuming: {partial} of {TOTAL} episodes found in the store" in err_text.decode()
    assert stored(out) == TOTAL
    episodes = read_logs([out / "recordings"])
    keys = [(json.dumps(e.header["meta"]["cell"], sort_keys=True),
             e.header["meta"]["arbiter_label"], e.header["seed"]) for e in episodes]
    assert len(keys) == len(set(keys)) == TOTAL
    assert all(e.complete for e in episodes)


def test_store_of_other_code_is_refused_unless_allowed(tmp_path, config, capsys):
    out = tmp_path / "o"
    args = ["tournament", str(config), "--out", str(out), "--workers", "1", "--no-progress",
            "--episodes", "3", "--no-record"]
    assert main(args) == 0
    store = out / "episodes.jsonl"
    lines = store.read_text().splitlines()
    header = json.loads(lines[0])
    assert header["code"]["coop_sa"] == "0.1.0"
    header["code"] = {"coop_sa": "0.0.1", "commit": "0" * 40}
    store.write_text("\n".join([json.dumps(header), *lines[1:]]) + "\n")
    capsys.readouterr()
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "made by other code (coop-sa 0.0.1" in err[0], err
    assert "--allow-other-code" in err[0] and "another --out" in err[0]
    assert main([*args, "--allow-other-code"]) == 0
    assert "resuming: 12 of 12" in capsys.readouterr().err


def test_a_store_with_only_a_header_takes_the_corrected_config(tmp_path, config, capsys):
    out = tmp_path / "o"
    broken = tmp_path / "broken.toml"
    broken.write_text(CONFIG.replace(f'human_0 = "{FX}:Sloppy"',
                                     f'human_0 = {{ name = "{FX}:Sloppy", bogus = 1 }}'))
    assert main(["tournament", str(broken), "--out", str(out), "--workers", "1",
                 "--no-progress", "--no-record"]) == 2
    assert "cell {'k': 2}, arbiter 'robot'" in capsys.readouterr().err
    assert len((out / "episodes.jsonl").read_text().splitlines()) == 1   # the header only
    assert main(["tournament", str(config), "--out", str(out), "--workers", "1",
                 "--no-progress", "--episodes", "2", "--no-record"]) == 0
