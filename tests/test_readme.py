"""The README's examples run as written."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


@pytest.mark.parametrize("code", blocks("python"))
def test_python_examples_run(code, capsys):
    exec(compile(code, "README.md", "exec"), {})
    assert capsys.readouterr().out.strip()


def test_quick_start_commands_run(tmp_path):
    quick = README.split("## Quick start", 1)[1].split("```bash", 1)[1].split("```", 1)[0]
    commands = [line.split("#", 1)[0].strip() for line in quick.splitlines()]
    commands = [c for c in commands if c.startswith("coop-sa")]
    assert len(commands) >= 3
    exe = [sys.executable, "-m", "coop_sa.cli"]
    for cmd in commands:
        parts = shlex.split(cmd.split(">", 1)[0])
        proc = subprocess.run(exe + parts[1:], capture_output=True, text=True, cwd=tmp_path)
        assert proc.returncode == 0, (cmd, proc.stderr)
        if ">" in cmd:
            (tmp_path / cmd.split(">", 1)[1].strip()).write_text(proc.stdout)
        assert proc.stdout.strip()


def test_command_line_examples_print_what_the_readme_shows(tmp_path):
    """Each ```bash example of the Command line section runs, and the indented lines the
    README shows after it ("prints, among the others,") are in its output, as written."""
    section = README.split("## Command line", 1)[1].split("\n## ", 1)[0]
    examples = re.findall(r"```bash\n([^`]*?)```\n\nprints, among the others,\n\n"
                          r"((?:    [^\n]*\n)+)", section)
    assert examples
    exe = [sys.executable, "-m", "coop_sa.cli"]
    for command, shown in examples:
        proc = subprocess.run(exe + shlex.split(command)[1:], capture_output=True, text=True,
                              cwd=tmp_path)
        assert proc.returncode == 0, (command, proc.stderr)
        lines = proc.stdout.splitlines()
        for line in shown.splitlines():
            if line.strip() != "...":
                assert line[4:] in lines, (command, line)
