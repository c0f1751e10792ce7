"""Summary statistics of a tournament: mean +- 95% CI per arbiter and cell, paired differences.

The CI is Student's t (``coop_sa.stats``): half-width t_{0.975, n-1} * s / sqrt(n).
Differences to the baseline are paired by seed (common random numbers make the pairs
positively correlated, so the paired CI is much tighter than the two means' CIs suggest); only
seeds both arbiters played count.
"""

from __future__ import annotations

import csv
import json
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.stats import mean_ci, paired_p_value
from coop_sa.tournament.config import TournamentConfig, cell_key

STAT_COLUMNS = ("arbiter", "runs", "mean", "std", "ci95", "diff_runs", "diff_mean",
                "diff_ci95", "p_value")


def summarize(records: list[dict[str, Any]], config: TournamentConfig) -> list[dict[str, Any]]:
    """One row per cell and arbiter (config order): cell params, runs, mean, ci95, and the
    paired difference to the baseline (arbiter minus baseline: diff_mean, diff_ci95)."""
    by_pair: dict[tuple[str, str], dict[int, float]] = defaultdict(dict)
    for r in records:
        by_pair[(cell_key(r["cell"]), r["arbiter"])].setdefault(int(r["seed"]),
                                                                float(r["metric"]))
    rows = []
    for cell in config.cells():
        key = cell_key(cell)
        base = by_pair.get((key, config.baseline), {})
        for label in config.arbiters:
            values = by_pair.get((key, label), {})
            if not values:
                continue
            seeds = sorted(values)
            mean, std, half = mean_ci(np.array([values[s] for s in seeds]))
            paired = [s for s in seeds if s in base]
            diffs = np.array([values[s] - base[s] for s in paired])
            d_mean, _, d_half = mean_ci(diffs)
            rows.append({**cell, "arbiter": label, "runs": len(seeds), "mean": mean, "std": std,
                         "ci95": half, "diff_runs": len(paired), "diff_mean": d_mean,
                         "diff_ci95": d_half, "p_value": paired_p_value(diffs)})
    return rows


def timing(records: list[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Seconds of planning (arbiter reset/act/observe) and of simulation, per arbiter, summed
    over workers (so it can exceed the wall time of a parallel run)."""
    out: dict[str, dict[str, float]] = {}
    for r in records:
        t = out.setdefault(r["arbiter"], {"episodes": 0, "plan_seconds": 0.0,
                                          "sim_seconds": 0.0})
        t["episodes"] += 1
        t["plan_seconds"] += float(r.get("plan_seconds", 0.0))
        t["sim_seconds"] += float(r.get("sim_seconds", 0.0))
    return out


def write_timing(records: list[dict[str, Any]], out_dir: Path,
                 wall_seconds: float) -> tuple[Path, str]:
    """``timing.json`` (this run's wall time and ``timing(records)``) in out_dir, and the
    one-line summary of the planning / simulation split that the commands print."""
    split = timing(records)
    path = Path(out_dir) / "timing.json"
    path.write_text(json.dumps({"wall_seconds_this_run": wall_seconds, **split}, indent=1)
                    + "\n", encoding="utf-8")
    plan = sum(t["plan_seconds"] for t in split.values())
    sim = sum(t["sim_seconds"] for t in split.values())
    line = (f"wall {wall_seconds:.1f} s this run; over all stored episodes: planning "
            f"{plan:.1f} s, simulation {sim:.1f} s (summed over workers)")
    return path, line


def _json_value(value: Any) -> Any:
    return None if isinstance(value, float) and not math.isfinite(value) else value


def write_tables(rows: list[dict[str, Any]], out_dir: Path,
                 stem: str = "summary") -> tuple[Path, Path]:
    """``summary.csv`` and ``summary.json`` (a list of rows; nan written as null) in out_dir."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    csv_path, json_path = out_dir / f"{stem}.csv", out_dir / f"{stem}.json"
    with csv_path.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _csv_value(row.get(k)) for k in columns})
    json_rows = [{k: _json_value(v) for k, v in row.items()} for row in rows]
    json_path.write_text(json.dumps(json_rows, indent=1, default=str) + "\n", encoding="utf-8")
    return csv_path, json_path


def _csv_value(value: Any) -> Any:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, list | dict):
        return json.dumps(value, sort_keys=True)
    return value


def format_table(rows: list[dict[str, Any]], metric: str = "metric") -> str:
    """A plain-text table for the terminal: mean +- ci95 and the paired difference."""
    if not rows:
        return "(no episodes)"
    cell_cols = [k for k in rows[0] if k not in STAT_COLUMNS]
    header = cell_cols + ["arbiter", "runs", f"{metric} mean +- 95% CI", "diff vs baseline"]
    body = []
    for r in rows:
        diff = (f"{r['diff_mean']:+.4g} +- {r['diff_ci95']:.3g}"
                if math.isfinite(r["diff_mean"]) else "-")
        body.append([_short(r[k]) for k in cell_cols] + [
            str(r["arbiter"]), str(r["runs"]), f"{r['mean']:.4g} +- {r['ci95']:.3g}", diff])
    widths = [max(len(h), *(len(b[i]) for b in body)) for i, h in enumerate(header)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(b, widths, strict=True)) for b in body]
    return "\n".join(lines)


def _short(value: Any) -> str:
    text = value if isinstance(value, str) else json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."
