"""Run a tournament: cells x arbiters x seeds, in parallel, resumable.

Common random numbers: episode seeds are ``seed .. seed+episodes-1`` in every cell and for
every arbiter, and everything random in an episode comes from that seed (the env's
``reset(seed)`` and ``run_episode``'s per-agent generators). Work is cut into tasks of a
batch of seeds for one (cell, arbiter); each finished task is appended to the store before it
counts, so a killed run loses at most the tasks in flight and a restart plays only what is
missing. Results do not depend on the backend, the number of workers or the batching.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from tqdm import tqdm

from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.recording import EpisodeRecorder
from coop_sa.tournament.config import TournamentConfig, cell_key, load_config
from coop_sa.tournament.store import EpisodeStore
from coop_sa.tournament.worker import Task, Worker, init_process, run_in_process

BACKENDS = ("process", "ray")
MAX_BATCH = 100


def _batch_size(config: TournamentConfig, remaining: int, workers: int) -> int:
    """Episodes per task: ``[run] batch``, else enough tasks to keep every worker busy."""
    if config.batch is not None:
        return config.batch
    return max(1, min(MAX_BATCH, math.ceil(remaining / (8 * workers))))


def plan_tasks(config: TournamentConfig, done: set[tuple[str, str, int]],
               workers: int) -> list[Task]:
    """The missing episodes as tasks, cell by cell, arbiters interleaved batch by batch."""
    missing: dict[tuple[int, str], list[int]] = {}
    for i, cell in enumerate(config.cells()):
        key = cell_key(cell)
        for label in config.arbiters:
            seeds = [s for s in config.seeds if (key, label, s) not in done]
            if seeds:
                missing[(i, label)] = seeds
    size = _batch_size(config, sum(map(len, missing.values())), workers)
    tasks: list[Task] = []
    for i in range(len(config.cells())):
        chunks = {label: [seeds[j:j + size] for j in range(0, len(seeds), size)]
                  for (c, label), seeds in missing.items() if c == i}
        for j in range(max(map(len, chunks.values()), default=0)):
            tasks += [(i, label, parts[j]) for label, parts in chunks.items() if j < len(parts)]
    return tasks


def _user_paths() -> list[str]:
    """sys.path entries outside the Python installation (where a user's own game lives)."""
    prefixes = {os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    found = []
    for entry in sys.path:
        real = os.path.realpath(entry or os.getcwd())
        if os.path.isdir(real) and not any(real.startswith(p + os.sep) or real == p
                                           for p in prefixes):
            found.append(real)
    return found


def _serial(config: TournamentConfig, tasks: list[Task],
            recorder: EpisodeRecorder | None = None) -> Iterator[list[dict]]:
    worker = Worker(config.raw, source=config.source, recorder=recorder)
    for task in tasks:
        yield worker.run(task)


def _processes(config: TournamentConfig, tasks: list[Task], workers: int,
               recorder: EpisodeRecorder | None = None) -> Iterator[list[dict]]:
    # spawn: no fork of a parent that may hold threads (tqdm, Ray) or open models
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=init_process,
                               initargs=(config.raw, config.source, recorder))
    pending = {pool.submit(run_in_process, t) for t in tasks}
    try:
        while pending:
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                yield future.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _ray(config: TournamentConfig, tasks: list[Task], workers: int | None,
         recorder: EpisodeRecorder | None = None) -> Iterator[list[dict]]:
    try:
        import ray
        import ray.exceptions
        from ray.util.actor_pool import ActorPool
    except ImportError:
        raise ParameterError("--backend ray needs Ray: pip install 'coop-sa[ray]'") from None
    started = False
    if not ray.is_initialized():
        if os.environ.get("RAY_ADDRESS"):
            ray.init(logging_level="WARNING")  # join the cluster the user points at
        else:
            ray.init(num_cpus=workers or os.cpu_count(), include_dashboard=False,
                     logging_level="WARNING")
        started = True
    n = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
    actor = ray.remote(num_cpus=1)(Worker)
    actors = [actor.remote(config.raw, _user_paths(), config.source, recorder)
              for _ in range(min(n, len(tasks)))]
    pool = ActorPool(actors)
    try:
        for task in tasks:
            pool.submit(lambda a, t: a.run.remote(t), task)
        while pool.has_next():
            try:
                batch = pool.get_next_unordered()
            except ray.exceptions.RayTaskError as exc:
                if isinstance(exc.cause, CoopSAError):   # one clear line, not Ray's traceback
                    raise exc.cause from None
                raise
            yield batch
    finally:
        for a in actors:
            ray.kill(a)
        if started:
            ray.shutdown()


def run_tournament(config: TournamentConfig | str | Path | dict[str, Any], store: Path,
                   workers: int | None = None, backend: str = "process",
                   progress: bool = True,
                   recorder: EpisodeRecorder | None = None) -> list[dict[str, Any]]:
    """Play every missing episode, appending to ``store``; return all records of the config.

    ``recorder``: record every episode played to MCAP (one file per batch of episodes, per
    worker; see ``coop_sa.recording``); None records nothing.

    ``workers``: None = one per CPU; 1 = play in this process (no pool). Records come back
    sorted by cell, arbiter and seed, whatever order they were played in.
    """
    if not isinstance(config, TournamentConfig):
        config = load_config(config)
    if backend not in BACKENDS:
        raise ParameterError(f"unknown backend {backend!r}; choose from {BACKENDS}")
    if workers is not None and workers < 1:
        raise ParameterError(f"workers must be >= 1, got {workers}")
    episode_store = EpisodeStore(Path(store), config)
    records = episode_store.load()
    n_workers = workers or os.cpu_count() or 1
    tasks = plan_tasks(config, set(records), n_workers)
    total = len(config.cells()) * len(config.arbiters) * config.episodes
    todo = sum(len(t[2]) for t in tasks)
    bar = tqdm(total=total, initial=total - todo, disable=not progress, unit="ep",
               desc=config.name, dynamic_ncols=True, file=sys.stderr)
    if not tasks:
        batches: Iterator[list[dict]] = iter(())
    elif backend == "ray":
        batches = _ray(config, tasks, workers, recorder)
    elif n_workers == 1:
        batches = _serial(config, tasks, recorder)
    else:
        batches = _processes(config, tasks, min(n_workers, len(tasks)), recorder)
    try:
        for batch in batches:
            for record in episode_store.append(batch):
                records.setdefault((cell_key(record["cell"]), record["arbiter"],
                                    record["seed"]), record)
            bar.update(len(batch))
    finally:
        bar.close()
        close = getattr(batches, "close", None)
        if close is not None:   # stop the pool / Ray now, even on an error or Ctrl-C
            close()
    return select(records.values(), config)


def select(records, config: TournamentConfig) -> list[dict[str, Any]]:
    """The records that belong to this config, sorted by cell, arbiter and seed."""
    cells = {cell_key(c): i for i, c in enumerate(config.cells())}
    labels = {label: i for i, label in enumerate(config.arbiters)}
    seeds = config.seeds
    chosen = [r for r in records if cell_key(r["cell"]) in cells and r["arbiter"] in labels
              and r["seed"] in seeds]
    return sorted(chosen, key=lambda r: (cells[cell_key(r["cell"])], labels[r["arbiter"]],
                                         r["seed"]))
