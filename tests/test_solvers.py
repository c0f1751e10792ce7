"""The exact solver against hand derivation and brute-force policy enumeration; value
iteration against the exact solver on fully observable models."""

from __future__ import annotations

import itertools
from functools import cache

import numpy as np
import pytest

from coop_sa.errors import ParameterError
from games.simple.model import SimpleTaskParams, build
from planners.exact import evaluate_policy, format_policy, solve_exact
from planners.value_iteration import value_iteration
from tests.helpers import random_momdp


def hand_value(p: SimpleTaskParams) -> tuple[float, dict]:
    """The simple k-task example by hand: the state is (task i, P(expert)); the posterior
    after a human success is p q_e / (p q_e + (1-p) q_n), after a failure with 1 - q."""

    @cache
    def v(i: int, pe: float) -> tuple[float, float]:  # (Q human, Q robot) at task i
        last = i == p.k
        qn, qe = (p.novice_last, p.expert_last) if last else (p.novice, p.expert)
        qr = p.robot_last if last else p.robot
        cost = p.final_fail_reward if last else p.fail_reward

        def cont(pe2):
            return 0.0 if last else max(v(i + 1, round(pe2, 14)))

        ps = (1 - pe) * qn + pe * qe
        q_h = ps * cont(pe * qe / ps) + (1 - ps) * (cost + cont(pe * (1 - qe) / (1 - ps)))
        q_r = qr * cont(pe) + (1 - qr) * (cost + cont(pe))
        return q_h, q_r

    return v(1, p.prior_expert), {}


def test_simple_k2_by_hand():
    # Human first: P(f1) = 0.5*0.4 + 0.5*0.2 = 0.3. After s1, P(expert) = 0.4/0.7 = 4/7 and the
    # human succeeds with 3/7*0.55 + 4/7*0.75 = 4.65/7 > 0.65; after f1, P(expert) = 1/3 and
    # the human's 2/3*0.55 + 1/3*0.75 = 0.6167 < 0.65, so the robot takes task 2.
    human_first = -5 * 0.3 + 0.7 * (-20 * (1 - 4.65 / 7)) + 0.3 * (-20 * 0.35)
    robot_first = -5 * 0.3 + (-20 * 0.35)  # belief unchanged, human and robot tie at 0.65
    assert human_first == pytest.approx(-8.3)
    assert robot_first == pytest.approx(-8.5)
    sol = solve_exact(build(k=2).to_momdp())
    assert sol.value == pytest.approx(human_first, abs=1e-12)
    assert sol.q == pytest.approx([human_first, robot_first], abs=1e-12)
    assert sol.first_action == 0


def test_simple_k2_policy_is_figure_4():
    model = build(k=2).to_momdp()
    root = solve_exact(model).policy()
    labels = model.action_labels
    assert labels[root.action] == "human"
    after = {model.obs_labels[x]: child for x, (_, child) in root.children.items()}
    assert set(after) == {"s1", "f1"}
    assert labels[after["s1"].action] == "human"
    assert labels[after["f1"].action] == "robot"
    np.testing.assert_allclose(after["s1"].belief, [3 / 7, 4 / 7])
    text = "\n".join(format_policy(model, root))
    assert "after s1 (p=0.700): human" in text and "after f1 (p=0.300): robot" in text


