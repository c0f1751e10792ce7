"""Salvage damaged MCAP recordings: keep every chunk whose CRC holds, whatever lies between.

Why a scanner of our own: the ``mcap`` stream reader stops at the first record it cannot
parse, so one flipped length byte loses everything after it. ``salvage`` walks the file
record by record and, where a record is damaged, resynchronises: it searches forward for the
next offset where a chunk starts (opcode 0x06, lengths inside the file, a known compression,
the decompressed size and CRC as the chunk says). Schemas and channels come from the chunks
and the summary section; if both are lost the coop-sa layout (``coop_sa.recording.format``'s
``SCHEMAS``, in registration order) stands in. ``recover`` rewrites what was kept into a
fresh file with a new header, drops messages whose episode header was lost, and checks that
the result reads back (``coop_sa.recording.reader.read_log``) before it replaces anything.
"""

from __future__ import annotations

import io
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path

from mcap.data_stream import ReadDataStream
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    Chunk,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    Message,
    MessageIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)
from mcap.stream_reader import breakup_chunk

from coop_sa.recording.format import FORMAT, PROFILE, LogError, serialised_schemas
from coop_sa.recording.mcap_writer import MAGIC, Writer
from coop_sa.recording.reader import read_bytes, read_log

CHUNK, MESSAGE = 0x06, 0x05
OPCODES = set(range(0x01, 0x10))
COMPRESSIONS = ("zstd", "", "lz4")
MAX_UNCOMPRESSED = 1 << 30   # a chunk claiming more than this is damage, not data


@dataclass
class Salvage:
    """What a pass over a damaged file found."""

    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    chunks: int = 0            # chunks kept (CRC held)
    bad_chunks: int = 0        # chunks dropped (CRC failed, damaged, or indexed but not found)
    skipped_bytes: int = 0     # bytes of damage passed over while resynchronising
    had_footer: bool = False
    magic_ok: bool = True
    stopped: str | None = None


def _chunk_at(data: bytes, pos: int) -> tuple[Chunk, int] | None:
    """The chunk record starting at ``pos`` if its structure is sound, and its end offset."""
    if pos + 9 > len(data) or data[pos] != CHUNK:
        return None
    (length,) = struct.unpack_from("<Q", data, pos + 1)
    end = pos + 9 + length
    if length < 40 or end > len(data):
        return None
    body = pos + 9
    _, _, size, crc, clen = struct.unpack_from("<QQQII", data, body)
    if clen > 8 or body + 32 + clen + 8 > end or size > MAX_UNCOMPRESSED:
        return None
    compression = data[body + 32:body + 32 + clen].decode("ascii", "replace")
    if compression not in COMPRESSIONS:
        return None
    (dlen,) = struct.unpack_from("<Q", data, body + 32 + clen)
    if body + 40 + clen + dlen != end:
        return None
    chunk = Chunk.read(ReadDataStream(io.BytesIO(data[body:end])))
    return chunk, end


def _records(chunk: Chunk) -> list | None:
    """The records of a chunk whose content checks out (it decompresses, with any of the
    MCAP compressions, and its CRC holds), else None."""
    try:
        return breakup_chunk(chunk, validate_crc=True)
    except Exception:   # damage shows as any of zstd's, lz4's, struct's or mcap's errors
        return None


def _take(out: Salvage, records) -> None:
    for rec in records:
        if isinstance(rec, Schema):
            out.schemas.setdefault(rec.id, rec)
        elif isinstance(rec, Channel):
            out.channels.setdefault(rec.id, rec)
        elif isinstance(rec, Message):
            out.messages.append(rec)


_READERS = {0x01: Header.read, 0x02: Footer.read, 0x03: Schema.read, 0x04: Channel.read,
            0x07: MessageIndex.read, 0x08: ChunkIndex.read, 0x0A: AttachmentIndex.read,
            0x0B: Statistics.read, 0x0D: MetadataIndex.read, 0x0E: SummaryOffset.read,
            0x0F: DataEnd.read, 0x0C: Metadata.read, 0x09: Attachment.read}


