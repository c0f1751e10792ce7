"""The recorder: files mcap's own reader validates, counts that match, exact replay,
beliefs, clean failure, the command-line helpers and one-line errors for damaged files."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest
from mcap.reader import NonSeekingReader, make_reader

from coop_sa.cli import main
from coop_sa.cli.record_options import add_record_arguments, recorder_from_args
from coop_sa.errors import CoopSAError, PluginError
from coop_sa.formalism.belief import update_belief
from coop_sa.play.agents import Arbiter
from coop_sa.play.provenance import episode_id
from coop_sa.recording.format import SCHEMAS, LogError
from coop_sa.recording.reader import log_files, read_log, read_logs, replay_episode
from coop_sa.recording.recorder import DEFAULT_DIR, EpisodeRecorder, run_recorded
from games.model.env import ModelGame, ModelOperator
from planners.baselines import AlwaysArbiter, RandomArbiter


class BayesArbiter(Arbiter):
    """Always picks operator ``index`` and keeps the exact Bayes belief over hidden states."""

    name = "bayes-test"

    def __init__(self, model, index: int = 0):
        self.model, self.index = model, index

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        self.b = self.model.b0.copy()
        self.x = self.model.x0

    def act(self, observation, mask=None):
        self.x = self.model.obs_index(observation)
        return self.index

    def observe(self, action, observation):
        x2 = self.model.obs_index(observation)
        self.b, _ = update_belief(self.model, self.b, self.x, action, x2)
        self.x = x2

    @property
    def belief(self):
        return {h: float(p) for h, p in zip(self.model.hidden_labels, self.b, strict=True)}


def operators_for(game):
    return {a: ModelOperator() for a in game.operator_agents}


def test_counts_match_mcap_summary_with_crcs(tmp_path):
    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", run="r")
    results = [rec.run_episode(game, BayesArbiter(game.momdp), operators_for(game), seed=s)
               for s in range(5)]
    files = sorted((tmp_path / "r").glob("*.mcap"))
    assert len(files) == 5
    assert not list((tmp_path / "r").glob(".*"))  # no temporary file left
    for path, result in zip(files, results, strict=True):
        with open(path, "rb") as f:
            reader = make_reader(f, validate_crcs=True)
            summary = reader.get_summary()
            stats = summary.statistics
            topics = {c.id: c.topic for c in summary.channels.values()}
            counts = {topics[cid]: n for cid, n in stats.channel_message_counts.items()}
            assert counts == {"/episode": 1, "/steps": 1, "/episode_end": 1}
            assert stats.schema_count == 3 and stats.channel_count == 3
            assert {s.name for s in summary.schemas.values()} == {n for n, _ in SCHEMAS.values()}
            assert all(s.encoding == "jsonschema" for s in summary.schemas.values())
            assert all(c.message_encoding == "json" for c in summary.channels.values())
            assert all(ci.compression == "zstd" for ci in summary.chunk_indexes)
            messages = list(reader.iter_messages())
            assert len(messages) == stats.message_count == sum(counts.values())
        with open(path, "rb") as f:  # the sequential reader also checks the data-section CRC
            seq = list(NonSeekingReader(f, validate_crcs=True).iter_messages())
        assert len(seq) == stats.message_count
        (batch,) = [json.loads(m.data) for _, c, m in seq if c.topic == "/steps"]
        cols = batch["columns"]      # one list per stored field, one entry per step
        assert len(batch["beliefs"]) == result.n_rounds + 1
        assert list(zip(cols["agent"], cols["action"], cols["state_after"], strict=True)) == [
            (s.agent, s.action, s.state_after) for s in result.steps]
        assert "state_before" not in cols   # every step starts where the previous one ended
        read = read_log(path)[0].steps
        assert [(s["agent"], s["state_before"], s["reward"]) for s in read] == [
            (s.agent, s.state_before, s.rewards["arbiter_0"]) for s in result.steps]


def _every_field(steps, profiles, seconds=None):
    """Every field of each step as the readers give it, built straight from the Steps (the
    reference); ``seconds``: the decision times as stored."""
    rounds, out = 0, []
    for i, s in enumerate(steps):
        out.append({"index": i, "round": rounds, "agent": s.agent, "action": s.action,
                    "state_before": s.state_before, "state_after": s.state_after,
                    "rewards": s.rewards, "reward": s.rewards.get("arbiter_0", 0.0),
                    "decision_s": s.seconds if seconds is None else seconds[i],
                    "privileged": {"profiles_before": profiles[i],
                                   "profiles_after": profiles[i + 1]}})
        rounds += s.agent != "arbiter_0"
    return out


@pytest.mark.parametrize("chained", [True, False])
def test_lean_steps_read_back_as_every_field(chained):
    """The lean /steps message (stored columns, profile changes) is read back into every
    per-step field, whether or not the states chain; the decision times are stored as whole
    nanoseconds."""
    from coop_sa.play.episode import Step
    from coop_sa.recording.format import FORMAT
    from coop_sa.recording.reader import _steps_of
    from coop_sa.recording.recorder import steps_message

    rng = np.random.default_rng(3)
    states = ["x0", "x1", "x2", "x3", "x4", "x5", "x6"]
    steps, profiles = [], [{"human": "normal", "auto": "nominal"}]
    for i in range(6):
        agent = "arbiter_0" if i % 2 == 0 else "human_0"
        before = states[i] if chained or i != 3 else "elsewhere"
        steps.append(Step(agent=agent, action=int(rng.integers(3)), state_before=before,
                          state_after=states[i + 1], seconds=float(rng.random()),
                          rewards={"arbiter_0": -float(i), "human_0": -float(i),
                                   "auto_0": 0.5}))
        profiles.append({"human": "fatigued" if i >= 3 else "normal", "auto": "nominal"})
    msg = json.loads(json.dumps(steps_message(steps, "x0", profiles, [])))
    assert ("state_before" in msg["columns"]) is not chained
    assert msg["privileged"]["profile_changes"] == [[3, profiles[4]]]
    header = {"format": FORMAT, "initial_state": "x0"}
    whole_ns = [int(s.seconds * 1e9) / 1e9 for s in steps]
    read = _steps_of(msg, header, "mem")
    assert read == _every_field(steps, profiles, whole_ns)
    assert all(abs(r["decision_s"] - s.seconds) < 1e-9 for r, s in zip(read, steps, strict=True))


def test_episode_content_and_belief(tmp_path):
    """Hand-derived belief: with b0 = 0.5/0.5 the human succeeding at t1 gives
    P(expert) = 0.8*0.5 / (0.8*0.5 + 0.6*0.5) = 4/7; failing gives 0.2/(0.2+0.4) = 1/3."""
    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", game_args={}, meta={"level": "none"})
    seen = set()
    for seed in range(30):
        rec.run_episode(game, BayesArbiter(game.momdp), operators_for(game), seed=seed)
        (ep,) = read_log(rec.last_path)
        h = ep.header
        assert h["seed"] == seed and h["game"] == "model" and h["level"] == "none"
        assert h["agents"] == ["arbiter_0", "human_0", "robot_0"]
        assert h["profiles"]["human"] in ("novice", "expert")
        # built by hand, not through the registry: logged under module:Class
        assert h["operators"][0] == {"agent": "human_0", "operator": "human",
                                     "policy": "games.model.env:ModelOperator",
                                     "source": {"name": "games.model.env:ModelOperator",
                                                "kwargs": {}},
                                     "profile": h["profiles"]["human"]}
        assert h["episode_id"] == episode_id(h) and len(h["episode_id"]) == 20
        before, after = ep.true_profiles(ep.steps[1])
        assert before == {"human": h["profiles"]["human"], "robot": "default"}
        assert "profiles_before" in ep.steps[1]["privileged"]
        assert ep.beliefs[0] == {"step": -1, "state": "t1",
                                 "belief": {"human=novice": 0.5, "human=expert": 0.5}}
        first = ep.steps[1]["state_after"]
        expert = ep.beliefs[1]["belief"]["human=expert"]
        assert expert == pytest.approx(4 / 7 if first == "s1" else 1 / 3, abs=1e-12)
        seen.add(first)
        assert ep.complete and ep.end["terminated"] and not ep.end["truncated"]
        assert ep.end["total_reward"] == sum(s["reward"] for s in ep.steps)
    assert seen == {"s1", "f1"}


def test_replay_is_exact_and_detects_tampering(tmp_path):
    game = ModelGame(max_rounds=50)
    rec = EpisodeRecorder(tmp_path, game="model")
    for seed in range(40):
        rec.run_episode(game, RandomArbiter(), operators_for(game), seed=seed,
                        options={"profiles": {"human": "expert"}} if seed % 2 else None)
    episodes = read_logs([tmp_path])
    assert len(episodes) == 40
    fresh = ModelGame(max_rounds=50)
    assert all(replay_episode(fresh, ep) == [] for ep in episodes)
    ep = episodes[0]
    arb = next(s for s in ep.steps if s["agent"] == "arbiter_0")
    arb["action"] = 1 - arb["action"]
    assert replay_episode(fresh, ep)
    assert main(["replay", str(tmp_path), "--verify"]) == 0


def test_failed_episode_leaves_no_file(tmp_path):
    class Boom(ModelOperator):
        def act(self, observation):
            raise RuntimeError("boom")

    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", run="r")
    with pytest.raises(PluginError, match=r"human_0 \(.*Boom\): act raised RuntimeError: boom"):
        rec.run_episode(game, AlwaysArbiter(0), {a: Boom() for a in game.operator_agents},
                        seed=0)
    assert list((tmp_path / "r").iterdir()) == []


def test_record_arguments_and_helper(tmp_path):
    parser = argparse.ArgumentParser()
    add_record_arguments(parser)
    args = parser.parse_args([])
    assert args.record == DEFAULT_DIR and not args.no_record
    rec = recorder_from_args(args, game="model")
    assert isinstance(rec, EpisodeRecorder) and str(rec.directory) == DEFAULT_DIR
    assert recorder_from_args(parser.parse_args(["--no-record"]), game="model") is None
    args = parser.parse_args(["--record", str(tmp_path / "elsewhere")])
    rec = recorder_from_args(args, game="model", run="x")
    game = ModelGame()
    run_recorded(rec, game, RandomArbiter(), operators_for(game), seed=1)
    assert len(list((tmp_path / "elsewhere" / "x").glob("*.mcap"))) == 1
    plain = run_recorded(None, game, RandomArbiter(), operators_for(game), seed=1)
    assert plain.n_rounds == 2


def test_globs_and_folders(tmp_path):
    game = ModelGame()
    for run in ("a", "b"):
        rec = EpisodeRecorder(tmp_path, game="model", run=run)
        for seed in range(3):
            rec.run_episode(game, RandomArbiter(), operators_for(game), seed=seed)
    (tmp_path / "a" / ".ep99999-s0-p1.mcap.part").write_bytes(b"junk")
    assert len(log_files([tmp_path])) == 6
    assert len(log_files([str(tmp_path / "*" / "*.mcap")])) == 6
    assert len(log_files([tmp_path / "a", str(tmp_path / "a" / "*.mcap")])) == 3
    with pytest.raises(LogError, match="no file matches"):
        log_files([str(tmp_path / "zzz*.mcap")])


@pytest.fixture
def damaged(tmp_path):
    game = ModelGame()
    rec = EpisodeRecorder(tmp_path, game="model", run="r")
    rec.run_episode(game, RandomArbiter(), operators_for(game), seed=0)
    good = rec.last_path.read_bytes()
    files = {"truncated": good[: len(good) - 40], "cut_early": good[:200],
             "not_mcap": b"hello world, not a log", "empty": b""}
    flipped = bytearray(good)   # one byte of the first chunk's compressed data
    with open(rec.last_path, "rb") as f:
        chunk = make_reader(f).get_summary().chunk_indexes[0]
    flipped[chunk.chunk_start_offset + chunk.chunk_length - 5] ^= 0xFF
    files["flipped"] = bytes(flipped)
    rng = np.random.default_rng(0)
    for k in range(20):
        noisy = bytearray(good)
        for i in rng.integers(8, len(good), size=3):
            noisy[i] = rng.integers(256)
        files[f"noisy{k}"] = bytes(noisy)
    paths = {}
    for name, data in files.items():
        p = tmp_path / f"{name}.mcap"
        p.write_bytes(data)
        paths[name] = p
    return paths


def test_damaged_files_raise_log_error(damaged):
    for name in ("truncated", "cut_early", "not_mcap", "empty", "flipped"):
        with pytest.raises(LogError) as info:
            read_log(damaged[name])
        assert str(damaged[name]) in str(info.value)
    with pytest.raises(LogError, match="truncated"):
        read_log(damaged["truncated"])
    with pytest.raises(LogError, match="not an MCAP file"):
        read_log(damaged["not_mcap"])
    with pytest.raises(LogError, match="corrupt"):
        read_log(damaged["flipped"])


def test_damaged_files_are_one_line_at_the_cli(damaged, capsys):
    for name, path in damaged.items():
        for argv in (["replay", str(path)], ["logs", "recover", str(path), "-o",
                                              str(path.with_suffix(".out"))]):
            status = main(argv)
            err = capsys.readouterr().err
            if status == 0:  # noise that missed every checked byte, or a recoverable file
                continue
            assert status == 2, (name, argv)
            lines = err.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("coop-sa: error: "), (name, err)
            assert "Traceback" not in err
    assert main(["logs", "info", str(damaged["truncated"])]) == 2
    out = capsys.readouterr().out
    assert out.startswith("BAD") and "recoverable" in out


def test_message_encoding_is_plain_json():
    from coop_sa.recording.format import dumps
    base = {"index": 3, "round": 1, "agent": "human_0", "action": 2, "state_before": 'a"b\\c',
            "state_after": "é|x", "rewards": {"arbiter_0": -0.1, "human_0": 1e-300},
            "reward": -0.1}
    assert json.loads(dumps(base)) == base
    assert json.loads(dumps({**base, "action": np.int64(2)})) == base
    assert json.loads(dumps({**base, "action": np.array([0.5, 1.0], dtype=np.float32)}))[
        "action"] == [0.5, 1.0]
    assert json.loads(dumps({**base, "reward": float("nan")}))["reward"] is None
    assert json.loads(dumps({1: {2, 1}})) == {"1": [1, 2]}


def test_run_mode_marks_a_failed_episode_incomplete(tmp_path):
    from coop_sa.estimation.counts import count_transitions

    class BoomLater(ModelOperator):
        def act(self, observation):
            raise RuntimeError("boom")

    game = ModelGame()
    good = operators_for(game)
    with EpisodeRecorder(tmp_path, game="model", run="r", per="run") as rec:
        rec.run_episode(game, AlwaysArbiter(1), good, seed=0)
        with pytest.raises(PluginError, match="act raised RuntimeError: boom"):
            rec.run_episode(game, AlwaysArbiter(1), {a: BoomLater() for a in good}, seed=1)
        rec.run_episode(game, AlwaysArbiter(1), good, seed=2)
    (path,) = (tmp_path / "r").glob("*.mcap")
    episodes = read_log(path)
    assert [ep.header["seed"] for ep in episodes] == [0, 1, 2]
    assert [ep.complete for ep in episodes] == [True, False, True]
    counts = count_transitions(episodes)
    assert counts.episodes == 2 and counts.skipped_incomplete == 1


def test_two_recorders_in_one_run_folder_do_not_collide(tmp_path):
    game = ModelGame()
    for per in ("episode", "run"):
        recs = [EpisodeRecorder(tmp_path, game="model", run=per, per=per) for _ in range(2)]
        for rec in recs:
            rec.run_episode(game, RandomArbiter(), operators_for(game), seed=0)
            rec.close()
        assert len(list((tmp_path / per).glob("*.mcap"))) == 2


def test_a_file_of_another_format_is_one_line(tmp_path):
    """Only the format this coop-sa writes is read; any other is refused, naming both."""
    from mcap.writer import Writer

    from coop_sa.recording.format import FORMAT, dumps
    path = tmp_path / "old.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="coop-sa", library="coop-sa/coop-sa-episode/1")
        channel = w.register_channel("/episode", "json",
                                     w.register_schema("/episode", "jsonschema", b"{}"))
        w.add_message(channel, log_time=0, publish_time=0, data=dumps(
            {"format": "coop-sa-episode/1", "game": "model", "seed": 4, "agents": [],
             "operators": [], "profiles": {}, "initial_state": "t1"}))
        w.finish()
    with pytest.raises(LogError, match=f"unknown recording format 'coop-sa-episode/1' "
                                       f"\\(this coop-sa reads {FORMAT}\\)"):
        read_log(path)


def test_true_profiles_are_read_once_a_step_and_must_be_new_dicts(tmp_path):
    """The profiles after each step come from one ``current_profiles()`` call a step; a game
    that hands out its own dict (so every step would show the last truth) is refused."""
    from coop_sa.play.episode import run_episode
    from games.uav.env import env
    from operators.uav import UAVAuto, UAVHuman

    game = env()
    base = game.unwrapped
    calls = []
    real = base.current_profiles
    base.current_profiles = lambda: calls.append(1) or real()
    ops = {"human_0": UAVHuman(), "auto_0": UAVAuto()}
    rec = EpisodeRecorder(tmp_path, game="uav", run="r")
    extra, lengths = set(), set()
    for seed in range(6):   # episodes of different lengths
        calls.clear()
        run_episode(game, RandomArbiter(), ops, seed=seed)
        plain = len(calls)   # the game's own calls, if any
        calls.clear()
        result = rec.run_episode(game, RandomArbiter(), ops, seed=seed)
        lengths.add(len(result.steps))
        extra.add(len(calls) - plain - len(result.steps))
        assert [s["privileged"]["profiles_after"] for s in read_log(rec.last_path)[-1].steps] \
            == [s.profiles for s in result.steps]
    assert len(lengths) > 1 and extra == {1}   # one call a step, and one at the reset
    shared = {"human": "normal", "auto": "nominal"}
    base.current_profiles = lambda: shared
    with pytest.raises(CoopSAError, match="same dict object"):
        rec.run_episode(game, RandomArbiter(), ops, seed=7)
    assert not list((tmp_path / "r").glob(".*"))   # the refused episode left no file


def test_readers_take_the_format_from_the_format_module_only():
    """The reader, recovery and Foxglove import the format (version, schemas, columns,
    errors, serialisation) from coop_sa.recording.format, never from the writer's modules."""
    import ast
    from pathlib import Path

    import coop_sa.recording as recording

    folder = Path(recording.__file__).parent
    writer = {"coop_sa.recording.recorder", "coop_sa.recording.storage",
              "coop_sa.recording.mcap_file"}
    for name in ("reader", "recovery", "foxglove"):
        tree = ast.parse((folder / f"{name}.py").read_text())
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        assert "coop_sa.recording.format" in imported, name
        assert not imported & writer, (name, imported & writer)
