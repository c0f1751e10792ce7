"""``logs recover`` over a corpus of damaged files this test makes: every chunk whose CRC
holds is kept (counted against the undamaged file), and the output always validates."""

from __future__ import annotations

import pytest
from mcap.reader import make_reader

from coop_sa.cli import main
from coop_sa.recording.format import LogError
from coop_sa.recording.reader import read_log
from coop_sa.recording.recorder import EpisodeRecorder
from coop_sa.recording.recovery import recover
from games.model.env import ModelGame, ModelOperator
from planners.baselines import RandomArbiter

EPISODES = 20


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """One file per run: one chunk per episode (the recorder flushes at every episode end)."""
    folder = tmp_path_factory.mktemp("corpus")
    game = ModelGame(max_rounds=30)
    ops = {a: ModelOperator() for a in game.operator_agents}
    with EpisodeRecorder(folder, game="model", run="r", per="run") as rec:
        for seed in range(EPISODES):
            rec.run_episode(game, RandomArbiter(), ops, seed=seed)
    path = rec.last_path
    with open(path, "rb") as f:
        chunks = make_reader(f).get_summary().chunk_indexes
    assert len(chunks) == EPISODES
    return path.read_bytes(), [(c.chunk_start_offset, c.chunk_length) for c in chunks]


def flip_length(data, chunks, i):
    start, _ = chunks[i]
    data[start + 3] ^= 0x40            # the chunk's record length


def zero(data, chunks, *which):
    for i in which:
        start, length = chunks[i]
        data[start:start + length] = bytes(length)


def flip_payload(data, chunks, i):
    start, length = chunks[i]
    data[start + length - 7] ^= 0xFF   # compressed bytes: the CRC fails


def flip_header(data, chunks):
    data[8 + 1] ^= 0x10                # the header record's length


def flip_magic(data, chunks):
    data[2] ^= 0x01


# (name, damage, chunks lost, cut the file at this chunk's start, or None)
CASES = [
    ("length byte in chunk 7", lambda d, c: flip_length(d, c, 7), {7}, None),
    ("three zeroed chunks", lambda d, c: zero(d, c, 3, 9, 15), {3, 9, 15}, None),
    ("one byte of the header", flip_header, set(), None),
    ("one byte of the magic", flip_magic, set(), None),
    ("payload byte in chunk 12", lambda d, c: flip_payload(d, c, 12), {12}, None),
    ("first chunk zeroed, no footer", lambda d, c: zero(d, c, 0), {0}, 19),
    ("length byte in chunk 4, cut in chunk 16",
     lambda d, c: flip_length(d, c, 4), {4}, 16),
    ("header and last chunk", lambda d, c: (flip_header(d, c), flip_length(d, c, 19)),
     {19}, None),
]


@pytest.mark.parametrize("name,damage,lost,cut", CASES, ids=[c[0] for c in CASES])
def test_recover_keeps_every_intact_chunk(tmp_path, good, name, damage, lost, cut, capsys):
    data, chunks = good
    broken = bytearray(data)
    damage(broken, chunks)
    if cut is not None:
        start, length = chunks[cut]
        broken = broken[:start + length // 2]
        lost = lost | set(range(cut, EPISODES))
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(bytes(broken))
    out = tmp_path / "fixed.mcap"
    assert main(["logs", "recover", str(bad), "-o", str(out)]) == 0
    line = capsys.readouterr().out.strip()
    kept = EPISODES - len(lost)
    assert f"from {kept} complete chunk(s)" in line, line
    episodes = read_log(out)                     # the output validates, CRCs and all
    assert [ep.header["seed"] for ep in episodes] == [s for s in range(EPISODES)
                                                      if s not in lost]
    assert all(ep.complete for ep in episodes)
    assert main(["logs", "info", str(out)]) == 0
    assert capsys.readouterr().out.startswith("OK")


def test_nothing_valid_is_refused_and_force_output_validates(tmp_path, good, capsys):
    data, chunks = good
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(bytes(1000))
    assert main(["logs", "recover", str(junk)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not an MCAP file" in err[0]
    assert not list(tmp_path.glob(".*recover*"))
    intact = tmp_path / "intact.mcap"
    intact.write_bytes(data)
    with pytest.raises(LogError, match="already a complete MCAP file"):
        recover(intact)
    report = recover(intact, tmp_path / "copy.mcap", force=True)
    assert report.chunks == EPISODES and report.bad_chunks == 0
    assert len(read_log(tmp_path / "copy.mcap")) == EPISODES


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_killed_run_file_is_recovered_whatever_its_compression(tmp_path, compression):
    """A run file as a kill leaves it (finished episodes flushed, no footer) gives back
    every finished episode with each of the compressions the recorder offers."""
    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", run="k", per="run", compression=compression)
    for seed in range(3):
        rec.run_episode(game, RandomArbiter(), {a: ModelOperator() for a in
                                                game.operator_agents}, seed=seed)
    killed = tmp_path / ".run-killed.mcap.part"
    killed.write_bytes(rec.storage.file.temp.read_bytes())   # what is on disk before the close
    rec.close()
    report = recover(killed, tmp_path / "recovered.mcap")
    assert report.complete_episodes == 3
    assert [ep.header["seed"] for ep in read_log(tmp_path / "recovered.mcap")] == [0, 1, 2]
