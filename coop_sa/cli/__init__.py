"""The ``coop-sa`` command line. Each command lives in its own module with a ``register``.

User errors (``CoopSAError``) print one line on stderr and exit with status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from coop_sa.errors import CoopSAError

# Modules under coop_sa.cli that define ``register(subparsers)``; each adds its commands.
COMMAND_MODULES = ["spec", "solve", "policy", "tournament", "logs", "replay", "play", "train",
                   "train_arbiter", "reproduce", "analyze", "list"]


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line with a pointer to ``--help`` (exit status 2),
    not the whole usage block."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see: {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="coop-sa",
        description="Shared autonomy as MOMDPs: model, solve, play, record, estimate, compare.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMAND_MODULES:
        module = importlib.import_module(f"coop_sa.cli.{name}")
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except CoopSAError as exc:
        print(f"coop-sa: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:   # a folder or file the user named cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"coop-sa: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("coop-sa: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
