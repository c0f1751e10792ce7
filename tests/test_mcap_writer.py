"""coop_sa.recording.mcap_writer against the reference: the mcap library's own Writer, byte
for byte."""

from __future__ import annotations

import io
import random

import pytest
from mcap.exceptions import EndOfFile
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType
from mcap.writer import Writer as LibraryWriter

from coop_sa.recording.mcap_writer import Writer

LIBRARY = {"none": CompressionType.NONE, "lz4": CompressionType.LZ4,
           "zstd": CompressionType.ZSTD}


def _write(writer, seed: int, messages: int = 300) -> None:
    """The same file through either writer: schemas and channels (one with metadata),
    messages of random size on random channels with times that also go backwards, and
    flushes (episode ends) at random points."""
    rnd = random.Random(seed)
    writer.start(profile="coop-sa", library="test")
    schema = writer.register_schema("s", "jsonschema", b'{"type": "object"}')
    channels = [writer.register_channel("/a", "json", schema),
                writer.register_channel("/b", "json", schema, {"k": "v"}),
                writer.register_channel("/c", "json", 0)]
    t = 10**18
    for i in range(messages):
        t += rnd.choice([1, 7, 1000, -3])
        data = bytes(rnd.randrange(256) for _ in range(rnd.randrange(400)))
        writer.add_message(rnd.choice(channels), log_time=t, data=data, publish_time=t + 5,
                           sequence=i)
        if rnd.random() < 0.1:
            writer.flush()
    writer.finish()


def _both(compression: str, chunk_size: int, seed: int) -> tuple[bytes, bytes]:
    reference = io.BytesIO()
    _write(LibraryWriter(reference, chunk_size=chunk_size, compression=LIBRARY[compression],
                         enable_crcs=True, enable_data_crcs=True), seed)
    ours = bytearray()
    _write(Writer(ours.extend, chunk_size=chunk_size, compression=compression), seed)
    return reference.getvalue(), bytes(ours)


@pytest.mark.parametrize("compression", ["none", "lz4"])
@pytest.mark.parametrize("chunk_size", [1 << 20, 700])
def test_same_bytes_as_the_library_writer(compression, chunk_size):
    """Same chunk compression (deterministic ones), same file: every record, index, CRC."""
    reference, ours = _both(compression, chunk_size, seed=chunk_size)
    assert ours == reference


@pytest.mark.parametrize("chunk_size", [1 << 20, 700])
def test_zstd_file_reads_back_like_the_library_one(chunk_size):
    """With zstd the compressed bytes differ (reused contexts, level 1); everything a
    reader sees does not, with every CRC checked."""

    def seen(data: bytes):
        reader = make_reader(io.BytesIO(data), validate_crcs=True)
        summary = reader.get_summary()
        messages = [(c.topic, m.log_time, m.publish_time, m.sequence, m.data)
                    for _, c, m in reader.iter_messages(log_time_order=False)]
        chunks = [(ci.message_start_time, ci.message_end_time, ci.uncompressed_size,
                   ci.compression) for ci in summary.chunk_indexes]
        return messages, chunks, summary.statistics, summary.channels, summary.schemas

    reference, ours = _both("zstd", chunk_size, seed=1)
    assert seen(ours) == seen(reference)
    assert len(seen(ours)[1]) > 10   # the flushes made many chunks


def _edges(writer, case: str) -> None:
    """Files at the edges: empty; schemas and channels but no message; a schema that fills
    the chunk before any message (no chunk may hold only schemas); flushes with nothing to
    flush; a channel registered mid-file, after flushed chunks."""
    writer.start(profile="p", library="l")
    if case == "schemas only":
        writer.register_channel("/a", "json", writer.register_schema("s", "jsonschema", b"{}"))
    if case == "mid-file":
        writer.flush()
        big = writer.register_schema("big", "jsonschema", b"x" * 2000)
        first = writer.register_channel("/a", "json", big)
        writer.flush()
        for t in range(5):
            writer.add_message(first, log_time=t, data=b"m" * 300, publish_time=t)
        writer.flush()
        writer.flush()
        writer.add_message(first, log_time=4, data=b"o" * 90, publish_time=4)
        # registered into a chunk holding a message, and filling it: the chunk ends there
        late = writer.register_channel("/late", "json", 0, {"why": "foxglove" * 100})
        for t in range(5, 9):
            writer.add_message(late if t % 2 else first, log_time=t, data=b"n" * 90,
                               publish_time=t)
    writer.finish()


@pytest.mark.parametrize("compression", ["none", "lz4"])
@pytest.mark.parametrize("case", ["empty", "schemas only", "mid-file"])
def test_same_bytes_at_the_edges(compression, case):
    reference = io.BytesIO()
    _edges(LibraryWriter(reference, chunk_size=700, compression=LIBRARY[compression],
                         enable_crcs=True, enable_data_crcs=True), case)
    ours = bytearray()
    _edges(Writer(ours.extend, chunk_size=700, compression=compression), case)
    assert bytes(ours) == reference.getvalue()
    if case == "mid-file":   # the case is what it says: several chunks, none without messages
        summary = make_reader(io.BytesIO(bytes(ours)), validate_crcs=True).get_summary()
        assert len(summary.chunk_indexes) >= 3
        assert all(ci.message_index_offsets for ci in summary.chunk_indexes)


def test_nothing_reaches_the_sink_before_a_flush():
    """What the recorder's durability rests on: the sink gets nothing between flushes, and
    at a flush complete records (the chunk, decompressed by the library's stream reader,
    and its message index), which a reader takes up to where they end."""
    out = bytearray()
    w = Writer(out.extend, chunk_size=1 << 20)
    w.start()
    w.register_channel("/a", "json", 0)
    w.add_message(1, log_time=5, data=b"{}", publish_time=5)
    assert len(out) == 0
    for t in range(1, 50):   # chunks that fill up mid-episode wait for the flush too
        w.add_message(1, log_time=5 + t, data=b"x" * 100_000, publish_time=5)
    assert len(out) == 0
    w.flush()
    assert len(out) == w.tell()
    seen = []
    with pytest.raises(EndOfFile):   # no footer yet: the records end, then the bytes do
        for record in StreamReader(io.BytesIO(bytes(out))).records:
            seen.append(type(record).__name__)
    assert seen[:3] == ["Header", "Channel", "Message"] and seen.count("Message") == 50
    assert seen[-1] == "MessageIndex"
    w.finish()
    assert bytes(out).endswith(b"\x89MCAP0\r\n")


def test_unknown_compression_is_refused():
    with pytest.raises(ValueError, match="compression 'brotli'"):
        Writer(bytearray().extend, compression="brotli")
