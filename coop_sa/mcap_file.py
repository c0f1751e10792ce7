"""One MCAP recording file being written: under a temporary name until it is complete, or
into memory for a worker that sends its recordings back to the process writing the files.

Why a module of its own: what the recorder records (``coop_sa.recording``) is one question,
how the bytes reach the disk cheaply and survive a kill is another. A short episode's
recording cost is mostly per episode (its messages, and the chunk finished at its end so
that a killed run keeps every finished episode), so this layer does each fixed piece of
work once: the writer's records wait in memory and reach the OS in one ``write`` when the
recorder ends an episode, and chunks are compressed with one reused zstd context.
(Foxglove's Rust SDK writer was measured as an alternative: no faster per episode here,
since it builds a zstd context per chunk; see docs/recording.md.)
"""

from __future__ import annotations

import io
import os
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mcap.writer
import zstandard
from mcap.writer import CompressionType, Writer

from coop_sa.errors import CoopSAError

COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
               "none": CompressionType.NONE}


ZSTD_LEVEL = 1   # level 3 (zstd's default) costs 1-2% more of a UAV episode for 2% less size
SMALL_CHUNK = 64 * 1024
# For a chunk of one short episode (a few KB): level 1's search with 4 KB tables instead of
# 64 KB and more. The tables are cold after an episode, so their size is the cost (45 us
# instead of 59 us for a UAV episode's 6 KB, the same 1.64 KB out).
_SMALL = zstandard.ZstdCompressionParameters(
    window_log=16, hash_log=12, chain_log=12, search_log=1, min_match=5, target_length=0,
    strategy=zstandard.STRATEGY_FAST)


class _ReusedZstd:
    """``mcap.writer`` compresses each chunk with ``zstandard.compress``, which builds a new
    compression context every call (about 0.1 ms, most of a short episode's recording cost);
    this stand-in for the module reuses two contexts per thread (small chunks, and the
    rest at ``ZSTD_LEVEL``) and forwards everything else."""

    def __init__(self) -> None:
        self._local = threading.local()

    def compress(self, data: bytes) -> bytes:
        ctx = getattr(self._local, "ctx", None)
        if ctx is None:
            ctx = self._local.ctx = (zstandard.ZstdCompressor(compression_params=_SMALL),
                                     zstandard.ZstdCompressor(level=ZSTD_LEVEL))
        return ctx[len(data) > SMALL_CHUNK].compress(data)

    def __getattr__(self, name: str) -> Any:
        return getattr(zstandard, name)


mcap.writer.zstandard = _ReusedZstd()


class _WrittenAtFlush:
    """The file the MCAP writer writes to: its records (a dozen per episode) wait in memory
    and reach the OS in one ``write`` at every ``flush``, which the writer's ``flush()`` ends
    with, i.e. when the recorder ends an episode. A killed process leaves everything flushed
    so far: complete chunks only, which ``coop-sa logs recover`` restores."""

    def __init__(self, path: Path):
        self.fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self.on_disk = 0              # bytes handed to the OS
        self.pending = bytearray()    # the bytes after them

    def write(self, data: bytes) -> int:
        self.pending += data
        return len(data)

    def tell(self) -> int:
        return self.on_disk + len(self.pending)

    def flush(self) -> None:
        with memoryview(self.pending) as view:
            done = 0
            while done < len(view):
                done += os.write(self.fd, view[done:])
        self.on_disk += len(self.pending)
        self.pending.clear()

    def fileno(self) -> int:
        return self.fd

    def close(self) -> None:
        self.flush()
        os.close(self.fd)


class EpisodeFile:
    """One MCAP file written under ``.NAME.part`` and renamed to ``final`` once complete,
    or (``final`` None) kept in memory. ``schemas`` maps each topic to (schema name, JSON
    schema); messages are JSON, serialised by ``dumps``."""

    def __init__(self, final: Path | None, schemas: dict[str, tuple[str, dict]],
                 dumps: Callable[[Any], bytes], *, profile: str, library: str,
                 chunk_size: int, compression: str, fsync: bool):
        self.final = final
        self.temp = final.with_name(f".{final.name}.part") if final is not None else None
        self.fsync = fsync
        self.pid = os.getpid()
        self.dumps = dumps
        try:
            self.stream: Any = io.BytesIO() if final is None else _WrittenAtFlush(self.temp)
        except OSError as exc:
            raise CoopSAError(f"cannot write recording {str(self.temp)!r}: "
                              f"{exc.strerror}") from None
        self.writer = Writer(self.stream, chunk_size=chunk_size,
                             compression=COMPRESSION[compression], enable_crcs=True,
                             enable_data_crcs=True)
        self.writer.start(profile=profile, library=library)
        self.channels: dict[str, int] = {}
        self.add_channels(schemas)
        self.sequence = 0   # messages written so far
        self.last_time = 0
        self.queue: list[tuple[int, int, bytes, int]] = []

    def add_channels(self, specs: dict[str, tuple[str, dict]]) -> None:
        """Register more JSON channels (topic -> (schema name, JSON schema)) once per file."""
        for topic, (name, schema) in specs.items():
            if topic not in self.channels:
                sid = self.writer.register_schema(name, "jsonschema", self.dumps(schema))
                self.channels[topic] = self.writer.register_channel(topic, "json", sid)

    def write(self, topic: str, message: Any) -> None:
        """Queue a message, stamped now; the queue goes to the writer in one burst when the
        episode ends (``flush``/``finish``), so the writer's code runs once an episode, not
        once at the reset and again at the end (every call after an episode is cache-cold).
        Nothing is on disk between flushes either way."""
        now = max(time.time_ns(), self.last_time + 1)
        self.last_time = now
        self.sequence += 1
        self.queue.append((self.channels[topic], now, self.dumps(message), self.sequence))

    def _drain(self) -> None:
        add = self.writer.add_message
        for channel, now, data, sequence in self.queue:
            add(channel, log_time=now, data=data, publish_time=now, sequence=sequence)
        self.queue.clear()

    def _failed(self, exc: OSError) -> CoopSAError:
        return CoopSAError(f"cannot write recording {str(self.temp)!r}: {exc.strerror}")

    def flush(self) -> None:
        """End the chunk in progress: everything so far is on disk as complete chunks."""
        try:
            self._drain()
            self.writer.flush()
            if self.fsync and self.final is not None:
                os.fsync(self.stream.fileno())
        except OSError as exc:
            raise self._failed(exc) from None

    def finish(self) -> Path | bytes:
        """Write the summary and footer; rename to the final name (or return the bytes)."""
        try:
            self._drain()
            self.writer.finish()
            if self.final is None:
                return self.stream.getvalue()
            self.stream.flush()
            if self.fsync:
                os.fsync(self.stream.fileno())
            self.stream.close()
            os.replace(self.temp, self.final)
        except OSError as exc:
            raise self._failed(exc) from None
        return self.final

    def abort(self) -> None:
        if self.temp is not None:
            os.close(self.stream.fd)
            self.temp.unlink(missing_ok=True)


def free_name(folder: Path, stem: str) -> Path:
    """``folder/stem.mcap``, or ``stem-2.mcap``... if a file (or its temporary) is there:
    two recorders of one process in one run folder must not overwrite each other."""
    k = 1
    while True:
        path = folder / (f"{stem}.mcap" if k == 1 else f"{stem}-{k}.mcap")
        if not path.exists() and not path.with_name(f".{path.name}.part").exists():
            return path
        k += 1
