"""The UAV models against the game and against hand-derived values."""

from __future__ import annotations

from collections import Counter, defaultdict

import numpy as np
import pytest

from coop_sa.errors import ParameterError
from games.uav import raw_env
from games.uav_model import UAVParams, build_counter_mdp, build_momdp
from operators.uav import UAVAuto, UAVHuman
from planners.value_iteration import value_iteration

TINY = "start: W1\n1.2\n"          # W1, one free cell, W2


@pytest.fixture()
def tiny_map(tmp_path):
    path = tmp_path / "tiny.txt"
    path.write_text(TINY)
    return str(path)


def test_sizes_and_labels():
    m = build_momdp({"n_f": 3})
    assert m.n_obs == 13 * 16 and m.hidden_labels == ("normal", "fatigued")
    assert m.action_labels == ("human", "auto")
    assert m.obs_labels[m.x0] == "W1|0000" and m.b0.tolist() == [1.0, 0.0]
    assert m.terminal.sum() == 13            # every free cell with all four flags set
    r = build_momdp({"n_f": 3}, reachable=True)
    assert set(r.obs_labels) <= set(m.obs_labels) and r.n_obs < m.n_obs
    d = build_counter_mdp({"n_f": 3})
    assert d.n_obs == m.n_obs * 4 and d.obs_labels[d.x0] == "W1|0000|c=0"


def test_photo_and_fatigue_rows_by_hand():
    p = UAVParams(n_f=2)
    f = 1 - 0.5 ** 0.5
    m = build_momdp(p)
    x = m.obs_index("W1|0000")
    done = m.obs_index("W1|1000")
    t = m.dense_transition()
    # human, normal: good photo 0.9 (profile before the step), fatigue f, 20 petrol
    assert t[0, x, 0, done, 0] == pytest.approx(0.9 * (1 - f))
    assert t[0, x, 0, done, 1] == pytest.approx(0.9 * f)
    assert t[0, x, 0, x, 1] == pytest.approx(0.1 * f)
    assert t[0, x, 1, done, 1] == pytest.approx(0.3)          # fatigued stays fatigued
    assert t[1, x, 0, done, 0] == pytest.approx(0.6)          # autonomy: no fatigue
    assert m.expected_reward()[:, x].tolist() == [[-20.0, -20.0], [-20.0, -20.0]]
    move = m.obs_index("W1|1000")
    assert m.expected_reward()[1, move, 0] == -60.0


def _transition_counts(n_f: int, episodes: int):
    """(x, h, a) -> Counter of (x', h') from the game, with a random arbiter."""
    e = raw_env(n_f=n_f)
    ops = {"human_0": UAVHuman(), "auto_0": UAVAuto()}
    rng = np.random.default_rng(123)
    counts: dict = defaultdict(Counter)
    for seed in range(episodes):
        e.reset(seed=seed)
        while not (e.terminations["arbiter_0"] or e.truncations["arbiter_0"]):
            x, h = e.abstract_state(), e.true_fatigue()
            a = int(rng.integers(2))
            e.step(a)
            agent = e.agent_selection
            e.step(ops[agent].act(e.observe(agent)))
            counts[(x, h, a)][(e.abstract_state(), e.true_fatigue())] += 1
    return counts


def test_momdp_transitions_match_game_frequencies():
    """Every (x, h, a) seen >= 100 times: each successor's frequency is within 5 standard
    errors of the model's probability (a few hundred comparisons, so a false alarm has
    probability < 1e-3), and the game never produces a successor the model excludes."""
    m = build_momdp({"n_f": 2})
    counts = _transition_counts(2, 1500)
    checked = 0
    for (xl, h, a), succ in counts.items():
        x = m.obs_index(xl)
        s = m.entries(a, x, h)
        model = {(m.obs_labels[x2], int(h2)): p
                 for x2, h2, p in zip(m.next_x[s], m.next_h[s], m.prob[s], strict=True)}
        assert set(succ) <= set(model), (xl, h, a, succ, model)
        n = sum(succ.values())
        if n < 100:
            continue
        for key, p in model.items():
            se = np.sqrt(p * (1 - p) / n)
            assert abs(succ[key] / n - p) <= 5 * se + 1e-12, (xl, h, a, key, succ[key], n, p)
            checked += 1
    assert checked > 50


def test_counter_mdp_values_by_hand(tiny_map):
    """Map W1 . W2 (2 moves), n_f = 1: the human is normal for its first step only.
    W2 with c = 0: human photo -20 + 0.1 * (-100/3) = -70/3 (autonomy: -100/3).
    W1 with c = 0: the autonomy's photo, (-20 + 0.6 * (-120 - 70/3)) / 0.6 = -530/3, and the
    human's, -20 + 0.9 * (-120 - 100/3) + 0.1 * (-100/3 - 120 - 100/3) = -530/3, tie."""
    d = build_counter_mdp({"map": tiny_map, "n_f": 1})
    vi = value_iteration(d)
    x0 = d.obs_index("W1|00|c=0")
    assert vi.V[x0] == pytest.approx(-530 / 3)
    assert vi.Q[:, x0] == pytest.approx([-530 / 3, -530 / 3])
    w2 = d.obs_index("W2|10|c=0")
    assert vi.V[w2] == pytest.approx(-70 / 3) and vi.policy[w2] == 0
    assert vi.V[d.obs_index("W2|10|c=1")] == pytest.approx(-100 / 3)
    assert vi.policy[d.obs_index("W2|10|c=1")] == 1
    move = d.obs_index("r0c1|10|c=0")                 # the human's move would use up c
    assert vi.Q[1, move] == pytest.approx(-60 - 70 / 3)
    assert vi.Q[0, move] == pytest.approx(-60 - 100 / 3)


def test_oracle_mdp_by_hand(tiny_map):
    """Seen fatigue: a normal human at W2 is worth -20 + 0.1 * V(W2, after) where the human
    stays normal with 1 - p = 1/2 (n_f = 1) and then keeps taking photos while normal."""
    m = build_momdp({"map": tiny_map, "n_f": 1})
    full = m.with_initial_hidden(0).fully_observable()
    vi = value_iteration(full)
    w2 = m.obs_index("W2|10")
    # V_N = -20 + 0.1 * (0.5 V_N + 0.5 V_F), V_F = max(-20/0.3, -20/0.6) = -100/3
    v_n = (-20 + 0.05 * (-100 / 3)) / (1 - 0.05)
    assert vi.V[w2 * 2 + 0] == pytest.approx(v_n)
    assert vi.V[w2 * 2 + 1] == pytest.approx(-100 / 3)


def test_counter_mdp_needs_integer_n_f():
    with pytest.raises(ParameterError, match="integer n_f"):
        build_counter_mdp({"n_f": 2.5})
