"""``coop-sa list [GROUP]``: every registered name, with its description and its options.

A name's description is the first line of its docstring (``coop_sa.play.registry.describe``);
its options are the keyword parameters of its factory with their defaults (what ``--op-arg``,
``--arbiter-arg`` or ``--game-arg`` pass). A plugin that cannot be loaded is listed with its
error on its line, and the listing goes on.
"""

from __future__ import annotations

import inspect
from typing import Any

from coop_sa.errors import CoopSAError
from coop_sa.play import registry

# Parameters the framework fills in itself, not options a user passes.
FILLED_IN = {"game_params", "self"}
WIDTH = 110   # a description longer than this is cut at a word, with " ..."


def register(sub) -> None:
    p = sub.add_parser("list", help="list the registered games, operators, arbiters, ...",
                       description="Print every registered name of GROUP (default: every "
                                   "group) with the first line of its docstring and its "
                                   "options (keyword arguments and their defaults). Built-ins "
                                   "and installed plugins alike; a plugin that fails to load "
                                   "is listed with its error.")
    p.add_argument("group", nargs="?", choices=registry.GROUPS, metavar="GROUP",
                   help=f"one of {', '.join(registry.GROUPS)}")
    p.set_defaults(func=run)


def options(group: str, obj: Any) -> str | None:
    """``angle_noise=0.5, power_noise=0.02`` from the factory's signature (``**name`` for a
    catch-all); None for a module (planners, experiments, ...), which has no factory. A game
    whose factory only passes ``**kwargs`` on shows its module's ``raw_env`` (the layout the
    README's Games section describes)."""
    if inspect.ismodule(obj) or not callable(obj):
        return None
    try:
        params = list(inspect.signature(obj).parameters.values())
    except (TypeError, ValueError):
        return None
    raw = getattr(inspect.getmodule(obj), "raw_env", None)
    if group == "games" and raw is not None and raw is not obj and all(
            p.kind is p.VAR_KEYWORD for p in params):
        return options(group, raw)
    out = []
    for p in params:
        if p.name in FILLED_IN or p.kind is p.VAR_POSITIONAL:
            continue
        if p.kind is p.VAR_KEYWORD:
            out.append(f"**{p.name}")
        elif p.default is p.empty:
            out.append(f"{p.name} (required)")
        else:
            out.append(f"{p.name}={p.default!r}")
    return ", ".join(out) or "none"


def entry(group: str, name: str) -> tuple[str, str | None]:
    """(description, options) of one name; the description is ``error: ...`` if it cannot be
    loaded."""
    try:
        obj = registry.resolve(group, name)
        return registry.describe(group, name) or "(no description)", options(group, obj)
    except CoopSAError as exc:
        return f"error: {exc}", None
    except Exception as exc:  # a plugin's own import-time bug: its line says so
        return f"error: {type(exc).__name__}: {exc}", None


def run(args) -> int:
    groups = [args.group] if args.group else list(registry.GROUPS)
    for k, group in enumerate(groups):
        if k:
            print()
        names = registry.names(group)
        print(f"{group}:")
        width = max(map(len, names), default=0)
        for name in names:
            description, opts = entry(group, name)
            if len(description) > WIDTH:
                description = description[:WIDTH].rsplit(" ", 1)[0] + " ..."
            print(f"  {name:{width}}  {description}")
            if opts is not None:
                print(f"  {'':{width}}  options: {opts}")
    return 0
