"""The estimator recovers known chains from logs of the model game playing a known system.

Ground truth: the system below. Episodes are recorded to MCAP with the recorder, read back
and counted, so the whole path (game -> recorder -> reader -> estimator -> spec) is tested.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import stats

from coop_sa.cli import main
from coop_sa.errors import ParameterError
from coop_sa.estimation.counts import count_transitions
from coop_sa.estimation.estimate import estimate
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.formalism.spec import dumps_spec, load_spec
from coop_sa.recording.reader import read_logs
from coop_sa.recording.recorder import EpisodeRecorder
from games.model.env import ModelGame, ModelOperator
from planners.baselines import RandomArbiter

STATES = ("A", "B", "C", "T")


def _rows(rows: dict) -> np.ndarray:
    m = np.zeros((4, 4))
    for s, row in rows.items():
        for t, p in row.items():
            m[STATES.index(s), STATES.index(t)] = p
    return m


ALPHA_P = _rows({"A": {"A": .2, "B": .5, "C": .3}, "B": {"A": .1, "C": .6, "T": .3},
                 "C": {"B": .3, "T": .7}})
ALPHA_Q = _rows({"A": {"B": .8, "C": .2}, "B": {"B": .3, "T": .7},
                 "C": {"A": .4, "B": .2, "T": .4}})
BETA = _rows({"A": {"A": .5, "B": .5}, "B": {"C": .5, "T": .5},
              "C": {"A": .25, "C": .25, "T": .5}})
TRUTH = {("alpha", "p"): ALPHA_P, ("alpha", "q"): ALPHA_Q, ("beta", "default"): BETA}


def known_system() -> SASystem:
    alpha = OperatorModel(name="alpha", profiles=("p", "q"), hidden=True,
                          performance=np.stack([ALPHA_P, ALPHA_Q]), initial=np.array([.4, .6]))
    beta = OperatorModel(name="beta", profiles=("default",), performance=BETA[None],
                         initial=np.ones(1))
    return SASystem(env_states=STATES, initial_env=0, operators=[alpha, beta],
                    terminal=np.array([False, False, False, True]),
                    enter_reward=np.array([0.0, 0.0, 0.0, 1.0]), name="known")


def record(directory, n: int, per: str = "episode") -> None:
    game = ModelGame(known_system())
    ops = {a: ModelOperator() for a in game.operator_agents}
    with EpisodeRecorder(directory, game="model", run="known", per=per) as rec:
        for seed in range(n):
            rec.run_episode(game, RandomArbiter(), ops, seed=seed)


@pytest.fixture(scope="module")
def episodes(tmp_path_factory):
    d = tmp_path_factory.mktemp("known")
    record(d, 4000, per="run")   # one file: the same messages, less file overhead
    return read_logs([d])


def _truth_on(states) -> dict:
    pos = [STATES.index(s) for s in states]
    return {k: m[np.ix_(pos, pos)] for k, m in TRUTH.items()}


def test_estimates_converge(episodes):
    est = estimate(count_transitions(episodes), prior=0.5)
    assert set(est.chains) == set(TRUTH)
    assert est.terminal.tolist() == [s == "T" for s in est.states]
    truth = _truth_on(est.states)
    for key, ch in est.chains.items():
        for i, s in enumerate(est.states):
            if s == "T":
                continue
            n = ch.counts[i].sum()
            k = ch.support[i].sum()
            assert n > 400, (key, s, n)
            p = truth[key][i]
            # 5 binomial standard errors plus the prior's largest pull on a mean.
            tol = 5 * np.sqrt(p * (1 - p) / n) + k * 0.5 / (n + k * 0.5)
            assert np.all(np.abs(ch.mean[i] - p) <= tol), (key, s, ch.mean[i], p)
            assert abs(ch.mean[i].sum() - 1) < 1e-12
    # The hidden operator's initial belief: P(p) = 0.4, binomial 5-sigma.
    init = est.initial_profiles["alpha"]
    n = sum(init.values())
    assert abs(init["p"] / n - 0.4) < 5 * np.sqrt(0.24 / n)


def test_true_zeros_are_structural(episodes):
    """Transitions no operator can make get probability 0 under the observed support."""
    est = estimate(count_transitions(episodes))
    i, j = est.states.index("A"), est.states.index("T")
    for ch in est.chains.values():
        assert not ch.support[i, j] and ch.mean[i, j] == 0 and ch.upper[i, j] == 0


def _exact_entry_coverage(p: float, n: int, k_support: int, prior: float) -> float:
    """P(p in I) when the entry's count is Binomial(n, p): the interval of a count c is the
    Beta(c + a, n + K a - c - a) equal-tailed one with the boundary fix."""
    c = np.arange(n + 1)
    a, b = c + prior, n + k_support * prior - c - prior
    lo = np.where(c == 0, 0.0, stats.beta.ppf(0.025, a, b))
    hi = np.where(c == n, 1.0, stats.beta.ppf(0.975, a, b))
    return float(stats.binom.pmf(c, n, p)[(lo <= p) & (p <= hi)].sum())


def test_intervals_cover_at_about_nominal_rate(episodes):
    """50 disjoint groups of 60 episodes are 50 independent datasets. In each, Y_g is the
    fraction of true positive-probability entries inside their 95% intervals, and E_g the
    exact expected fraction given each row's number of transitions (binomial marginals).
    The mean of Y_g - E_g must be within 4 standard errors of 0, and the expected rate near
    the nominal 0.95."""
    observed, expected = [], []
    for g in range(50):
        est = estimate(count_transitions(episodes[g * 60:(g + 1) * 60]), prior=0.5)
        truth = _truth_on(est.states)
        hit = total = 0
        exp = 0.0
        for key, ch in est.chains.items():
            for i, _ in enumerate(est.states):
                n = int(ch.counts[i].sum())
                if est.terminal[i] or n == 0:
                    continue
                p = truth[key][i]
                live = p > 0
                total += live.sum()
                hit += ((ch.lower[i] <= p) & (p <= ch.upper[i]))[live].sum()
                k = int(ch.support[i].sum())
                exp += sum(_exact_entry_coverage(q, n, k, 0.5) for q in p[live])
        observed.append(hit / total)
        expected.append(exp / total)
    diff = np.array(observed) - np.array(expected)
    se = diff.std(ddof=1) / np.sqrt(len(diff))
    print(f"coverage {np.mean(observed):.4f}, exact expectation {np.mean(expected):.4f}, "
          f"SE of the difference {se:.4f}")
    assert abs(diff.mean()) <= 4 * se
    assert abs(np.mean(expected) - 0.95) < 0.02
    assert abs(np.mean(observed) - 0.95) < 0.03


def test_interval_exact_coverage_against_binomial():
    """For one binomial entry the exact coverage is computable: simulate rows of n=40 draws
    of a 3-way row and compare the simulated coverage of entry 0 with the exact value."""
    rng = np.random.default_rng(7)
    p = np.array([0.3, 0.5, 0.2])
    n, reps = 40, 4000
    from coop_sa.estimation.counts import _posterior
    covered = 0
    for _ in range(reps):
        c = rng.multinomial(n, p)
        m = np.zeros((3, 3))
        m[0] = c
        ch = _posterior("x", "y", m, np.ones((3, 3), bool), np.array([False, True, True]),
                        0.5, 0.95)
        covered += ch.lower[0, 0] <= p[0] <= ch.upper[0, 0]
    # exact: sum over k of Binom(k; n, p0) * [p0 in I(k)], with I from Beta(k+.5, n+1.5-k-.5)
    exact = 0.0
    for k in range(n + 1):
        lo = 0.0 if k == 0 else stats.beta.ppf(0.025, k + 0.5, n + 1.5 - k - 0.5)
        hi = 1.0 if k == n else stats.beta.ppf(0.975, k + 0.5, n + 1.5 - k - 0.5)
        if lo <= p[0] <= hi:
            exact += stats.binom.pmf(k, n, p[0])
    assert abs(exact - 0.95) < 0.02
    assert abs(covered / reps - exact) < 5 * np.sqrt(exact * (1 - exact) / reps)


def test_spec_round_trip_and_template(episodes, tmp_path):
    est = estimate(count_transitions(episodes[:500]))
    system = est.to_system(name="est")
    again = load_spec_text(dumps_spec(system), tmp_path)
    assert [op.name for op in again.operators] == ["alpha", "beta"]
    assert again.operator("alpha").hidden and not again.operator("beta").hidden
    np.testing.assert_allclose(again.operator("alpha").performance,
                               system.operator("alpha").performance, atol=1e-14)
    # With the true system as template: its rewards and states are kept.
    filled = est.to_system(template=known_system())
    assert filled.env_states == STATES
    np.testing.assert_array_equal(filled.enter_reward, [0, 0, 0, 1])
    assert filled.to_momdp().n_hidden == 2


def load_spec_text(text: str, tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text(text)
    return load_spec(path)


def test_bad_parameters():
    with pytest.raises(ParameterError, match="prior"):
        estimate(count_transitions([]), prior=0)
    with pytest.raises(ParameterError, match="no complete episode"):
        estimate(count_transitions([]))


def test_replay_estimate_command(tmp_path, capsys):
    record(tmp_path / "logs", 200)
    out = tmp_path / "est.toml"
    assert main(["replay", str(tmp_path / "logs"), "--estimate", str(out), "--summary"]) == 0
    printed = capsys.readouterr().out
    assert "episodes 200 unique (200 complete, 0 duplicate(s) dropped)" in printed
    system = load_spec(out)
    assert {op.name for op in system.operators} == {"alpha", "beta"}
    table = json.loads(out.with_suffix(".estimate.json").read_text())
    assert table["prior"] == 0.5 and table["level"] == 0.95
    total = sum(prof["transitions"] for op in table["operators"].values()
                for prof in op["profiles"].values())
    assert total == table["transitions"]
    row = table["operators"]["beta"]["profiles"]["default"]["rows"]["A"]
    assert sum(s["count"] for s in row["successors"].values()) == row["n"]
    assert all(s["lo"] <= s["p"] <= s["hi"] for s in row["successors"].values())
