"""Tournaments between arbiters: any coop-sa game x parameter sweeps x operators x seeds.

``load_config`` reads a TOML config, ``run_tournament`` plays it (in parallel, resumable,
with common random numbers), ``summarize`` turns records into mean +- 95% CI rows with paired
differences to the baseline, ``write_tables`` and ``plot_sweep`` write CSV/JSON and a PNG.
The runner imports no game: everything is found through ``coop_sa.play.registry``.

Names are imported lazily, so that a worker process does not pay for scipy and matplotlib.
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "PlayerSpec": "config", "TournamentConfig": "config", "cell_key": "config",
    "load_config": "config",
    "BACKENDS": "runner", "run_tournament": "runner", "select": "runner",
    "format_table": "stats", "summarize": "stats", "timing": "stats",
    "write_tables": "stats", "write_timing": "stats",
    "plot_sweep": "plots",
    "EpisodeStore": "store",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module 'coop_sa.tournament' has no attribute {name!r}")
    return getattr(importlib.import_module(f"coop_sa.tournament.{_WHERE[name]}"), name)


def __dir__() -> list[str]:
    return __all__
