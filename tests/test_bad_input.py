"""Every bad input of issue 12, as a hostile user would try it: exit status 2, one line on
stderr, no traceback; the resource bombs also stay under 1 GB of memory (measured in a child
process) and are refused before they cost anything."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from coop_sa.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLUGIN = '''
from coop_sa.play.agents import Arbiter, OperatorPolicy


class FloatArbiter(Arbiter):
    def act(self, observation, mask=None):
        return 0.7


class ExitArbiter(Arbiter):
    def act(self, observation, mask=None):
        raise SystemExit(0)


class BadInit(Arbiter):
    def __init__(self):
        raise RuntimeError("no licence")

    def act(self, observation, mask=None):
        return 0


class NoneOp(OperatorPolicy):
    def act(self, observation):
        return None


class StrOp(OperatorPolicy):
    def act(self, observation):
        return "north"


class RaiseOp(OperatorPolicy):
    def act(self, observation):
        raise ValueError("lost the stick")
'''
SPEC_HEAD = '[system]\nstates = ["a", "b"]\nterminal = ["b"]\n'
OPERATOR = ('[operators.h]\nhidden = {hidden}\nprofiles = ["x", "y"]\ninitial = {initial}\n'
            '[operators.h.performance.x]\na = {{ b = {p} }}\n'
            '[operators.h.performance.y]\na = {{ b = 1.0 }}\n')


def spec(extra: str = "", hidden: str = "true", initial: str = "{ x = 0.5, y = 0.5 }",
         p: str = "1.0") -> str:
    return SPEC_HEAD + extra + OPERATOR.format(hidden=hidden, initial=initial, p=p)


@pytest.fixture
def files(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    (tmp_path / "hostile.py").write_text(PLUGIN)
    (tmp_path / "broken_import.py").write_text('raise RuntimeError("import-time failure")\n')
    (tmp_path / "latin1.toml").write_bytes(b"[system]\nname = 'caf\xe9'\n")
    (tmp_path / "latin1.xml").write_bytes(b'<?xml version="1.0"?><Level>\xe9</Level>')
    (tmp_path / "big_horizon.toml").write_text(spec("horizon = 3000000000\n"))
    (tmp_path / "bool_horizon.toml").write_text(spec("horizon = true\n"))
    (tmp_path / "str_initial.toml").write_text(spec(initial='"x"'))
    (tmp_path / "str_prob.toml").write_text(spec(p='"1.0"'))
    (tmp_path / "cfg.toml").write_bytes(b'name = "t"\ngame = "model"\n\xff\xfe\n')
    good = ('name = "t"\ngame = "model"\n[operators]\nhuman_0 = "model-operator"\n'
            'robot_0 = "model-operator"\n[arbiters]\nrandom = "random"\n[run]\nepisodes = 2\n')
    (tmp_path / "good.toml").write_text(good)
    (tmp_path / "tailed").mkdir()
    assert main(["tournament", "good.toml", "--out", "tailed", "--workers", "1",
                 "--no-progress", "--no-record"]) == 0
    with open(tmp_path / "tailed" / "episodes.jsonl", "ab") as fh:
        fh.write(b"\x00\xff\xfe binary tail\n")
    (tmp_path / "ro" / "episodes.jsonl").mkdir(parents=True)   # unwritable (even by root)
    return tmp_path


MODEL_OPS = ["--op", "human_0=model-operator", "--op", "robot_0=model-operator"]
PLAY = ["play", "model", "--games", "1", "--no-record", "--no-progress"]
CASES = {
    "spec not UTF-8": (["solve", "latin1.toml"], "not UTF-8 text"),
    "level not UTF-8": (["play", "angry-birds", "--level", "latin1.xml", "--known", "known",
                         "--unknown", "random", "--games", "1", "--no-record"],
                        "the level is not UTF-8 text"),
    "config not UTF-8": (["tournament", "cfg.toml", "--out", "o"], "not UTF-8 text"),
    "store with a binary tail": (["tournament", "good.toml", "--out", "tailed", "--workers",
                                  "1", "--no-record"], "not UTF-8 text"),
    "horizon 3e9": (["solve", "big_horizon.toml"], "horizon must be in [1, 1000000]"),
    "horizon true": (["solve", "bool_horizon.toml"], "horizon must be an integer, got True"),
    "string probability": (["solve", "str_prob.toml"], "expected a number, got '1.0'"),
    "string initial of a hidden operator": (["solve", "str_initial.toml"],
                                            "'initial' must be a distribution"),
    "negative --seed": ([*PLAY, *MODEL_OPS, "--seed", "-1"], "a seed is an integer"),
    "negative generator_seed": (["play", "angry-birds", "--known", "known", "--unknown",
                                 "random", "--games", "1", "--no-record", "--game-arg",
                                 "generator_seed=-1"], "generator_seed must be in"),
    "--unknown ,": (["play", "angry-birds", "--known", "known", "--unknown", ",",
                     "--no-record"], "no operator name given for unknown_0"),
    "plugin import raises": ([*PLAY, *MODEL_OPS, "--arbiter", "broken_import:X"],
                             "raised RuntimeError: import-time failure"),
    "plugin __init__ raises": ([*PLAY, *MODEL_OPS, "--arbiter", "hostile:BadInit"],
                               "__init__ raised RuntimeError: no licence"),
    "operator act raises": ([*PLAY, "--op", "human_0=hostile:RaiseOp", "--op",
                             "robot_0=hostile:RaiseOp", "--arbiter", "always-known"],
                            "(hostile:RaiseOp): act raised ValueError: lost the stick"),
    "act returns None": ([*PLAY, "--op", "human_0=hostile:NoneOp", "--op",
                          "robot_0=hostile:NoneOp", "--arbiter", "always-known"],
                         "(hostile:NoneOp): act returned None"),
    "act returns a string": ([*PLAY, "--op", "human_0=hostile:StrOp", "--op",
                              "robot_0=hostile:StrOp", "--arbiter", "always-known"],
                             "act returned 'north'"),
    "arbiter action 0.7": ([*PLAY, *MODEL_OPS, "--arbiter", "hostile:FloatArbiter"],
                           "act returned 0.7, not an operator index"),
    "plugin raises SystemExit(0)": ([*PLAY, *MODEL_OPS, "--arbiter", "hostile:ExitArbiter"],
                                    "act raised SystemExit"),
    "unwritable --out": (["tournament", "good.toml", "--out", "/proc/coop-sa-out",
                          "--no-record"], "/proc/coop-sa-out"),
    "unwritable episodes.jsonl": (["tournament", "good.toml", "--out", "ro", "--no-record"],
                                  "cannot open the store for writing: Is a directory"),
    "argparse error": (["solve", "simple", "--k", "two"], "(see: coop-sa solve --help)"),
    "unknown command": (["bogus"], "invalid choice"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input_is_one_line_and_status_2(files, case, capsys):
    argv, expected = CASES[case]
    try:
        status = main(argv)
    except SystemExit as exc:   # argparse exits by itself
        status = exc.code
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert status == 2, (status, captured.err)
    assert len(lines) == 1 and "Traceback" not in captured.err, captured.err
    assert expected in lines[0], lines[0]


def run_measured(argv: list[str], cwd: Path) -> tuple[int, str, float]:
    """Run the CLI in a child that reports the peak memory of its own child (MB)."""
    code = ("import resource, subprocess, sys; r = subprocess.run(sys.argv[1:], "
            "capture_output=True, text=True); sys.stderr.write(r.stderr); "
            "print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    done = subprocess.run([sys.executable, "-c", code, sys.executable, "-m", "coop_sa.cli",
                           *argv], cwd=cwd, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    status, kib = done.stdout.split()
    return int(status), done.stderr, int(kib) / 1024


def test_resource_bombs_are_refused_within_1_gb(tmp_path):
    n = 100_000
    (tmp_path / "deep.xml").write_text('<?xml version="1.0"?>\n<Level>' + "<a>" * n
                                       + "</a>" * n + "</Level>\n")           # 700 KB
    (tmp_path / "flat.xml").write_text("<Level>" + "<Pig/>" * n + "</Level>\n")
    row = "." * 3000 + "\n"
    (tmp_path / "huge_map.txt").write_text("S" + row[1:] + row * 4000)     # 12 MB
    (tmp_path / "wide_map.txt").write_text("S" + "." * 999 + "\n" + ("." * 1000 + "\n") * 999)
    ab = ["play", "angry-birds", "--known", "known", "--unknown", "random", "--games", "1",
          "--no-record", "--no-progress"]
    uav = ["play", "uav", "--op", "human_0=uav-human", "--op", "auto_0=uav-auto", "--games",
           "1", "--no-record", "--no-progress"]
    bombs = [([*ab, "--level", "deep.xml"], "nested 33 deep"),
             ([*ab, "--level", "flat.xml"], "more than 20000 elements"),
             ([*uav, "--game-arg", "map=huge_map.txt"], "more than the 1048576"),
             ([*uav, "--game-arg", "map=wide_map.txt"], "a map may have at most 40000"),
             (["solve", "simple", "--k", "100000"], "k must be in [1, 999]")]
    for argv, expected in bombs:
        status, err, mb = run_measured(argv, tmp_path)
        lines = err.strip().splitlines()
        assert status == 2 and len(lines) == 1 and expected in lines[0], (argv, err)
        assert mb < 1024, (argv, mb)
    # a pool of 100,000 procedural levels is made lazily: one game costs one level
    status, err, mb = run_measured([*ab, "--game-arg", "generated_levels=100000"], tmp_path)
    assert status == 0, err
    assert mb < 1024, mb


def test_limits_are_documented():
    from coop_sa import limits

    readme = (ROOT / "README.md").read_text()
    for name in dir(limits):
        if name.startswith("MAX_"):
            assert name in readme, f"{name} is not documented in README.md"
