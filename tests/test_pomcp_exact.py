"""POMCP against the exact solver: root Q convergence, first-action choice over 200 seeded
runs, and whole episodes on 20 random small SA-MOMDPs.

Soundness of the tolerances:
* Every simulation follows some policy, so E[Q_hat(a)] <= Q*(a) (a supermartingale argument:
  each return's conditional mean is at most the optimum). The upper check is Azuma-Hoeffding
  for returns in a range of width W: Q_hat <= Q* + W sqrt(ln(1/delta) / (2 n)), delta = 1e-6.
* From below, UCB's exploration inside the subtree biases the mean return by a term that
  shrinks as the budget grows; the test asserts that it shrinks (by half over two decades) and
  that the greedy action's estimate ends within 1.5 % of |Q*|.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest

from games.simple.model import SimpleTaskParams, build
from planners.exact import solve_exact
from planners.pomcp import POMCP
from tests.helpers import random_system

DELTA = 1e-6


def random_params(seed: int) -> SimpleTaskParams:
    rng = np.random.default_rng(seed)
    robot = rng.uniform(0.55, 0.85)
    novice, expert = rng.uniform(0.35, 0.65), rng.uniform(0.7, 0.95)
    return SimpleTaskParams(k=int(rng.integers(2, 4)), robot=robot,
                            robot_last=robot - 0.05, novice=novice, novice_last=novice - 0.05,
                            expert=expert, expert_last=expert - 0.05,
                            prior_expert=rng.uniform(0.3, 0.7))


@cache
def simple(spec):
    params = SimpleTaskParams(k=spec) if isinstance(spec, int) else random_params(spec[1])
    model = build(params).to_momdp()
    return params, model, solve_exact(model)


def width(params: SimpleTaskParams) -> float:
    return abs(params.fail_reward) * (params.k - 1) + abs(params.final_fail_reward)


CASES = [2, 3, 4, ("draw", 1), ("draw", 2), ("draw", 3)]


@pytest.mark.parametrize("case", CASES, ids=str)
def test_root_q_converges_to_exact(case):
    params, model, sol = simple(case)
    budgets = (10_000, 100_000, 1_000_000)
    greedy = sol.first_action
    err = []
    for n in budgets:
        qs = []
        for seed in range(4):
            p = POMCP(model, sims=n, seed=seed, preset="paper")
            p.search()
            stats = p.root_stats()
            q, visits = np.array(stats["q"]), np.array(stats["visits"])
            bound = width(params) * np.sqrt(math.log(1 / DELTA) / (2 * np.maximum(visits, 1)))
            tried = visits > 0
            assert np.all(q[tried] <= sol.q[tried] + bound[tried]), (n, seed, q, sol.q)
            qs.append(q[greedy])
        err.append(abs(np.mean(qs) - sol.q[greedy]))
    print(case, "exact", sol.q, "greedy errors", np.round(err, 4))
    assert err[-1] <= 0.5 * err[0] + 1e-3
    assert err[-1] <= 0.015 * abs(sol.q[greedy])


FIRST_ACTION_CASES = [2, 3, ("draw", 1), ("draw", 4)]
FIRST_ACTION_BUDGET = 300_000


@pytest.mark.slow
@pytest.mark.parametrize("case", FIRST_ACTION_CASES, ids=str)
def test_first_action_is_optimal_in_95_percent_of_200_runs(case):
    _, model, sol = simple(case)
    gap = abs(sol.q[0] - sol.q[1])
    if gap < 0.1:
        pytest.skip(f"exact Q gap {gap:.3f} < 0.1: the criterion does not apply")
    hits = sum(POMCP(model, sims=FIRST_ACTION_BUDGET, seed=s, preset="paper").search()
               == sol.first_action for s in range(200))
    print(case, "gap", round(gap, 3), "hits", hits, "/ 200")
    assert hits >= 190


def test_first_action_k2_quick():
    _, model, sol = simple(2)
    hits = sum(POMCP(model, sims=FIRST_ACTION_BUDGET, seed=s, preset="paper").search()
               == sol.first_action for s in range(20))
    assert hits >= 19


def play_episode(model, planner: POMCP, rng: np.random.Generator) -> float:
    x = model.x0
    h = int(rng.choice(model.n_hidden, p=model.b0))
    g, disc = 0.0, 1.0
    for _ in range(model.horizon or 10_000):
        if model.terminal[x]:
            break
        a = planner.search()
        x, h, r = model.step(x, h, a, rng)
        g += disc * r
        disc *= model.discount
        planner.update(a, x)
    return g


# 20 models at once: each model's interval is the family-wise 95% one (Bonferroni,
# two-sided, z = 3.02), else one model in twenty would miss its own 95% CI by chance alone.
# The search is the arbiters' default (preset "qmdp-dp": QMDP leaves and priors at exact node
# beliefs, DP-UCT Bellman backups) at 1000 simulations per step; Silver & Veness's POMCP
# (preset "paper") needed 10,000 here, and at 2000 model 11 fell short by 8% (docs/pomcp.md).
FAMILY_Z = 3.02
EPISODE_BUDGET = 1000


@pytest.mark.slow
def test_episodes_on_20_random_sa_momdps_reach_the_exact_value():
    results = []
    for i in range(20):
        model = random_system(np.random.default_rng(1000 + i)).to_momdp()
        v_star = solve_exact(model).value
        env = np.random.default_rng(i)
        planner = POMCP(model, sims=EPISODE_BUDGET, seed=i, preset="qmdp-dp")
        returns = []
        for _ in range(600):
            planner.restart()
            returns.append(play_episode(model, planner, env))
        mean = float(np.mean(returns))
        ci = FAMILY_Z * float(np.std(returns, ddof=1)) / math.sqrt(len(returns))
        ok = abs(mean - v_star) <= max(0.02 * abs(v_star), ci)
        results.append((i, v_star, mean, ci, ok))
    for i, v_star, mean, ci, ok in results:
        print(f"model {i} exact {v_star:.4f} pomcp {mean:.4f} +- {ci:.4f} {ok}")
    assert all(ok for *_, ok in results)
