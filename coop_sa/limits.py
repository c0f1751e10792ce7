"""Bounds on what a user's files and parameters may ask for, and reading user files safely.

Why: a hostile or mistaken input (a level nested 100,000 deep, a 12 MB map, a model with
200,000 states, ``horizon = 3000000000``) must fail at once with one line, not exhaust the
machine's memory or time. Every limit is far above any real input (the shipped levels have
depth 3 and under 100 elements, the default map 48 cells, the paper's models a few hundred
states) and far below what exhausts memory. They are documented in README.md ("Limits").
"""

from __future__ import annotations

import re
from pathlib import Path

from coop_sa.errors import CoopSAError, ParameterError

MAX_SPEC_BYTES = 16 * 1024 * 1024      # a model spec or tournament config (TOML)
MAX_LEVEL_BYTES = 4 * 1024 * 1024      # an Angry Birds level (XML)
MAX_LEVEL_DEPTH = 32                   # XML nesting of a level
MAX_LEVEL_ELEMENTS = 20_000            # XML elements in a level
MAX_MAP_BYTES = 1024 * 1024            # a UAV map (text)
MAX_MAP_CELLS = 40_000                 # rows x columns of a UAV map
MAX_ENV_STATES = 2_000                 # environment states of an SA system (dense n x n tables)
MAX_TABLE_ENTRIES = 20_000_000         # profiles x states x states of one operator (160 MB)
MAX_MODEL_SIZE = 10_000_000            # observable states x hidden states x actions of a model
MAX_HORIZON = 1_000_000                # a planning horizon
MAX_SEED = 2**63 - 1                   # seeds are non-negative 64-bit integers
MAX_GENERATED_LEVELS = 1_000_000       # procedural levels in one pool (made lazily)
MAX_NAME_CHARS = 100                   # a name that becomes part of a file or folder name


def read_user_text(path: str | Path, what: str, limit: int,
                   error: type[CoopSAError] = CoopSAError, encoding: str = "utf-8") -> str:
    """The text of a user's file, or ``error`` with one line: missing, unreadable, larger than
    ``limit`` bytes, or not ``encoding`` text (naming the first bad byte)."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > limit:
            raise error(f"{path}: {size} bytes, more than the {limit} a {what} may have")
        data = path.read_bytes()
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what} file") from None
    except OSError as exc:
        raise error(f"{path}: cannot read the {what}: {exc.strerror}") from None
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        label = encoding.upper().removesuffix("-SIG")
        raise error(f"{path}: the {what} is not {label} text (byte {exc.start} "
                    f"is 0x{data[exc.start]:02x})") from None


_SAFE_NAME = re.compile(rf"[A-Za-z0-9][A-Za-z0-9._-]{{0,{MAX_NAME_CHARS - 1}}}")


def check_name(value: object, what: str, error: type[CoopSAError] = ParameterError) -> str:
    """A name that becomes part of a path (a tournament's name): letters, digits, ``.``,
    ``_`` and ``-``, starting with a letter or digit, at most ``MAX_NAME_CHARS``. So it can
    be neither absolute nor ``..`` nor hold a separator, and no shell or file system
    misreads it: a file is never written, nor deleted, outside the folder the user named."""
    if not isinstance(value, str) or not _SAFE_NAME.fullmatch(value):
        raise error(f"{what} {value!r} cannot be used in a file name: use 1-{MAX_NAME_CHARS} "
                    "letters, digits, '.', '_' or '-', starting with a letter or digit")
    return value


def safe_name(text: str) -> str:
    """``text`` made into a name ``check_name`` accepts (for defaults such as a file's stem)."""
    name = re.sub(r"[^A-Za-z0-9._-]+", "-", text).lstrip("._-")[:MAX_NAME_CHARS]
    return name or "unnamed"


def check_integer(value: object, name: str, minimum: int, maximum: int,
                  error: type[CoopSAError] = ParameterError) -> int:
    """``value`` if it is an integer (not a boolean) in [minimum, maximum], else one line."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise error(f"{name} must be an integer, got {value!r}")
    if not minimum <= value <= maximum:
        raise error(f"{name} must be in [{minimum}, {maximum}], got {value}")
    return value


def check_seed(value: object, name: str = "seed") -> int:
    return check_integer(value, name, 0, MAX_SEED)


def check_model_size(observable: int, hidden: int, actions: int, where: str) -> None:
    """Refuse a model whose tables would not fit (``MAX_MODEL_SIZE``) before building them."""
    size = observable * hidden * actions
    if size > MAX_MODEL_SIZE:
        raise ParameterError(f"{where}: {observable} observable states x {hidden} hidden x "
                             f"{actions} actions = {size} exceeds the limit of "
                             f"{MAX_MODEL_SIZE}")


def seed_argument(text: str) -> int:
    """An argparse ``type`` for seeds: a non-negative integer below 2**63."""
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"a seed is an integer in [0, 2**63 - 1], got {value}")
    return value
