"""Crash safety: a recorder killed with SIGKILL keeps every finished episode, and
``coop-sa logs recover`` turns a footerless file into a valid one with every complete chunk."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
from mcap.reader import make_reader

from coop_sa.cli import main
from coop_sa.recording.format import LogError
from coop_sa.recording.reader import read_log
from coop_sa.recording.recorder import EpisodeRecorder
from coop_sa.recording.recovery import default_output, recover, salvage
from games.model.env import ModelGame, ModelOperator
from planners.baselines import RandomArbiter

ROOT = Path(__file__).resolve().parents[1]

SCRIPT = textwrap.dedent("""
    import sys, time
    import numpy as np
    from planners.baselines import RandomArbiter
    from coop_sa.formalism.operator_model import OperatorModel
    from coop_sa.recording.format import LogError
    from coop_sa.recording.recorder import EpisodeRecorder
    from coop_sa.formalism.sa_system import SASystem
    from games.model.env import ModelGame, ModelOperator

    class Slow(ModelOperator):
        def act(self, observation):
            time.sleep(0.002)
            return 0

    # A long game: a <-> b, ending with probability 0.02 a step (or truncated at 60 rounds);
    # small chunks, so that an episode spans several (none reaches the disk before it ends).
    t = np.array([[0.1, 0.88, 0.02], [0.88, 0.1, 0.02], [0, 0, 0]])
    ops = [OperatorModel(name=n, profiles=("only",), performance=t[None], initial=np.ones(1))
           for n in ("left", "right")]
    system = SASystem(env_states=("a", "b", "end"), initial_env=0, operators=ops,
                      terminal=np.array([False, False, True]))
    game = ModelGame(system, max_rounds=60)
    rec = EpisodeRecorder(sys.argv[1], game="model", run="killed", chunk_size=400,
                          per=sys.argv[2])
    ops = {a: Slow() for a in game.operator_agents}
    seed = 0
    while True:
        rec.run_episode(game, RandomArbiter(), ops, seed=seed)
        print(rec.last_path, seed, flush=True)
        seed += 1
