"""The tournament's figure: the metric against a sweep parameter, one line per arbiter.

Error bars are the rows' 95% CI half-widths. If other cell columns vary too (another sweep
parameter, an operator identity), each combination gets its own line.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from coop_sa.errors import ParameterError
from coop_sa.tournament.stats import STAT_COLUMNS


def _numeric(values: list[Any]) -> bool:
    return all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)


def plot_sweep(rows: list[dict[str, Any]], x: str, out: Path, ylabel: str | None = None,
               title: str | None = None) -> Path:
    """Write a PNG of mean +- 95% CI against ``x`` for each arbiter; return its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not rows:
        raise ParameterError("nothing to plot: no summary rows")
    if x not in rows[0]:
        cols = [k for k in rows[0] if k not in STAT_COLUMNS]
        raise ParameterError(f"cannot plot against {x!r}: not a cell column; columns: {cols}")
    others = [k for k in rows[0] if k not in STAT_COLUMNS and k != x]
    xs_all = list(dict.fromkeys(r[x] for r in rows))
    numeric = _numeric(xs_all)
    position = ({v: float(v) for v in xs_all} if numeric
                else {v: float(i) for i, v in enumerate(xs_all)})
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in rows:
        label_parts = [str(r["arbiter"])]
        label_parts += [f"{k}={r[k]}" for k in others
                        if len({str(row[k]) for row in rows}) > 1]
        groups.setdefault(tuple(label_parts), []).append(r)
    spacing = min((b - a for a, b in zip(sorted(position.values()),
                                         sorted(position.values())[1:], strict=False)),
                  default=1.0)
    width = 0.25 * spacing
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    for g, (label, members) in enumerate(groups.items()):
        shift = (g - (len(groups) - 1) / 2) * width / max(len(groups) - 1, 1)
        members = sorted(members, key=lambda r: position[r[x]])
        xs = [position[r[x]] + shift for r in members]
        ys = [r["mean"] for r in members]
        err = [r["ci95"] if math.isfinite(r["ci95"]) else 0.0 for r in members]
        ax.errorbar(xs, ys, yerr=err, marker="o", markersize=4, capsize=3, linewidth=1.2,
                    label=", ".join(label))
    if not numeric:
        ax.set_xticks(list(position.values()), [str(v) for v in xs_all])
    elif len(xs_all) <= 20:
        ax.set_xticks(sorted(position.values()), [str(v) for v in sorted(xs_all)])
    ax.set_xlabel(x)
    ax.set_ylabel(ylabel or "mean")
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, format="png")
    plt.close(fig)
    return out
