"""The SA composition (Eqs 1-5) against an explicit product of the Markov chains, and the
belief update against brute-force Bayes over the full joint state space."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coop_sa.errors import SpecError
from coop_sa.formalism.belief import ImpossibleObservation, observation_distribution, update_belief
from coop_sa.formalism.markov import MarkovChain
from coop_sa.formalism.operator_model import OperatorModel
from tests.helpers import random_momdp, random_system


def explicit_product(system, a: int) -> dict:
    """Eq 2 written out: T_active^a((s, x_a), (s', x_a')) * prod_k T_dormant^k(x_k, x_k')."""
    ops = system.operators
    n = len(system.env_states)
    out = {}
    act = ops[a].active_transition()  # (S, L, S, L), Eq 1
    for s, prof in itertools.product(range(n), itertools.product(
            *[range(o.n_profiles) for o in ops])):
        for s2, prof2 in itertools.product(range(n), itertools.product(
                *[range(o.n_profiles) for o in ops])):
            p = act[s, prof[a], s2, prof2[a]]
            for k, o in enumerate(ops):
                if k != a:
                    p *= o.dormant[prof[k], prof2[k]]
            out[(s, prof, s2, prof2)] = p
    return out


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("hidden", [(True, False, False), (True, False, True), (False,) * 3])
def test_composition_matches_explicit_product(seed, hidden):
    rng = np.random.default_rng(seed)
    system = random_system(rng, hidden=hidden)
    model = system.to_momdp()
    T = model.dense_transition()
    ops = system.operators
    vis = [i for i, h in enumerate(hidden) if not h]
    hid = [i for i, h in enumerate(hidden) if h]
    vis_combos = list(itertools.product(*[range(ops[i].n_profiles) for i in vis]))
    hid_combos = list(itertools.product(*[range(ops[i].n_profiles) for i in hid]))

    def split(s, prof):
        x = s * len(vis_combos) + vis_combos.index(tuple(prof[i] for i in vis))
        return x, hid_combos.index(tuple(prof[i] for i in hid))

    for a in range(len(ops)):
        for (s, prof, s2, prof2), p in explicit_product(system, a).items():
            x, h = split(s, prof)
            x2, h2 = split(s2, prof2)
            assert T[a, x, h, x2, h2] == pytest.approx(p, abs=1e-12)
    # reward: R(s, a) plus the reward of the move s -> s' plus the reward of entering s'
    for k in range(model.n_actions * model.n_obs * model.n_hidden):
        a = k // (model.n_obs * model.n_hidden)
        x = (k // model.n_hidden) % model.n_obs
        s = x // len(vis_combos)
        for j in range(model.ptr[k], model.ptr[k + 1]):
            s2 = model.next_x[j] // len(vis_combos)
            assert model.reward[j] == pytest.approx(
                system.action_reward[s, a] + system.transition_reward[s, s2]
                + system.enter_reward[s2])


def test_simple_example_equations_3_and_4():
    """Two operators, human hidden: Eq 3 (robot acts, human dormant) and Eq 4."""
    from games.simple.model import build

    model = build(k=2).to_momdp()
    T = model.dense_transition()
    t1, s1, f1 = (model.obs_index(s) for s in ("t1", "s1", "f1"))
    human, robot = 0, 1
    nov, exp = 0, 1
    assert T[human, t1, nov, s1, nov] == pytest.approx(0.6)
    assert T[human, t1, exp, f1, exp] == pytest.approx(0.2)
    assert T[human, t1, exp, s1, nov] == 0.0           # no profile transitions
    assert T[robot, t1, nov, s1, nov] == pytest.approx(0.7)
    assert T[robot, t1, exp, s1, exp] == pytest.approx(0.7)
    assert T[robot, s1, nov].sum() == pytest.approx(1.0)


def brute_force_bayes(model, belief, x, a, x2):
    """POMDP filtering over the flattened joint state: predict, then condition on o = x'."""
    X, H = model.n_obs, model.n_hidden
    T = model.dense_transition()[a].reshape(X * H, X * H)
    joint = np.zeros(X * H)
    joint[x * H:(x + 1) * H] = belief
    predicted = joint @ T
    obs_of_state = np.repeat(np.arange(X), H)
    likelihood = (obs_of_state == x2).astype(float)       # Phi(o | s') = delta(o, x(s'))
    post = predicted * likelihood
    total = post.sum()
    return (post.reshape(X, H)[x2] / total if total > 0 else None), total


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), X=st.integers(2, 4), H=st.integers(1, 4),
       A=st.integers(1, 3))
