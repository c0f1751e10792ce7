"""``coop-sa reproduce uav``: runs the shipped Figure 6 config and writes its table/figure."""

from __future__ import annotations

import csv
import json

import pytest

from coop_sa.cli import main
from coop_sa.cli.reproduce_uav import parse_range
from coop_sa.errors import ParameterError


def test_parse_range():
    assert parse_range("1-13") == list(range(1, 14))
    assert parse_range("2,5,9") == [2, 5, 9]
    assert parse_range("1-3,8,2") == [1, 2, 3, 8]
    for bad in ("0-3", "3-1", "a", ""):
        with pytest.raises(ParameterError):
            parse_range(bad)


def test_reproduce_uav_writes_table_and_figure(tmp_path, capsys):
    out = tmp_path / "fig6"
    args = ["reproduce", "uav", "--nf", "2", "--runs", "12", "--workers", "1", "--out",
            str(out), "--no-progress", "--record", str(tmp_path / "logs")]
    assert main(args) == 0
    from coop_sa.recording.reader import read_logs

    assert len(read_logs([tmp_path / "logs"])) == 5 * 12   # every episode recorded
    printed = capsys.readouterr().out
    assert "mean_petrol" not in printed and "momdp" in printed and "oracle" in printed
    rows = json.loads((out / "figure6.json").read_text())
    assert {r["arbiter"] for r in rows} == {"mdp", "momdp", "momdp-paper", "momdp-exact",
                                            "oracle"}
    for r in rows:
        assert {"n_f", "arbiter", "runs", "mean_petrol", "ci95", "diff_vs_mdp",
                "diff_ci95"} <= set(r)
        assert r["n_f"] == 2 and r["runs"] == 12 and r["mean_petrol"] > 0
    mdp = next(r for r in rows if r["arbiter"] == "mdp")
    assert mdp["diff_vs_mdp"] == 0
    with (out / "figure6.csv").open() as fh:
        assert len(list(csv.DictReader(fh))) == 5
    assert (out / "figure6.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # a second run finds every episode in the store and prints the same table
    assert main(args) == 0
    assert capsys.readouterr().out.splitlines()[:5] == printed.splitlines()[:5]


def test_reproduce_bad_options_are_one_line_errors(tmp_path, capsys):
    assert main(["reproduce", "uav", "--nf", "0-2", "--out", str(tmp_path)]) == 2
    assert main(["reproduce", "uav", "--runs", "1", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(e.startswith("coop-sa: error: ") for e in err)
