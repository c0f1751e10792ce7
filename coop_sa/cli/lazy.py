"""Option choices and defaults that a game defines, read through the registry when used.

``coop-sa reproduce angry-birds --level-set`` and ``coop-sa train angry-birds --level-set``
offer the game's level sets (``LEVEL_SETS`` and ``DEFAULT_LEVEL_SET`` of the experiment or
trainer module): importing the game to build the parser would cost every command a few tenths
of a second, so ``Registered`` looks the value up only when argparse checks a value, shows
``--help`` or a command reads the default (``str(args.level_set)``).
"""

from __future__ import annotations

import functools
from typing import Any

from coop_sa.errors import CoopSAError
from coop_sa.play import registry


class Registered:
    """The attribute ``attr`` of what ``name`` stands for in the registry ``group``, looked up
    on first use: as ``choices`` (``in``, iteration) or as a default (``str``). A part that
    fails to load offers no choices and accepts any value, so that the command itself reports
    the plugin's error in one line."""

    def __init__(self, group: str, name: str, attr: str):
        self.group, self.name, self.attr = group, name, attr

    @functools.cached_property
    def value(self) -> Any:
        try:
            return getattr(registry.resolve(self.group, self.name), self.attr)
        except (CoopSAError, AttributeError):
            return None

    def __contains__(self, item: object) -> bool:
        return self.value is None or item in self.value

    def __iter__(self):
        return iter(self.value or ())

    def __str__(self) -> str:
        return str(self.value)

    def __repr__(self) -> str:
        return repr(self.value)


def level_set_option(p, group: str, what: str) -> None:
    """``--level-set SET``: the Angry Birds level sets, as the registered ``group`` module
    (the experiment, the trainer) offers them, with its default."""
    p.add_argument("--level-set", metavar="SET",
                   choices=Registered(group, "angry-birds", "LEVEL_SETS"),
                   default=Registered(group, "angry-birds", "DEFAULT_LEVEL_SET"),
                   help=f"{what}: one of %(choices)s (default %(default)s; see "
                        "docs/angry_birds.md, Shipped levels)")
