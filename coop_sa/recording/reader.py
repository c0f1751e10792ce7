"""Read coop-sa MCAP recordings back, check them, replay episodes.

Why a module of its own: the recorder must stay small and fast; reading has to cope with
every way a file can be damaged (killed writer, truncated copy, flipped bytes) and turn each
into one ``LogError`` line, never a traceback.
"""

from __future__ import annotations

import glob
import io
import json
import struct
import zlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mcap.reader import NonSeekingReader
from mcap.records import Channel, Message

from coop_sa.play.agents import Arbiter, OperatorPolicy, operator_of
from coop_sa.play.contract import ARBITER
from coop_sa.play.episode import EndEpisode, Step, run_episode
from coop_sa.play.provenance import episode_id
from coop_sa.recording.format import FORMAT, SCHEMAS, LogError
from coop_sa.recording.mcap_writer import FOOTER_SIZE, MAGIC

TOPICS = tuple(SCHEMAS)   # /episode, /steps, /episode_end


@dataclass
class EpisodeLog:
    """One recorded episode: its ``/episode`` header, steps, beliefs and ``/episode_end``."""

    path: str
    header: dict
    steps: list[dict] = field(default_factory=list)
    beliefs: list[dict] = field(default_factory=list)
    end: dict | None = None

    @property
    def complete(self) -> bool:
        return self.end is not None and bool(self.end.get("complete", False))

    @property
    def aborted(self) -> bool:
        """The person ended this episode (closed the window, Esc); it is not complete."""
        return self.end is not None and bool(self.end.get("aborted", False))

    @property
    def total_reward(self) -> float:
        if self.end is not None:
            return float(self.end["total_reward"])
        return float(sum(s["reward"] for s in self.steps))

    @property
    def operator_steps(self) -> list[dict]:
        return [s for s in self.steps if s["agent"] != ARBITER]

    @property
    def game(self) -> str:
        return str(self.header.get("game"))

    @property
    def episode_id(self) -> str:
        """The recorded stable id (computed from the header if it lacks one)."""
        return str(self.header.get("episode_id") or episode_id(self.header))

    @staticmethod
    def true_profiles(step: dict) -> tuple[dict, dict] | None:
        """Privileged: every operator's true profile before and after ``step``, or None when
        the log does not know them (a real person's log)."""
        priv = step.get("privileged") or {}
        before, after = priv.get("profiles_before"), priv.get("profiles_after")
        if before is None or after is None:
            return None
        return dict(before), dict(after)

    def profile_before(self, step: dict, operator: str | None = None) -> Any:
        """An operator's true profile when ``step`` began (default: the acting operator's);
        per-step if the game logs it, else the episode's profile from the header."""
        op = operator or operator_of(step["agent"])
        return self.profile_given(self.true_profiles(step), op)

    def profile_given(self, known: tuple[dict, dict] | None, operator: str) -> Any:
        """``operator``'s profile before a step whose ``true_profiles`` are ``known``: from
        them when they name it, else the episode's profile from the header."""
        if known is not None and operator in known[0]:
            return known[0][operator]
        return self.header.get("profiles", {}).get(operator)


def drop_duplicates(episodes: Sequence[EpisodeLog]) -> tuple[list[EpisodeLog], int]:
    """One episode per ``episode_id`` (a complete copy preferred, else the first seen) and
    how many copies were dropped: resumed, repeated or concurrent runs record an episode
    more than once, and counting it twice biases estimates and shrinks standard errors."""
    chosen: dict[str, EpisodeLog] = {}
    for ep in episodes:
        key = ep.episode_id
        if key not in chosen or (ep.complete and not chosen[key].complete):
            chosen[key] = ep
    kept = list(chosen.values())
    return kept, len(episodes) - len(kept)


