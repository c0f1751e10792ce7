"""Where a generic model-based arbiter's model comes from: a TOML spec, an ``SASystem`` or a
``TabularMOMDP``, composed once per process (and per spec file version)."""

from __future__ import annotations

import os
from collections.abc import Callable
from functools import lru_cache
from typing import Any

from coop_sa.errors import ParameterError
from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.formalism.sa_system import SASystem


@lru_cache(maxsize=16)
def _spec_system(path: str, mtime_ns: int) -> SASystem:
    from coop_sa.formalism.spec import load_spec

    return load_spec(path)


def load_system(spec: str | os.PathLike) -> SASystem:
    """The SASystem of a spec file (cached until the file changes)."""
    path = os.path.abspath(os.fspath(spec))
    try:
        mtime = os.stat(path).st_mtime_ns
    except FileNotFoundError:
        raise ParameterError(f"model spec {os.fspath(spec)!r}: no such file") from None
    return _spec_system(path, mtime)


_ONCE: dict[tuple[int, Any], tuple[Any, Any]] = {}


def solved(obj: Any, key: Any, build: Callable[[], Any]) -> Any:
    """``build()`` once per (object, key) in a process: systems and models are mutable,
    unhashable dataclasses, so they are keyed by identity and kept alive with what was built
    from them (compositions here, solutions in ``planners.policies``)."""
    hit = _ONCE.get((id(obj), key))
    if hit is None or hit[0] is not obj:
        hit = _ONCE[(id(obj), key)] = (obj, build())
    return hit[1]


def composed(system: SASystem, merged: bool = False) -> TabularMOMDP:
    """The system's SA-MOMDP (or, ``merged=True``, the SA-MDP with each hidden operator's
    profiles merged by its prior), built once per system object."""
    if merged:
        return solved(system, "merged", lambda: system.merged().to_momdp())
    return solved(system, "momdp", system.to_momdp)


def resolve_model(spec: str | os.PathLike | None, system: SASystem | None,
                  model: TabularMOMDP | None, game_params: dict | None, who: str
                  ) -> tuple[SASystem | None, TabularMOMDP | None]:
    """(system, MOMDP) from ``spec`` / ``system`` / ``model`` or the game parameter ``spec``;
    (None, None) if nothing was given (the arbiter then takes the game's at ``setup``)."""
    if sum(v is not None for v in (spec, system, model)) > 1:
        raise ParameterError(f"{who}: give one of spec=, system=, model=")
    if model is not None:
        if not isinstance(model, TabularMOMDP):
            raise ParameterError(f"{who}: model= must be a TabularMOMDP, got "
                                 f"{type(model).__name__}")
        return None, model
    if system is None:
        spec = spec if spec is not None else (game_params or {}).get("spec")
        system = load_system(spec) if spec is not None else None
    return (system, composed(system)) if system is not None else (None, None)