@pytest.mark.parametrize("k", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("overrides", [{}, {"robot": 0.75, "expert": 0.9},
                                       {"prior_expert": 0.3, "novice_last": 0.2},
                                       {"fail_reward": -1.0, "robot_last": 0.7}])
def test_simple_k_tasks_against_hand_recursion(k, overrides):
    params = SimpleTaskParams(k=k, **overrides)
    (q_h, q_r), _ = hand_value(params)
    sol = solve_exact(build(params).to_momdp())
    assert sol.q == pytest.approx([q_h, q_r], abs=1e-9)


def enumerate_policies_value(model, horizon: int) -> float:
    """Max over every deterministic history policy, each scored by summing over every
    trajectory of the joint (x, h) chain."""
    X, H, A = model.n_obs, model.n_hidden, model.n_actions
    T = model.dense_transition()
    R = np.zeros_like(T)
    for k in range(A * X * H):
        a, rest = divmod(k, X * H)
        x, h = divmod(rest, H)
        for j in range(model.ptr[k], model.ptr[k + 1]):
            R[a, x, h, model.next_x[j], model.next_h[j]] = model.reward[j]
    # every observable history of length < horizon that does not pass a terminal state
    histories = [(model.x0,)]
    frontier = [(model.x0,)]
    for _ in range(horizon - 1):
        frontier = [hist + (x2,) for hist in frontier if not model.terminal[hist[-1]]
                    for x2 in range(X)]
        histories += frontier
    decision = [hst for hst in histories if not model.terminal[hst[-1]]]

    def score(policy: dict) -> float:
        total = 0.0
        stack = [((model.x0,), h, model.b0[h], 0.0, 1.0) for h in range(H)]
        while stack:
            hist, h, p, ret, disc = stack.pop()
            x = hist[-1]
            if p == 0 or model.terminal[x] or len(hist) > horizon:
                total += p * ret
                continue
            a = policy[hist]
            for x2, h2 in itertools.product(range(X), range(H)):
                q = T[a, x, h, x2, h2]
                if q > 0:
                    stack.append((hist + (x2,), h2, p * q, ret + disc * R[a, x, h, x2, h2],
                                  disc * model.discount))
        return total

    best = -np.inf
    for actions in itertools.product(range(A), repeat=len(decision)):
        best = max(best, score(dict(zip(decision, actions, strict=True))))
    return best


@pytest.mark.parametrize("seed", range(12))
def test_exact_solver_against_policy_enumeration(seed):
    rng = np.random.default_rng(seed)
    horizon = 3 if seed % 2 else 2
    X = 2 if horizon == 3 else 3
    model = random_momdp(rng, X=X, H=2, A=2, acyclic=False, discount=0.9, horizon=horizon)
    sol = solve_exact(model)
    assert sol.value == pytest.approx(enumerate_policies_value(model, horizon), abs=1e-10)


@pytest.mark.parametrize("seed", range(8))
def test_value_iteration_matches_exact_on_fully_observable(seed):
    rng = np.random.default_rng(100 + seed)
    # acyclic and undiscounted
    m = random_momdp(rng, X=5, H=1, A=3, acyclic=True)
    vi = value_iteration(m)
    assert vi.V[m.x0] == pytest.approx(solve_exact(m).value, abs=1e-10)
    # cyclic, discounted, finite horizon
    m = random_momdp(rng, X=4, H=1, A=2, acyclic=False, discount=0.8, horizon=4)
    vi = value_iteration(m)
    assert vi.V[0, m.x0] == pytest.approx(solve_exact(m).value, abs=1e-10)
    # cyclic, discounted, infinite horizon: exact uses the eps-horizon
    m = random_momdp(rng, X=3, H=1, A=2, acyclic=False, discount=0.5)
    vi = value_iteration(m)
    assert vi.V[m.x0] == pytest.approx(solve_exact(m).value, abs=1e-7)


def test_oracle_bounds_and_mdp_policy_evaluation():
    model = build(k=2).to_momdp()
    exact = solve_exact(model).value
    oracle = sum(model.b0[h] * value_iteration(model.with_initial_hidden(h).fully_observable())
                 .V[model.x0 * 2 + h] for h in range(2))
    assert oracle == pytest.approx(0.5 * -8.5 + 0.5 * -6.0)
    assert oracle >= exact
    always_robot = evaluate_policy(model, lambda x, b, t: 1)
    assert always_robot == pytest.approx(-5 * 0.3 - 20 * 0.35)
    assert always_robot <= exact


def test_solver_parameter_errors():
    m = random_momdp(np.random.default_rng(0), acyclic=False)
    with pytest.raises(ParameterError, match="horizon"):
        solve_exact(m)
    with pytest.raises(ParameterError, match="hidden"):
        value_iteration(build(k=2).to_momdp())
    with pytest.raises(ParameterError, match="horizon"):
        solve_exact(build(k=2).to_momdp(), horizon=0)