""")


def _messages(path):
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        msgs = [(c.topic, m.log_time, m.data) for _, c, m in reader.iter_messages()]
    return summary, msgs


def _record_then_kill(tmp_path, per: str) -> list[tuple[Path, int]]:
    """Run the recorder in a child process, SIGKILL it in the middle of an episode after four
    episodes have finished; return the (path, seed) it reported for finished episodes."""
    script = tmp_path / "record_forever.py"
    script.write_text(SCRIPT)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, str(script), str(tmp_path / "logs"), per],
                            stdout=subprocess.PIPE, text=True, env=env)
    finished = []
    deadline = time.monotonic() + 120
    try:
        while len(finished) < 4 and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            path, seed = line.split()
            finished.append((Path(path), int(seed)))
        time.sleep(0.05)  # well into the next episode: some of its chunks are on disk
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert len(finished) >= 4
    return finished


def test_sigkill_keeps_finished_episodes(tmp_path):
    finished = [p for p, _ in _record_then_kill(tmp_path, "episode")]
    run = tmp_path / "logs" / "killed"
    done = sorted(run.glob("*.mcap"))
    assert set(finished) <= set(done)
    for path in done:  # every finished episode is a complete, CRC-valid file
        summary, msgs = _messages(path)
        assert summary.statistics.message_count == len(msgs)
        (ep,) = read_log(path)
        assert ep.complete and ep.end["rounds"] == len(ep.operator_steps)
    # At most the episode in flight is lost: at most one temporary file.
    parts = sorted(run.glob(".*.part"))
    assert len(parts) <= 1
    salvaged = 0
    for part in parts:
        # What reached the disk before the kill: maybe nothing (still in the write buffer).
        try:
            found = salvage(part)
        except LogError as exc:
            assert "empty" in str(exc) or "MCAP magic" in str(exc)
            continue
        if found.messages:
            salvaged += 1
            report = recover(part)
            # A kill after the episode's last message reached the disk but before the footer
            # and the rename leaves a complete episode in the .part (steps are one batched
            # message, so the disk holds all of the episode or none): recovery keeps it.
            assert report.complete_episodes <= 1
            out = default_output(part)
            assert out.name.endswith(".mcap") and not out.name.startswith(".")
            summary, msgs = _messages(out)
            assert summary.statistics.message_count == len(msgs) == report.messages
            (ep,) = read_log(out)
            assert ep.complete == (report.complete_episodes == 1)
            assert [s["index"] for s in ep.steps] == list(range(len(ep.steps)))
    print(f"finished {len(done)} episodes, {len(parts)} in flight, {salvaged} salvaged")


def _long_episode(tmp_path) -> Path:
    game = ModelGame(max_rounds=80)
    rec = EpisodeRecorder(tmp_path, game="model", run="long", chunk_size=300)
    ops = {a: ModelOperator() for a in game.operator_agents}
    # Pick a seed whose episode is long enough to span several chunks.
    for seed in range(200):
        rec.run_episode(game, RandomArbiter(), ops, seed=seed)
        if len(_messages(rec.last_path)[0].chunk_indexes) >= 3:
            return rec.last_path
    raise AssertionError("no long episode")


def test_recover_restores_footerless_file(tmp_path, capsys):
    good = _long_episode(tmp_path)
    data = good.read_bytes()
    summary, original = _messages(good)
    assert len(summary.chunk_indexes) >= 3
    # Cut off the summary and footer (a writer killed after its last chunk): all messages.
    data_end = min(ci.chunk_start_offset + ci.chunk_length for ci in summary.chunk_indexes[-1:])
    cut = tmp_path / "no_footer.mcap"
    cut.write_bytes(data[: data_end + 200])
    assert main(["logs", "recover", str(cut)]) == 0
    assert "recovered" in capsys.readouterr().out
    summary2, recovered = _messages(cut)
    assert recovered == original
    counts = {summary2.channels[c].topic: n
              for c, n in summary2.statistics.channel_message_counts.items()}
    assert sum(counts.values()) == len(original)
    (ep,) = read_log(cut)
    assert ep.complete
    # Cut in the middle of the third chunk: the first two chunks' messages, exactly.
    third = summary.chunk_indexes[2]
    mid = tmp_path / "mid.mcap"
    mid.write_bytes(data[: third.chunk_start_offset + third.chunk_length // 2])
    report = recover(mid, tmp_path / "mid_fixed.mcap")
    assert report.chunks == 2 and report.complete_episodes == 0
    _, prefix = _messages(tmp_path / "mid_fixed.mcap")
    assert 0 < len(prefix) < len(original) and prefix == original[: len(prefix)]
    # A complete file is left alone unless forced.
    assert main(["logs", "recover", str(good)]) == 2
    assert "already a complete MCAP file" in capsys.readouterr().err
    assert main(["logs", "recover", str(good), "--force", "-o",
                 str(tmp_path / "copy.mcap")]) == 0
    assert _messages(tmp_path / "copy.mcap")[1] == original


def test_recover_drops_damaged_chunk_and_keeps_the_rest(tmp_path):
    good = _long_episode(tmp_path)
    data = bytearray(good.read_bytes())
    summary, original = _messages(good)
    second = summary.chunk_indexes[1]
    data[second.chunk_start_offset + second.chunk_length - 5] ^= 0xFF   # inside chunk 2
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(bytes(data[: len(data) - 30]))   # and no footer
    report = recover(bad, tmp_path / "fixed.mcap")
    assert report.bad_chunks == 1 and report.chunks == len(summary.chunk_indexes) - 1
    _, kept = _messages(tmp_path / "fixed.mcap")
    assert len(kept) < len(original)
    assert all(m in original for m in kept)
    assert np.all(np.diff([t for _, t, _ in kept]) > 0)


def test_sigkill_in_run_mode_then_recover(tmp_path, capsys):
    """One file per run: the killed process leaves a footerless .part file; recover gives
    back every episode that finished, complete, and at most the one in flight incomplete."""
    finished = _record_then_kill(tmp_path, "run")
    run = tmp_path / "logs" / "killed"
    (part,) = run.glob(".*.part")
    assert main(["logs", "recover", str(part)]) == 0
    assert "recovered" in capsys.readouterr().out
    (fixed,) = run.glob("*.mcap")
    summary, msgs = _messages(fixed)
    assert summary.statistics.message_count == len(msgs)
    episodes = read_log(fixed)
    complete = [ep for ep in episodes if ep.complete]
    assert [ep.header["seed"] for ep in complete][: len(finished)] == [s for _, s in finished]
    assert len(episodes) - len(complete) <= 1
    assert all(ep.complete for ep in episodes[:-1])


def test_run_mode_file(tmp_path):
    import pickle
    game = ModelGame()
    ops = {a: ModelOperator() for a in game.operator_agents}
    with EpisodeRecorder(tmp_path, game="model", run="r", per="run") as rec:
        results = [rec.run_episode(game, RandomArbiter(), ops, seed=s) for s in range(10)]
        assert pickle.loads(pickle.dumps(rec))._storage is None   # a worker opens its own
    (path,) = (tmp_path / "r").glob("*.mcap")
    assert not list((tmp_path / "r").glob(".*"))
    summary, msgs = _messages(path)
    topics = {c.id: c.topic for c in summary.channels.values()}
    counts = {topics[c]: n for c, n in summary.statistics.channel_message_counts.items()}
    assert counts == {"/episode": 10, "/steps": 10, "/episode_end": 10}
    assert sum(len(ep.steps) for ep in read_log(path)) == sum(len(r.steps) for r in results)
    episodes = read_log(path)
    assert [ep.header["seed"] for ep in episodes] == list(range(10))
    assert [ep.total_reward for ep in episodes] == [r.total_reward for r in results]
