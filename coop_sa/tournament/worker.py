"""A tournament worker: plays batches of episodes of one (cell, arbiter).

A worker builds each game, operator and arbiter once per cell (a model is built, or value
iteration solved, once per worker and cell, not per episode) and keeps them in a small LRU
cache. Everything is found through ``coop_sa.play.registry``: the runner imports no game. The same
class runs in this process, in a spawned worker process, or in a Ray task.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import numpy as np

from coop_sa.errors import CoopSAError, PluginError, raised_at
from coop_sa.play import registry
from coop_sa.play.agents import Arbiter
from coop_sa.play.contract import ARBITER
from coop_sa.play.metric import episode_metric
from coop_sa.recording.recorder import EpisodeRecorder, run_recorded
from coop_sa.tournament.config import PlayerSpec, TournamentConfig, load_config
from coop_sa.tournament.files import FileBundle

# A task: (index of the cell in config.cells(), arbiter label, seeds to play).
Task = tuple[int, str, list[int]]
CACHE_SIZE = 32


def build_player(group: str, spec: PlayerSpec, game_params: dict[str, Any]) -> Any:
    """``factory(game_params=..., **kwargs)``; a factory without ``game_params`` gets kwargs."""
    return registry.build(group, spec.name, spec.kwargs, game_params)


class TimedArbiter(Arbiter):
    """Wraps an arbiter to time its planning (reset, act and observe) for the timing split;
    it passes on what the arbiter reads (the game's facts and observation; the game itself
    to an oracle)."""

    def __init__(self, inner: Any):
        self.inner = inner
        self.name = getattr(inner, "name", "arbiter")
        self.reads_observation = bool(getattr(inner, "reads_observation", False))
        if hasattr(inner, "attach_privileged"):   # an oracle: it is handed the game too
            self.attach_privileged = inner.attach_privileged
        self.seconds = 0.0

    def setup(self, game: Any) -> None:
        setup = getattr(self.inner, "setup", None)
        if setup is not None:
            setup(game)

    def reset(self, rng: np.random.Generator, n_operators: int) -> None:
        self.seconds = 0.0
        t = time.perf_counter()
        self.inner.reset(rng, n_operators)
        self.seconds += time.perf_counter() - t

    def act(self, state: Any, mask: np.ndarray | None = None, **observation: Any) -> int:
        t = time.perf_counter()
        choice = self.inner.act(state, mask, **observation)
        self.seconds += time.perf_counter() - t
        return choice

    def observe(self, action: int, state: Any) -> None:
        t = time.perf_counter()
        self.inner.observe(action, state)
        self.seconds += time.perf_counter() - t

    @property
    def belief(self) -> dict[str, float] | None:
        return getattr(self.inner, "belief", None)

    @property
    def model_mismatches(self) -> int | None:
        return getattr(self.inner, "model_mismatches", None)


class _LRU(OrderedDict):
    def get_or_build(self, key: str, build: Callable[[], Any]) -> Any:
        if key in self:
            self.move_to_end(key)
            return self[key]
        value = build()
        self[key] = value
        while len(self) > CACHE_SIZE:
            self.popitem(last=False)
        return value


def _where(exc: CoopSAError, place: str) -> CoopSAError:
    """The same kind of error, its message prefixed with the cell, arbiter and seed."""
    try:
        return type(exc)(f"{place}: {exc}")
    except Exception:
        return CoopSAError(f"{place}: {exc}")


class Worker:
    """Plays tasks of one tournament; ``run(task)`` returns one record per episode and, if it
    records, the MCAP bytes of the batch (the process that owns the store writes the file).

    ``files``: the content of every file the config names (``coop_sa.tournament.files``).
    ``node``: where this worker runs (a Ray node id), put into every record.
    """

    def __init__(self, config: dict[str, Any], sys_path: list[str] | None = None,
                 source: str = "<config>", files: dict[str, bytes] | None = None,
                 record: bool = False, node: str | None = None):
        for entry in sys_path or []:
            if entry not in sys.path:
                sys.path.append(entry)
        self.config: TournamentConfig = load_config(config, source=source)
        self.files = FileBundle(files or {})
        self.cells = self.config.cells()
        self.cache = _LRU()
        self.node = node
        self.recorder = (EpisodeRecorder(game=self.config.game, run=f"tournament-"
                                         f"{self.config.name}", per="memory",
                                         meta={"tournament": self.config.name})
                         if record else None)

    @classmethod
    def from_payload(cls, payload: dict[str, Any], sys_path: list[str] | None = None,
                     node: str | None = None) -> Worker:
        """The worker of a runner's payload (config, its source, the file bundle, record)."""
        return cls(payload["config"], sys_path, payload["source"], payload["files"],
                   payload["record"], node=node)

    def _env(self, game_params: dict[str, Any]) -> Any:
        def build():
            env = registry.build("games", self.config.game, self.files.localize(game_params))
            agents = list(env.possible_agents)
            wanted = set(agents[1:])
            given = set(self.config.operators)
            if agents[0] != ARBITER:
                raise PluginError(f"game {self.config.game!r}: first agent must be "
                                  f"{ARBITER!r}, got {agents[0]!r}")
            if wanted != given:
                raise PluginError(
                    f"game {self.config.game!r} has operator agents {sorted(wanted)}, "
                    f"[operators] names {sorted(given)}: missing {sorted(wanted - given)}, "
                    f"unknown {sorted(given - wanted)}")
            return env
        return self.cache.get_or_build(json.dumps(["game", game_params], sort_keys=True,
                                                  default=str), build)

    def _player(self, group: str, spec: PlayerSpec, game_params: dict[str, Any],
                slot: str) -> Any:
        key = json.dumps([group, slot, spec.key(), game_params], sort_keys=True, default=str)
        local = PlayerSpec(spec.name, self.files.localize(spec.kwargs))
        return self.cache.get_or_build(
            key, lambda: build_player(group, local, self.files.localize(game_params)))

    def run(self, task: Task) -> tuple[list[dict[str, Any]], bytes | None]:
        cell_index, label, seeds = task
        cell = self.cells[cell_index]
        game_params = self.config.cell_game_params(cell)
        try:
            env = self._env(game_params)
            operators = {agent: self._player("operators", spec, game_params, agent)
                         for agent, spec in self.config.cell_operators(cell).items()}
            arbiter = TimedArbiter(self._player("arbiters", self.config.arbiters[label],
                                                game_params, label))
        except CoopSAError as exc:
            raise _where(exc, f"cell {cell}, arbiter {label!r}") from None
        except Exception as exc:  # a bug in a game or plugin's constructor: say where
            raise PluginError(f"cell {cell}, arbiter {label!r}: building the game and players "
                              f"failed: {raised_at(exc)}") from None
        if self.recorder is not None:
            self.recorder.game_args = dict(game_params)
        try:
            records = [self._episode(env, arbiter, operators, cell, label, seed)
                       for seed in seeds]
        finally:
            data = self.recorder.take() if self.recorder is not None else None
        return records, data

    def _episode(self, env, arbiter: TimedArbiter, operators, cell, label, seed) -> dict:
        start = time.perf_counter()
        place = f"cell {cell}, arbiter {label!r}, seed {seed}"
        try:
            result = run_recorded(self.recorder, env, arbiter, operators, seed,
                                  meta={"cell": cell, "arbiter_label": label})
            metric = episode_metric(result, self.config.metric, self.config.game)
        except CoopSAError as exc:
            raise _where(exc, place) from None
        except Exception as exc:  # a bug in a game, operator or arbiter: say where
            raise PluginError(f"episode failed ({place}): {raised_at(exc)}") from None
        wall = time.perf_counter() - start
        return {"cell": cell, "arbiter": label, "seed": int(seed),
                "metric": metric, "return": float(result.total_reward),
                "rounds": result.n_rounds, "info": result.info,
                "plan_seconds": arbiter.seconds,
                "sim_seconds": max(wall - arbiter.seconds, 0.0), "node": self.node}


# The process backend: one Worker per spawned process, made by the pool's initializer.
_WORKER: Worker | None = None
PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int) -> None:
    """Ask Linux to SIGKILL this process when its parent dies (``prctl(PR_SET_PDEATHSIG)``),
    so that a killed tournament leaves no worker behind; exit now if it is already gone."""
    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:
        os._exit(1)


def init_process(payload: dict[str, Any]) -> None:
    global _WORKER
    die_with_parent(payload["parent"])
    _WORKER = Worker.from_payload(payload)


def run_in_process(task: Task) -> tuple[list[dict[str, Any]], bytes | None]:
    assert _WORKER is not None, "init_process was not called"
    return _WORKER.run(task)
