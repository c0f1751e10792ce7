"""Summary statistics against hand-computed values; tables and the plot on disk."""

from __future__ import annotations

import csv
import json
import math

import matplotlib.image
import numpy as np
import pytest

from coop_sa.errors import ParameterError
from coop_sa.tournament import format_table, load_config, plot_sweep, summarize, write_tables

FX = "tests.tournament_fixture"
ALWAYS = "planners.baselines:AlwaysArbiter"
# Student t quantiles t_{0.975, df} from a printed table.
T975 = {1: 12.7062, 3: 3.18245}


def config(sweep=None):
    return load_config({
        "game": f"{FX}:env", "sweep": sweep or {"k": [1, 2]},
        "operators": {"human_0": f"{FX}:Careful", "robot_0": f"{FX}:Careful"},
        "arbiters": {"a": {"name": ALWAYS}, "b": {"name": ALWAYS, "index": 1}},
        "run": {"episodes": 5, "baseline": "a"}})


def rec(k, arbiter, seed, metric):
    return {"cell": {"k": k}, "arbiter": arbiter, "seed": seed, "metric": float(metric),
            "return": 0.0, "info": {}, "plan_seconds": 0.5, "sim_seconds": 1.5}


def records():
    a = {0: 1, 1: 2, 2: 3, 3: 4}
    b = {0: 3, 1: 5, 2: 4, 3: 8, 4: 100}          # seed 4 has no baseline partner
    out = [rec(1, "b", s, v) for s, v in reversed(b.items())]
    out += [rec(1, "a", s, v) for s, v in a.items()]
    out += [rec(2, "a", 0, 10), rec(2, "a", 1, 12), rec(2, "b", 1, 20)]
    return out


def test_mean_ci_and_paired_difference_by_hand():
    rows = summarize(records(), config())
    assert [(r["k"], r["arbiter"]) for r in rows] == [(1, "a"), (1, "b"), (2, "a"), (2, "b")]
    a1, b1, a2, b2 = rows
    # a: 1,2,3,4 -> mean 2.5, s = sqrt(5/3), half-width t(3) s / 2
    s = math.sqrt(5 / 3)
    assert a1["runs"] == 4 and a1["mean"] == 2.5
    assert a1["std"] == pytest.approx(s, rel=1e-12)
    assert a1["ci95"] == pytest.approx(T975[3] * s / 2, rel=1e-5)
    assert a1["diff_mean"] == 0.0 and a1["diff_ci95"] == 0.0 and a1["diff_runs"] == 4
    # b: 5 runs (mean 24); paired by seed with a on seeds 0..3: diffs 2,3,1,4
    assert b1["runs"] == 5 and b1["mean"] == pytest.approx(24.0)
    assert b1["diff_runs"] == 4 and b1["diff_mean"] == 2.5
    assert b1["diff_ci95"] == pytest.approx(T975[3] * s / 2, rel=1e-5)
    # paired t statistic 2.5 / (s / 2) = 3.873 on 3 df: two-sided p = 0.0305 (t table)
    assert b1["p_value"] == pytest.approx(0.0305, abs=5e-4)
    # cell k=2: a has 2 runs (10, 12): s = sqrt(2), half-width t(1) s / sqrt(2) = t(1)
    assert a2["mean"] == 11.0 and a2["ci95"] == pytest.approx(T975[1], rel=1e-5)
    # b has one run: no CI; its one pair (seed 1) gives a difference of 8 without a CI
    assert b2["runs"] == 1 and math.isnan(b2["ci95"])
    assert b2["diff_runs"] == 1 and b2["diff_mean"] == 8.0 and math.isnan(b2["diff_ci95"])


def test_constant_values_have_zero_width():
    rows = summarize([rec(1, lab, s, 3.0) for lab in "ab" for s in range(4)],
                     config({"k": [1]}))
    assert all(r["ci95"] == 0.0 and r["diff_ci95"] == 0.0 and r["diff_mean"] == 0.0
               for r in rows)
    assert math.isnan(rows[1]["p_value"])


def test_tables_round_trip(tmp_path):
    rows = summarize(records(), config())
    csv_path, json_path = write_tables(rows, tmp_path / "out")
    loaded = json.loads(json_path.read_text())
    assert len(loaded) == 4 and loaded[3]["ci95"] is None          # nan -> null
    assert loaded[1]["diff_mean"] == rows[1]["diff_mean"]
    with csv_path.open() as fh:
        table = list(csv.DictReader(fh))
    assert list(table[0])[:3] == ["k", "arbiter", "runs"]
    assert float(table[0]["ci95"]) == rows[0]["ci95"]                # full precision
    assert table[3]["ci95"] == ""
    text = format_table(rows, "failures")
    assert "failures mean" in text and "+2.5 +- " in text


def test_plot_has_a_line_per_arbiter(tmp_path):
    rows = summarize(records(), config())
    out = plot_sweep(rows, x="k", out=tmp_path / "fig.png", ylabel="failures")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(out)
    assert image.shape[0] > 300 and image.shape[1] > 500
    assert np.std(image[..., :3]) > 0.01                             # not blank
    with pytest.raises(ParameterError, match="not a cell column"):
        plot_sweep(rows, x="n_f", out=tmp_path / "x.png")
