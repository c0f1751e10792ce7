"""Record episodes of any coop-sa AEC game to MCAP: one file per episode, renamed when done.

Why one file per episode (the default): a file is written under a hidden temporary name
(``.epNNNNN-....mcap.part``) and renamed to its final ``*.mcap`` name only after the MCAP
footer is written, so a killed process loses at most the episode in flight, every finished
episode is a complete, CRC-checked MCAP file, and parallel workers never share a file. For
many short episodes ``per="run"`` puts a process's episodes in one file instead, flushed at
every episode boundary (the per-file cost, ~0.2 ms, then goes away); a killed run then needs
``coop-sa logs recover`` to get its finished episodes back.

Each file holds JSON messages (named JSON schemas, zstd chunks, written by
``coop_sa.recording.mcap_file``) on three channels (formats 1 to 3 are still read):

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
                   has ``current_profiles()``; and the arbiter's ``belief`` at the start and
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

import atexit
import os
import re
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from coop_sa.errors import CoopSAError, SessionAborted
from coop_sa.play.agents import Arbiter, OperatorPolicy, operator_of
from coop_sa.play.contract import ARBITER
from coop_sa.play.episode import EpisodeResult, Step, run_episode
from coop_sa.play.provenance import built_from, code_version, episode_id, players_key
from coop_sa.recording.format import FORMAT, PROFILE, dumps, serialised_schemas
from coop_sa.recording.mcap_file import EpisodeFile, free_name
from coop_sa.recording.mcap_writer import COMPRESSION

DEFAULT_DIR = os.environ.get("COOP_SA_LOG_DIR", "logs")   # where recordings go by default
DEFAULT_CHUNK_SIZE = 1024 * 1024
PER = ("episode", "run")   # the command-line choices; "memory" is for workers


def steps_message(steps: list[Step], initial_state: Any, profiles: list[dict] | None,
                  beliefs: list[dict]) -> dict:
    """The ``/steps`` message of an episode: the steps' stored fields as columns (field ->
    one value per step: a few list passes instead of a dict per step), the state before a
    step only if some step did not start where the previous one ended (``initial_state``
    for the first), the true ``profiles`` (at the reset, then after every step) as the
    start and the changes, and the beliefs. ``log_reader`` turns it back into one dict per
    step. Why so lean: a short episode's recording cost grows with what is written."""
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


def _fresh(probed: list[dict]) -> bool:
    """Whether the game's ``current_profiles()`` gave new dicts, as it must (the built-in
    games do): a game handing out its own dict would show every step the last truth. Its
    last two answers are compared, once per episode, instead of copying at every step."""
    return len(probed) < 2 or probed[-1] is not probed[-2]


def _keeps_belief(arbiter: Any) -> bool:
    """Whether ``arbiter.belief`` can be anything but None (the base class's property always
    is None): asked once per episode instead of after every step."""
    if "belief" in getattr(arbiter, "__dict__", {}):
        return True
    found = getattr(type(arbiter), "belief", None)
    return found is not None and found is not Arbiter.belief


def _true_profiles(base: Any, info: dict, operators: dict[str, OperatorPolicy]
                   ) -> dict[str, Any]:
    """Every operator's true profile: the game's ``current_profiles()``, else its
    ``episode_info()['profiles']`` (``info``), else the policies' ``profile`` attributes."""
    found: dict[str, Any] = {}
    if hasattr(base, "current_profiles"):
        found = dict(base.current_profiles())
    else:
        found = dict(info.get("profiles", {}) or {})
    out = {}
    for agent, policy in operators.items():
        op = operator_of(agent)
        out[op] = found.get(op, found.get(agent, getattr(policy, "profile", None)))
    return out


