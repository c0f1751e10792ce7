"""docs/tournament.md's examples run as written (with fewer episodes, to keep the test short)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

from tests.docs_shell import ROOT, code_blocks, run_shell

DOC = (ROOT / "docs" / "tournament.md").read_text()


def block(lang: str) -> str:
    return code_blocks(DOC, lang)[0]


def test_first_tournament_and_python_api_examples(tmp_path):
    script = block("sh").replace("episodes = 2000", "episodes = 150")
    assert script != block("sh")
    proc = run_shell(script, tmp_path, repo_on_path=False)
    assert proc.returncode == 0, proc.stderr
    assert "diff vs baseline" in proc.stdout
    out = tmp_path / "demo" / "results" / "tournament" / "simple-k"
    rows = json.loads((out / "summary.json").read_text())
    assert len(rows) == 9 and {r["runs"] for r in rows} == {150}
    # k = 2: both fixed arbiters have expected return -8.5 (see the doc); a return lies in
    # [-25, 0], so its sd is at most 12.5
    for r in rows[:2]:
        assert abs(r["mean"] + 8.5) < 4 * 12.5 / math.sqrt(150), r
    assert (out / "return_vs_spec.png").exists()

    demo = tmp_path / "demo"
    (demo / "api.py").write_text(block("python"))
    proc = subprocess.run([sys.executable, "api.py"], cwd=demo, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert json.loads((out / "api" / "summary.json").read_text()) == rows
    assert "'arbiter': 'robot'" in proc.stdout
