"""The Ray backend: tournament tasks as Ray tasks, on a local Ray or on a cluster.

Why tasks and not actors: a task that dies with its node (or its worker process) is retried
by Ray elsewhere (``max_retries``), and a retried batch is simply played again (the store
keeps one record per episode). A task needs nothing on its node but the installed package:
the config and the content of every file it names travel in one object (``ray.put`` once);
records and the batch's MCAP bytes come back to the driver, which writes the store and the
recordings. Each Ray worker process keeps one ``Worker`` per tournament (its model cache).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any

from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.tournament.worker import Task, Worker

MAX_RETRIES = 5   # per task, for system failures (a node or worker process that died)
# This Ray worker process's Worker and the key of its payload: one tournament at a time per
# process, so a new payload's Worker replaces (and frees the models of) the last one.
_WORKER: tuple[str, Worker] | None = None


def _play(key: str, payload: dict[str, Any], sys_path: list[str], task: Task):
    """Run one task in a Ray worker process (the body of the remote function)."""
    import ray

    global _WORKER
    if _WORKER is None or _WORKER[0] != key:
        _WORKER = None   # free the last tournament's models before building the next
        _WORKER = (key, Worker.from_payload(payload, sys_path,
                                            node=ray.get_runtime_context().get_node_id()))
    return _WORKER[1].run(task)


def _connect(workers: int | None) -> bool:
    """Join the cluster in RAY_ADDRESS, or start a local Ray; True if this call started it."""
    import ray

    if ray.is_initialized():
        return False
    if os.environ.get("RAY_ADDRESS"):
        try:
            ray.init(logging_level="WARNING")
        except (ConnectionError, RuntimeError, ValueError) as exc:
            raise CoopSAError(f"cannot join the Ray cluster at RAY_ADDRESS="
                              f"{os.environ['RAY_ADDRESS']}: {exc}") from None
    else:
        ray.init(num_cpus=workers or os.cpu_count(), include_dashboard=False,
                 logging_level="WARNING")
    return True


def run_on_ray(payload: dict[str, Any], tasks: list[Task], workers: int | None,
               sys_path: list[str]) -> Iterator[tuple[Task, Any]]:
    """Yield ``(task, (records, mcap bytes))`` as the tasks finish, at most ``workers`` (default:
    the cluster's CPUs) in flight."""
    try:
        import ray
        import ray.exceptions
    except ImportError:
        raise ParameterError("--backend ray needs Ray: pip install 'coop-sa[ray]'") from None
    started = _connect(workers)
    running: dict[Any, Task] = {}
    try:
        n = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        remote = ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(_play)
        ref = ray.put(payload)
        key = ref.hex()   # an object id: unique in the cluster (it holds the job id)
        queue = list(reversed(tasks))
        while queue or running:
            while queue and len(running) < n:
                task = queue.pop()
                running[remote.remote(key, ref, sys_path, task)] = task
            done, _ = ray.wait(list(running), num_returns=1)
            for obj in done:
                task = running.pop(obj)
                try:
                    yield task, ray.get(obj)
                except ray.exceptions.RayTaskError as exc:
                    if isinstance(exc.cause, CoopSAError):   # one line, not Ray's traceback
                        raise exc.cause from None
                    raise
    finally:
        for obj in running:   # an error or Ctrl-C: stop what is still running
            ray.cancel(obj, force=True)
        if started:
            ray.shutdown()
