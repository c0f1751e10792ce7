"""One MCAP recording file being written: under a temporary name until it is complete, or
into memory for a worker that sends its recordings back to the process writing the files.

Why a module of its own: what the recorder records (``coop_sa.recording.recorder``) is one question,
how the bytes reach the disk cheaply and survive a kill is another. A short episode's
recording cost is mostly per episode (its messages, and the chunk finished at its end so
that a killed run keeps every finished episode), so each fixed piece of work is done once
an episode: the writer (``coop_sa.recording.mcap_writer``) keeps the records in memory until the
recorder ends the episode, and then they reach the OS in one ``write``. (Foxglove's Rust
SDK writer was measured as an alternative: no faster per episode here, since it builds a
zstd context per chunk; see docs/recording.md.)
"""

from __future__ import annotations

import io
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from coop_sa.errors import CoopSAError
from coop_sa.recording.mcap_writer import Writer


def _write_all(fd: int) -> Callable[[bytes], None]:
    """A sink writing to ``fd``: the bytes a flush hands over, in one ``write`` (more only
    if the OS takes part of them). A killed process leaves everything flushed so far:
    complete chunks only, which ``coop-sa logs recover`` restores."""

    def write(data: bytes) -> None:
        with memoryview(data) as view:
            done = 0
            while done < len(view):
                done += os.write(fd, view[done:])

    return write


class EpisodeFile:
    """One MCAP file written under ``.NAME.part`` and renamed to ``final`` once complete,
    or (``final`` None) kept in memory. ``schemas`` maps each topic to (schema name, JSON
    schema serialised: a file per episode would serialise it again each time); messages
    are JSON, serialised by ``dumps``."""

    def __init__(self, final: Path | None, schemas: dict[str, tuple[str, bytes]],
                 dumps: Callable[[Any], bytes], *, profile: str, library: str,
                 chunk_size: int, compression: str, fsync: bool):
        self.final = final
        self.temp = final.with_name(f".{final.name}.part") if final is not None else None
        self.fsync = fsync
        self.pid = os.getpid()
        self.dumps = dumps
        self.fd = -1
        self.memory = io.BytesIO() if final is None else None
        if self.memory is None:
            try:
                self.fd = os.open(self.temp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            except OSError as exc:
                raise CoopSAError(f"cannot write recording {str(self.temp)!r}: "
                                  f"{exc.strerror}") from None
        sink = self.memory.write if self.memory is not None else _write_all(self.fd)
        self.writer = Writer(sink, chunk_size=chunk_size, compression=compression)
        self.writer.start(profile=profile, library=library)
        self.channels: dict[str, int] = {}
        self.add_channels(schemas)
        self.sequence = 0   # messages written so far
        self.last_time = 0

    def add_channels(self, specs: dict[str, tuple[str, bytes]]) -> None:
        """Register more JSON channels (topic -> (schema name, JSON schema serialised)) once
        per file."""
        for topic, (name, schema) in specs.items():
            if topic not in self.channels:
                sid = self.writer.register_schema(name, "jsonschema", schema)
                self.channels[topic] = self.writer.register_channel(topic, "json", sid)

    def write(self, topic: str, message: Any) -> None:
        """Add a message, stamped now. The writer keeps it in memory until ``flush`` or
        ``finish`` (the episode's end): nothing is on disk between flushes."""
        now = max(time.time_ns(), self.last_time + 1)
        self.last_time = now
        self.sequence += 1
        self.writer.add_message(self.channels[topic], log_time=now, data=self.dumps(message),
                                publish_time=now, sequence=self.sequence)

    def _failed(self, exc: OSError) -> CoopSAError:
        """The one-line error of a failed write. A write that failed part way (a full disk
        takes what fits, then refuses) is cut off again, so the file still ends at the last
        complete flush; the writer keeps those bytes and hands them over at the next one."""
        if self.fd >= 0:
            os.ftruncate(self.fd, self.writer.flushed)
            os.lseek(self.fd, self.writer.flushed, os.SEEK_SET)
        return CoopSAError(f"cannot write recording {str(self.temp)!r}: {exc.strerror}")

    def _close(self) -> None:
        if self.fd >= 0:
            fd, self.fd = self.fd, -1
            os.close(fd)

    def flush(self) -> None:
        """End the chunk in progress: everything so far is on disk as complete chunks."""
        try:
            self.writer.flush()
            if self.fsync and self.fd >= 0:
                os.fsync(self.fd)
        except OSError as exc:
            raise self._failed(exc) from None

    def finish(self) -> Path | bytes:
        """Write the summary and footer; rename to the final name (or return the bytes).
        If that fails the file is closed and left as ``.NAME.part``, its complete chunks
        recoverable (``abort`` deletes it)."""
        try:
            self.writer.finish()
            if self.memory is not None:
                return self.memory.getvalue()
            if self.fsync:
                os.fsync(self.fd)
            self._close()
            os.replace(self.temp, self.final)
        except OSError as exc:
            error = self._failed(exc)
            self._close()
            raise error from None
        return self.final

    def abort(self) -> None:
        self._close()
        if self.temp is not None:
            self.temp.unlink(missing_ok=True)


def free_name(folder: Path, stem: str) -> Path:
    """``folder/stem.mcap``, or ``stem-2.mcap``... if a file (or its temporary) is there:
    two recorders of one process in one run folder must not overwrite each other."""
    k, where = 1, str(folder)
    while True:
        name = f"{stem}.mcap" if k == 1 else f"{stem}-{k}.mcap"
        path = os.path.join(where, name)
        if not os.path.exists(path) and not os.path.exists(os.path.join(where, f".{name}.part")):
            return Path(path)
        k += 1