def _simple_record(data: bytes, pos: int, out: Salvage, indexed: set[int]) -> int | None:
    """Read the record (not a chunk) at ``pos``; the offset after it, or None if it is damaged:
    its length must be exactly what its fields use, so a bad length cannot swallow a chunk."""
    opcode = data[pos]
    if opcode not in OPCODES or opcode == CHUNK or pos + 9 > len(data):
        return None
    (length,) = struct.unpack_from("<Q", data, pos + 1)
    end = pos + 9 + length
    if end > len(data):
        return None
    stream = ReadDataStream(io.BytesIO(data[pos + 9:end]))
    try:
        record = (Message.read(stream, length) if opcode == MESSAGE
                  else _READERS[opcode](stream))
    except Exception:
        return None
    if stream.count != length:
        return None
    if isinstance(record, ChunkIndex):
        indexed.add(record.chunk_start_offset)
    elif isinstance(record, Footer):
        out.had_footer = True
    else:
        _take(out, [record])
    return end


def _resync(data: bytes, pos: int) -> int:
    """The next offset after ``pos`` where a sound chunk starts (len(data) if none)."""
    at = data.find(bytes([CHUNK]), pos + 1)
    while at != -1:
        found = _chunk_at(data, at)
        if found is not None and _records(found[0]) is not None:
            return at
        at = data.find(bytes([CHUNK]), at + 1)
    return len(data)


def salvage(path: str | Path) -> Salvage:
    """Every chunk of ``path`` whose CRC holds, and the schemas and channels found anywhere."""
    path = str(path)
    data = read_bytes(path)
    out = Salvage(magic_ok=data.startswith(MAGIC))
    pos = len(MAGIC) if out.magic_ok else _resync(data, -1)
    kept: set[int] = set()
    indexed: set[int] = set()
    while pos < len(data):
        if data[pos:pos + len(MAGIC)] == MAGIC and pos == len(data) - len(MAGIC):
            break   # the closing magic
        found = _chunk_at(data, pos)
        if found is not None:   # a sound chunk record: keep it if its content checks out
            chunk, end = found
            records = _records(chunk)
            if records is None:
                out.bad_chunks += 1
                out.stopped = out.stopped or f"a chunk at byte {pos} fails its CRC"
            else:
                _take(out, records)
                out.chunks += 1
                kept.add(pos)
            pos = end
            continue
        after = _simple_record(data, pos, out, indexed)
        if after is not None:
            pos = after
            continue
        nxt = _resync(data, pos)   # a damaged record: skip to the next sound chunk
        out.skipped_bytes += nxt - pos
        out.bad_chunks += data[pos] == CHUNK
        out.stopped = out.stopped or f"damage at byte {pos}"
        pos = nxt
    if indexed:   # the summary's index says how many chunks there were
        out.bad_chunks = len(indexed - kept)
    elif out.skipped_bytes and out.bad_chunks == 0:
        out.bad_chunks = 1   # at least one chunk was in the damaged stretch
    _default_layout(out)
    return out


def _default_layout(out: Salvage) -> None:
    """Channels lost with their chunk: the coop-sa layout (ids in registration order)."""
    used = {m.channel_id for m in out.messages}
    if used <= set(out.channels):
        return
    for i, (topic, (name, schema)) in enumerate(serialised_schemas().items(), start=1):
        out.schemas.setdefault(i, Schema(id=i, name=name, encoding="jsonschema", data=schema))
        out.channels.setdefault(i, Channel(id=i, topic=topic, message_encoding="json",
                                           schema_id=i, metadata={}))


@dataclass
class RecoverReport:
    source: str
    output: str
    messages: int
    chunks: int
    bad_chunks: int
    episodes: int
    complete_episodes: int
    had_footer: bool
    orphans: int = 0

    def line(self) -> str:
        lost = f", {self.bad_chunks} damaged chunk(s) dropped" if self.bad_chunks else ""
        orphans = (f", {self.orphans} message(s) of episodes whose header was lost dropped"
                   if self.orphans else "")
        return (f"{self.source}: recovered {self.messages} messages from {self.chunks} "
                f"complete chunk(s){lost}{orphans}; {self.complete_episodes} of "
                f"{self.episodes} episode(s) complete -> {self.output}")


