"""POMCP: parameters, determinism, tree reuse, terminal states, rollouts, beliefs, both paths.

Ground truth is exact: hand-derived values of the simple example (Q(human) = -8.3,
Q(robot) = -8.5 at k = 2), deterministic models whose returns are known, and the exact Bayes
update of ``coop_sa.formalism.belief``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

from coop_sa.errors import ParameterError
from coop_sa.formalism.belief import ImpossibleObservation, update_belief
from coop_sa.formalism.momdp import from_dense
from games.simple.model import build
from planners import pomcp as pomcp_module
from planners.policies import POMCPPolicy
from planners.pomcp import (
    DEFAULT_PRESET,
    POMCP,
    PRESETS,
    ParticleDeprivation,
    POMCPConfig,
    configure,
    default_depth,
)
from planners.rollout import TableRollout
from tests.helpers import random_momdp, random_system


@pytest.fixture(scope="module")
def k2():
    return build(k=2).to_momdp()


@pytest.fixture(scope="module")
def k3():
    return build(k=3).to_momdp()


class Generative:
    """A model that only has the generative protocol (not a TabularMOMDP)."""

    def __init__(self, tab, exact: bool = True):
        self.tab = tab
        self.n_actions = tab.n_actions
        self.x0 = tab.x0
        self.b0 = tab.b0
        self.discount = tab.discount
        self.horizon = tab.horizon
        if exact:
            self.update_belief = lambda b, x, a, x2: update_belief(tab, b, x, a, x2)[0]

    def step(self, x, h, a, rng):
        return self.tab.step(x, h, a, rng)

    def is_terminal(self, x):
        return bool(self.tab.terminal[x])

    def reward_range(self):
        return self.tab.reward_range()


def chain(length: int = 4):
    """Observable chain 0 -> 1 -> ... -> length (terminal), one hidden state; action 0 pays 0,
    action 1 pays -1; both move forward deterministically."""
    X, H, A = length + 1, 1, 2
    T = np.zeros((A, X, H, X, H))
    for x in range(length):
        T[:, x, 0, x + 1, 0] = 1.0
    R = np.zeros((A, X, H))
    R[1] = -1.0
    terminal = np.zeros(X, dtype=bool)
    terminal[length] = True
    return from_dense(T, R, terminal, np.ones(1))


def tree_arrays(p: POMCP) -> dict:
    be = p._backend
    n = int(be.tree.counts[0])
    return {k: v[:n * (p.n_actions if k.startswith("q") else 1)].copy()
            for k, v in be.tree._asdict().items()}


# parameters -------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, words", [
    ({"sims": 10, "c": -1.0}, "exploration constant"),
    ({"sims": 10, "depth": 0}, "depth"),
    ({"sims": 10, "depth": -3}, "depth"),
    ({}, "no budget"),
    ({"sims": 0}, "sims"),
    ({"seconds": 0.0}, "seconds"),
    ({"sims": 10, "particles": 0}, "particles"),
    ({"sims": 10, "discount": 1.5}, "discount"),
    ({"sims": 10, "c_scale": -0.5}, "c_scale"),
    ({"sims": 10, "c": 1.0, "c_scale": 0.5}, "not both"),
])
def test_invalid_parameters_raise(k2, kwargs, words):
    with pytest.raises(ParameterError, match=words):
        POMCP(k2, **kwargs)


def test_unbounded_model_is_rejected():
    model = random_momdp(np.random.default_rng(0), X=3, acyclic=False)
    assert not model.terminal.any() and model.discount == 1.0 and model.horizon is None
    with pytest.raises(ParameterError, match="no terminal states, discount 1 and no horizon"):
        POMCP(model, sims=10)
    POMCP(model, sims=10, discount=0.9, preset="paper").search()  # a discount < 1 bounds it
    with pytest.raises(ParameterError, match="use the model's discount 1.0, not discount=0.9"):
        POMCP(model, sims=10, discount=0.9)  # QMDP values are the model's: its discount


def test_search_budget_errors(k2):
    p = POMCP(k2, sims=10)
    with pytest.raises(ParameterError, match="sims"):
        p.search(sims=-1)
    p.search()
    p.update(0, k2.obs_index("s1"))
    p.update(0, k2.obs_index("s2"))
    with pytest.raises(ParameterError, match="terminal"):
        p.search()


def test_defaults():
    assert default_depth(0.95, None) == math.ceil(math.log(0.01) / math.log(0.95)) == 90
    assert default_depth(1.0, None) == 100
    assert default_depth(0.9, 7) == 7
    p = POMCP(build(k=2).to_momdp(), sims=5)
    assert p.config.c == 20.0  # reward range 0 - (-20), as in Silver's code
    assert POMCP(build(k=2).to_momdp(), sims=5, c_scale=0.25).config.c == 5.0


def test_options_are_one_frozen_config_checked_when_made(k3):
    cfg = POMCPConfig(sims=100, c=3.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.c = 4.0
    with pytest.raises(ParameterError, match="exploration constant"):
        dataclasses.replace(cfg, c=-1.0)          # a replaced field is checked too
    with pytest.raises(ParameterError, match="not both"):
        dataclasses.replace(cfg, c_scale=2.0)
    with pytest.raises(ParameterError, match="unknown option 'sim'"):
        POMCP(k3, sims=10, sim=5)
    with pytest.raises(ParameterError, match="unknown preset 'nope'"):
        configure("nope")
    with pytest.raises(ParameterError, match="a config or a preset"):
        POMCP(k3, cfg, preset="paper")
    p = POMCP(k3, cfg)                            # what the model decides, filled in
    assert p.config == dataclasses.replace(
        cfg, discount=k3.discount, depth=default_depth(k3.discount, k3.horizon),
        node_beliefs=True)
    assert POMCP(k3, cfg, c=5.0).config.c == 5.0 and cfg.c == 3.0


def test_presets_are_configs_and_everything_shares_the_default(k3):
    assert PRESETS[DEFAULT_PRESET] == POMCPConfig() == configure()
    assert all(isinstance(c, POMCPConfig) for c in PRESETS.values())
    assert PRESETS["paper"].paper and not POMCPConfig().paper
    assert POMCP(k3, sims=10).config == POMCP(k3, sims=10, preset=DEFAULT_PRESET).config
    # a user's option replaces the preset's field
    p = POMCP(k3, sims=10, preset="qmdp-dp", leaf="rollout")
    assert (p.config.leaf, p.config.prior, p.config.backup) == ("rollout", "qmdp", "bellman")
    assert POMCPPolicy().config == PRESETS[DEFAULT_PRESET]     # the POMCP arbiters
    assert POMCPPolicy(preset="paper", c=3.0).config == dataclasses.replace(
        PRESETS["paper"], c=3.0)


def test_solve_runs_the_default_preset(capsys):
    from coop_sa.cli import main

    args = ["solve", "simple", "--k", "3", "--planner", "pomcp", "--sims", "300", "--json"]
    outs = []
    for extra in ([], ["--preset", DEFAULT_PRESET]):
        assert main(args + extra) == 0
        outs.append(json.loads(capsys.readouterr().out))
    assert outs[0]["preset"] == DEFAULT_PRESET
    assert (outs[0]["q"], outs[0]["visits"]) == (outs[1]["q"], outs[1]["visits"])
    with pytest.raises(SystemExit):
        main(["solve", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert re.search(r"search setting — (\S+) \([^)]*default", help_text)[1] == DEFAULT_PRESET


def test_the_planner_owns_its_clock_rng_and_position(k3):
    p = POMCP(k3, sims=200, seed=0)
    for name, value in (("t", 3), ("x", 1), ("rng", np.random.default_rng(1))):
        with pytest.raises(AttributeError):
            setattr(p, name, value)
    a = p.search()
    p.update(a, k3.obs_index("s1"))
    assert (p.t, p.x) == (1, k3.obs_index("s1"))
    x, b = k3.obs_index("f1"), np.array([0.3, 0.7])
    p.restart(x, b, t=2, rng=np.random.default_rng(5))
    assert (p.t, p.x, p.tree_size) == (2, x, 1) and np.allclose(p.belief, b)
    fresh = POMCP(k3, sims=200, seed=np.random.default_rng(5))  # the same generator
    fresh.restart(x, b, t=2)
    assert p.search() == fresh.search() and p.root_stats() == fresh.root_stats()
    model = random_system(np.random.default_rng(5)).to_momdp()   # horizon 3
    q = POMCP(model, sims=50, seed=0)
    q.restart(t=2)
    assert q.max_depth() == 1
    q.search()
    assert q.root_stats()["q"] == pytest.approx(
        [float(model.reward[model.entries(a, model.x0, 0)] @ model.prob[
            model.entries(a, model.x0, 0)]) * model.b0[0]
         + float(model.reward[model.entries(a, model.x0, 1)] @ model.prob[
             model.entries(a, model.x0, 1)]) * model.b0[1]
         for a in range(model.n_actions)], abs=1e-9)


@pytest.mark.parametrize("particles", [None, 30])
def test_kernel_arguments_keep_the_types_the_kernels_were_typed_for(k3, particles):
    """The backend calls machine code typed once (``_pomcp_arrays.typed``); after the arrays
    grow and the tree is compacted into the spare buffers the arguments still have those
    types (a call with other types would read memory wrongly)."""
    from games.uav.model import UAVParams, cached_momdp

    model = cached_momdp(UAVParams(n_f=3))
    preset = "paper" if particles else None
    p = POMCP(model, sims=10, c=3.0, seed=0, preset=preset, particles=particles)  # 64 nodes
    be = p._backend
    a = p.search(sims=3000)
    p.update(a, int(model.next_x[model.entries(a, model.x0, 0)][0]))
    p.search(sims=3000)
    assert be.cap > 64 and (particles is None or len(be.tree.p_h) > 64)
    root = pomcp_module.T.Root(p.t, p.max_depth(), be.cdf, be.root_particles)
    for kernel, args in ((pomcp_module.K.simulate, (1, p.rng, be.kmodel, be.ksearch, root,
                                                    be.tree, be.scratch)),
                         (pomcp_module.K.compact, (0, be.A, be.H, be.bufs[0], be.bufs[1])),
                         (pomcp_module.K.init_root, (0, be.A, be.tree))):
        assert tuple(numba.typeof(v) for v in args) in kernel.signatures


# determinism ------------------------------------------------------------------------------
def test_seeded_runs_are_bit_for_bit_reproducible(k3):
    runs = []
    for _ in range(2):
        p = POMCP(k3, preset="paper", sims=3000, seed=42)
        a = p.search()
        p.update(a, k3.obs_index("f1"))
        a2 = p.search()
        runs.append((a, a2, p.root_stats(), tree_arrays(p), p.belief))
    (a, a2, s, t, b), (a_, a2_, s_, t_, b_) = runs
    assert (a, a2) == (a_, a2_) and s == s_
    assert all(np.array_equal(t[k], t_[k]) for k in t)
    assert np.array_equal(b, b_)
    other = POMCP(k3, preset="paper", sims=3000, seed=43)
    other.search()
    p0 = POMCP(k3, preset="paper", sims=3000, seed=42)
    p0.search()
    assert other.root_stats()["q"] != p0.root_stats()["q"]


def test_seeded_run_is_reproducible_across_processes(k3):
    script = ("from games.simple.model import build; from planners.pomcp import POMCP; "
              "m = build(k=3).to_momdp(); p = POMCP(m, preset='paper', sims=5000, seed=7); "
              "a = p.search(); p.update(a, m.obs_index('s1')); p.search(); "
              "print(repr(p.root_stats()))")
    root = Path(__file__).resolve().parents[1]
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         cwd=root, check=True).stdout.strip()
    p = POMCP(k3, preset="paper", sims=5000, seed=7)
    p.update(p.search(), k3.obs_index("s1"))
    p.search()
    assert out == repr(p.root_stats())


# tree reuse -------------------------------------------------------------------------------
@pytest.mark.parametrize("generative", [False, True])
def test_tree_reuse_keeps_the_chosen_subtree(k3, generative):
    model = Generative(k3) if generative else k3
    p = POMCP(model, preset="paper", sims=6000 if generative else 20000, seed=1)
    a = p.search()
    x2 = k3.obs_index("s1")
    if generative:
        child = p._backend.root.children[a][x2]
        visits, q = child.n, list(child.qv)
    else:
        be = p._backend
        child = pomcp_module.K.find_child(0, a, x2, be.A, be.tree.v_x, be.tree.v_sib,
                                          be.tree.q_head)
        visits = int(be.tree.v_n[child])
        q = list(be.tree.q_v[child * be.A:(child + 1) * be.A])
    assert visits > 500
    p.update(a, x2)
    stats = p.root_stats()
    assert stats["root_visits"] == visits
    assert stats["q"] == q
    p.search(sims=100)
    assert p.root_stats()["root_visits"] == visits + 100
    fresh = POMCP(model, preset="paper", sims=500, seed=1, reuse=False)
    fresh.update(fresh.search(), x2)
    assert fresh.root_stats()["root_visits"] == 0 and fresh.tree_size == 1


def test_reuse_compaction_keeps_every_subtree_node(k3):
    p = POMCP(k3, preset="paper", sims=5000, seed=3)
    a = p.search()
    be = p._backend
    x2 = k3.obs_index("f1")
    child = pomcp_module.K.find_child(0, a, x2, be.A, be.tree.v_x, be.tree.v_sib,
                                      be.tree.q_head)

    def count(v, t):
        n = 1
        for b in range(be.A):
            c = t.q_head[v * be.A + b]
            while c != -1:
                n += count(c, t)
                c = t.v_sib[c]
        return n

    expected = count(child, be.tree)
    p.update(a, x2)
    assert p.tree_size == expected == count(0, be.tree)


# algorithm details ------------------------------------------------------------------------
def test_untried_action_is_never_returned(k2):
    # With one simulation only one action is tried; its Q is negative while the untried one
    # would read 0 (what pomdp_py returns at tiny budgets).
    for seed in range(20):
        p = POMCP(k2, preset="paper", sims=1, seed=seed)
        a = p.search()
        stats = p.root_stats()
        assert stats["visits"][a] == 1 and stats["visits"][1 - a] == 0
        assert math.isnan(stats["q"][1 - a])


def test_terminal_states_end_simulations():
    model = build(k=1).to_momdp()  # one decision, then a terminal state
    p = POMCP(model, preset="paper", sims=4000, seed=0)
    p.search()
    assert p.tree_size == 1  # no node below a terminal state, no step taken from it
    stats = p.root_stats()
    assert sum(stats["visits"]) == 4000
    # every return is 0 or -20: the mean is -20 times the failure frequency, within [-20, 0]
    for q, n in zip(stats["q"], stats["visits"], strict=True):
        fails = -q * n / 20
        assert fails == pytest.approx(round(fails), abs=1e-6)


@pytest.mark.parametrize("kind", ["table", "array", "callable"])
def test_rollout_policy_is_used(kind):
    model = chain(4)
    always_costly = np.ones(5, dtype=np.int64)  # action 1 everywhere
    rollout = {"table": TableRollout(always_costly), "array": always_costly,
               "callable": lambda x, rng: 1}[kind]
    p = POMCP(model, preset="paper", sims=2, rollout=rollout, seed=0)
    p.search()
    # Each root action tried once, then a rollout of 3 steps of action 1: -3 more.
    assert p.root_stats()["q"] == [-3.0, -4.0]
    free = np.zeros(5, dtype=np.int64)  # action 0 everywhere: the rollouts cost nothing
    p = POMCP(model, preset="paper", sims=2,
              rollout=free if kind != "callable" else (lambda x, rng: 0))
    p.search()
    assert p.root_stats()["q"] == [0.0, -1.0]


def test_depth_limits_steps():
    model = chain(6)
    p = POMCP(model, preset="paper", sims=2, depth=3, rollout=np.ones(7, dtype=np.int64),
              seed=0)
    p.search()
    assert p.root_stats()["q"] == [-2.0, -3.0]


def test_horizon_caps_depth_after_real_steps():
    system = random_system(np.random.default_rng(5))
    model = system.to_momdp()
    assert model.horizon == 3 and not model.terminal.any()
    rng = np.random.default_rng(0)
    p = POMCP(model, preset="paper", sims=200, seed=0, depth=50)
    x, h = model.x0, int(rng.choice(model.n_hidden, p=model.b0))
    for t in range(3):
        assert p.max_depth() == 3 - t
        a = p.search()
        x, h, _ = model.step(x, h, a, rng)
        p.update(a, x)
    with pytest.raises(ParameterError, match="horizon"):
        p.search()


def test_seconds_budget(k3):
    p = POMCP(k3, preset="paper", seconds=0.05, seed=0)
    p.search()
    assert p.last_sims > 0 and p.root_stats()["sims"] == p.last_sims
    p.search(sims=10, seconds=5.0)  # whichever ends first
    assert p.last_sims == 10


def test_k2_root_q_near_hand_values(k2):
    # Hand values: Q(human) = -8.3, Q(robot) = -8.5. Every simulation follows some policy, so
    # a mean return is at most the optimum in expectation: above, the bound is 4 standard
    # errors (returns lie in [-25, 0], so sd <= 12.5); below, UCB's exploration in the
    # subtree costs a bias that shrinks with the budget (stated allowance 0.1 / 0.2).
    p = POMCP(k2, preset="paper", sims=300_000, seed=0)
    assert p.search() == 0  # human first
    q = np.array(p.root_stats()["q"])
    n = np.array(p.root_stats()["visits"])
    upper = 4 * 12.5 / np.sqrt(n)
    assert -8.3 - 0.1 <= q[0] <= -8.3 + upper[0]
    assert -8.5 - 0.2 <= q[1] <= -8.5 + upper[1]


# beliefs ----------------------------------------------------------------------------------
def test_exact_belief_update_is_bayes(k3):
    p = POMCP(k3, preset="paper", sims=500, seed=0)
    b = k3.b0
    x = k3.x0
    for label in ("f1", "s2"):
        a = p.search()
        x2 = k3.obs_index(label)
        b, _ = update_belief(k3, b, x, a, x2)
        p.update(a, x2)
        x = x2
        assert np.allclose(p.belief, b, atol=1e-14)
    with pytest.raises(ImpossibleObservation):
        p.update(0, k3.obs_index("t1"))


@pytest.mark.parametrize("reuse", [True, False])
def test_particle_belief_tracks_the_exact_posterior(k3, reuse):
    n = 20000
    p = POMCP(k3, preset="paper", sims=2000, seed=0, particles=n, reuse=reuse)
    b, x = k3.b0, k3.x0
    for label in ("f1", "f2"):
        a = 0  # the human acts: informative
        p.search()
        x2 = k3.obs_index(label)
        b, _ = update_belief(k3, b, x, a, x2)
        p.update(a, x2)
        x = x2
        # binomial sampling error of the expert fraction; 5 sd
        tol = 5 * math.sqrt(b[1] * (1 - b[1]) / n) + 1e-12
        assert abs(p.belief[1] - b[1]) < tol


def test_particle_reinvigoration_when_rejection_falls_short(k3, monkeypatch):
    from planners import _pomcp_tabular

    monkeypatch.setattr(_pomcp_tabular, "REJECTION_ATTEMPTS", 0)
    n = 20000
    p = POMCP(k3, preset="paper", sims=50, seed=0, particles=n, reuse=False)
    p.search()
    p.update(0, k3.obs_index("f1"))  # no kept particles, no attempts: all reinvigorated
    b, _ = update_belief(k3, k3.b0, k3.x0, 0, k3.obs_index("f1"))
    assert abs(p.belief[1] - b[1]) < 5 * math.sqrt(b[1] * (1 - b[1]) / n)
    with pytest.raises(ParticleDeprivation):
        p.update(0, k3.obs_index("t1"))


def test_generative_particles_and_deprivation(k3):
    model = Generative(k3, exact=False)
    n = 3000
    p = POMCP(model, preset="paper", sims=1000, seed=0, particles=n)
    p.search()
    p.update(0, k3.obs_index("f1"))
    b, _ = update_belief(k3, k3.b0, k3.x0, 0, k3.obs_index("f1"))
    assert abs(p.belief[1] - b[1]) < 5 * math.sqrt(b[1] * (1 - b[1]) / n)
    small = POMCP(model, preset="paper", sims=100, seed=0, particles=50)
    small.search()
    with pytest.raises(ParticleDeprivation):
        small.update(0, k3.obs_index("t1"))


def test_generative_path_runs_the_same_algorithm(k2):
    # The Python path and the compiled path draw differently, so compare distributions: the
    # mean root Q over 12 seeds at 10 000 simulations, two-sample z at 4 standard errors.
    def estimates(model):
        rows = []
        for seed in range(12):
            p = POMCP(model, preset="paper", sims=10_000, seed=seed)
            p.search()
            rows.append(p.root_stats()["q"] + [p.root_stats()["visits"][0] / 10_000])
        return np.array(rows)

    py, nb = estimates(Generative(k2)), estimates(k2)
    se = np.sqrt(py.var(axis=0, ddof=1) / len(py) + nb.var(axis=0, ddof=1) / len(nb))
    assert np.all(np.abs(py.mean(axis=0) - nb.mean(axis=0)) <= 4 * se), (py.mean(0), nb.mean(0))
    p = POMCP(Generative(k2), preset="paper", sims=100, seed=0)
    p.search()
    assert np.allclose(p.belief, k2.b0)


def test_full_state_rollout_follows_the_oracle_policy():
    """A full-state rollout table is read at row x*H + h: from (t1, h) the oracle rollout's
    mean return is the oracle's value, -8.5 for a novice (robot twice) and -6 for an expert
    (human twice)."""
    from games.simple.model import build
    from planners import _pomcp_numba as kernels
    from planners.rollout import oracle_rollout

    model = build(k=2).to_momdp()
    table = oracle_rollout(model)
    assert table.full_state and table.pi.shape == (model.n_obs * model.n_hidden, 2)
    be = POMCP(model, sims=1, rollout=table, preset="paper")._backend
    assert be.ksearch.use_table and be.ksearch.discount == 1.0
    assert np.array_equal(be.ksearch.rollout_cdf,
                          table.for_model(model.n_obs, model.n_actions, model.n_hidden))
    rng = np.random.default_rng(5)
    for h, expected in ((0, -8.5), (1, -6.0)):
        returns = np.array([kernels.rollout(rng, be.kmodel, be.ksearch, model.x0, h, 10)
                            for _ in range(20_000)])
        se = returns.std(ddof=1) / np.sqrt(len(returns))
        assert abs(returns.mean() - expected) < 4 * se
    with pytest.raises(ParameterError, match="observable, hidden"):
        TableRollout(np.zeros(model.n_obs, dtype=np.int64), full_state=True).for_model(
            model.n_obs, model.n_actions, model.n_hidden)
