"""Record episodes of any coop-sa AEC game to MCAP: a subscriber of the episode loop.

``EpisodeRecorder`` holds what a run's episodes share (the folder, the game and its
arguments, the storage: ``coop_sa.recording.storage``); for each episode it makes an
``EpisodeWriter``, a subscriber of ``coop_sa.play.episode.run_episode`` that writes the
episode's messages into the file the storage opened. A killed process loses at most the
episode in flight (``docs/recording.md``: files, crash safety and cost).

Each file holds JSON messages (named JSON schemas in ``coop_sa.recording.format``, zstd
chunks written by ``coop_sa.recording.mcap_file``) on three channels:

- ``/episode``     one message: game, game arguments, level, seed, reset options, agents,
                   operators under the name they were built from (registry name, entry point
                   or ``module:Class``, with keyword arguments) and their true profile, the
                   arbiter under its label and name, a stable ``episode_id``, the code
                   version, the initial abstract state, the env's ``episode_info()`` at reset;
- ``/steps``       one message per episode, the steps as columns: agent, action, abstract
                   state after the step (and before it, only where that is not the state
                   the previous step ended in), the per-agent rewards, the wall-clock nanoseconds
                   the agent took to decide (``decision_ns``: a person's thinking time);
                   under ``privileged`` (what a real person's log lacks) every operator's
                   true profile at the start and the steps where it changed, if the game
                   offers ``current_profiles()``; and the arbiter's ``belief`` at the start and
                   after every operator step (only if the arbiter keeps one). Readers
                   (``coop_sa.recording.reader``) give back one dict per step with the derived
                   fields too: index, round, state before, team reward, true profiles
                   before and after, the decision time in seconds (``decision_s``);
- ``/episode_end`` one message: return, steps, rounds, choices, whether the game terminated
                   or was truncated, ``episode_info()`` at the end. An episode the person
                   ended (closed the window, Esc) gets ``complete: false, aborted: true``
                   and its file is finished like any other.

The seed, the reset options and every action are enough to replay an episode exactly
(``coop_sa.recording.reader.replay_episode``).
"""

from __future__ import annotations

import os
import re
import time
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from coop_sa.errors import CoopSAError, SessionAborted
from coop_sa.play.agents import Arbiter, OperatorPolicy, operator_of
from coop_sa.play.contract import ARBITER, EpisodeInfo, offers
from coop_sa.play.episode import EpisodeResult, EpisodeStart, Step, keeps_belief, run_episode
from coop_sa.play.provenance import built_from, code_version, episode_id, players_key
from coop_sa.recording.format import FORMAT
from coop_sa.recording.mcap_file import EpisodeFile
from coop_sa.recording.mcap_writer import COMPRESSION
from coop_sa.recording.storage import PER, InMemory, Storage, storage_for

DEFAULT_DIR = os.environ.get("COOP_SA_LOG_DIR", "logs")   # where recordings go by default
DEFAULT_CHUNK_SIZE = 1024 * 1024
__all__ = ["DEFAULT_DIR", "PER", "EpisodeRecorder", "EpisodeWriter", "run_recorded",
           "steps_message"]


def steps_message(steps: list[Step], initial_state: Any, profiles: list[dict] | None,
                  beliefs: list[dict]) -> dict:
    """The ``/steps`` message of an episode: the steps' stored fields as columns (field ->
    one value per step: a few list passes instead of a dict per step), the state before a
    step only if some step did not start where the previous one ended (``initial_state``
    for the first), the true ``profiles`` (at the reset, then after every step) as the
    start and the changes, and the beliefs. ``coop_sa.recording.reader`` turns it back into
    one dict per step. Why so lean: a short episode's recording cost grows with what is
    written."""
    before = [s.state_before for s in steps]
    after = [s.state_after for s in steps]
    columns = {"agent": [s.agent for s in steps], "action": [s.action for s in steps],
               "state_after": after, "rewards": [s.rewards for s in steps],
               # whole nanoseconds: a float's 17 digits were half the compressed steps
               "decision_ns": [int(s.seconds * 1e9) for s in steps]}
    try:
        chained = before[:1] == [initial_state][:len(before)] and before[1:] == after[:-1]
    except (ValueError, TypeError):   # states that do not compare (arrays): keep them all
        chained = False
    if not chained:
        columns["state_before"] = before
    message: dict[str, Any] = {"columns": columns, "beliefs": beliefs}
    if profiles is not None:
        message["privileged"] = {
            "profiles_start": profiles[0],
            "profile_changes": [[i, p] for i, p in enumerate(profiles[1:])
                                if p != profiles[i]]}
    return message


