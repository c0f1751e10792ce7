"""The generic model-based arbiters against ground truth on the simple k-task model game.

Each arbiter's mean return over many episodes of the model game (which samples the true
chains) must match the exact expected return of its policy: the exact solver's value for the
exact arbiter and POMCP, evaluate_policy for the MDP policy, the per-profile VI value for the
oracle. Tolerance: 3.29 standard errors (a two-sided 0.1% test; seeds are fixed, so the test
is deterministic).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from coop_sa.formalism.belief import ImpossibleObservation
from coop_sa.formalism.spec import dumps_spec
from coop_sa.play import registry
from coop_sa.play.agents import GameFacts
from coop_sa.play.episode import run_episode
from games.model.env import ModelGame, ModelOperator
from games.simple.model import build
from planners.exact import evaluate_policy, solve_exact
from planners.model_arbiters import (
    exact_arbiter,
    mdp_vi_arbiter,
    oracle_arbiter,
    pomcp_arbiter,
    qmdp_arbiter,
)
from planners.value_iteration import value_iteration

Z = 3.29
N = 3000


@pytest.fixture(scope="module")
def system():
    return build()


def mean_se(arbiter, system, n=N):
    env = ModelGame(system=system)
    ops = {a: ModelOperator() for a in env.possible_agents[1:]}
    r = np.array([run_episode(env, arbiter, ops, seed=s).total_reward for s in range(n)])
    return r.mean(), r.std(ddof=1) / np.sqrt(n)


def test_exact_arbiter_matches_solver(system):
    value = solve_exact(system.to_momdp()).value
    mean, se = mean_se(exact_arbiter(system=system), system)
    assert value == pytest.approx(-8.3)
    assert abs(mean - value) < Z * se


def test_pomcp_arbiter_matches_exact_value(system):
    value = solve_exact(system.to_momdp()).value
    mean, se = mean_se(pomcp_arbiter(system=system, sims=2000), system)
    assert abs(mean - value) < Z * se


def test_mdp_vi_arbiter_matches_its_policy_value(system):
    arb = mdp_vi_arbiter(system=system)
    model = system.to_momdp()
    policy = arb.policy.solution.policy
    value = evaluate_policy(model, lambda x, b, t: int(policy[x]))
    mean, se = mean_se(arb, system)
    assert abs(mean - value) < Z * se
    assert value <= solve_exact(model).value + 1e-9


def test_oracle_at_least_exact(system):
    model = system.to_momdp()
    full = model.with_initial_hidden(0).fully_observable()
    vi = value_iteration(full)
    H = model.n_hidden
    value = sum(model.b0[h] * vi.V[model.x0 * H + h] for h in range(H))
    mean, se = mean_se(oracle_arbiter(system=system), system)
    assert abs(mean - value) < Z * se
    assert value >= solve_exact(model).value - 1e-9


def test_spec_file_and_registry(system, tmp_path):
    path = tmp_path / "simple.toml"
    path.write_text(dumps_spec(system), encoding="utf-8")
    for name, cls in [("pomcp", pomcp_arbiter), ("mdp-vi", mdp_vi_arbiter),
                      ("exact", exact_arbiter), ("oracle", oracle_arbiter),
                      ("qmdp", qmdp_arbiter)]:
        factory = registry.resolve("arbiters", name)
        assert factory is cls
        arb = factory(spec=str(path))
        assert arb.model.obs_labels == system.to_momdp().obs_labels
    # the model game's own spec parameter is used when spec= is not given
    arb = exact_arbiter(game_params={"spec": str(path)})
    assert arb.policy.solution.value == pytest.approx(-8.3)


def test_operators_matched_by_name(system):
    arb = exact_arbiter(system=system)  # model actions: human, robot
    arb.setup(GameFacts(operators=("robot_0", "human_0")))
    arb.reset(np.random.default_rng(0), 2)
    # optimal first action is human (model action 0), which is game operator 1 here
    assert arb.act("t1") == 1


def test_impossible_observation_rules(system):
    model = system.to_momdp()
    # t1 -> t1 never happens under any profile
    for rule, expect in [("keep", None), ("predict", None), ("prior", model.b0)]:
        arb = exact_arbiter(system=system, on_mismatch=rule)
        arb.reset(np.random.default_rng(0), 2)
        arb.observe(0, "s1")           # human succeeded: belief moves towards expert
        moved = np.array(list(arb.belief.values()))
        assert moved[1] > 0.5
        arb.observe(0, "t1")           # impossible under the model
        after = np.array(list(arb.belief.values()))
        # (profiles never change in this model, so "predict" keeps the belief too)
        np.testing.assert_allclose(after, moved if expect is None else expect)
        assert arb.model_mismatches == 1
        # and the arbiter goes on from the observed state: the belief is b0 again (this model
        # has no profile dynamics), so it acts as at the start
        assert arb.act("t1") == solve_exact(model).first_action
    arb = exact_arbiter(system=system, on_mismatch="error")
    arb.reset(np.random.default_rng(0), 2)
    with pytest.raises(ImpossibleObservation):
        arb.observe(0, "t1")
    p = pomcp_arbiter(system=system, sims=200)
    p.reset(np.random.default_rng(0), 2)
    p.act("t1")
    p.observe(0, "t1")                 # the search restarts at t1 with the same belief
    np.testing.assert_allclose(list(p.belief.values()), model.b0)
    assert p.policy.planner.x == model.obs_index("t1") and p.model_mismatches == 1
    assert p.act("t1") == solve_exact(model).first_action   # qmdp-dp: exact on this tree


def test_oracle_needs_true_profiles(system):
    arb = oracle_arbiter(system=system)
    arb.setup(GameFacts(operators=("human_0", "robot_0")))
    arb.attach_privileged(SimpleNamespace(current_profiles=lambda: {}))
    arb.reset(np.random.default_rng(0), 2)
    with pytest.raises(Exception, match="does not tell the true profile"):
        arb.act("t1")


def test_model_taken_from_the_game(system):
    """Without spec=, the arbiter plans on the SASystem the model game plays."""
    env = ModelGame(system=system)
    ops = {a: ModelOperator() for a in env.possible_agents[1:]}
    arb = exact_arbiter()
    assert arb.model is None
    run_episode(env, arb, ops, seed=0)
    assert arb.policy.solution.value == pytest.approx(-8.3)
    with pytest.raises(Exception, match="no model"):
        exact_arbiter().reset(np.random.default_rng(0), 2)