# reading ---------------------------------------------------------------------------------
def read_bytes(path: str) -> bytes:
    """A log file's bytes, or one ``LogError`` line: missing, unreadable, or empty (nothing
    reached the disk before the writer stopped)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        raise LogError(f"{path}: no such file") from None
    except OSError as exc:
        raise LogError(f"{path}: cannot read: {exc.strerror}") from None
    if not data:
        raise LogError(f"{path}: empty file (nothing reached the disk before the writer "
                       "stopped)")
    return data


def _check_magic(data: bytes, path: str) -> None:
    """Fail with one clear line unless the file starts like an MCAP file."""
    head = data[:len(MAGIC)]
    if len(head) < len(MAGIC) and MAGIC.startswith(head):
        raise LogError(f"{path}: truncated inside the MCAP magic bytes")
    if head != MAGIC:
        raise LogError(f"{path}: not an MCAP file (it does not start with the MCAP magic)")


def _describe(exc: BaseException) -> str:
    text = str(exc).strip()
    name = type(exc).__name__
    if name == "EndOfFile" or isinstance(exc, EOFError | struct.error):
        return "truncated: the file ends before its footer"
    if name == "InvalidMagic":
        return "not an MCAP file (bad magic bytes)"
    if name == "RecordLengthLimitExceeded":
        return "truncated or corrupt: a record claims to be longer than the whole file"
    if name == "CRCValidationError":
        return f"corrupt: {text}"
    return f"corrupt or unreadable ({name}: {text})" if text else f"corrupt ({name})"


def _check_summary_crc(data: bytes, path: str) -> None:
    """The footer's CRC over the summary section (mcap's reader does not check it)."""
    footer = len(data) - len(MAGIC) - FOOTER_SIZE
    summary_start, _, crc = struct.unpack_from("<QQI", data, footer + 9)
    if crc == 0:
        return
    start = summary_start if summary_start else footer
    if not 0 < start <= footer:
        raise LogError(f"{path}: corrupt: the footer points outside the file")
    actual = zlib.crc32(data[start:len(data) - len(MAGIC) - 4])
    if actual != crc:
        raise LogError(f"{path}: corrupt: crc validation failed in the summary section, "
                       f"expected: {crc}, calculated: {actual}")


def _steps_of(msg: dict, header: dict, path: str) -> list[dict]:
    """The per-step dicts of a ``/steps`` message (stored as columns). Only what cannot be
    derived is stored; the rest is filled in here: index, round, state before (the previous
    state after; the header's initial state first), team reward (the arbiter's), the true
    profiles before and after (from the start and the changes) and the decision time in
    seconds from the stored nanoseconds."""
    cols = msg.get("columns")
    if not isinstance(cols, dict) or len({len(v) for v in cols.values()}) > 1:
        raise LogError(f"{path}: corrupt /steps message (columns of unequal length)")
    keys = list(cols)
    steps = [dict(zip(keys, row, strict=True)) for row in zip(*cols.values(), strict=True)]
    try:
        _derive(steps, header, msg.get("privileged"))
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
        raise LogError(f"{path}: corrupt /steps message ({type(exc).__name__}: {exc})") from None
    return steps


def _derive(steps: list[dict], header: dict, privileged: dict | None) -> None:
    """Fill in the fields the format does not store (see ``_steps_of``)."""
    state, rounds = header.get("initial_state"), 0
    changes = dict((int(i), p) for i, p in privileged["profile_changes"]) if privileged else {}
    profiles = privileged["profiles_start"] if privileged else None
    for i, step in enumerate(steps):
        step["index"], step["round"] = i, rounds
        step.setdefault("state_before", state)
        state = step["state_after"]
        step["reward"] = step["rewards"].get(ARBITER, 0.0)
        rounds += step["agent"] != ARBITER
        step["decision_s"] = step.pop("decision_ns") / 1e9
        if privileged:
            after = changes.get(i, profiles)
            step["privileged"] = {"profiles_before": profiles, "profiles_after": after}
            profiles = after


def _episodes_from(messages: Iterable[tuple[str, dict]], path: str) -> list[EpisodeLog]:
    episodes: list[EpisodeLog] = []
    current: EpisodeLog | None = None
    for topic, msg in messages:
        if topic == "/episode":
            if msg.get("format") != FORMAT:
                raise LogError(f"{path}: unknown recording format {msg.get('format')!r} "
                               f"(this coop-sa reads {FORMAT})")
            current = EpisodeLog(path=path, header=msg)
            episodes.append(current)
        elif current is None:
            raise LogError(f"{path}: {topic} message outside an episode (no /episode before "
                           "it)")
        elif topic == "/steps":
            current.steps.extend(_steps_of(msg, current.header, path))
            current.beliefs.extend(msg["beliefs"])
        elif topic == "/episode_end":
            current.end = msg
            current = None   # anything after it needs its own /episode
    return episodes


def _decode(channel: Channel, message: Message, path: str) -> dict:
    if channel.message_encoding != "json":
        raise LogError(f"{path}: channel {channel.topic} is {channel.message_encoding!r}, "
                       "not a coop-sa JSON channel")
    try:
        return json.loads(message.data)
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise LogError(f"{path}: corrupt JSON message on {channel.topic}: {exc}") from None


def read_log(path: str | Path) -> list[EpisodeLog]:
    """Every episode in one MCAP file, with chunk and data-section CRCs checked.

    A file that ends before its footer, fails a CRC or is not a coop-sa recording raises
    ``LogError`` naming the file and what is wrong.
    """
    path = str(path)
    data = read_bytes(path)
    _check_magic(data, path)
    messages: list[tuple[str, dict]] = []
    try:
        # No record can be longer than the file: a damaged length fails fast.
        reader = NonSeekingReader(io.BytesIO(data), validate_crcs=True,
                                  record_size_limit=len(data))
        for _, channel, message in reader.iter_messages(log_time_order=False):
            if channel.topic in TOPICS:
                messages.append((channel.topic, _decode(channel, message, path)))
        _check_summary_crc(data, path)
    except LogError:
        raise
    except Exception as exc:  # any damage the mcap reader trips over
        hint = f" (try: coop-sa logs recover {path})" if "truncated" in _describe(exc) else ""
        raise LogError(f"{path}: {_describe(exc)}{hint}") from None
    episodes = _episodes_from(messages, path)
    if not episodes:
        raise LogError(f"{path}: no coop-sa episode in this file")
    return episodes


def log_files(paths: Sequence[str | Path], unfinished: list[Path] | None = None) -> list[Path]:
    """The ``*.mcap`` files named by ``paths``: files, folders (searched recursively) and
    glob patterns. Temporary ``.part`` files in folders (episodes or runs a killed process
    left) are not read; they are added to ``unfinished`` if given."""
    found: list[Path] = []
    for raw in paths:
        raw = str(raw)
        matches = sorted(glob.glob(raw, recursive=True)) if glob.has_magic(raw) else [raw]
        if not matches:
            raise LogError(f"{raw}: no file matches this pattern")
        for m in matches:
            p = Path(m)
            if p.is_dir():
                found.extend(sorted(q for q in p.rglob("*.mcap") if not q.name.startswith(".")))
                if unfinished is not None:
                    unfinished.extend(sorted(p.rglob(".*.part")))
            elif p.exists():
                found.append(p)
            else:
                raise LogError(f"{raw}: no such file or folder")
    unique = list(dict.fromkeys(found))
    if not unique:
        raise LogError(f"no .mcap files in {', '.join(map(str, paths))}")
    return unique


def read_logs(paths: Sequence[str | Path], skip_bad: bool = False,
              errors: list[str] | None = None) -> list[EpisodeLog]:
    """Episodes of every file ``paths`` names; with ``skip_bad`` a damaged file is noted in
    ``errors`` and skipped instead of raising."""
    episodes: list[EpisodeLog] = []
    for p in log_files(paths):
        try:
            episodes.extend(read_log(p))
        except LogError as exc:
            if not skip_bad:
                raise
            if errors is not None:
                errors.append(str(exc))
    return episodes


# replay ----------------------------------------------------------------------------------
class _Record:
    """A recorded episode's steps, for players that repeat them one after another, and a
    subscriber comparing what the replay does with what was recorded. Where the replay
    leaves the record it notes why and ends the episode (``EndEpisode``)."""

    def __init__(self, episode: EpisodeLog):
        self.episode, self.steps = episode, episode.steps
        self.next = 0   # the recorded step to play next
        self.problems: list[str] = []

    def action(self, agent: str) -> Any:
        if self.next >= len(self.steps):   # an aborted episode stops where the person quit
            if not self.episode.aborted:
                self.problems.append(f"the replay goes on after the {len(self.steps)} "
                                     "recorded steps")
            raise EndEpisode("the record ends here")
        rec = self.steps[self.next]
        self.next += 1
        if rec["agent"] != agent:
            self.problems.append(f"step {rec['index']}: recorded agent {rec['agent']}, "
                                 f"replay has {agent}")
            raise EndEpisode("the replay left the record")
        return rec["action"]

    def on_step(self, step: Step) -> None:
        rec = self.steps[self.next - 1]
        if (step.state_before, step.state_after) != (rec["state_before"], rec["state_after"]):
            self.problems.append(f"step {rec['index']}: recorded {rec['state_before']} -> "
                                 f"{rec['state_after']}, replay {step.state_before} -> "
                                 f"{step.state_after}")
        reward = step.rewards.get(ARBITER, 0.0)
        if reward != rec["reward"]:
            self.problems.append(f"step {rec['index']}: recorded reward {rec['reward']}, "
                                 f"replay {reward}")


class _RecordedOperator(OperatorPolicy):
    name = "recorded"

    def __init__(self, record: _Record, agent: str):
        self.record, self.agent = record, agent

    def act(self, observation: Any) -> Any:
        return self.record.action(self.agent)


class _RecordedArbiter(Arbiter):
    """The recorded choices, and the recorded belief after every operator step."""

    def __init__(self, record: _Record):
        self.record = record
        self.name = str(record.episode.header.get("arbiter", ""))
        self.by_step = {b["step"]: b["belief"] for b in record.episode.beliefs}
        self._belief = None

    def reset(self, rng: Any, n_operators: int) -> None:
        self._belief = self.by_step.get(-1)

    def act(self, state: Any, mask: Any = None) -> int:
        return self.record.action(ARBITER)

    def observe(self, action: int, state: Any) -> None:
        self._belief = self.by_step.get(self.record.next - 1, self._belief)

    @property
    def belief(self) -> dict[str, float] | None:
        return self._belief


def replay_episode(env: Any, episode: EpisodeLog, subscribers: Iterable[Any] = ()
                   ) -> list[str]:
    """Re-play ``episode`` in ``env`` (built like the recorded game) through the episode loop,
    from its seed, options and recorded actions (and the recorded beliefs, for the
    subscribers); return the mismatches between recorded and replayed abstract states and
    rewards (empty: the replay is exact). ``subscribers`` hear the replayed episode's events
    (``replay --render`` films it so, as ``play --render`` films a live one)."""
    record = _Record(episode)
    operators = {a: _RecordedOperator(record, a) for a in env.possible_agents[1:]}
    try:
        run_episode(env, _RecordedArbiter(record), operators, episode.header["seed"],
                    episode.header.get("options"), [record, *subscribers])
    except EndEpisode:
        pass
    if record.next < len(record.steps):
        record.problems.append("the replay ended before the recorded steps did")
    return record.problems
