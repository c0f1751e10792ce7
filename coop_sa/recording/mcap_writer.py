"""An MCAP writer whose per-message and per-chunk records are each one ``struct.pack``.

Why not the ``mcap`` library's ``Writer``: it builds every record field by field in a
``BytesIO``, seeking back to fill in each length, behind a dataclass per message. A short
episode must end its chunk so that a killed run keeps it, and for a short episode that
record building was a third of the recorder's cost (docs/recording.md, "Cost").
This writer writes the same bytes as the library's ``Writer(enable_crcs=True,
enable_data_crcs=True)`` with its default indexes, given the same chunk compression (a
test compares the two byte for byte). The records of variable layout written once per
file or per chunk index (header, schemas, channels, statistics, chunk indexes) are
serialised by the library's own record classes; reading stays with the library
(``mcap.reader``).

Chunks are compressed with zstd contexts reused for the life of the process (the library
builds one per chunk, which costs more than compressing a short episode): small tables for
chunks up to ``SMALL_CHUNK``, which is what a cache-cold episode end pays for, level
``ZSTD_LEVEL`` above.
"""

from __future__ import annotations

import struct
import threading
import zlib
from collections.abc import Callable
from typing import Any

import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    ChunkIndex,
    Header,
    McapRecord,
    Schema,
    Statistics,
)

MAGIC = b"\x89MCAP0\r\n"
ZSTD_LEVEL = 1   # zstd's default, 3, costs more time than the bytes it saves
SMALL_CHUNK = 64 * 1024
# For a chunk of one short episode (a few KB): level 1's search with 4 KB tables instead of
# 64 KB and more. The tables are cold after an episode, so their size is the cost (the same
# bytes out; docs/recording.md, "Cost").
_SMALL = zstandard.ZstdCompressionParameters(
    window_log=16, hash_log=12, chain_log=12, search_log=1, min_match=5, target_length=0,
    strategy=zstandard.STRATEGY_FAST)

COMPRESSION = ("zstd", "lz4", "none")   # the chunk compressions ``Writer`` takes by name

_MESSAGE = struct.Struct("<BQHIQQ")   # opcode, length, channel, sequence, log and publish time
_MESSAGE_FIXED = 2 + 4 + 8 + 8
_DATA_END = struct.Struct("<BQI")
_SUMMARY_OFFSET = struct.Struct("<BQBQQ")   # opcode, length, group opcode, start, length
_FOOTER = struct.Struct("<BQQQI")
FOOTER_SIZE = _FOOTER.size   # the footer record, opcode and length included


class _Compressors:
    """Chunk compression by name ("zstd", "lz4", "none"); zstd with one reused context per
    thread and table size."""

    def __init__(self) -> None:
        self._local = threading.local()

    def zstd(self, data: bytes) -> bytes:
        ctx = getattr(self._local, "ctx", None)
        if ctx is None:
            ctx = self._local.ctx = (zstandard.ZstdCompressor(compression_params=_SMALL),
                                     zstandard.ZstdCompressor(level=ZSTD_LEVEL))
        return ctx[len(data) > SMALL_CHUNK].compress(data)

    def get(self, name: str) -> Callable[[bytes], bytes]:
        if name == "zstd":
            return self.zstd
        if name == "lz4":   # optional in mcap's own requirements, so imported when asked for
            import lz4.frame

            return lz4.frame.compress
        if name == "none":
            return _stored
        raise ValueError(f"unknown MCAP chunk compression {name!r}")


def _stored(data: bytes) -> bytes:
    return data


_COMPRESSORS = _Compressors()


def _packed(record: McapRecord) -> bytes:
    builder = RecordBuilder()
    record.write(builder)
    return builder.end()


