"""Where a recorder's episodes go: one file per episode, one file per run, or memory.

Why three small classes behind one interface: the recorder (``coop_sa.recording.recorder``)
writes an episode's messages the same way whatever becomes of them; only the storage knows
whether a finished episode is a renamed file, a flushed chunk of a longer file, or bytes a
tournament worker sends back. The recorder chooses one when it is made (``per=``):

- ``EpisodeFiles`` (``per="episode"``): ``RUN/epNNNNN-s<seed>-p<pid>.mcap`` per episode,
  written as ``.NAME.part`` and renamed once its footer is written; no file is open
  between episodes (a recorder can be pickled to workers); a failed episode's file is
  deleted.
- ``RunFile`` (``per="run"``): every episode of the process in ``RUN/run-p<pid>.mcap``,
  written as ``.NAME.part``; at every episode's end the chunk is flushed (a killed run then
  keeps every finished episode: ``coop-sa logs recover`` gives the file its footer);
  renamed by ``close()``, also called at exit. A failed episode stays, marked incomplete.
- ``InMemory`` (``per="memory"``): the episodes in memory until ``take()`` hands over their
  MCAP bytes (a tournament worker; the process owning the store writes the files).

Each has ``open(seed, index)`` (the file an episode writes into), ``finish(file)`` (the
episode is written: make it safe; where it is), ``abort(file)`` (the episode failed) and
``close()``.
"""

from __future__ import annotations

import atexit
import os
import sys
from collections.abc import Callable
from pathlib import Path

from coop_sa.errors import CoopSAError
from coop_sa.recording.format import FORMAT, PROFILE, dumps, serialised_schemas
from coop_sa.recording.mcap_file import EpisodeFile, free_name

PER = ("episode", "run")   # the command-line choices; "memory" is for workers


def _new_file(final: Path | None, chunk_size: int, compression: str,
              fsync: bool) -> EpisodeFile:
    return EpisodeFile(final, serialised_schemas(), dumps, profile=PROFILE,
                       library=f"coop-sa/{FORMAT}", chunk_size=chunk_size,
                       compression=compression, fsync=fsync and final is not None)


class _Folder:
    """The run folder, created once per process (not before every episode's file)."""

    def __init__(self, run_dir: Path):
        self.run_dir = run_dir
        self._made: int | None = None   # the pid that made it

    def ensure(self) -> Path:
        if self._made != os.getpid():
            try:
                self.run_dir.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise CoopSAError(f"cannot create log folder {str(self.run_dir)!r}: "
                                  f"{exc.strerror}") from None
            self._made = os.getpid()
        return self.run_dir


class EpisodeFiles:
    """One complete MCAP file per episode (``per="episode"``)."""

    keeps_failed = False   # a failed episode leaves no file

    def __init__(self, run_dir: Path, make: Callable[[Path | None], EpisodeFile]):
        self.folder, self.make = _Folder(run_dir), make

    def open(self, seed: int, index: int) -> EpisodeFile:
        stem = f"ep{index:05d}-s{seed}-p{os.getpid()}"
        return self.make(free_name(self.folder.ensure(), stem))

    def finish(self, out: EpisodeFile) -> Path:
        try:
            return out.finish()
        except CoopSAError:
            out.abort()   # no half-written file left behind
            raise

    def abort(self, out: EpisodeFile) -> None:
        out.abort()

    def close(self) -> None:
        return None


class RunFile:
    """Every episode of this process in one MCAP file (``per="run"``)."""

    keeps_failed = True   # a failed episode stays in the file, marked incomplete

    def __init__(self, run_dir: Path, make: Callable[[Path | None], EpisodeFile]):
        self.folder, self.make = _Folder(run_dir), make
        self.file: EpisodeFile | None = None

    def open(self, seed: int, index: int) -> EpisodeFile:
        if self.file is None or self.file.pid != os.getpid():
            final = free_name(self.folder.ensure(), f"run-p{os.getpid()}")
            self.file = self.make(final)
            atexit.register(self._close_at_exit)
        return self.file

    def finish(self, out: EpisodeFile) -> Path | None:
        """The episode's chunk, flushed: on disk as complete chunks (the ``.part`` file)."""
        out.flush()
        return out.temp

    def abort(self, out: EpisodeFile) -> None:
        out.flush()   # what was written of it (marked incomplete) is kept

    def close(self) -> Path | None:
        """The footer written and the file renamed to its final name."""
        if self.file is None:
            return None
        f, self.file = self.file, None
        return f.finish()

    def _close_at_exit(self) -> None:
        """``close`` at interpreter exit, where an error (a full disk) gets one line, not an
        "Exception ignored" traceback: the command has already reported its own error."""
        part = self.file.temp if self.file is not None else None
        try:
            self.close()
        except CoopSAError as exc:
            print(f"coop-sa: {exc}; the run's finished episodes are in {str(part)!r} "
                  "(coop-sa logs recover restores them)", file=sys.stderr)


class InMemory:
    """The episodes' MCAP bytes in memory until ``take()`` (``per="memory"``)."""

    keeps_failed = True

    def __init__(self, make: Callable[[Path | None], EpisodeFile]):
        self.make = make
        self.file: EpisodeFile | None = None

    def open(self, seed: int, index: int) -> EpisodeFile:
        if self.file is None:
            self.file = self.make(None)
        return self.file

    def finish(self, out: EpisodeFile) -> None:
        return None   # the bytes wait for take()

    def abort(self, out: EpisodeFile) -> None:
        out.flush()

    def close(self) -> None:
        return None

    def take(self) -> bytes | None:
        """The MCAP bytes of the episodes since the last ``take`` (None if there were none)."""
        if self.file is None:
            return None
        f, self.file = self.file, None
        return f.finish()


Storage = EpisodeFiles | RunFile | InMemory


def storage_for(per: str, run_dir: Path, chunk_size: int, compression: str,
                fsync: bool) -> Storage:
    """The storage ``per`` names (``PER``, or ``"memory"``)."""
    def make(final: Path | None) -> EpisodeFile:
        return _new_file(final, chunk_size, compression, fsync)

    if per == "episode":
        return EpisodeFiles(run_dir, make)
    if per == "run":
        return RunFile(run_dir, make)
    if per == "memory":
        return InMemory(make)
    raise CoopSAError(f"recording per {per!r}: choose one of {PER}")