@dataclass
class EpisodeRecorder:
    """Plays episodes through ``coop_sa.play.episode.run_episode`` and records them to MCAP.

    ``per="episode"`` (default): one file per episode, ``directory/run/epNNNNN-s<seed>-p<pid>
    .mcap``, written as ``.NAME.part`` and renamed once complete; no file is open between
    episodes, so the recorder can be pickled to workers. ``per="run"``: all episodes of this
    process in one file, ``directory/run/run-p<pid>.mcap``, written as ``.NAME.part``, the
    chunk flushed at every episode end and renamed by ``close()`` (also called at exit); a
    killed process leaves the ``.part`` file, whose finished episodes ``coop-sa logs recover``
    restores. ``run`` defaults to ``<UTC time>-<game>``. ``game`` and ``game_args`` are stored
    so that a replay can rebuild the game (keep ``game_args`` JSON-able); ``meta`` goes into
    every ``/episode`` message. ``foxglove=True`` adds the channels of
    ``coop_sa.recording.foxglove`` (the scene of every step, the belief as a plot) for
    Foxglove's viewer.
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
    _file: EpisodeFile | None = field(default=None, repr=False, compare=False)
    _cache: tuple | None = field(default=None, repr=False, compare=False)
    _made: tuple | None = field(default=None, repr=False, compare=False)  # (pid, run folder)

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
        state["_file"] = state["_cache"] = state["_made"] = None   # a worker opens its own
        return state

    def __enter__(self) -> EpisodeRecorder:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        """Finish the run file (``per="run"``): footer written, renamed to its final name."""
        if self._file is not None and self._file.final is not None:
            f, self._file = self._file, None
            self.last_path = f.finish()

    def _close_at_exit(self) -> None:
        """``close`` at interpreter exit, where an error (a full disk) gets one line, not an
        "Exception ignored" traceback: the command has already reported its own error."""
        part = self._file.temp if self._file is not None else None
        try:
            self.close()
        except CoopSAError as exc:
            print(f"coop-sa: {exc}; the run's finished episodes are in {str(part)!r} "
                  "(coop-sa logs recover restores them)", file=sys.stderr)

    def take(self) -> bytes | None:
        """``per="memory"``: the MCAP bytes of the episodes since the last ``take`` (None if
        there were none), for a worker that sends them to the process writing the files."""
        if self._file is None or self._file.final is not None:
            return None
        f, self._file = self._file, None
        return f.finish()

    @property
    def run_dir(self) -> Path:
        return Path(self.directory) / str(self.run)

    def _new_file(self, final: Path | None) -> EpisodeFile:
        return EpisodeFile(final, serialised_schemas(), dumps, profile=PROFILE,
                           library=f"coop-sa/{FORMAT}", chunk_size=self.chunk_size,
                           compression=self.compression, fsync=self.fsync and final is not None)

    def _open(self, seed: int) -> EpisodeFile:
        if self.per == "memory":
            if self._file is None:
                self._file = self._new_file(None)
            return self._file
        if self.per == "run" and self._file is not None and self._file.pid == os.getpid():
            return self._file
        run_dir = self.run_dir
        if self._made != (os.getpid(), run_dir):   # once, not before every episode's file
            try:
                run_dir.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise CoopSAError(f"cannot create log folder {str(run_dir)!r}: "
                                  f"{exc.strerror}") from None
            self._made = (os.getpid(), run_dir)
        if self.per == "run":
            self._file = self._new_file(free_name(run_dir, f"run-p{os.getpid()}"))
            atexit.register(self._close_at_exit)
            return self._file
        stem = f"ep{self.episodes_written:05d}-s{seed}-p{os.getpid()}"
        return self._new_file(free_name(run_dir, stem))

    def _players(self, base: Any, arbiter: Arbiter, operators: dict[str, OperatorPolicy],
                 label: Any) -> tuple[list[str], list[dict], dict, bytes]:
        """The header fields a run's episodes share (agents, operators and arbiter as built,
        their part of the episode id), worked out again only when they change (compared by
        value: a run builds new players for every episode): they are a good part of a short
        episode's recording cost."""
        agents = base.possible_agents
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

    def _header(self, env: Any, arbiter: Arbiter, operators: dict[str, OperatorPolicy],
                seed: int, options: dict | None, meta: dict | None) -> dict:
        """The ``/episode`` message, read right after the reset."""
        base = env.unwrapped
        all_meta = {**self.meta, **(meta or {})} if meta else self.meta
        label = all_meta.get("arbiter_label")
        agents, ops, arb, key = self._players(base, arbiter, operators, label)
        info = dict(base.episode_info()) if hasattr(base, "episode_info") else {}
        profiles = _true_profiles(base, info, {a: operators[a] for a in agents[1:]
                                               if a in operators})
        header = {
            "format": FORMAT, "game": self.game, "game_args": self.game_args,
            "level": all_meta.get("level", info.get("level")),
            "seed": int(seed), "options": options, "episode": self.episodes_written,
            "run": self.run, "agents": agents,
            "operators": [{**o, "profile": profiles.get(o["operator"])} for o in ops],
            "profiles": profiles,
            "arbiter": str(label) if label is not None else arb["name"],
            "arbiter_name": arb["name"], "arbiter_label": label, "arbiter_source": arb,
            "code_version": code_version(),
            "initial_state": base.abstract_state(), "start_info": info, "meta": all_meta}
        header["episode_id"] = episode_id(header, key)
        return header

    def run_episode(self, env: Any, arbiter: Arbiter, operators: dict[str, OperatorPolicy],
                    seed: int, options: dict | None = None, meta: dict | None = None,
                    on_step: Callable[[Step, Any], None] | None = None) -> EpisodeResult:
        """``coop_sa.play.episode.run_episode`` with every message recorded; returns its result.

        Per step only references are kept (the step, the true profiles, the belief after an
        operator's step); the ``/steps`` message is built once, at the episode's end."""
        out = self._open(seed)
        base = env.unwrapped
        current_profiles = getattr(base, "current_profiles", None)
        played = EpisodeResult(seed=seed, total_reward=0.0)
        steps = played.steps
        beliefs: list[dict] = []
        start: dict[str, Any] = {}   # set once the header is written: state and profiles
        keeps_belief = _keeps_belief(arbiter)
        started = time.perf_counter()
        fox = None
        if self.foxglove:
            from coop_sa.recording.foxglove import recorder_hook

            fox = recorder_hook(out, base)

        def after_reset(_env: Any) -> None:
            header = self._header(env, arbiter, operators, seed, options, meta)
            out.write("/episode", header)
            start["state"] = header["initial_state"]
            if current_profiles is not None:
                start["profiles"] = dict(current_profiles())

        def snapshot(index: int, state: Any) -> None:
            """The arbiter's belief (copied once) after step ``index``, and the scene."""
            belief = arbiter.belief if keeps_belief else None
            if belief is not None:
                belief = dict(belief)
                beliefs.append({"step": index, "state": state, "belief": belief})
            if fox is not None:
                fox(index, belief)

        def record(step: Step, env_: Any) -> None:
            """Only for what the probe does not give: beliefs, the scene, the caller's hook."""
            if len(steps) == 1:   # the arbiter has been reset: its belief and the scene
                snapshot(-1, step.state_before)
            if step.agent != ARBITER:
                snapshot(len(steps) - 1, step.state_after)
            if on_step is not None:
                on_step(step, env_)

        def write_rest(end: dict) -> None:
            truth = None   # the start, then after every step; not if the game shared a dict
            if "profiles" in start and _fresh(played.probes):
                truth = [start["profiles"], *played.probes]
            out.write("/steps", steps_message(steps, start["state"], truth, beliefs))
            out.write("/episode_end", {**end, "steps": len(steps),
                                       "wall_time_s": time.perf_counter() - started})

        def end_file() -> None:
            if self.per == "run":
                out.flush()
                self.last_path = out.temp
            elif self.per == "episode":
                try:
                    self.last_path = out.finish()
                except CoopSAError:
                    out.abort()   # no half-written file left behind
                    raise

        try:
            hook = record if keeps_belief or fox is not None or on_step is not None else None
            result = run_episode(env, arbiter, operators, seed, on_step=hook, options=options,
                                 on_reset=after_reset, result=played, probe=current_profiles)
            if current_profiles is not None and not _fresh(played.probes):
                raise CoopSAError(f"game {self.game!r}: current_profiles() returned the same "
                                  "dict object at two steps; it must return a new dict at "
                                  "every call (else the earlier steps' truth is overwritten)")
        except SessionAborted:
            # the person quit: keep the episode, marked aborted, in a finished file
            if start:   # the header is written
                write_rest({"total_reward": played.total_reward,
                            "rounds": sum(s.agent != ARBITER for s in steps),
                            "complete": False, "aborted": True})
                self.episodes_written += 1
                end_file()
            elif self.per == "episode":
                out.abort()
            raise
        except BaseException:
            if self.per != "episode" and start:  # mark it incomplete
                write_rest({"total_reward": 0.0, "complete": False,
                            "rounds": sum(s.agent != ARBITER for s in steps)})
                out.flush()
            elif self.per == "episode":
                out.abort()
            raise
        write_rest({"total_reward": result.total_reward, "rounds": result.n_rounds,
                    "choices": result.choices, "info": result.info,
                    "terminated": result.terminated, "truncated": result.truncated,
                    "complete": True})
        end_file()
        self.episodes_written += 1
        return result


def run_recorded(recorder: EpisodeRecorder | None, env: Any, arbiter: Arbiter,
                 operators: dict[str, OperatorPolicy], seed: int, options: dict | None = None,
                 meta: dict | None = None,
                 on_step: Callable[[Step, Any], None] | None = None) -> EpisodeResult:
    """Play one episode, recorded if ``recorder`` is not None (what every command calls)."""
    if recorder is None:
        return run_episode(env, arbiter, operators, seed, on_step=on_step, options=options)
    return recorder.run_episode(env, arbiter, operators, seed, options=options, meta=meta,
                                on_step=on_step)