def _true_profiles(found: dict | None, info: dict, operators: dict[str, OperatorPolicy]
                   ) -> dict[str, Any]:
    """Every operator's true profile: the game's ``current_profiles()`` (``found``), else its
    ``episode_info()['profiles']`` (``info``), else the policies' ``profile`` attributes."""
    known = dict(found) if found is not None else dict(info.get("profiles", {}) or {})
    out = {}
    for agent, policy in operators.items():
        op = operator_of(agent)
        out[op] = known.get(op, known.get(agent, getattr(policy, "profile", None)))
    return out


def _operator_steps(steps: list[Step]) -> int:
    return sum(s.agent != ARBITER for s in steps)


class EpisodeWriter:
    """One episode's messages, as a subscriber of the episode loop: the ``/episode`` header at
    the reset; the ``/steps`` and ``/episode_end`` messages at the end, built once from the
    steps (each carries the belief and true profiles after it). An episode the person ended
    is kept, marked aborted; a failed one is marked incomplete where the storage keeps it
    (a file of many episodes), else its file is deleted."""

    wants_profiles = True

    def __init__(self, recorder: EpisodeRecorder, out: EpisodeFile, meta: dict | None,
                 started: float):
        self.recorder, self.out, self.meta, self.started = recorder, out, meta, started
        self.start: EpisodeStart | None = None   # set once the header is written
        self.state: Any = None

    def on_reset(self, start: EpisodeStart) -> None:
        header = self.recorder.header(start, self.meta)
        self.out.write("/episode", header)
        self.start, self.state = start, header["initial_state"]

    def on_end(self, result: EpisodeResult, error: BaseException | None) -> None:
        rec, storage, steps = self.recorder, self.recorder.storage, result.steps
        if error is None and self._shared_dict(steps):
            error = CoopSAError(f"game {rec.game!r}: current_profiles() returned the same "
                                "dict object at two steps; it must return a new dict at "
                                "every call (else the earlier steps' truth is overwritten)")
            self._failed(error, steps)
            raise error
        if error is None:
            self._write_rest(steps, {
                "total_reward": result.total_reward, "rounds": result.n_rounds,
                "choices": result.choices, "info": result.info,
                "terminated": result.terminated, "truncated": result.truncated,
                "complete": True})
            rec.stored(storage.finish(self.out))
            rec.episodes_written += 1
        elif isinstance(error, SessionAborted) and self.start is not None:
            # the person quit: keep the episode, marked aborted, in a finished file
            self._write_rest(steps, {"total_reward": result.total_reward,
                                     "rounds": _operator_steps(steps), "complete": False,
                                     "aborted": True})
            rec.episodes_written += 1
            rec.stored(storage.finish(self.out))
        else:
            self._failed(error, steps)

    def _failed(self, error: BaseException, steps: list[Step]) -> None:
        storage = self.recorder.storage
        if storage.keeps_failed and self.start is not None:   # mark it incomplete
            self._write_rest(steps, {"total_reward": 0.0, "complete": False,
                                     "rounds": _operator_steps(steps)})
        storage.abort(self.out)

    def _shared_dict(self, steps: list[Step]) -> bool:
        """Whether the game's ``current_profiles()`` handed out one dict twice (the last two
        steps' are compared, once an episode, instead of copying at every step): every step
        would then show the last truth."""
        return (self.start is not None and self.start.profiles is not None
                and len(steps) >= 2 and steps[-1].profiles is steps[-2].profiles)

    def _write_rest(self, steps: list[Step], end: dict) -> None:
        start = self.start
        truth = None   # the start, then after every step; not if the game shared a dict
        if start.profiles is not None and not self._shared_dict(steps):
            truth = [dict(start.profiles)]
            truth += [s.profiles for s in steps]
        beliefs = [] if start.belief is None else [
            {"step": -1, "state": start.state, "belief": start.belief}]
        if keeps_belief(start.arbiter):   # else every step's is None
            beliefs += [{"step": i, "state": s.state_after, "belief": s.belief}
                        for i, s in enumerate(steps)
                        if s.agent != ARBITER and s.belief is not None]
        self.out.write("/steps", steps_message(steps, self.state, truth, beliefs))
        self.out.write("/episode_end", {**end, "steps": len(steps),
                                        "wall_time_s": time.perf_counter() - self.started})


