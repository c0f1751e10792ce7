"""``coop-sa reproduce uav``: the paper's Figure 6 (see docs/uav.md).

Runs the shipped Figure 6 tournament (``games/uav/experiment.py``, found in the registry's
``experiments`` group) and prints its table (``format_uav``, which ``reproduce all`` reports).
"""

from __future__ import annotations

from pathlib import Path

from coop_sa.cli.tournament import add_store_arguments, store_options
from coop_sa.errors import ParameterError
from coop_sa.play import registry

DEFAULT_OUT = Path("results") / "reproduce"


def parse_range(text: str) -> list[int]:
    """``"1-13"``, ``"2,5,9"`` or ``"1-3,8"`` as a sorted list of distinct integers >= 1."""
    values: set[int] = set()
    try:
        for part in text.split(","):
            lo, sep, hi = part.strip().partition("-")
            a, b = int(lo), int(hi) if sep else int(lo)
            if a < 1 or b < a:
                raise ValueError
            values.update(range(a, b + 1))
    except ValueError:
        raise ParameterError(f"--nf {text!r}: give integers >= 1 like 1-13, 2,5,9 "
                             "or 1-3,8") from None
    return sorted(values)


def add_parser(exp, name: str) -> None:
    u = exp.add_parser(name, help="Figure 6: UAV petrol, MDP vs MOMDP policies, n_f = 1..13",
                       description="Runs games/uav/configs/uav_figure6.toml through the "
                                   "tournament runner; writes figure6.csv, figure6.json, "
                                   "figure6.png and the episode store (a restart resumes) in "
                                   "--out.")
    u.add_argument("--runs", type=int, default=None,
                   help="episodes per n_f and arbiter (default 5000; --quick: 300)")
    u.add_argument("--nf", default=None,
                   help="n_f values, e.g. 1-13 (default) or 2,5,9 (--quick: 1,3,5,8,13)")
    u.add_argument("--workers", type=int, default=None,
                   help="worker processes (default: one per CPU; 1 = this process)")
    u.add_argument("--out", type=Path, default=None,
                   help=f"output folder (default {DEFAULT_OUT}/uav, --quick: .../uav-quick)")
    u.add_argument("--quick", action="store_true",
                   help="a small run (n_f 1,3,5,8,13; 300 runs) that takes a couple of minutes")
    u.add_argument("--config", type=Path, default=None,
                   help="the tournament config to run (default: the shipped "
                        "games/uav/configs/uav_figure6.toml)")
    u.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_store_arguments(u)
    u.set_defaults(func=run_uav)


def run_uav(args) -> int:
    experiment = registry.resolve("experiments", "uav")
    out = args.out or DEFAULT_OUT / ("uav-quick" if args.quick else "uav")
    result = experiment.run(out, config=args.config or experiment.CONFIG,
                            n_f=parse_range(args.nf) if args.nf is not None else None,
                            runs=args.runs, quick=args.quick, workers=args.workers,
                            progress=not args.no_progress, **store_options(args, out))
    print(format_uav(experiment, result))
    return 0


def format_uav(experiment, result: dict) -> str:
    """What ``reproduce uav`` prints (and ``reproduce all`` reports) of the UAV experiment's
    ``run`` result: the Figure 6 table, the timing line and the files written."""
    return "\n".join([experiment.format_rows(result["rows"]), result["timing"],
                      f"wrote {', '.join(map(str, result['files']))}"])
