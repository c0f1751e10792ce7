"""POMCP's value estimates, priors, node beliefs and Bellman backups against ground truth.

* Node beliefs are the exact Bayes posterior of ``coop_sa.formalism.belief`` along the node's
  history.
* With Bellman backups (DP-UCT) over a fully expanded finite tree, the root Q values *are* the
  exact MOMDP's Q values (the backup is the exact belief-MDP recursion), to rounding.
* The QMDP leaf and priors read the fully observable MDP's values: checked against value
  iteration on ``fully_observable()``; a constant leaf value is what a depth-1 search returns.
* Tree reuse with outcome tables keeps the subtree's values and beliefs.
"""

from __future__ import annotations

import numpy as np
import pytest

from coop_sa.errors import ParameterError
from coop_sa.formalism.belief import update_belief
from games.simple.model import build
from planners import pomcp as pomcp_module
from planners.exact import solve_exact
from planners.pomcp import POMCP
from planners.value_iteration import fully_observable_values, value_iteration
from tests.helpers import random_system


@pytest.fixture(scope="module")
def k3():
    return build(k=3).to_momdp()


def child_of(p: POMCP, a: int, x2: int) -> int:
    be = p._backend
    return int(pomcp_module.K.find_child(0, a, x2, be.A, be.tree.v_x, be.tree.v_sib,
                                         be.tree.q_head))


def test_node_beliefs_are_the_exact_posteriors(k3):
    p = POMCP(k3, sims=3000, seed=0, preset="qmdp-dp", c=10.0)
    p.search()
    be = p._backend
    for a in range(k3.n_actions):
        for label in ("s1", "f1"):
            x2 = k3.obs_index(label)
            v = child_of(p, a, x2)
            assert v != -1
            post, _ = update_belief(k3, k3.b0, k3.x0, a, x2)
            assert np.allclose(be.tree.v_b[v * be.H:(v + 1) * be.H], post, atol=1e-12)


@pytest.mark.parametrize("seed", [3, 7, 11])
def test_bellman_backups_reach_the_exact_q_values(seed):
    """Horizon-3 models, explored widely (c = 200): every outcome of every action gets a
    node, and one step before the horizon QMDP is exact (max_a of the expected reward), so
    the Bellman backups give the exact Q of every root action. (With rollout leaves a node
    seen once keeps its one rollout sample as its value: close, not exact.)"""
    model = random_system(np.random.default_rng(seed)).to_momdp()
    exact = solve_exact(model)
    p = POMCP(model, sims=60_000, seed=seed, preset="paper", leaf="qmdp", backup="bellman",
              c=200.0)
    p.search()
    q = np.array(p.root_stats()["q"])
    assert np.allclose(q, exact.q, atol=1e-9), (q, exact.q)


def test_bellman_q_is_exact_on_the_simple_example(k3):
    exact = solve_exact(k3)
    p = POMCP(k3, sims=20_000, seed=2, preset="qmdp-dp", c=10.0)
    assert p.search() == exact.first_action
    assert np.allclose(p.root_stats()["q"], exact.q, atol=1e-9)


def test_fully_observable_values_match_value_iteration(k3):
    fo = fully_observable_values(k3)
    vi = value_iteration(k3.with_initial_hidden(0).fully_observable())
    assert np.allclose(fo.V[0], vi.V if vi.horizon is None else vi.V[0])
    b = np.array([0.25, 0.75])
    want = vi.Q[:, k3.x0 * 2:(k3.x0 + 1) * 2] @ b
    assert np.allclose(fo.qmdp_q(k3.x0, b), want)


def test_qmdp_priors_set_new_nodes_q_values(k3):
    """Right after a node is expanded its actions hold the QMDP Q values at its belief."""
    p = POMCP(k3, sims=2, seed=0, preset="paper", leaf="qmdp", prior="qmdp", prior_count=3,
              c=10.0)
    p.search()
    be = p._backend
    fo = fully_observable_values(k3)
    for v in range(1, be.tree_size()):
        x = int(be.tree.v_x[v])
        b = be.tree.v_b[v * be.H:(v + 1) * be.H]
        untouched = be.tree.q_n[v * be.A:(v + 1) * be.A] == 3
        q = be.tree.q_v[v * be.A:(v + 1) * be.A]
        assert np.allclose(q[untouched], fo.qmdp_q(x, b, t=1)[untouched])


def one_simulation(model, **kw):
    """A search of one simulation: (action tried, the child's x, its belief, Q(root, a))."""
    p = POMCP(model, sims=1, seed=0, c=10.0, preset="paper", **kw)
    p.search()
    be = p._backend
    a = int(np.flatnonzero(np.array(p.root_stats()["visits"]) == 1)[0])
    x2 = int(be.tree.v_x[1])
    s = model.entries(a, model.x0, 0)
    r = float(model.reward[s][model.next_x[s] == x2][0])
    return a, x2, r, p.root_stats()["q"][a]


def test_leaf_estimates_are_what_a_new_node_backs_up(k3):
    """After one simulation the root Q of the tried action is the step's reward plus the new
    node's leaf estimate: the constant, or the QMDP value at the node's exact belief."""
    a, x2, r, q = one_simulation(k3, leaf=-3.0)
    assert q == pytest.approx(r - 3.0, abs=1e-12)
    a, x2, r, q = one_simulation(k3, leaf="qmdp")
    post, _ = update_belief(k3, k3.b0, k3.x0, a, x2)
    fo = fully_observable_values(k3)
    want = r + float(fo.V[fo.row(1), x2 * 2:(x2 + 1) * 2] @ post)
    assert q == pytest.approx(want, abs=1e-12)
    a, x2, r, q = one_simulation(k3, leaf="qmdp", node_beliefs=False)   # the root belief
    want = r + float(fo.V[fo.row(1), x2 * 2:(x2 + 1) * 2] @ k3.b0)
    assert q == pytest.approx(want, abs=1e-12)


def test_reuse_keeps_values_and_beliefs_of_the_subtree(k3):
    p = POMCP(k3, sims=5000, seed=4, preset="qmdp-dp", c=10.0)
    a = p.search()
    x2 = k3.obs_index("f1")
    v = child_of(p, a, x2)
    be = p._backend
    q_before = be.tree.q_v[v * be.A:(v + 1) * be.A].copy()
    b_before = be.tree.v_b[v * be.H:(v + 1) * be.H].copy()
    p.update(a, x2)
    assert np.allclose(p.root_stats()["q"], q_before)
    assert np.allclose(p.belief, b_before)
    p.search(sims=200)                     # outcome tables survived the compaction
    exact = solve_exact(k3)
    sub = exact._solver.q_values(x2, p.belief, 1)
    assert np.allclose(p.root_stats()["q"], sub, atol=1e-9)


def test_a_belief_other_than_the_models_starts_a_fresh_tree(k3):
    p = POMCP(k3, sims=2000, seed=4, preset="qmdp-dp", c=10.0)
    a = p.search()
    x2 = k3.obs_index("s1")
    p.update(a, x2, belief=np.array([0.5, 0.5]))
    assert p.tree_size == 1
    assert np.allclose(p.belief, [0.5, 0.5])


def test_bad_estimate_options_are_refused(k3):
    for kw in ({"leaf": "magic"}, {"prior": "uniform"}, {"backup": "max"},
               {"prior_count": -1}, {"leaf": float("nan")}, {"preset": "nope"},
               {"backup": "bellman", "node_beliefs": False},
               {"backup": "bellman", "particles": 100}):
        with pytest.raises(ParameterError):
            POMCP(k3, sims=10, **kw)
