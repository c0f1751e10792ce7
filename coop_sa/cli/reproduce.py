"""``coop-sa reproduce EXPERIMENT``: re-run one of the paper's experiments and write its table
and figure. Each experiment is a subcommand (``uav``, ``angry-birds``, ``all``: see
``EXPERIMENTS``) in its own module, over a game's ``experiment`` module found in the registry's
``experiments`` group."""

from __future__ import annotations

import importlib


def register(sub) -> None:
    p = sub.add_parser("reproduce", help="re-run one of the paper's experiments",
                       description="Re-run an experiment of the paper from its shipped config "
                                   "(docs/uav.md, docs/angry_birds.md) and write its table and "
                                   "figures.")
    exp = p.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True)
    for name, module in EXPERIMENTS.items():
        importlib.import_module(f"coop_sa.cli.{module}").add_parser(exp, name)


# subcommand -> the module under coop_sa.cli whose ``add_parser`` adds it
EXPERIMENTS = {"uav": "reproduce_uav", "angry-birds": "reproduce_angry_birds",
               "all": "reproduce_all"}