def test_belief_update_matches_brute_force(seed, X, H, A):
    rng = np.random.default_rng(seed)
    model = random_momdp(rng, X=X, H=H, A=A, acyclic=False)
    belief = rng.dirichlet(np.ones(H)) * (rng.random(H) > 0.3)
    if belief.sum() == 0:
        belief[0] = 1.0
    belief /= belief.sum()
    x, a = int(rng.integers(X)), int(rng.integers(A))
    dist = observation_distribution(model, belief, x, a)
    assert sum(dist.values()) == pytest.approx(1.0)
    for x2 in range(X):
        expected, p_obs = brute_force_bayes(model, belief, x, a, x2)
        if p_obs == 0:
            with pytest.raises(ImpossibleObservation):
                update_belief(model, belief, x, a, x2)
            continue
        post, p = update_belief(model, belief, x, a, x2)
        assert p == pytest.approx(p_obs, abs=1e-12)
        assert dist[x2] == pytest.approx(p_obs, abs=1e-12)
        np.testing.assert_allclose(post, expected, atol=1e-12)


def test_generative_step_frequencies_match_table():
    rng = np.random.default_rng(3)
    model = random_momdp(rng, X=3, H=2, A=2, acyclic=False)
    T = model.dense_transition()
    n = 20_000
    counts = np.zeros((3, 2))
    for _ in range(n):
        x2, h2, _ = model.step(1, 1, 0, rng)
        counts[x2, h2] += 1
    p = T[0, 1, 1]
    # each cell within 5 standard errors of its probability
    se = np.sqrt(p * (1 - p) / n)
    assert np.all(np.abs(counts / n - p) <= 5 * se + 1e-12)


def test_markov_chain_and_operator_validation():
    with pytest.raises(SpecError, match="sum"):
        MarkovChain(("a", "b"), 0, np.array([[0.5, 0.4], [0, 1]]))
    with pytest.raises(SpecError, match="negative"):
        MarkovChain(("a", "b"), 0, np.array([[1.2, -0.2], [0, 1]]))
    mc = MarkovChain(("a", "b"), 0, np.array([[0.5, 0.5], [0, 1]]))
    path = mc.sample_path(20, np.random.default_rng(0))
    assert path[0] == 0 and path[-1] == 1 and len(path) == 21
    op = OperatorModel(name="o", profiles=("p",), performance=np.eye(2)[None], initial=[1.0])
    # Eq 1 as a table: the active transition of an identity MC with a single profile
    np.testing.assert_array_equal(op.active_transition()[:, 0, :, 0], np.eye(2))


def test_updater_counts_mismatches_and_applies_each_rule():
    from coop_sa.formalism.belief import BeliefUpdater, predicted_hidden
    from games.simple.model import build

    model = build(k=2).to_momdp()
    x, a = model.x0, 0
    s1 = model.obs_index("s1")
    f2 = model.obs_index("f2")            # unreachable from t1 in one step
    post, _ = update_belief(model, model.b0, x, a, s1)
    for rule, expect in [("predict", predicted_hidden(model, model.b0, x, a)),
                         ("prior", model.b0), ("keep", model.b0)]:
        up = BeliefUpdater(model, on_mismatch=rule)
        assert np.allclose(up.update(x, a, s1), post)     # ordinary Bayes, no mismatch
        assert up.mismatches == 0
        up.reset()
        assert np.allclose(up.update(x, a, f2), expect)
        assert up.mismatches == 1
    up = BeliefUpdater(model, on_mismatch="error")
    with pytest.raises(ImpossibleObservation):
        up.update(x, a, f2)
