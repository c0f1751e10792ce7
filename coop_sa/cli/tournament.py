"""``coop-sa tournament CONFIG.toml``: run a tournament, print and write its table and plot."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from coop_sa.errors import ParameterError

DEFAULT_OUT = Path("results") / "tournament"


def register(sub) -> None:
    p = sub.add_parser(
        "tournament", help="run arbiters against each other on any game (TOML config)",
        description="Play every arbiter of CONFIG in every cell of its parameter sweep, on the "
                    "same seeds (common random numbers); resume from the store in --out if it "
                    "exists; print mean +- 95% CI and paired differences to the baseline; "
                    "write summary.csv, summary.json and a PNG plot. See docs/tournament.md.")
    p.add_argument("config", help="tournament config (TOML)")
    p.add_argument("--workers", type=int, default=None, metavar="W",
                   help="worker processes (default: one per CPU; 1 = play in this process)")
    p.add_argument("--backend", choices=["process", "ray"], default="process",
                   help="process pool (default) or Ray (local, or the cluster in RAY_ADDRESS)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help=f"output folder (default: {DEFAULT_OUT}/<name>); it holds the "
                        "episode store episodes.jsonl that a restart resumes from")
    p.add_argument("--episodes", type=int, default=None, metavar="N",
                   help="episodes per cell and arbiter (overrides [run] episodes)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_store_arguments(p)
    p.set_defaults(func=run)


def add_store_arguments(p) -> None:
    """The options of a command that runs a tournament store: lock, code check, recording."""
    p.add_argument("--wait", action="store_true",
                   help="if another run is writing the same store, wait for it to end "
                        "(default: refuse)")
    p.add_argument("--allow-other-code", action="store_true",
                   help="resume a store that another coop-sa version or commit wrote")
    group = p.add_argument_group("recording")
    group.add_argument("--record", metavar="DIR", type=Path, default=None,
                       help="folder for the MCAP recordings (default: OUT/recordings; a "
                            "given DIR gets a subfolder tournament-<name>-<store id>), one "
                            "file per batch of episodes")
    group.add_argument("--no-record", action="store_true", help="do not record the episodes")


def store_options(args, out: Path) -> dict:
    """``run_tournament`` keyword arguments for the options ``add_store_arguments`` added."""
    record = None if args.no_record else (args.record or out / "recordings")
    return {"record": record, "record_default": args.record is None,
            "wait_lock": args.wait, "allow_other_code": args.allow_other_code}


def _plot_axis(config) -> str | None:
    """The sweep parameter to plot against: the first with more than one numeric value."""
    for key, values in config.sweep.items():
        if len(values) > 1 and all(isinstance(v, int | float) and not isinstance(v, bool)
                                   for v in values):
            return key
    for key, values in config.sweep.items():
        if len(values) > 1:
            return key
    return config.swept_operators[0] if config.swept_operators else None


def run(args) -> int:
    from coop_sa.play.episode import mismatch_summary
    from coop_sa.tournament import (
        format_table,
        load_config,
        plot_sweep,
        run_tournament,
        summarize,
        write_tables,
        write_timing,
    )

    # A user's own game, operator or arbiter may sit beside the config or in the cwd.
    for entry in (str(Path(args.config).resolve().parent), os.getcwd()):
        if entry not in sys.path:
            sys.path.append(entry)
    config = load_config(args.config)
    if args.episodes is not None:
        if args.episodes < 1:
            raise ParameterError(f"--episodes must be >= 1, got {args.episodes}")
        config = config.with_episodes(args.episodes)
    out = args.out if args.out is not None else DEFAULT_OUT / config.name
    start = time.perf_counter()
    records = run_tournament(config, out / "episodes.jsonl", workers=args.workers,
                             backend=args.backend, progress=not args.no_progress,
                             **store_options(args, out))
    wall = time.perf_counter() - start
    rows = summarize(records, config)
    csv_path, json_path = write_tables(rows, out)
    print(format_table(rows, config.metric))
    print(f"baseline: {config.baseline}; diff = arbiter - baseline, paired by seed")
    for label in config.arbiters:
        line = mismatch_summary([r.get("info", {}) for r in records if r["arbiter"] == label])
        if line is not None:
            print(f"{label}: {line}")
    written = [csv_path, json_path]
    x = _plot_axis(config)
    if x is not None:
        written.append(plot_sweep(rows, x=x, out=out / f"{config.metric}_vs_{x}.png",
                                  ylabel=f"{config.metric} (mean +- 95% CI)",
                                  title=config.name))
    timing_path, split_line = write_timing(records, out, wall)
    print(split_line)
    print("wrote " + ", ".join(str(p) for p in written + [timing_path]))
    return 0
