"""docs/people.md's watching session runs as written."""

from __future__ import annotations

from PIL import Image

from tests.docs_shell import ROOT, code_blocks, run_shell

DOC = (ROOT / "docs" / "people.md").read_text()


def test_watching_session_runs_as_written(tmp_path):
    proc = run_shell(code_blocks(DOC, "sh")[0], tmp_path)
    assert proc.returncode == 0, proc.stderr
    with Image.open(tmp_path / "uav.gif") as im:
        assert im.n_frames > 20
    assert "wrote uav.gif: episode 0 (uav, seed 0)" in proc.stdout