class Writer:
    """Writes an MCAP file to ``sink`` (called with the next bytes of the file, in order):
    ``start``, ``register_schema``/``register_channel``, ``add_message``, then ``finish``.
    Nothing reaches ``sink`` before ``flush`` or ``finish``; ``flush`` ends the chunk in
    progress, so everything flushed is complete chunks."""

    def __init__(self, sink: Callable[[bytes], Any], *, chunk_size: int = 1024 * 1024,
                 compression: str = "zstd"):
        self._sink = sink
        self._compress = _COMPRESSORS.get(compression)
        name = b"" if compression == "none" else compression.encode()
        # opcode, length, start and end time, uncompressed size and CRC, the compression's
        # name, compressed size: the chunk record up to its data
        self._chunk_head = struct.Struct(f"<BQQQQII{len(name)}sQ")
        self._compression_name = name
        self._chunk_size = chunk_size
        self._written = 0             # bytes handed to the sink
        self._pending = bytearray()   # complete records not handed over yet
        self._crc = 0                 # of the data section so far
        self._schemas: list[bytes] = []    # the records, for the chunk and the summary
        self._channels: list[bytes] = []
        self._chunk_indexes: list[tuple] = []
        self._counts: dict[int, int] = {}   # messages per channel, in order of first message
        self._messages = 0
        self._first = self._last = 0        # log times over the file
        self._new_chunk()

    def _new_chunk(self) -> None:
        self._chunk = bytearray()
        self._index: dict[int, list[int]] = {}   # channel -> [log time, offset, ...]
        self._chunk_first = self._chunk_last = 0

    def _append(self, data: bytes) -> None:
        self._pending += data
        self._crc = zlib.crc32(data, self._crc)

    def tell(self) -> int:
        return self._written + len(self._pending)

    @property
    def flushed(self) -> int:
        """Bytes the sink has taken (all of every flush that returned)."""
        return self._written

    def start(self, profile: str = "", library: str = "") -> None:
        self._append(MAGIC + _packed(Header(profile, library)))

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        record = _packed(Schema(id=len(self._schemas) + 1, data=data, encoding=encoding,
                                name=name))
        self._schemas.append(record)
        self._add_to_chunk(record)
        return len(self._schemas)

    def register_channel(self, topic: str, message_encoding: str, schema_id: int,
                         metadata: dict[str, str] | None = None) -> int:
        record = _packed(Channel(id=len(self._channels) + 1, topic=topic,
                                 message_encoding=message_encoding, schema_id=schema_id,
                                 metadata=dict(metadata or {})))
        self._channels.append(record)
        self._add_to_chunk(record)
        return len(self._channels)

    def _add_to_chunk(self, record: bytes) -> None:
        self._chunk += record
        if len(self._chunk) > self._chunk_size:
            self._end_chunk()

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int,
                    sequence: int = 0) -> None:
        if self._messages == 0:
            self._first = self._last = log_time
        elif log_time < self._first:
            self._first = log_time
        elif log_time > self._last:
            self._last = log_time
        self._messages += 1
        self._counts[channel_id] = self._counts.get(channel_id, 0) + 1
        chunk, index = self._chunk, self._index
        if not index:
            self._chunk_first = self._chunk_last = log_time
        elif log_time < self._chunk_first:
            self._chunk_first = log_time
        elif log_time > self._chunk_last:
            self._chunk_last = log_time
        entries = index.get(channel_id)
        if entries is None:
            entries = index[channel_id] = []
        entries += (log_time, len(chunk))
        chunk += _MESSAGE.pack(Opcode.MESSAGE, _MESSAGE_FIXED + len(data), channel_id, sequence,
                               log_time, publish_time)
        chunk += data
        if len(chunk) > self._chunk_size:
            self._end_chunk()

    def _end_chunk(self) -> None:
        """The chunk record, then one message index record per channel in it."""
        if not self._index:   # no message yet: schemas and channels wait for the first
            return
        data = self._chunk
        packed = self._compress(data)
        name = self._compression_name
        start = self.tell()
        head = self._chunk_head.pack(
            Opcode.CHUNK, 8 + 8 + 8 + 4 + 4 + len(name) + 8 + len(packed), self._chunk_first,
            self._chunk_last, len(data), zlib.crc32(data), len(name), name, len(packed))
        self._append(head)
        self._append(packed)
        after = self.tell()
        offsets = {}
        for channel, entries in self._index.items():
            offsets[channel] = self.tell()
            n = len(entries)
            self._append(struct.pack(f"<BQHI{n}Q", Opcode.MESSAGE_INDEX, 6 + 8 * n, channel,
                                     8 * n, *entries))
        self._chunk_indexes.append((self._chunk_first, self._chunk_last, start, after - start,
                                    offsets, self.tell() - after, len(packed), len(data)))
        self._new_chunk()

    def flush(self) -> None:
        """End the chunk in progress and hand every complete record to the sink."""
        self._end_chunk()
        if self._pending:
            self._sink(self._pending)   # the sink must not keep the buffer
            self._written += len(self._pending)
            self._pending.clear()

    def finish(self) -> None:
        """The last chunk, the data end, the summary (schemas, channels, statistics, chunk
        indexes, empty attachment and metadata indexes, their offsets) and the footer."""
        self._end_chunk()
        self._append(_DATA_END.pack(Opcode.DATA_END, 4, self._crc))
        summary_start = self.tell()
        summary, offsets = bytearray(), []

        def group(opcode: Opcode, records: list[bytes]) -> None:
            begin = len(summary)
            for record in records:
                summary.extend(record)
            offsets.append(_SUMMARY_OFFSET.pack(Opcode.SUMMARY_OFFSET, 17, opcode,
                                                summary_start + begin, len(summary) - begin))

        name = self._compression_name.decode()
        group(Opcode.SCHEMA, self._schemas)
        group(Opcode.CHANNEL, self._channels)
        group(Opcode.STATISTICS, [_packed(Statistics(
            message_count=self._messages, schema_count=len(self._schemas),
            channel_count=len(self._channels), attachment_count=0, metadata_count=0,
            chunk_count=len(self._chunk_indexes), message_start_time=self._first,
            message_end_time=self._last, channel_message_counts=self._counts))])
        group(Opcode.CHUNK_INDEX, [_packed(ChunkIndex(
            message_start_time=t0, message_end_time=t1, chunk_start_offset=at,
            chunk_length=length, message_index_offsets=index, message_index_length=index_length,
            compression=name, compressed_size=packed, uncompressed_size=size))
            for t0, t1, at, length, index, index_length, packed, size in self._chunk_indexes])
        group(Opcode.ATTACHMENT_INDEX, [])
        group(Opcode.METADATA_INDEX, [])
        offset_start = summary_start + len(summary)
        for offset in offsets:
            summary += offset
        footer = _FOOTER.pack(Opcode.FOOTER, 8 + 8 + 4, summary_start, offset_start, 0)
        crc = zlib.crc32(footer[:-4], zlib.crc32(summary))   # the footer up to its CRC
        self._pending += summary
        self._pending += footer[:-4] + struct.pack("<I", crc)
        self._pending += MAGIC
        self.flush()
