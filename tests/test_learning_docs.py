"""docs/learning.md's end-to-end loop runs as written: the pilot plugin and the tournament
file from the page, then its commands, with fewer episodes (400 recorded, 5 bootstrap
refits, 60 tournament episodes per arbiter) to fit the test budget."""

from __future__ import annotations

import json

import pytest

from tests.docs_shell import ROOT, code_blocks, run_shell

DOC = (ROOT / "docs" / "learning.md").read_text()
LOOP = DOC.split("## The loop, end to end", 1)[1].split("\n## ", 1)[0]


@pytest.mark.slow
def test_the_loop_runs_as_written(tmp_path):
    plugin = code_blocks(LOOP, "python")[0]
    config = code_blocks(LOOP, "toml")[0]
    script = code_blocks(LOOP, "sh")[0]
    (tmp_path / "sloppy_pilot.py").write_text(plugin)
    (tmp_path / "loop.toml").write_text(config.replace("episodes = 1000", "episodes = 60"))
    script = script.replace("--games 1000", "--games 400").replace("--bootstrap 50",
                                                                    "--bootstrap 5")
    proc = run_shell(script.replace("export PYTHONPATH=$PWD", f"export PYTHONPATH=$PWD:{ROOT}"),
                     tmp_path, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "human (EM): initial careful" in proc.stdout
    rows = {r["arbiter"]: r for r in json.loads((tmp_path / "loop-out" / "summary.json")
                                                .read_text())}
    assert set(rows) == {"momdp-estimated", "mdp-estimated", "momdp-true"}
    assert all(r["runs"] == 60 for r in rows.values())
    assert all(r["diff_runs"] == 60 for r in rows.values())      # paired by seed
    # what the arbiters were built on: the EM estimate (hidden careful/sloppy) and the truth
    report = json.loads((tmp_path / "pilot.estimate.json").read_text())["operators"]["human"]
    assert report["latent"] and report["labels"] == ["careful", "sloppy"]
    assert report["dynamics"]["fit"]["converged"] and report["episodes"] == 400
    from coop_sa.formalism.spec import load_spec

    est, true = load_spec(tmp_path / "pilot.toml"), load_spec(tmp_path / "pilot-true.toml")
    assert est.operator("human").hidden and true.operator("human").hidden
    assert set(est.env_states) <= set(true.env_states)          # the same state labels
