"""Profile chains from logs: labelled counts and latent EM, tested against the chain that
generated the data (the model game playing a known system, seeded), plus the forward-backward
pass against brute-force enumeration of every hidden path."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

from coop_sa.cli import main
from coop_sa.estimation.counts import count_transitions, pooled_rate
from coop_sa.estimation.estimate import estimate
from coop_sa.estimation.latent import LatentParams, e_step, latent_data
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.formalism.spec import load_spec
from coop_sa.recording.reader import read_logs
from coop_sa.recording.recorder import EpisodeRecorder
from games.model.env import ModelGame, ModelOperator
from planners.baselines import RandomArbiter

STATES = ("t1", "t2", "t3", "T")
CAREFUL, SLOPPY, ROBOT = 0.9, 0.4, 0.6     # success: move on; failure: try the task again
HAZARD, RECOVERY = 0.2, 0.3                 # careful -> sloppy per pilot step; back when dormant
SUCCESS = [("t1", "t2"), ("t2", "t3"), ("t3", "T")]


def _tasks(p: float) -> np.ndarray:
    m = np.zeros((4, 4))
    for i in range(3):
        m[i, i], m[i, i + 1] = 1 - p, p
    return m


def true_system() -> SASystem:
    pilot = OperatorModel(
        name="pilot", profiles=("careful", "sloppy"), hidden=True,
        performance=np.stack([_tasks(CAREFUL), _tasks(SLOPPY)]), initial=np.array([1.0, 0.0]),
        active_profile=np.broadcast_to([[1 - HAZARD, HAZARD], [0.0, 1.0]], (4, 2, 2)),
        dormant=np.array([[1.0, 0.0], [RECOVERY, 1 - RECOVERY]]))
    robot = OperatorModel(name="robot", profiles=("default",), performance=_tasks(ROBOT)[None],
                          initial=np.ones(1))
    return SASystem(env_states=STATES, initial_env=0, operators=[pilot, robot],
                    terminal=np.array([False, False, False, True]),
                    action_reward=np.array([[-1.0, -2.0]] * 3 + [[0.0, 0.0]]), name="pilot")


def record(directory, n: int, game: str = "model") -> None:
    env = ModelGame(true_system())
    ops = {a: ModelOperator() for a in env.operator_agents}
    with EpisodeRecorder(directory, game=game, run="pilot", per="run") as rec:
        for seed in range(n):
            rec.run_episode(env, RandomArbiter(), ops, seed=seed)


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    d = tmp_path_factory.mktemp("pilot")
    record(d, 1500)
    return d


@pytest.fixture(scope="module")
def counts(logs):
    return count_transitions(read_logs([logs]))


def test_forward_backward_matches_enumeration():
    """Likelihood and expected counts of the compiled pass equal a sum over all paths."""
    rng = np.random.default_rng(5)
    K, S = 2, 3
    support = np.ones((S, S), dtype=bool)
    p = LatentParams(initial=rng.dirichlet(np.ones(K)), active=rng.dirichlet(np.ones(K), K),
                     dormant=rng.dirichlet(np.ones(K), K),
                     emission=rng.dirichlet(np.ones(S), (K, S)))
    seqs = [[(bool(rng.random() < 0.6), int(rng.integers(S)), int(rng.integers(S)))
             for _ in range(int(rng.integers(1, 6)))] for _ in range(4)]
    data = latent_data(seqs, S, support)
    ex = e_step(data, p)
    loglik, c_act, c_dor, c_em = 0.0, np.zeros((K, K)), np.zeros((K, K)), np.zeros((K, S, S))
    c0 = np.zeros(K)
    for seq in seqs:
        paths = {}
        for z in itertools.product(range(K), repeat=len(seq)):
            w = p.initial[z[0]]
            for t, (act, a, b) in enumerate(seq):
                if act:
                    w *= p.emission[z[t], a, b]
                if t + 1 < len(seq):
                    w *= (p.active if act else p.dormant)[z[t], z[t + 1]]
            paths[z] = w
        total = sum(paths.values())
        loglik += np.log(total)
        for z, w in paths.items():
            q = w / total
            c0[z[0]] += q
            for t, (act, a, b) in enumerate(seq):
                if act:
                    c_em[z[t], a, b] += q
                if t + 1 < len(seq):
                    (c_act if act else c_dor)[z[t], z[t + 1]] += q
    assert ex.loglik == pytest.approx(loglik, abs=1e-10)
    for got, want in ((ex.initial, c0), (ex.active, c_act), (ex.dormant, c_dor),
                      (ex.emission, c_em)):
        np.testing.assert_allclose(got, want, atol=1e-10)


def test_labelled_profile_chain_covers_the_truth(counts):
    est = estimate(counts)
    dyn = est.dynamics["pilot"]
    assert dyn.method == "labels" and dyn.profiles == ("careful", "sloppy")
    for mode, (i, j), truth in (("active", (0, 1), HAZARD), ("dormant", (1, 0), RECOVERY)):
        assert dyn.lower[mode][i, j] <= truth <= dyn.upper[mode][i, j], (mode, dyn.matrices)
    assert dyn.active[1, 0] == 0 and dyn.dormant[0, 1] == 0   # never seen: structural zeros
    assert dyn.initial.tolist() == [1.0, 0.0]
    rate = pooled_rate(est, "pilot", SUCCESS)
    assert rate["careful"]["ci95_low"] <= CAREFUL <= rate["careful"]["ci95_high"]
    assert rate["sloppy"]["ci95_low"] <= SLOPPY <= rate["sloppy"]["ci95_high"]
    # rewards from the logged step rewards: the system's R(s, a), operator by operator
    ops = list(est.operators())
    for s in ("t1", "t2", "t3"):
        i = est.states.index(s)
        assert est.action_reward[i, ops.index("pilot")] == -1.0
        assert est.action_reward[i, ops.index("robot")] == -2.0


def test_latent_em_recovers_the_generating_chain(counts):
    """K = 2 without labels: every parameter within 4 bootstrap standard deviations of the
    truth (a family-wise bound over the handful of checks), and the stated order puts the
    profile the episodes start in first."""
    est = estimate(counts, latent={"pilot": ["a", "b"]},
                   em={"seed": 1, "restarts": 3, "bootstrap_samples": 40})
    dyn = est.dynamics["pilot"]
    assert dyn.method == "em" and dyn.profiles == ("a", "b")
    assert dyn.fit["converged"] and dyn.initial[0] > 0.9
    sd = {mode: (dyn.upper[mode] - dyn.lower[mode]) / (2 * 1.96) for mode in dyn.matrices}
    assert abs(dyn.active[0, 1] - HAZARD) < 4 * sd["active"][0, 1] + 1e-3
    assert abs(dyn.dormant[1, 0] - RECOVERY) < 4 * sd["dormant"][1, 0] + 1e-3
    rate = pooled_rate(est, "pilot", SUCCESS)
    for label, truth in (("a", CAREFUL), ("b", SLOPPY)):
        r = rate[label]
        half = (r["ci95_high"] - r["ci95_low"]) / 2
        assert r["ci95_low"] <= r["p"] <= r["ci95_high"]
        assert abs(r["p"] - truth) < 2 * half + 1e-3, (label, r)
    other = estimate(counts, latent={"pilot": ["a", "b"]},
                     em={"seed": 9, "restarts": 3, "bootstrap_samples": 0})
    assert other.dynamics["pilot"].initial[0] > 0.9       # the same order from another seed
    np.testing.assert_allclose(other.dynamics["pilot"].active, dyn.active, atol=0.02)


def test_replay_latent_writes_a_solvable_spec_and_report(logs, tmp_path, capsys):
    out, report = tmp_path / "est.toml", tmp_path / "report.json"
    assert main(["replay", str(logs), "--estimate", str(out), "--latent", "pilot_0=2",
                 "--bootstrap", "10", "--restarts", "2", "--report", str(report),
                 "--rate", "success=" + ",".join(f"{a}>{b}" for a, b in SUCCESS)]) == 0
    printed = capsys.readouterr().out
    assert "pilot (EM)" in printed and "rewards from the logged step rewards" in printed
    system = load_spec(out)
    pilot = system.operator("pilot")
    assert pilot.hidden and pilot.profiles == ("profile0", "profile1")
    assert not np.allclose(pilot.dormant, np.eye(2))           # the dormant chain is learnt
    assert system.action_reward.any() or system.transition_reward.any()
    rep = json.loads(report.read_text())
    entry = rep["operators"]["pilot"]
    assert entry["labels"] == ["profile0", "profile1"] and entry["latent"]
    dyn = entry["dynamics"]
    assert set(dyn["active"]) >= {"matrix", "ci95_low", "ci95_high"}
    assert np.isfinite(entry["loglik"]) and entry["episodes"] == 1500
    assert rep["dropped"] == {"duplicates": 0, "other_game": 0, "incomplete": 0}
    assert set(entry["rates"]["success"]) == {"profile0", "profile1"}
    assert main(["solve", str(out), "--planner", "vi", "--json"]) == 0
    solved = json.loads(capsys.readouterr().out)
    assert solved["value"] < 0 and "value_in_momdp" in solved
    assert main(["play", "model", "--game-arg", f"spec={out}", "--op", "pilot_0=model-operator",
                 "--op", "robot_0=model-operator", "--arbiter", "mdp-vi", "--games", "5",
                 "--no-record", "--no-progress", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["mean_reward"] < 0


def test_two_games_are_refused_unless_one_is_picked(tmp_path, capsys):
    record(tmp_path / "logs", 30, game="model")
    record(tmp_path / "logs" / "b", 20, game="model-b")
    out = tmp_path / "est.toml"
    assert main(["replay", str(tmp_path / "logs"), "--estimate", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "model (30), model-b (20)" in err[0] and "--game" in err[0]
    assert main(["replay", str(tmp_path / "logs"), "--estimate", str(out), "--game",
                 "model-b"]) == 0
    assert "20 episodes" in capsys.readouterr().out
    assert main(["replay", str(tmp_path / "logs"), "--summary", "--game", "nope"]) == 2


def test_markov_policy_evaluation_matches_the_belief_tree():
    """On the (acyclic) simple example the chain evaluation equals the exact belief-tree
    evaluation of the same MDP policy; on a cyclic model it equals the tree at a long finite
    horizon, which the tree can still unroll."""
    from games.simple.model import build
    from planners.exact import evaluate_policy
    from planners.value_iteration import evaluate_markov_policy, value_iteration

    system = build(k=3)
    model, vi = system.to_momdp(), value_iteration(system.merged().to_mdp())
    tree = evaluate_policy(model, lambda x, b, t: vi.action(x, t))
    assert evaluate_markov_policy(model, vi) == pytest.approx(tree, abs=1e-9)
    cyclic = true_system()
    model, vi = cyclic.to_momdp(), value_iteration(cyclic.merged().to_mdp(), horizon=12)
    tree = evaluate_policy(model, lambda x, b, t: vi.action(x, t), horizon=12)
    assert evaluate_markov_policy(model, vi, horizon=12) == pytest.approx(tree, abs=1e-9)
