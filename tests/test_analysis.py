"""coop-sa analyze: the exact values of the MOMDP, merged-MDP, oracle and single-operator
policies, against the exact solver and against the simple example's values by hand."""

from __future__ import annotations

import json

import pytest

from coop_sa.cli import main
from games.simple.model import build
from planners.analysis import analyze, format_analysis
from planners.exact import evaluate_policy, solve_exact
from planners.value_iteration import value_iteration


def test_simple_example_values_by_hand():
    """k = 2: robot 0.7/0.65, novice 0.6/0.55, expert 0.8/0.75, -5 on f1, -20 on f2."""
    a = analyze(build(k=2))
    robot = -(0.3 * 5 + 0.35 * 20)                       # -8.5
    novice, expert = -(0.4 * 5 + 0.45 * 20), -(0.2 * 5 + 0.25 * 20)   # -11, -6
    assert a.alone["robot"] == pytest.approx(robot)
    assert a.alone["human"] == pytest.approx(0.5 * novice + 0.5 * expert)
    # the oracle lets the expert act and the novice never: 0.5 * -8.5 + 0.5 * -6
    assert a.oracle == pytest.approx(0.5 * robot + 0.5 * expert)
    assert a.momdp == pytest.approx(-8.3)                 # the paper's Figure 4 policy
    assert a.merged_mdp == pytest.approx(-8.5)            # merged human = robot: no gain
    assert a.oracle_gain == pytest.approx(-7.25 + 8.5)
    assert a.momdp_gain == pytest.approx(0.2)
    assert a.captured == pytest.approx(0.2 / 1.25)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_matches_the_exact_solver(k):
    system = build(k=k)
    model = system.to_momdp()
    a = analyze(system)
    assert a.momdp == pytest.approx(solve_exact(model).value, abs=1e-12)
    vi = value_iteration(system.merged().to_mdp())
    assert a.merged_mdp == pytest.approx(
        evaluate_policy(model, lambda x, b, t: vi.action(x, t)), abs=1e-12)
    oracle = 0.0
    for h in range(model.n_hidden):   # oracle: every hidden start played fully observed
        obs = model.with_initial_hidden(h).fully_observable()
        oracle += model.b0[h] * value_iteration(obs).V[obs.x0]
    assert a.oracle == pytest.approx(oracle, abs=1e-12)
    assert a.merged_mdp <= a.momdp + 1e-12 <= a.oracle + 2e-12
    assert a.oracle_gain == pytest.approx(a.oracle - a.merged_mdp)


def test_cli_table_and_json_agree_with_solve(capsys):
    assert main(["analyze", "simple", "--k", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert main(["solve", "simple", "--k", "3", "--json"]) == 0
    exact = json.loads(capsys.readouterr().out)
    assert main(["solve", "simple", "--k", "3", "--planner", "vi", "--mdp", "observed",
                 "--json"]) == 0
    oracle = json.loads(capsys.readouterr().out)
    assert main(["solve", "simple", "--k", "3", "--planner", "vi", "--json"]) == 0
    merged = json.loads(capsys.readouterr().out)
    assert out["momdp"] == pytest.approx(exact["value"])
    assert out["oracle"] == pytest.approx(oracle["value"])
    assert out["merged_mdp"] == pytest.approx(merged["value_in_momdp"])
    assert out["momdp_gain"] == pytest.approx(exact["value"] - merged["value_in_momdp"])
    assert main(["analyze", "simple"]) == 0
    text = capsys.readouterr().out
    assert text == format_analysis(analyze(build(k=2))) + "\n"
    assert "oracle - merged MDP" in text and "+1.2500" in text and "-8.3000" in text


def test_cli_bad_model_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("this is = = not toml")
    assert main(["analyze", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("coop-sa: error:")
