"""The paper's UAV experiment (section 5.1, Figure 6), top to bottom, returning its data.

Figure 6 is a tournament: the shipped config ``configs/uav_figure6.toml`` (MDP-VI against
MOMDP-POMCP, the exact MOMDP policy and the oracle, n_f = 1..13, 5000 runs each) through
``coop_sa.tournament``, then the summary rows in Figure 6's terms and the figure.
``coop-sa reproduce uav`` calls ``run`` and prints ``format_rows``.
"""

from __future__ import annotations

import math
import time
import tomllib
from pathlib import Path

from coop_sa.errors import ParameterError
from coop_sa.limits import MAX_SPEC_BYTES, read_user_text
from coop_sa.tournament import (
    load_config,
    plot_sweep,
    run_tournament,
    summarize,
    write_tables,
    write_timing,
)

CONFIG = Path(__file__).resolve().parent / "configs" / "uav_figure6.toml"
QUICK_NF = [1, 3, 5, 8, 13]
QUICK_RUNS = 300


def figure6_config(config: Path = CONFIG, n_f: list[int] | None = None,
                   runs: int | None = None, quick: bool = False) -> dict:
    """The Figure 6 config with ``n_f`` / ``runs`` / ``quick`` applied."""
    text = read_user_text(config, "config", MAX_SPEC_BYTES, ParameterError)
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{config}: not valid TOML: {exc}") from None
    if n_f is not None:
        raw.setdefault("sweep", {})["n_f"] = list(n_f)
    elif quick:
        raw.setdefault("sweep", {})["n_f"] = QUICK_NF
    runs = runs if runs is not None else (QUICK_RUNS if quick else None)
    if runs is not None:
        if runs < 2:
            raise ParameterError(f"--runs must be >= 2 (a CI needs two runs), got {runs}")
        raw.setdefault("run", {})["episodes"] = runs
    return raw


def figure6_rows(rows: list[dict]) -> list[dict]:
    """The summary rows in Figure 6's terms: n_f, arbiter, runs, mean_petrol, ci95 and the
    paired difference to the MDP arbiter (diff_vs_mdp, diff_ci95; negative = less petrol)."""
    out = []
    for r in rows:
        out.append({"n_f": r["n_f"], "arbiter": r["arbiter"], "runs": r["runs"],
                    "mean_petrol": r["mean"], "ci95": r["ci95"], "std": r["std"],
                    "diff_vs_mdp": r["diff_mean"], "diff_ci95": r["diff_ci95"],
                    "diff_excludes_0": bool(math.isfinite(r["diff_ci95"])
                                            and abs(r["diff_mean"]) > r["diff_ci95"]),
                    "p_value": r["p_value"]})
    return out


def format_rows(rows: list[dict]) -> str:
    """Figure 6's rows as an aligned text table."""
    header = ["n_f", "arbiter", "runs", "petrol mean +- 95% CI", "vs mdp (paired) +- 95% CI"]
    body = []
    for r in rows:
        diff = (f"{r['diff_vs_mdp']:+.2f} +- {r['diff_ci95']:.2f}"
                if math.isfinite(r["diff_ci95"]) else f"{r['diff_vs_mdp']:+.2f}")
        body.append([str(r["n_f"]), r["arbiter"], str(r["runs"]),
                     f"{r['mean_petrol']:.2f} +- {r['ci95']:.2f}", diff])
    widths = [max(len(h), *(len(b[i]) for b in body)) for i, h in enumerate(header)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(b, widths, strict=True)) for b in body]
    return "\n".join(lines)


def run(out: Path, config: Path = CONFIG, n_f: list[int] | None = None,
        runs: int | None = None, quick: bool = False, workers: int | None = None,
        progress: bool = True, **store_options) -> dict:
    """Run Figure 6 into ``out`` (a restart resumes its store); return the rows, the files
    written and the timing line. ``store_options`` go to ``run_tournament``."""
    if workers is not None and workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {workers}")
    tournament = load_config(figure6_config(config, n_f, runs, quick), source=str(config))
    if tournament.baseline != "mdp" or "n_f" not in tournament.sweep:
        raise ParameterError(f"{config}: Figure 6 needs a sweep over n_f and baseline 'mdp'")
    start = time.perf_counter()
    records = run_tournament(tournament, out / "episodes.jsonl", workers=workers,
                             progress=progress, **store_options)
    wall = time.perf_counter() - start
    summary = summarize(records, tournament)
    rows = figure6_rows(summary)
    csv_path, json_path = write_tables(rows, out, stem="figure6")
    png = plot_sweep(summary, x="n_f", out=out / "figure6.png",
                     ylabel="petrol used (mean +- 95% CI; lower is better)",
                     title="UAV surveillance (Figure 6)")
    timing_path, split_line = write_timing(records, out, wall)
    return {"rows": rows, "files": [csv_path, json_path, png, timing_path],
            "timing": split_line, "seconds": wall}
