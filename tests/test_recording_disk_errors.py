"""A disk that fills up under the recorder: one line each time, and no file left corrupt,
half-written or open."""

from __future__ import annotations

import errno
import os

import pytest

import coop_sa.recording.mcap_file as mcap_file
from coop_sa.errors import CoopSAError
from coop_sa.recording.reader import read_log
from coop_sa.recording.recorder import EpisodeRecorder
from games.model.env import ModelGame, ModelOperator
from planners.baselines import RandomArbiter

_write = os.write


def _disk_fills_once(monkeypatch, fits: int) -> dict:
    """From now on, the next write to a recording takes ``fits`` bytes (if any) and the one
    after it fails as a full disk does (ENOSPC); then the disk has room again."""
    state = {"calls": 0}

    def write(fd, data):
        if state["calls"] >= 0 and os.readlink(f"/proc/self/fd/{fd}").endswith(".part"):
            state["calls"] += 1
            if state["calls"] == 1 and fits:
                return _write(fd, bytes(data[:fits]))
            state["calls"] = -1
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return _write(fd, data)

    monkeypatch.setattr(mcap_file.os, "write", write)
    return state


def _play(rec, game, seeds):
    ops = {a: ModelOperator() for a in game.operator_agents}
    for seed in seeds:
        rec.run_episode(game, RandomArbiter(), ops, seed=seed)


def _open_fds() -> int:
    return len(os.listdir("/proc/self/fd"))


@pytest.mark.parametrize("fits", [0, 100])
def test_run_file_stays_sound_after_a_failed_write(tmp_path, monkeypatch, fits):
    """Per run: the episode whose write fails is one line; the part of it a full disk took
    is undone, so the file is not corrupt, and every episode is in it once."""
    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", run="full", per="run")
    _play(rec, game, [1, 2])
    state = _disk_fills_once(monkeypatch, fits)
    with pytest.raises(CoopSAError, match="cannot write recording .*No space left"):
        _play(rec, game, [3])
    assert state["calls"] == -1   # the failure happened, and only once
    _play(rec, game, [4, 5])
    rec.close()
    episodes = read_log(rec.last_path)   # every CRC checked
    assert sorted(ep.header["seed"] for ep in episodes) == [1, 2, 3, 4, 5]
    assert all(ep.complete for ep in episodes)


def test_episode_file_that_cannot_be_written_is_removed(tmp_path, monkeypatch):
    """Per episode: no half-written ``.part`` file and no open descriptor is left."""
    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", run="full", per="episode")
    _play(rec, game, [1])
    fds = _open_fds()
    _disk_fills_once(monkeypatch, 100)
    with pytest.raises(CoopSAError, match="No space left"):
        _play(rec, game, [2])
    assert _open_fds() == fds
    assert [p.name for p in rec.run_dir.iterdir() if p.name.endswith(".part")] == []
    _play(rec, game, [3])
    assert sorted(read_log(p)[0].header["seed"] for p in rec.run_dir.glob("*.mcap")) == [1, 3]


def test_run_file_that_cannot_be_finished_at_exit_is_one_line(tmp_path, monkeypatch, capsys):
    """The interpreter-exit close of a run file on a full disk: one line naming the ``.part``
    file and how to recover it, no traceback; the file keeps its finished episodes."""
    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", run="full", per="run")
    _play(rec, game, [1, 2])
    part = rec.storage.file.temp
    _disk_fills_once(monkeypatch, 0)
    rec.storage._close_at_exit()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "No space left" in err[0] and str(part) in err[0]
    assert "coop-sa logs recover" in err[0]
    monkeypatch.undo()
    from coop_sa.recording.recovery import recover
    assert recover(part).complete_episodes == 2
