"""Resolve the MODEL argument of the CLI: a registered model generator or a spec file."""

from __future__ import annotations

import math
from pathlib import Path

from coop_sa.errors import ParameterError, SpecError
from coop_sa.formalism.sa_system import SASystem
from coop_sa.play import registry


def add_model_arguments(parser) -> None:
    """The MODEL argument with --k and --param, shared by spec, solve and policy."""
    parser.add_argument("model", help="'simple', 'uav' or a TOML spec file")
    parser.add_argument("--k", type=int, default=None,
                        help="number of tasks of 'simple' (default 2)")
    parser.add_argument("--param", "--game-arg", action="append", metavar="NAME=VALUE",
                        help="override a parameter of a built-in model, e.g. n_f=8 or "
                             "map=my.map for 'uav' (repeatable)")


def parse_params(pairs: list[str] | None, strings: tuple[str, ...] = ()
                 ) -> dict[str, float | int | str]:
    """``["robot=0.7", "k=3"]`` -> {"robot": 0.7, "k": 3}; names in ``strings`` (a map
    file) keep their text."""
    out: dict[str, float | int | str] = {}
    for pair in pairs or []:
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise ParameterError(f"--param expects NAME=VALUE, got {pair!r}")
        if name in strings:
            out[name] = value
            continue
        try:
            out[name] = int(value) if value.strip().lstrip("-").isdigit() else float(value)
        except ValueError:
            raise ParameterError(f"--param {name}: {value!r} is not a number") from None
        if not math.isfinite(out[name]):
            raise ParameterError(f"--param {name}: {value!r} is not a finite number")
    return out


def load_model(name: str, k: int | None = None, params: list[str] | None = None) -> SASystem:
    """A model generator of the registry's ``models`` group (``simple`` with k and parameter
    overrides, ``uav`` with its parameters; called as ``generator(k=k, params=params)``) or
    the path of a TOML spec."""
    if name in registry.names("models"):
        return registry.resolve("models", name)(k=k, params=params)
    if params:
        raise ParameterError("--param applies to built-in models only; edit the spec file")
    path = Path(name)
    if not path.exists():
        raise SpecError(f"no model {name!r}: not a built-in "
                        f"({', '.join(registry.names('models'))}) and no such file")
    from coop_sa.formalism.spec import load_spec

    return load_spec(path)
