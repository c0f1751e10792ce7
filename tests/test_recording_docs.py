"""docs/recording.md's first session runs as written."""

from __future__ import annotations

from tests.docs_shell import ROOT, code_blocks, run_shell

DOC = (ROOT / "docs" / "recording.md").read_text()


def test_first_session_runs_as_written(tmp_path):
    proc = run_shell(code_blocks(DOC, "sh")[0], tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "files 300, episodes 300 unique (300 complete, 0 duplicate(s) dropped)" in out
    assert "wrote estimated.toml and estimated.estimate.json" in out
    assert "[operators.human.performance.expert]" in out
    assert "verified 300 episode(s): 300 replay exactly, 0 differ" in out
    assert "BAD  cut.mcap: truncated" in out and "(exit status 2)" in out
    assert "cut.mcap: recovered" in out
    assert out.rstrip().splitlines()[-1].startswith("OK   cut.mcap: 1 episode(s) (1 complete)")
    assert (tmp_path / "estimated.estimate.json").exists()


def test_a_subscriber_of_your_own_runs_as_written(tmp_path):
    import os
    import subprocess
    import sys

    block = code_blocks(DOC, "python")[0]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "logs/subscribed/ep00000-s0-p" in proc.stdout
    assert len(list((tmp_path / "logs" / "subscribed").glob("*.mcap"))) == 1