def default_output(path: str | Path) -> Path:
    """Where ``recover`` writes: a ``.name.mcap.part`` file becomes ``name.mcap``; any other
    file is rewritten in place."""
    p = Path(path)
    if p.name.endswith(".part"):
        name = p.name[: -len(".part")]
        return p.with_name(name[1:] if name.startswith(".") else name)
    return p


def _episode_messages(found: Salvage) -> tuple[list[Message], int]:
    """The messages that belong to a kept episode header (in file order), and how many did
    not (their ``/episode`` message was in a lost chunk)."""
    topics = {cid: ch.topic for cid, ch in found.channels.items()}
    kept, orphans, inside = [], 0, False
    for m in found.messages:
        topic = topics.get(m.channel_id)
        if topic is None:
            orphans += 1
            continue
        if topic == "/episode":
            inside = True
        if inside:
            kept.append(m)
        else:
            orphans += 1
        if topic == "/episode_end":
            inside = False
    return kept, orphans


def _write(found: Salvage, messages: list[Message], tmp: Path) -> None:
    with open(tmp, "wb") as f:
        writer = Writer(f.write, compression="zstd")
        writer.start(profile=PROFILE, library=f"coop-sa/{FORMAT} (recovered)")
        schema_ids = {sid: writer.register_schema(s.name, s.encoding, s.data)
                      for sid, s in found.schemas.items()}
        channel_ids = {cid: writer.register_channel(ch.topic, ch.message_encoding,
                                                    schema_ids.get(ch.schema_id, 0),
                                                    dict(ch.metadata))
                       for cid, ch in found.channels.items()}
        for m in messages:
            writer.add_message(channel_ids[m.channel_id], log_time=m.log_time, data=m.data,
                               publish_time=m.publish_time, sequence=m.sequence)
        writer.finish()


def recover(path: str | Path, output: str | Path | None = None,
            force: bool = False) -> RecoverReport:
    """Rewrite a damaged or footerless file into a valid one with every chunk whose CRC
    holds; the result is read back with every check before it replaces anything."""
    path = str(path)
    found = salvage(path)
    if not found.messages and not found.magic_ok:
        raise LogError(f"{path}: not an MCAP file (no MCAP magic and no sound chunk)")
    intact = (found.had_footer and found.stopped is None and found.bad_chunks == 0
              and found.magic_ok)
    if intact and not force:
        raise LogError(f"{path}: already a complete MCAP file (use --force to rewrite it)")
    messages, orphans = _episode_messages(found)
    if not messages:
        why = [found.stopped] if found.stopped else []
        if found.bad_chunks:
            why.append(f"{found.bad_chunks} damaged chunk(s) dropped")
        reason = f" ({'; '.join(why)})" if why else ""
        raise LogError(f"{path}: no complete chunk to recover{reason}")
    dest = Path(output) if output is not None else default_output(path)
    tmp = dest.with_name(f".{dest.name}.recover-{os.getpid()}")
    try:
        _write(found, messages, tmp)
        episodes = read_log(tmp)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise LogError(f"{dest}: cannot write: {exc.strerror}") from None
    except LogError as exc:
        tmp.unlink(missing_ok=True)
        raise LogError(f"{path}: what survives does not make a valid recording "
                       f"({str(exc).removeprefix(str(tmp) + ': ')}); nothing written") from None
    try:
        os.replace(tmp, dest)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise LogError(f"{dest}: cannot write: {exc.strerror}") from None
    if dest != Path(path) and Path(path).name.endswith(".part"):
        Path(path).unlink(missing_ok=True)
    return RecoverReport(source=path, output=str(dest), messages=len(messages),
                         chunks=found.chunks, bad_chunks=found.bad_chunks,
                         episodes=len(episodes),
                         complete_episodes=sum(ep.complete for ep in episodes),
                         had_footer=found.had_footer, orphans=orphans)
