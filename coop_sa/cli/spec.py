"""``coop-sa spec``: print the TOML spec of a model."""

from __future__ import annotations

from coop_sa.formalism.spec import dumps_spec
from coop_sa.play.models import add_model_arguments, load_model


def register(sub) -> None:
    p = sub.add_parser("spec", help="print a model's TOML spec",
                       description="Print the TOML spec of a built-in model (or re-print and "
                                   "so validate a spec file).")
    add_model_arguments(p)
    p.set_defaults(func=run)


def run(args) -> int:
    system = load_model(args.model, args.k, args.param)
    print(dumps_spec(system, header=f"coop-sa model spec: {system.name}"), end="")
    return 0
