"""``coop-sa reproduce all``: every experiment of the paper, and a Markdown report.

Runs the simple example (exact solver, policy tree, POMCP against the exact Q values), the UAV
experiment (Figure 6) and the Angry Birds experiment (Figures 7-8) through their own
subcommands, and writes ``report.md`` with their tables and figures into ``--out``.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
import time
from pathlib import Path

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


def _run_sub(argv: list[str]) -> tuple[int, str]:
    """Run a coop-sa subcommand in this process; return its status and what it printed."""
    from coop_sa.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        status = main(argv)
    text = buf.getvalue()
    sys.stdout.write(text)
    sys.stdout.flush()
    return status, text


def run(args) -> int:
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    out = args.out or Path(f"{DEFAULT_OUT}-quick" if args.quick else DEFAULT_OUT)
    out.mkdir(parents=True, exist_ok=True)
    common = (["--quick"] if args.quick else []) + (
        ["--workers", str(args.workers)] if args.workers else []) + (
        ["--no-progress"] if args.no_progress else []) + (
        ["--no-record"] if args.no_record else ["--record", str(args.record)])
    start = time.perf_counter()
    print("== simple k-task example", flush=True)
    simple_md, simple = _simple_section()
    print(simple_md)
    sections = [simple_md]
    timings = {"simple": time.perf_counter() - start}
    for name, folder, figures, title in (
            ("uav", "uav", ["figure6.png"], "UAV surveillance (paper 5.1, Figure 6)"),
            ("angry-birds", "angry-birds", ["figure7.png", "figure8.png"],
             "Angry Birds (paper 5.2, Figures 7-8)")):
        print(f"== reproduce {name}", flush=True)
        t = time.perf_counter()
        extra = {"uav": (["--runs", str(args.uav_runs)] if args.uav_runs else [])
                 + (["--nf", args.uav_nf] if args.uav_nf else []),
                 "angry-birds": ["--games", str(args.ab_games)] if args.ab_games else []}[name]
        status, text = _run_sub(["reproduce", name, "--out", str(out / folder), *common,
                                 *extra])
        timings[name] = time.perf_counter() - t
        if status != 0:
            return status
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
