"""The names of this project's own games, operators and arbiters (see ``coop_sa.registry``)."""

from coop_sa.registry import register_builtin

# Each line maps a CLI name to "module:attribute". Modules are imported only when used.
BUILTINS: dict[str, dict[str, str]] = {
    "games": {},
    "operators": {},
    "arbiters": {},
}

for _group, _entries in BUILTINS.items():
    for _name, _target in _entries.items():
        register_builtin(_group, _name, _target)
