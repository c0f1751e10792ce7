"""Where an episode came from: the names its players were built from, the code version, and
the stable episode id readers use to drop duplicate recordings.

Why: a log is a shared pool (resumed runs, repeated tournaments, concurrent writers), and an
estimate or a summary that counts one episode twice over-weights it and under-states its
standard error. Two recordings of the same game, parameters, seed, reset options, operators,
arbiter and code are the same episode.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.metadata
import importlib.util
import subprocess
from pathlib import Path
from typing import Any

import orjson


def built_from(obj: Any) -> dict[str, Any]:
    """The registry name and keyword arguments ``obj`` was built from (``registry.build``
    stamps them on the instance); for an object built by hand, ``module:Class``. Wrappers
    with ``.inner`` (the tournament's timing wrapper) are looked through. Read from the
    instance's ``__dict__``: ``hasattr`` on a missing name raises inside, and this runs for
    every player of every recorded episode."""
    attrs = getattr(obj, "__dict__", None) or {}
    while "built_from" not in attrs and "inner" in attrs:
        obj = attrs["inner"]
        attrs = getattr(obj, "__dict__", None) or {}
    source = attrs.get("built_from")
    if isinstance(source, dict) and "name" in source:
        return {"name": str(source["name"]), "kwargs": dict(source.get("kwargs") or {})}
    cls = type(obj)
    return {"name": f"{cls.__module__}:{cls.__qualname__}", "kwargs": {}}


def _git(root: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                              timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout if done.returncode == 0 else None


@functools.cache
def code_identity() -> dict[str, Any]:
    """The package version and, where the planners and games sit in a git checkout, the
    last commit that touched them (with a hash of uncommitted changes, if any): what an
    episode's outcome depends on (a tournament store and every recorded episode carry it)."""
    try:
        version = importlib.metadata.version("coop-sa")
    except importlib.metadata.PackageNotFoundError:
        version = None
    spec = importlib.util.find_spec("planners")
    if spec is None or spec.origin is None:
        return {"coop_sa": version, "commit": None}
    root = Path(spec.origin).parent.parent
    commit = _git(root, "log", "-1", "--format=%H", "--", "planners", "games")
    if not commit or not commit.strip():
        return {"coop_sa": version, "commit": None}
    commit = commit.strip()
    changes = (_git(root, "status", "--porcelain", "--", "planners", "games") or "")
    if changes.strip():
        diff = _git(root, "diff", "HEAD", "--", "planners", "games") or ""
        commit += "+" + hashlib.sha256((changes + diff).encode()).hexdigest()[:10]
    return {"coop_sa": version, "commit": commit}


@functools.cache
def code_version() -> str:
    """``code_identity()`` as one string, e.g. ``0.1.0+g1a2b3c4d5e6f`` (recorded per episode)."""
    ident = code_identity()
    commit = ident["commit"]
    return f"{ident['coop_sa']}" + (f"+g{commit[:12]}{commit[40:]}" if commit else "")


_KEY_OPTIONS = orjson.OPT_SORT_KEYS | orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_NON_STR_KEYS


def players_key(header: dict[str, Any]) -> bytes:
    """The part of an episode's identity a run's episodes share: game, game arguments,
    operators and arbiter (as built) and code version."""
    key = {"game": header.get("game"), "game_args": header.get("game_args"),
           "operators": [(o.get("agent"), o.get("source")) for o in header.get("operators", [])],
           "arbiter": [header.get("arbiter_label"), header.get("arbiter_source")],
           "code": header.get("code_version")}
    return orjson.dumps(key, default=str, option=_KEY_OPTIONS)


def episode_id(header: dict[str, Any], players: bytes | None = None) -> str:
    """A stable id of what an episode is: game, game arguments, seed, reset options,
    operators and arbiter (as built) and code version. Two recordings of the same episode
    (a resumed or repeated run) get the same id, so readers can drop the copy. ``players``:
    ``players_key(header)``, for a recorder that has it already (it is paid per episode)."""
    if players is None:
        players = players_key(header)
    seed = orjson.dumps([header.get("seed"), header.get("options")], default=str,
                        option=_KEY_OPTIONS)
    # blake2b, not sha256: the same 80 bits at a third of the cost
    return hashlib.blake2b(players + b"\n" + seed, digest_size=10).hexdigest()
