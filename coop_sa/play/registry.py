"""One registry for games, operators, arbiters and the project's other named parts.

A name resolves, in order, to: an entry point of this project (``coop-sa``'s own, declared in
its ``pyproject.toml``), an entry point of another installed package in the same group
(``coop_sa.games``, ``coop_sa.operators``, ``coop_sa.arbiters``, ...), or a
``package.module:Name`` path. Built-ins and a user's own game, player or arbiter plug in the
same way, and nothing in ``coop_sa`` imports ``planners``, ``games`` or ``operators`` by
module name: the CLI, tournaments and reproductions find them here (as ``gymnasium.make``
does).
"""

from __future__ import annotations

import copy
import functools
import importlib
import inspect
import re
from importlib.metadata import EntryPoint, entry_points
from typing import Any

from coop_sa.errors import CoopSAError, PluginError

# The groups a user plugs into (built by ``build``) and the groups that name the project's
# other parts the CLI reaches (planners, model generators, experiments, trainers): their
# entries are modules or functions, documented in docs/games.md and the README.
PLUGIN_GROUPS = ("games", "operators", "arbiters")
GROUPS = (*PLUGIN_GROUPS, "models", "planners", "experiments", "trainers")
OWN_DISTRIBUTION = "coop-sa"


def _check_group(group: str) -> None:
    if group not in GROUPS:
        raise ValueError(f"unknown registry group {group!r}; groups are {GROUPS}")


@functools.cache
def _entries(group: str) -> dict[str, tuple[EntryPoint, bool]]:
    """The group's entry points by name, each with whether it is this project's own; an
    installed package cannot shadow a built-in name."""
    found: dict[str, tuple[EntryPoint, bool]] = {}
    for ep in entry_points(group=f"coop_sa.{group}"):
        dist = getattr(ep, "dist", None)
        own = dist is not None and dist.name.lower().replace("_", "-") == OWN_DISTRIBUTION
        if ep.name not in found or (own and not found[ep.name][1]):
            found[ep.name] = (ep, own)
    return found


def _load_path(target: str, module_ok: bool = False) -> Any:
    """The object at ``"package.module:Name"`` (or the module itself when ``module_ok`` and
    there is no ``:Name``)."""
    module_name, _, attr = target.partition(":")
    if not module_name or (not attr and not module_ok):
        raise PluginError(f"{target!r} is not of the form package.module:Name")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise PluginError(f"cannot import module {module_name!r} for {target!r}: {exc}") from None
    except (Exception, SystemExit) as exc:   # the module's own code failed on import
        raise PluginError(f"importing module {module_name!r} for {target!r} raised "
                          f"{type(exc).__name__}: {exc}") from None
    obj = module
    for part in attr.split(".") if attr else ():
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise PluginError(f"module {module_name!r} has no attribute {attr!r}") from None
    return obj


def names(group: str) -> list[str]:
    """Every name the group knows: built-ins and installed entry points."""
    _check_group(group)
    return sorted(_entries(group))


def resolve(group: str, name: str) -> Any:
    """The object that ``name`` stands for in ``group``; a PluginError names what is missing."""
    _check_group(group)
    entry = _entries(group).get(name)
    if entry is not None:
        ep, own = entry
        if own:   # the project's own: the same errors as a package.module:Name path
            return _load_path(ep.value, module_ok=group not in PLUGIN_GROUPS)
        try:
            return ep.load()
        except Exception as exc:  # a broken third-party package
            raise PluginError(
                f"entry point {name!r} of coop_sa.{group} failed: {exc}") from None
    if ":" in name:
        return _load_path(name)
    known = ", ".join(names(group)) or "none"
    what = group[:-1] if group in PLUGIN_GROUPS else f"{group} entry"
    raise PluginError(f"unknown {what} {name!r}; known: {known}; or give package.module:Name")


def describe(group: str, name: str) -> str:
    """The one-line description of what ``name`` stands for (for ``coop-sa list``): the first
    sentence of its own docstring (not one a class inherits), else of its module's; a game's
    module's first (a game's module is the game; its factory is often a one-line wrapper)."""
    obj = resolve(group, name)
    docs = [getattr(obj, "__doc__", None), getattr(inspect.getmodule(obj), "__doc__", None)]
    for doc in reversed(docs) if group == "games" else docs:
        if isinstance(doc, str) and doc.strip():
            first = " ".join(inspect.cleandoc(doc).split("\n\n")[0].split())
            # a sentence ends at . ! ? before a capital ("et al. 2014" and "e.g. x" go on)
            end = re.match(r"(.+?[.!?])(?=\s+[A-Z]|$)", first)
            return end.group(1) if end else first
    return ""


# What an object of each group must have (see coop_sa.play.agents and coop_sa.play.episode).
INTERFACES = {"operators": (("act", "reset"), "coop_sa.play.agents.OperatorPolicy"),
              "arbiters": (("act", "reset"), "coop_sa.play.agents.Arbiter"),
              "games": (("reset", "step", "possible_agents"), "a PettingZoo AEC env")}


def takes_game_params(factory: Any) -> bool:
    """True if ``factory`` accepts a ``game_params`` keyword (or any keyword)."""
    try:
        params = inspect.signature(factory).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.name == "game_params" or p.kind is p.VAR_KEYWORD for p in params)


def build(group: str, name: str, kwargs: dict[str, Any] | None = None,
          game_params: dict[str, Any] | None = None) -> Any:
    """Resolve ``name`` in ``group`` and call it with ``kwargs``.

    Operators and arbiters whose factory takes ``game_params`` also get the game's parameters
    (so that a model-based arbiter plans on the world the game simulates). A PluginError says
    what does not fit: a factory that rejects its arguments, or an object without the group's
    interface.
    """
    factory = resolve(group, name)
    if not callable(factory):
        raise PluginError(f"{group[:-1]} {name!r} is {type(factory).__name__}, not a class or "
                          "factory")
    kwargs = dict(kwargs or {})
    if game_params is not None and group != "games" and takes_game_params(factory):
        kwargs["game_params"] = copy.deepcopy(game_params)
    try:
        obj = factory(**kwargs)
    except CoopSAError:
        raise
    except TypeError as exc:
        raise PluginError(f"{group[:-1]} {name!r} rejected its arguments "
                          f"{sorted(k for k in kwargs if k != 'game_params')}: {exc}") from None
    except (Exception, SystemExit) as exc:   # the plugin's own constructor failed
        raise PluginError(f"{group[:-1]} {name!r}: __init__ raised {type(exc).__name__}"
                          f"{': ' + str(exc) if str(exc) else ''}") from None
    needs, interface = INTERFACES[group]
    missing = [m for m in needs if not hasattr(obj, m)]
    if missing:
        raise PluginError(f"{group[:-1]} {name!r} built {type(obj).__name__}, which does not "
                          f"fit {interface} (missing {', '.join(missing)})")
    if group == "games":
        return obj
    source = {"name": name, "kwargs": {k: v for k, v in kwargs.items() if k != "game_params"}}
    try:  # recordings log a player under the name it was built from (coop_sa.recording.recorder)
        obj.built_from = source
    except (AttributeError, TypeError):  # an object that takes no new attributes
        pass
    return obj
