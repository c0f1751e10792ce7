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
import re
import sys
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from tqdm import tqdm

from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.recording.mcap_file import free_name
from coop_sa.tournament.config import TournamentConfig, cell_key, load_config
from coop_sa.tournament.files import bundle_files
from coop_sa.tournament.store import EpisodeStore, StoreLock, record_key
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


Batch = tuple[list[dict[str, Any]], bytes | None]


def _serial(payload: dict[str, Any], tasks: list[Task]) -> Iterator[tuple[Task, Batch]]:
    worker = Worker.from_payload(payload)
    for task in tasks:
        yield task, worker.run(task)


def _processes(payload: dict[str, Any], tasks: list[Task],
               workers: int) -> Iterator[tuple[Task, Batch]]:
    # spawn: no fork of a parent that may hold threads (tqdm, Ray) or open models; each
    # worker dies with this process (init_process sets PR_SET_PDEATHSIG)
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=init_process, initargs=(payload,))
    pending = {pool.submit(run_in_process, t): t for t in tasks}
    try:
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                yield pending.pop(future), future.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _ray(payload: dict[str, Any], tasks: list[Task],
         workers: int | None) -> Iterator[tuple[Task, Batch]]:
    from coop_sa.tournament.ray_backend import run_on_ray

    yield from run_on_ray(payload, tasks, workers, _user_paths())


def _recording_dir(record: Path, store: EpisodeStore, default: bool) -> Path:
    """The folder of this store's recordings: ``record`` itself if it is the default
    (``OUT/recordings``), else a subfolder named after the tournament and the store."""
    if default:
        return record
    return record / f"tournament-{store.header['name']}-{store.header['store_id'][:8]}"


_BATCH_FILE = re.compile(r"^c\d+-.+-s\d+-n\d+(-\d+)?\.mcap$")


def _drop_orphans(folder: Path, records: dict) -> None:
    """Delete batch files no stored record names (a run killed between writing a batch's
    recording and storing it): the episodes are played again, so recordings hold each once."""
    if not folder.is_dir():
        return
    kept = {r.get("recording") for r in records.values()}
    for path in folder.iterdir():
        part = path.name.startswith(".") and path.name.endswith(".part")
        name = path.name[1:-5] if part else path.name
        if _BATCH_FILE.match(name) and (part or name not in kept):
            path.unlink(missing_ok=True)


def _write_recording(folder: Path, task: Task, data: bytes) -> str:
    """Write one batch's MCAP bytes as ``c<cell>-<label>-s<first seed>-n<count>.mcap``
    (through a temporary name, so a file is complete or absent); return its name."""
    cell, label, seeds = task
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", label)
    path = free_name(folder, f"c{cell:03d}-{safe}-s{seeds[0]}-n{len(seeds)}")
    temp = path.with_name(f".{path.name}.part")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        temp.write_bytes(data)
        os.replace(temp, path)
    except OSError as exc:
        temp.unlink(missing_ok=True)
        raise CoopSAError(f"cannot write recording {str(path)!r}: {exc.strerror}") from None
    return path.name


def run_tournament(config: TournamentConfig | str | Path | dict[str, Any], store: Path,
                   workers: int | None = None, backend: str = "process",
                   progress: bool = True, record: str | Path | None = None,
                   record_default: bool = True, wait_lock: bool = False,
                   allow_other_code: bool = False) -> list[dict[str, Any]]:
    """Play every missing episode, appending to ``store``; return all records of the config.

    ``record``: a folder for the MCAP recordings, written by this process as the batches
    come back (one file per batch, each episode once even after a kill and resume); None
    records nothing. With ``record_default`` the folder is the store's own; otherwise (a
    folder shared with other runs) they go into ``tournament-<name>-<store id>/`` in it.

    ``workers``: None = one per CPU; 1 = play in this process (no pool). Records come back
    sorted by cell, arbiter and seed, whatever order they were played in. ``wait_lock``:
    wait for another run writing the same store instead of refusing; ``allow_other_code``:
    resume a store that other code (version or commit) wrote.
    """
    if not isinstance(config, TournamentConfig):
        config = load_config(config)
    if backend not in BACKENDS:
        raise ParameterError(f"unknown backend {backend!r}; choose from {BACKENDS}")
    if workers is not None and workers < 1:
        raise ParameterError(f"workers must be >= 1, got {workers}")
    episode_store = EpisodeStore(Path(store), config, allow_other_code=allow_other_code)
    lock = StoreLock(episode_store.path)
    lock.acquire(wait=wait_lock)
    try:
        return _run_locked(config, episode_store, workers, backend, progress, record,
                           record_default)
    finally:
        lock.release()


def _run_locked(config: TournamentConfig, episode_store: EpisodeStore, workers: int | None,
                backend: str, progress: bool, record: str | Path | None,
                record_default: bool) -> list[dict[str, Any]]:
    records = episode_store.load()
    folder = (_recording_dir(Path(record), episode_store, record_default)
              if record is not None else None)
    if folder is not None:
        _drop_orphans(folder, records)
    n_workers = workers or os.cpu_count() or 1
    tasks = plan_tasks(config, set(records), n_workers)
    total = len(config.cells()) * len(config.arbiters) * config.episodes
    todo = sum(len(t[2]) for t in tasks)
    if records:
        found = total - todo   # the tasks are exactly the config's episodes not stored
        print(f"{episode_store.path}: resuming: {found} of {total} episodes found in the store, "
              f"{todo} to play", file=sys.stderr)
    payload = {"config": config.raw, "source": config.source, "record": folder is not None,
               "files": bundle_files(config.raw, _file_folders(config)),
               "parent": os.getpid()}
    bar = tqdm(total=total, initial=total - todo, disable=not progress, unit="ep",
               desc=config.name, dynamic_ncols=True, file=sys.stderr)
    if not tasks:
        batches: Iterator[tuple[Task, Batch]] = iter(())
    elif backend == "ray":
        batches = _ray(payload, tasks, workers)
    elif n_workers == 1:
        batches = _serial(payload, tasks)
    else:
        batches = _processes(payload, tasks, min(n_workers, len(tasks)))
    try:
        for task, (batch, data) in batches:
            if folder is not None and data is not None:
                name = _write_recording(folder, task, data)
                batch = [{**r, "recording": name} for r in batch]
            for rec in episode_store.append(batch):
                records.setdefault(record_key(rec), rec)
            bar.update(len(batch))
    finally:
        bar.close()
        close = getattr(batches, "close", None)
        if close is not None:   # stop the pool / Ray now, even on an error or Ctrl-C
            close()
    return select(records.values(), config)


def _file_folders(config: TournamentConfig) -> list[Path]:
    """Where relative file names in a config are looked up: the current folder, then the
    config's own folder."""
    folders = [Path.cwd()]
    if config.source != "<config>":
        folders.append(Path(config.source).resolve().parent)
    return folders


def select(records, config: TournamentConfig) -> list[dict[str, Any]]:
    """The records that belong to this config, sorted by cell, arbiter and seed."""
    cells = {cell_key(c): i for i, c in enumerate(config.cells())}
    labels = {label: i for i, label in enumerate(config.arbiters)}
    seeds = config.seeds
    chosen = [r for r in records if cell_key(r["cell"]) in cells and r["arbiter"] in labels
              and r["seed"] in seeds]
    return sorted(chosen, key=lambda r: (cells[cell_key(r["cell"])], labels[r["arbiter"]],
                                         r["seed"]))