@dataclass
class EpisodeRecorder:
    """Records the episodes played through it (``subscribers``, ``run_episode``) to MCAP.

    ``per`` chooses the storage (``coop_sa.recording.storage``): ``"episode"`` (default), one
    file per episode, ``directory/run/epNNNNN-s<seed>-p<pid>.mcap``; ``"run"``, all episodes
    of this process in ``directory/run/run-p<pid>.mcap``, renamed by ``close()`` (also called
    at exit); ``"memory"``, the bytes for ``take()``. ``run`` defaults to ``<UTC
    time>-<game>``. ``game`` and ``game_args`` are stored so that a replay can rebuild the
    game (keep ``game_args`` JSON-able); ``meta`` goes into every ``/episode`` message.
    ``foxglove=True`` adds the channels of ``coop_sa.recording.foxglove`` (the scene of every
    step, the belief as a plot) for Foxglove's viewer.
    """

    directory: str | Path = DEFAULT_DIR
    game: str = "unknown"
    game_args: dict = field(default_factory=dict)
    run: str | None = None
    meta: dict = field(default_factory=dict)
    chunk_size: int = DEFAULT_CHUNK_SIZE
    compression: str = "zstd"
    fsync: bool = False
    per: str = "episode"
    foxglove: bool = False
    episodes_written: int = 0
    last_path: Path | None = None
    _storage: Storage | None = field(default=None, repr=False, compare=False)
    _cache: tuple | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.run is None:
            stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%S")
            safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", self.game)
            self.run = f"{stamp}-{safe}"
        if self.compression not in COMPRESSION:
            raise CoopSAError(f"compression must be one of {sorted(COMPRESSION)}, got "
                              f"{self.compression!r}")
        if self.per not in (*PER, "memory"):
            raise CoopSAError(f"recording per {self.per!r}: choose one of {PER}")

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["_storage"] = state["_cache"] = None   # a worker opens its own
        return state

    def __enter__(self) -> EpisodeRecorder:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    @property
    def run_dir(self) -> Path:
        return Path(self.directory) / str(self.run)

    @property
    def storage(self) -> Storage:
        """Where the episodes go, chosen once by ``per``."""
        if self._storage is None:
            self._storage = storage_for(self.per, self.run_dir, self.chunk_size,
                                        self.compression, self.fsync)
        return self._storage

    def stored(self, where: Path | None) -> None:
        if where is not None:
            self.last_path = where

    def close(self) -> None:
        """Finish the run file (``per="run"``): footer written, renamed to its final name."""
        if self._storage is not None:
            self.stored(self._storage.close())

    def take(self) -> bytes | None:
        """``per="memory"``: the MCAP bytes of the episodes since the last ``take`` (None if
        there were none), for a worker that sends them to the process writing the files."""
        storage = self.storage
        return storage.take() if isinstance(storage, InMemory) else None

    def subscribers(self, env: Any, seed: int, meta: dict | None = None) -> list[Any]:
        """The subscribers that record one episode of ``env`` played from ``seed`` into the
        file the storage opens now: its messages and, with ``foxglove``, the Foxglove
        channels (registered before the header, as the file's layout has them)."""
        started = time.perf_counter()
        out = self.storage.open(seed, self.episodes_written)
        writer = EpisodeWriter(self, out, meta, started)
        if not self.foxglove:
            return [writer]
        from coop_sa.recording.foxglove import FoxgloveChannels

        return [writer, FoxgloveChannels(out, env.unwrapped)]

    def run_episode(self, env: Any, arbiter: Arbiter, operators: dict[str, OperatorPolicy],
                    seed: int, options: dict | None = None, meta: dict | None = None,
                    subscribers: tuple = ()) -> EpisodeResult:
        """``coop_sa.play.episode.run_episode`` with the episode recorded (and
        ``subscribers`` listening too); its result."""
        return run_episode(env, arbiter, operators, seed, options,
                           [*self.subscribers(env, seed, meta), *subscribers])

    # the /episode header ----------------------------------------------------------------
    def _players(self, agents: list[str], arbiter: Any, operators: dict[str, Any],
                 label: Any) -> tuple[list[str], list[dict], dict, bytes]:
        """The header fields a run's episodes share (agents, operators and arbiter as built,
        their part of the episode id), worked out again only when they change (compared by
        value: a run builds new players for every episode): they are a good part of a short
        episode's recording cost."""
        sources = [built_from(operators.get(a)) for a in agents[1:]]
        arb = built_from(arbiter)
        who = (agents, sources, arb, label, self.game, self.game_args)
        if self._cache is not None and self._cache[0] == who:
            return self._cache[1]
        ops = [{"agent": a, "operator": operator_of(a), "policy": source["name"],
                "source": source} for a, source in zip(agents[1:], sources, strict=True)]
        key = players_key({"game": self.game, "game_args": self.game_args, "operators": ops,
                           "arbiter_label": label, "arbiter_source": arb,
                           "code_version": code_version()})
        self._cache = (who, (list(agents), ops, arb, key))
        return self._cache[1]

    def header(self, start: EpisodeStart, meta: dict | None) -> dict:
        """The ``/episode`` message of the episode that ``start`` begins."""
        base = start.env.unwrapped
        all_meta = {**self.meta, **(meta or {})} if meta else self.meta
        label = all_meta.get("arbiter_label")
        agents, ops, arb, key = self._players(base.possible_agents, start.arbiter,
                                              start.operators, label)
        info = dict(base.episode_info()) if offers(base, EpisodeInfo) else {}
        profiles = _true_profiles(start.profiles, info, {
            a: start.operators[a] for a in agents[1:] if a in start.operators})
        header = {
            "format": FORMAT, "game": self.game, "game_args": self.game_args,
            "level": all_meta.get("level", info.get("level")),
            "seed": int(start.seed), "options": start.options,
            "episode": self.episodes_written, "run": self.run, "agents": agents,
            "operators": [{**o, "profile": profiles.get(o["operator"])} for o in ops],
            "profiles": profiles,
            "arbiter": str(label) if label is not None else arb["name"],
            "arbiter_name": arb["name"], "arbiter_label": label, "arbiter_source": arb,
            "code_version": code_version(),
            "initial_state": base.abstract_state(), "start_info": info, "meta": all_meta}
        header["episode_id"] = episode_id(header, key)
        return header


def run_recorded(recorder: EpisodeRecorder | None, env: Any, arbiter: Arbiter,
                 operators: dict[str, OperatorPolicy], seed: int, options: dict | None = None,
                 meta: dict | None = None, subscribers: tuple = ()) -> EpisodeResult:
    """Play one episode, recorded if ``recorder`` is not None (what every command calls);
    ``subscribers`` listen too (a film)."""
    if recorder is None:
        return run_episode(env, arbiter, operators, seed, options, subscribers)
    return recorder.run_episode(env, arbiter, operators, seed, options=options, meta=meta,
                                subscribers=subscribers)
