"""``coop-sa reproduce angry-birds``: the paper's Figures 7-8 (see docs/angry_birds.md).

Records the players alone, estimates the SA-MOMDP from those logs, plays the SA arbiters and
the players alone per unknown identity, and writes the table, figure7.png and figure8.png.
"""

from __future__ import annotations

from pathlib import Path

from coop_sa.cli.lazy import level_set_option
from coop_sa.errors import ParameterError
from coop_sa.play import registry
from coop_sa.recording.recorder import DEFAULT_DIR as DEFAULT_LOG_DIR

DEFAULT_OUT = Path("results") / "reproduce"


def add_parser(exp, name: str) -> None:
    p = exp.add_parser(name, help="Figures 7-8: Angry Birds, SA-MOMDP vs SA-MDP vs each player",
                       description="Records GAMES games of each player alone (known, random, "
                                   "greedy), estimates the profile MCs over (birds, pigs) from "
                                   "the logs, builds the SA-MOMDP and the merged SA-MDP, plays "
                                   "GAMES games per unknown identity under MOMDP-POMCP, MDP-VI, "
                                   "exact MOMDP, oracle and each player alone (config "
                                   "games/angry_birds/configs/angry_birds_figures.toml) and "
                                   "writes the Figure 7-8 table, CSV/JSON and figure7.png, "
                                   "figure8.png.")
    p.add_argument("--games", type=int, default=None,
                   help="games per player alone and per identity and arbiter (default 150; "
                        "--quick: 20)")
    p.add_argument("--out", type=Path, default=None,
                   help=f"output folder (default {DEFAULT_OUT}/angry-birds, with -easy for "
                        "the easy set and -quick for --quick)")
    p.add_argument("--quick", action="store_true",
                   help="20 games per cell: a couple of minutes on 2 cores")
    p.add_argument("--workers", type=int, default=None,
                   help="worker processes (default: one per CPU; 1 = this process)")
    p.add_argument("--record", type=Path, default=Path(DEFAULT_LOG_DIR), metavar="DIR",
                   help=f"folder for the MCAP recordings (default {DEFAULT_LOG_DIR}/, or "
                        "$COOP_SA_LOG_DIR); each run writes "
                        "DIR/reproduce-<out name>/{solo-known,solo-unknown,evaluation}")
    p.add_argument("--no-record", action="store_true",
                   help="do not record the evaluation games (the solo games are still "
                        "recorded, under OUT/logs: the model is estimated from them)")
    level_set_option(p, "experiments", "shipped level set played")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def run(args) -> int:
    experiment = registry.resolve("experiments", "angry-birds")
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    games = games_per_cell(experiment, args.games, args.quick)
    level_set = str(args.level_set)
    default_set = level_set == experiment.DEFAULT_LEVEL_SET
    name = "angry-birds" + ("" if default_set else f"-{level_set}")
    out = args.out or DEFAULT_OUT / (name + ("-quick" if args.quick else ""))
    summary = experiment.run_experiment(out, games=games, workers=args.workers,
                                        record=None if args.no_record else args.record,
                                        progress=not args.no_progress, level_set=level_set)
    print(format_angry_birds(experiment, summary, out))
    return 0


def games_per_cell(experiment, games: int | None, quick: bool) -> int:
    """``--games``, else the experiment's default (``--quick``: its quick one); at least 2."""
    games = games if games is not None else (
        experiment.QUICK_GAMES if quick else experiment.DEFAULT_GAMES)
    if games < 2:
        raise ParameterError(f"--games must be >= 2 (a CI needs two games), got {games}")
    return games


def format_angry_birds(experiment, summary: dict, out: Path) -> str:
    """What ``reproduce angry-birds`` prints (and ``reproduce all`` reports) of the
    experiment's ``run_experiment`` summary: the Figure 7-8 table, the model's predictions,
    the paper's figures, the timing and the files written."""
    sec = summary["seconds"]
    return "\n".join([
        f"level set: {summary['level_set']} ({summary['games']} games per cell)",
        experiment.format_report(summary["rows"], summary["comparisons"]),
        "\nwhat the estimated model predicts (50/50 prior):",
        summary["analysis"],
        "paper (for comparison only): "
        + ", ".join(f"{k} {v}" for k, v in experiment.PAPER.items()),
        f"wall {sec['total']:.1f} s (solo games {sec['solo']:.1f} s, model "
        f"{sec['model']:.1f} s, evaluation {sec['evaluation']:.1f} s)",
        f"wrote {out}/figures.csv, comparisons.csv, results.json, figure7.png, figure8.png, "
        f"angry_birds_model.toml, angry_birds_estimate.json; logs in {summary['logs']}"])
