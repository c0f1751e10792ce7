"""Model specs: round trip, hand-checked edits, and one test per class of spec error."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib

import numpy as np
import pytest

from coop_sa.cli import main
from coop_sa.errors import SpecError
from coop_sa.formalism.spec import dumps_spec, load_spec, parse_spec
from games.simple.model import build
from planners.exact import solve_exact
from tests.helpers import random_system


def spec_text(k: int = 2) -> str:
    return dumps_spec(build(k=k))


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_round_trip_gives_the_same_model(k):
    system = build(k=k)
    again = parse_spec(tomllib.loads(dumps_spec(system)))
    a, b = system.to_momdp(), again.to_momdp()
    np.testing.assert_allclose(a.dense_transition(), b.dense_transition(), atol=1e-15)
    np.testing.assert_allclose(a.expected_reward(), b.expected_reward(), atol=1e-15)
    assert solve_exact(a).value == pytest.approx(solve_exact(b).value, abs=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_round_trip_with_profile_dynamics(seed):
    system = random_system(np.random.default_rng(seed))
    again = parse_spec(tomllib.loads(dumps_spec(system)))
    np.testing.assert_allclose(system.to_momdp().dense_transition(),
                               again.to_momdp().dense_transition(), atol=1e-14)
    np.testing.assert_allclose(system.to_momdp().expected_reward(),
                               again.to_momdp().expected_reward(), atol=1e-14)
    assert again.horizon == system.horizon and again.discount == system.discount


def test_cli_spec_file_equals_builtin(tmp_path, capsys):
    path = tmp_path / "m.toml"
    assert main(["spec", "simple", "--k", "3"]) == 0
    path.write_text(capsys.readouterr().out)
    import json

    assert main(["solve", str(path), "--planner", "exact", "--json"]) == 0
    from_file = json.loads(capsys.readouterr().out)
    assert main(["solve", "simple", "--k", "3", "--planner", "exact", "--json"]) == 0
    builtin = json.loads(capsys.readouterr().out)
    assert from_file["first_action"] == builtin["first_action"]
    assert from_file["value"] == pytest.approx(builtin["value"], abs=1e-12)
    for a in builtin["q"]:
        assert from_file["q"][a] == pytest.approx(builtin["q"][a], abs=1e-12)


def test_editing_a_probability_changes_the_answer_as_by_hand(tmp_path, capsys):
    """k=2 with the robot's first-task success raised to 0.9: robot first costs
    -5*0.1 + -20*0.35 = -7.5 (the belief stays at 0.5, human and robot tie on task 2 at 0.65),
    human first still -8.3, so the robot goes first with value -7.5."""
    text = spec_text(2)
    robot_row = "t1 = { s1 = 0.7, f1 = 0.3 }"
    assert text.count(robot_row) == 1
    path = tmp_path / "m.toml"
    path.write_text(text.replace(robot_row, "t1 = { s1 = 0.9, f1 = 0.1 }"))
    import json

    assert main(["solve", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["first_action"] == "robot"
    assert out["q"]["robot"] == pytest.approx(-7.5)
    assert out["q"]["human"] == pytest.approx(-8.3)


# one test per class of error: each names where it is --------------------------------------
ERRORS = {
    "unknown state in a row": (
        ("t1 = { s1 = 0.6, f1 = 0.4 }", "t1 = { s1 = 0.6, x9 = 0.4 }"),
        r"operator 'human', profile 'novice', row 't1'.*unknown state 'x9'"),
    "row not summing to 1": (
        ("t1 = { s1 = 0.6, f1 = 0.4 }", "t1 = { s1 = 0.6, f1 = 0.3 }"),
        r"operator 'human', profile 'novice', row 't1': probabilities sum to 0\.(9|8999)"),
    "negative probability": (
        ("t1 = { s1 = 0.6, f1 = 0.4 }", "t1 = { s1 = 1.4, f1 = -0.4 }"),
        r"operator 'human', profile 'novice', row 't1' -> 'f1': negative probability"),
    "missing profile": (
        ("[operators.human.performance.expert]", "[operators.human.performance.unused]"),
        r"operator 'human': performance given for unknown profile 'unused'"),
    "belief not summing to 1": (
        ("initial = { novice = 0.5, expert = 0.5 }", "initial = { novice = 0.5, expert = 0.6 }"),
        r"operator 'human': initial belief sums to 1\.1"),
    "unknown key": (("discount = 1.0", "discount = 1.0\ndiscont = 0.9"),
                    r"\[system\]: unknown key\(s\) \['discont'\]"),
    "unknown initial state": (('initial = "t1"', 'initial = "t0"'),
                              r"initial state 't0' is not a state"),
    "unknown terminal state": (('terminal = ["s2", "f2"]', 'terminal = ["s2", "f9"]'),
                               r"terminal state 'f9' is not a state"),
    "missing row": (("s1 = { s2 = 0.75, f2 = 0.25 }\n", ""),
                    r"operator 'human', profile 'expert': missing row for non-terminal state "
                    r"'s1'"),
    "row for unknown state": (("t1 = { s1 = 0.8, f1 = 0.2 }", "t9 = { s1 = 0.8, f1 = 0.2 }"),
                              r"profile 'expert': row for unknown state 't9'"),
    "not a number": (("t1 = { s1 = 0.6, f1 = 0.4 }", 't1 = { s1 = "0.6", f1 = 0.4 }'),
                     r"row 't1' -> 's1': expected a number"),
    "bad discount": (("discount = 1.0", "discount = 1.5"), r"discount 1\.5 is not in \[0, 1\]"),
    "not TOML": (("[system]", "[system"), r"not valid TOML"),
}


@pytest.mark.parametrize("case", sorted(ERRORS))
def test_spec_error_names_where(case, tmp_path):
    (old, new), pattern = ERRORS[case]
    text = spec_text(2)
    assert old in text, f"fixture for {case!r} is stale"
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(SpecError, match=pattern):
        load_spec(path)


@pytest.mark.parametrize("case", sorted(ERRORS))
def test_cli_bad_spec_prints_one_line_and_fails(case, tmp_path):
    (old, new), _ = ERRORS[case]
    path = tmp_path / "bad.toml"
    path.write_text(spec_text(2).replace(old, new, 1))
    proc = subprocess.run([sys.executable, "-m", "coop_sa.cli", "solve", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("coop-sa: error: ")
    assert "Traceback" not in proc.stderr


def test_cli_unknown_model_and_bad_param(capsys):
    assert main(["solve", "no-such-model.toml"]) == 2
    assert "no model" in capsys.readouterr().err
    assert main(["solve", "simple", "--param", "robot=2"]) == 2
    assert re.search(r"robot must be a probability", capsys.readouterr().err)
    assert main(["solve", "simple", "--param", "colour=1"]) == 2
    assert "unknown parameter" in capsys.readouterr().err
