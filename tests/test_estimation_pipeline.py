"""The one estimate -> spec + report pipeline (``coop_sa.estimation.pipeline``): the fallback
rule for template rows without data against posteriors computed by hand, and the pipeline on
recorded episodes (copies dropped, report, spec read back) as ``replay --estimate`` runs it."""

from __future__ import annotations

import json
from collections import Counter

import numpy as np
import pytest

from coop_sa.cli import main
from coop_sa.estimation.counts import TransitionCounts
from coop_sa.estimation.estimate import estimate
from coop_sa.estimation.pipeline import EstimateOptions, Fallback, estimate_model, fill_rows
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.formalism.spec import load_spec
from coop_sa.recording.reader import read_logs
from coop_sa.recording.recorder import EpisodeRecorder
from games.model.env import ModelGame, ModelOperator
from planners.baselines import RandomArbiter

STATES = ("A", "B", "C", "D", "T")   # D: in the template, never seen in the logs


def template() -> SASystem:
    """Every non-terminal row of the template goes straight to T (recognisable when kept)."""
    to_t = np.zeros((5, 5))
    to_t[:4, 4] = 1.0
    alpha = OperatorModel("alpha", ("p", "q"), np.stack([to_t, to_t]), np.array([.5, .5]),
                          hidden=True)
    beta = OperatorModel("beta", ("default",), to_t[None].copy(), np.ones(1))
    return SASystem(env_states=STATES, initial_env=0, operators=[alpha, beta],
                    terminal=np.array([False, False, False, False, True]),
                    enter_reward=np.zeros(5), name="tpl")


def counts() -> TransitionCounts:
    """alpha/p leaves A and B, alpha/q leaves A and C, beta leaves A and B; nobody is in D."""
    moves = {("alpha", "p"): {("A", "B"): 3, ("B", "A"): 1, ("B", "T"): 1},
             ("alpha", "q"): {("A", "C"): 2, ("C", "B"): 1, ("C", "T"): 3},
             ("beta", "default"): {("A", "B"): 2, ("B", "T"): 2}}
    tc = TransitionCounts(states=["A", "B", "C", "T"],
                          counts={k: Counter(v) for k, v in moves.items()},
                          initial_states=Counter({"A": 5}), end_states=Counter({"T": 5}),
                          episodes=5, transitions=sum(sum(v.values()) for v in moves.values()))
    tc.initial_profiles = {"alpha": Counter({"p": 3, "q": 2}), "beta": Counter({"default": 5})}
    return tc


def test_fallback_pools_the_operator_then_everyone_then_keeps_the_template():
    est = estimate(counts(), prior=0.5)
    tpl = template()
    filled = fill_rows(est, tpl, Fallback(kept="template"))
    assert filled == {"alpha/p": ["C <- operator", "D <- template"],
                      "alpha/q": ["B <- operator", "D <- template"],
                      "beta/default": ["C <- all", "D <- template"]}
    alpha, beta = tpl.operator("alpha"), tpl.operator("beta")
    idx = {s: i for i, s in enumerate(STATES)}
    # alpha/p never left C: alpha/q's C -> B once, C -> T three times; the support of C is
    # {B, T} (what anyone did from C), Dirichlet(0.5): (1 + .5) / 5 and (3 + .5) / 5
    np.testing.assert_allclose(alpha.performance[0, idx["C"]], [0, .3, 0, 0, .7], atol=1e-15)
    # alpha/q never left B: alpha/p's B -> A once, B -> T once (not beta's B -> T twice)
    np.testing.assert_allclose(alpha.performance[1, idx["B"]], [.5, 0, 0, 0, .5], atol=1e-15)
    # beta never left C, nor did any profile of beta: everyone pooled (alpha/q's counts)
    np.testing.assert_allclose(beta.performance[0, idx["C"]], [0, .3, 0, 0, .7], atol=1e-15)
    # D: no data anywhere, the template's row stays
    for op in (alpha, beta):
        np.testing.assert_array_equal(op.performance[:, idx["D"]],
                                      np.tile([0, 0, 0, 0, 1.0], (len(op.profiles), 1)))
    # rows with data are left to to_system, which puts the estimate's own in
    system = est.to_system(template=tpl)
    own = est.chains[("alpha", "p")].mean[est.states.index("B")]
    np.testing.assert_allclose(system.operator("alpha").performance[0, idx["B"]],
                               [own[0], own[1], own[2], 0, own[3]])


def test_fallback_covers_only_the_states_it_is_given():
    est = estimate(counts(), prior=0.5)
    tpl = template()
    filled = fill_rows(est, tpl, Fallback(states=["A", "B", "D"], kept="miss"))
    assert filled == {"alpha/q": ["B <- operator", "D <- miss"], "alpha/p": ["D <- miss"],
                      "beta/default": ["D <- miss"]}
    # C was not covered: alpha/p's row C is still the template's
    np.testing.assert_array_equal(tpl.operator("alpha").performance[0, 2], [0, 0, 0, 0, 1])


def _record(directory, seeds) -> None:
    game = ModelGame()
    ops = {a: ModelOperator() for a in game.operator_agents}
    with EpisodeRecorder(directory, game="model", run="pipeline", per="run") as rec:
        for seed in seeds:
            rec.run_episode(game, RandomArbiter(), ops, seed=seed)


@pytest.fixture(scope="module")
def episodes(tmp_path_factory):
    d = tmp_path_factory.mktemp("pipeline")
    _record(d / "a", range(120))
    _record(d / "b", range(100, 130))    # seeds 100-119 again: the same 20 episodes
    return read_logs([d])


def test_the_pipeline_drops_copies_and_reports_them(episodes, tmp_path):
    assert len(episodes) == 150
    model = estimate_model(episodes, EstimateOptions(report_name="m.estimate.json"),
                           dropped={"other_game": 4})
    assert model.duplicates == 20 and len(model.episodes) == 130
    assert model.report["dropped"] == {"other_game": 4, "duplicates": 20, "incomplete": 0}
    once = estimate_model(model.episodes)
    assert once.duplicates == 0
    for key, chain in model.estimate.chains.items():
        np.testing.assert_array_equal(chain.counts, once.estimate.chains[key].counts)
    assert model.report["rewards"] == "from the logged step rewards"
    assert all(e["episodes"] == 130 for e in model.report["operators"].values())
    assert "are in m.estimate.json." in model.header
    model.write(tmp_path / "m.toml", tmp_path / "m.estimate.json")
    assert load_spec(tmp_path / "m.toml").meta["estimate"]["table"] == "m.estimate.json"
    assert json.loads((tmp_path / "m.estimate.json").read_text()) == model.report


def test_replay_estimate_is_the_pipeline(episodes, tmp_path, capsys):
    """The command writes what the pipeline makes with the same options, byte for byte."""
    logs = {ep.path for ep in episodes}
    out = tmp_path / "r.toml"
    assert main(["replay", *sorted(logs), "--estimate", str(out), "--prior", "1"]) == 0
    printed = capsys.readouterr().out
    assert "20 duplicates and 0 of other games dropped" in printed
    from coop_sa.recording.reader import drop_duplicates

    unique, dropped = drop_duplicates(episodes)
    model = estimate_model(unique, EstimateOptions(prior=1.0, name="r",
                                                   report_name="r.estimate.json"),
                           dropped={"duplicates": dropped, "other_game": 0})
    assert out.read_text() == model.spec_text()
    assert json.loads(out.with_suffix(".estimate.json").read_text()) == model.report
