"""``coop-sa reproduce all``: every experiment of the paper, and a Markdown report.

Runs the simple example (exact solver, policy tree, POMCP against the exact Q values), the UAV
experiment (Figure 6) and the Angry Birds experiment (Figures 7-8): each experiment's own
function (``run``, ``run_experiment``, found in the registry's ``experiments`` group), its
data formatted as ``reproduce uav`` and ``reproduce angry-birds`` print it, and writes
``report.md`` with their tables and figures into ``--out``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from coop_sa.cli.reproduce_angry_birds import format_angry_birds, games_per_cell
from coop_sa.cli.reproduce_uav import format_uav, parse_range
from coop_sa.errors import ParameterError
from coop_sa.play import registry
from coop_sa.recording.recorder import DEFAULT_DIR

DEFAULT_OUT = Path("results") / "report"


def add_parser(exp, name: str) -> None:
    p = exp.add_parser(name, help="all experiments (simple example, UAV, Angry Birds) and a "
                                  "Markdown report",
                       description="Run the simple example, `reproduce uav` and `reproduce "
                                   "angry-birds`, then write OUT/report.md with their tables "
                                   "and figures (OUT/uav/, OUT/angry-birds/).")
    p.add_argument("--quick", action="store_true",
                   help="the quick versions of each experiment (a few minutes in all)")
    p.add_argument("--out", type=Path, default=None,
                   help=f"report folder (default {DEFAULT_OUT}, --quick: {DEFAULT_OUT}-quick)")
    p.add_argument("--workers", type=int, default=None,
                   help="worker processes (default: one per CPU)")
    p.add_argument("--record", type=Path, default=Path(DEFAULT_DIR), metavar="DIR",
                   help=f"folder for the MCAP recordings (default {DEFAULT_DIR}/)")
    p.add_argument("--no-record", action="store_true", help="do not record the episodes")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.add_argument("--uav-runs", type=int, default=None, metavar="N",
                   help="passed to `reproduce uav --runs` (default: its own)")
    p.add_argument("--uav-nf", default=None, metavar="NF",
                   help="passed to `reproduce uav --nf` (default: its own)")
    p.add_argument("--ab-games", type=int, default=None, metavar="N",
                   help="passed to `reproduce angry-birds --games` (default: its own)")
    p.set_defaults(func=run)


def _simple_section() -> tuple[str, dict]:
    result = registry.resolve("experiments", "simple").run()
    lines = ["## Simple k-task example (paper section 4.6, Figure 4)", "",
             "| k | exact value | Q(human) | Q(robot) | first action | POMCP first action "
             "| POMCP Q(human) | POMCP Q(robot) |", "|---|---|---|---|---|---|---|---|"]
    for k, r in result["rows"].items():
        q, pq = r["q"], r["pomcp_q"]
        lines.append(f"| {k} | {r['value']:.4f} | {q[0]:.4f} | {q[1]:.4f} | "
                     f"{r['first_action']} | {r['pomcp_first_action']} | "
                     f"{pq[0]:.4f} | {pq[1]:.4f} |")
    lines += ["", f"POMCP: {result['sims']} simulations, seed {result['seed']}. The optimal "
              "policy for k = 2 (`coop-sa policy simple --k 2`):", "", "```",
              *result["policy_k2"], "```", ""]
    return "\n".join(lines), result["rows"]


def _uav(args, out: Path) -> str:
    """``reproduce uav`` into ``out`` with ``reproduce all``'s options; what it prints."""
    experiment = registry.resolve("experiments", "uav")
    result = experiment.run(out, n_f=parse_range(args.uav_nf) if args.uav_nf else None,
                            runs=args.uav_runs or None, quick=args.quick,
                            workers=args.workers, progress=not args.no_progress,
                            record=None if args.no_record else args.record,
                            record_default=False, wait_lock=False, allow_other_code=False)
    return format_uav(experiment, result)


def _angry_birds(args, out: Path) -> str:
    """``reproduce angry-birds`` into ``out`` with ``reproduce all``'s options; what it
    prints."""
    experiment = registry.resolve("experiments", "angry-birds")
    games = games_per_cell(experiment, args.ab_games or None, args.quick)
    summary = experiment.run_experiment(out, games=games, workers=args.workers,
                                        record=None if args.no_record else args.record,
                                        progress=not args.no_progress)
    return format_angry_birds(experiment, summary, out)


# name -> (folder under --out, its figures, the report's section title, run and format it)
EXPERIMENTS = {
    "uav": ("uav", ["figure6.png"], "UAV surveillance (paper 5.1, Figure 6)", _uav),
    "angry-birds": ("angry-birds", ["figure7.png", "figure8.png"],
                    "Angry Birds (paper 5.2, Figures 7-8)", _angry_birds)}


def run(args) -> int:
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    out = args.out or Path(f"{DEFAULT_OUT}-quick" if args.quick else DEFAULT_OUT)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    print("== simple k-task example", flush=True)
    simple_md, simple = _simple_section()
    print(simple_md)
    sections = [simple_md]
    timings = {"simple": time.perf_counter() - start}
    for name, (folder, figures, title, experiment) in EXPERIMENTS.items():
        print(f"== reproduce {name}", flush=True)
        t = time.perf_counter()
        text = experiment(args, out / folder)
        print(text, flush=True)
        timings[name] = time.perf_counter() - t
        body = [f"## {title}", "", f"`coop-sa reproduce {name}{' --quick' if args.quick else ''}`"
                f" ({timings[name]:.0f} s); tables and data in `{folder}/`.", "", "```",
                text.rstrip(), "```", ""]
        body += [f"![{fig}]({folder}/{fig})" for fig in figures if (out / folder / fig).exists()]
        sections.append("\n".join(body) + "\n")
    total = time.perf_counter() - start
    head = ["# coop-sa reproduction report", "",
            f"{'Quick run' if args.quick else 'Full run'}; {total:.0f} s in all. Lower petrol is "
            "better (UAV); more pigs is better (Angry Birds). The paper's own figures are for "
            "comparison only: these are the numbers this code measured.", ""]
    report = out / "report.md"
    report.write_text("\n".join(head) + "\n" + "\n".join(sections), encoding="utf-8")
    (out / "report.json").write_text(json.dumps({"simple": simple, "seconds": timings,
                                                 "total_seconds": total}, indent=1) + "\n",
                                     encoding="utf-8")
    print(f"wrote {report} ({total:.0f} s)")
    return 0
