"""Run a docs page's examples as a user would, for the tests that check they run as
written."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def code_blocks(text: str, lang: str) -> list[str]:
    """The fenced ``lang`` blocks of a Markdown text, in order."""
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def run_shell(script: str, cwd: Path, *, repo_on_path: bool = True,
              timeout: int = 300) -> subprocess.CompletedProcess:
    """``bash -e`` on ``script`` in ``cwd``, with this environment's commands first on PATH
    (and the repository on PYTHONPATH, for the plugins the pages import)."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    if repo_on_path:
        env["PYTHONPATH"] = str(ROOT)
    return subprocess.run(["bash", "-e", "-c", script], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)
