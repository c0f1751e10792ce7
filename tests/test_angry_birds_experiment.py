"""A tiny end-to-end run of the Angry Birds Figures 7-8 pipeline (2 games per cell).

Checks the files it writes, that the estimated model's chains are exactly the Dirichlet
posterior means of the transitions counted independently from the recorded MCAP logs, and
that the table is consistent with the per-episode store (CRN pairing, the 50/50 mix).
"""

from __future__ import annotations

import json
from collections import Counter, defaultdict

import numpy as np
import pytest

from coop_sa.formalism.spec import load_spec
from coop_sa.play.agents import operator_of
from coop_sa.recording.reader import read_logs
from games.angry_birds.experiment import (
    IDENTITIES,
    PRIOR,
    evaluation_config,
    run_experiment,
    template_system,
)

GAMES = 2


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("ab")
    out, logs = root / "out", root / "logs"
    summary = run_experiment(out, games=GAMES, workers=1, record=logs, progress=False)
    return out, logs, summary


def test_files_written(run):
    out, logs, summary = run
    for name in ("figures.csv", "comparisons.csv", "results.json", "angry_birds_model.toml",
                 "angry_birds_estimate.json"):
        assert (out / name).stat().st_size > 0, name
    for name in ("figure7.png", "figure8.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    on_disk = json.loads((out / "results.json").read_text())
    assert on_disk["games"] == GAMES
    assert on_disk["level_set"] == "competition"
    assert summary["solo_games"] == {"known/known": GAMES, "unknown/random": GAMES,
                                     "unknown/greedy": GAMES}
    # the evaluation games were recorded too: 6 arbiters x 2 identities x GAMES episodes
    evaluation = read_logs([summary["logs"] + "/evaluation"])
    assert len(evaluation) == 6 * len(IDENTITIES) * GAMES


def test_estimated_chains_are_the_recorded_counts(run):
    out, logs, summary = run
    episodes = read_logs([logs / "reproduce-out" / "solo-known",
                          logs / "reproduce-out" / "solo-unknown"])
    assert len(episodes) == 3 * GAMES
    counts: dict[tuple[str, str], Counter] = defaultdict(Counter)
    for ep in episodes:
        for step in ep.steps:
            if step["agent"] == "arbiter_0":
                continue
            op = operator_of(step["agent"])
            prof = ep.header["profiles"][op]
            counts[(op, prof)][(step["state_before"], step["state_after"])] += 1
    assert set(counts) == {("known", "known"), ("unknown", "random"), ("unknown", "greedy")}
    # the solo players really played alone
    assert all(ep.header["meta"]["arbiter_label"] in ("known", "unknown") for ep in episodes)
    successors: dict[str, set] = defaultdict(set)   # the pooled "observed" support
    for c in counts.values():
        for a, b in c:
            successors[a].add(b)
    system = load_spec(out / "angry_birds_model.toml")
    states = list(system.env_states)
    checked = 0
    for op in system.operators:
        for j, prof in enumerate(op.profiles):
            c = counts[(op.name, prof)]
            for s in {a for a, _ in c}:
                n = sum(v for (a, _), v in c.items() if a == s)
                k = len(successors[s])
                for b in successors[s]:
                    want = (c[(s, b)] + PRIOR) / (n + k * PRIOR)
                    got = op.performance[j, states.index(s), states.index(b)]
                    assert got == pytest.approx(want, abs=1e-12), (op.name, prof, s, b)
                    checked += 1
                row = op.performance[j, states.index(s)]
                assert row.sum() == pytest.approx(1.0)
    assert checked > 0
    # structure: the template's states, terminal flags and transition reward are kept
    tpl = template_system()
    assert tuple(states) == tpl.env_states
    np.testing.assert_array_equal(system.terminal, tpl.terminal)
    np.testing.assert_allclose(system.transition_reward, tpl.transition_reward)
    assert system.operator("unknown").hidden
    np.testing.assert_allclose(system.operator("unknown").initial, [0.5, 0.5])


def test_table_matches_store(run):
    out, logs, summary = run
    store = next(out.glob("evaluation-*.jsonl"))
    recs = [json.loads(line) for line in store.read_text().splitlines() if line.strip()]
    recs = [r for r in recs if "arbiter" in r and "seed" in r]
    by = defaultdict(dict)
    for r in recs:
        by[(r["arbiter"], r["cell"]["unknown_identity"])][r["seed"]] = r["metric"]
    # common random numbers: the known player alone plays the same games whoever the unknown is
    assert by[("known", "random")] == by[("known", "greedy")]
    rows = {(r["unknown"], r["arbiter"]): r for r in summary["rows"]}
    for arb in summary["arbiters"]:
        for ident in IDENTITIES:
            vals = list(by[(arb, ident)].values())
            assert len(vals) == GAMES
            assert rows[(ident, arb)]["mean"] == pytest.approx(np.mean(vals))
        mix = np.mean([rows[(i, arb)]["mean"] for i in IDENTITIES])
        assert rows[("mixed", arb)]["mean"] == pytest.approx(mix)
    comps = {(c["unknown"], c["a"], c["b"]): c for c in summary["comparisons"]}
    c = comps[("random", "momdp", "mdp")]
    diff = np.mean([by[("momdp", "random")][s] - by[("mdp", "random")][s]
                    for s in by[("mdp", "random")]])
    assert c["diff"] == pytest.approx(diff)


def test_predictions_are_the_analysis_of_the_estimated_model(run):
    """The table printed beside the measured one is `coop-sa analyze` of the written spec."""
    from planners.analysis import analyze, format_analysis

    out, _, summary = run
    system = load_spec(out / "angry_birds_model.toml")
    a = analyze(system)
    assert summary["analysis"] == format_analysis(a)
    pred = summary["predicted"]
    assert pred["momdp"] == pytest.approx(a.momdp) and pred["oracle"] == pytest.approx(a.oracle)
    assert pred["merged_mdp"] <= pred["momdp"] + 1e-9 <= pred["oracle"] + 2e-9


def test_evaluation_config_points_at_the_model(tmp_path):
    raw = evaluation_config(tmp_path / "m.toml", 7)
    assert raw["run"]["episodes"] == 7
    specs = [a["spec"] for a in raw["arbiters"].values() if isinstance(a, dict) and "spec" in a]
    assert len(specs) == 4 and all(s == str(tmp_path / "m.toml") for s in specs)


def test_game_tells_the_oracle_the_identity(run):
    from coop_sa.play.episode import run_episode
    from games.angry_birds.env import env as make_env
    from operators.angry_birds import GreedyPlayer, KnownPlayer
    from planners.model_arbiters import oracle_arbiter

    out, _, _ = run
    game = make_env(unknown_identity="greedy")
    assert game.unwrapped.current_profiles() == {"unknown": "greedy"}
    game.reset(seed=0, options={"unknown_identity": "random"})
    assert game.unwrapped.current_profiles() == {"unknown": "random"}
    arb = oracle_arbiter(spec=str(out / "angry_birds_model.toml"))
    ops = {"known_0": KnownPlayer(), "unknown_0": GreedyPlayer(simulate=0)}
    result = run_episode(game, arb, ops, seed=1, options={"unknown_identity": "greedy"})
    assert arb.updater.true_hidden() == arb.model.hidden_labels.index("unknown=greedy")
    assert result.n_rounds >= 1
    with pytest.raises(Exception, match="does not tell"):
        run_episode(make_env(), oracle_arbiter(spec=str(out / "angry_birds_model.toml")), ops,
                    seed=1)
