"""``coop-sa spec``: print the TOML spec of a model."""

from __future__ import annotations

from coop_sa.models import load_model
from coop_sa.spec import dumps_spec


def register(sub) -> None:
    p = sub.add_parser("spec", help="print a model's TOML spec",
                       description="Print the TOML spec of a built-in model (or re-print and "
                                   "so validate a spec file).")
    p.add_argument("model", help="'simple' or a spec file")
    p.add_argument("--k", type=int, default=None, help="number of tasks of 'simple' (default 2)")
    p.add_argument("--param", action="append", metavar="NAME=VALUE",
                   help="override a parameter of a built-in model (repeatable)")
    p.set_defaults(func=run)


def run(args) -> int:
    system = load_model(args.model, args.k, args.param)
    print(dumps_spec(system, header=f"coop-sa model spec: {system.name}"), end="")
    return 0
