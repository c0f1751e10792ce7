"""The UAV models against the game and against hand-derived values."""

from __future__ import annotations

from collections import Counter, defaultdict

import numpy as np
import pytest

from coop_sa.errors import ParameterError
from games.uav.env import raw_env
from games.uav.model import UAVParams, build_counter_mdp, build_momdp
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
    assert m.n_obs == 13 * 16 and m.hidden_labels == ("human=normal", "human=fatigued")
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


def _hand_composed(params: UAVParams, reachable: bool) -> set:
    """The UAV SA-MOMDP as it was built by hand before it went through SASystem: every
    (a, x, h, x', h', p, r), from the flying policies, the skills and the fatigue chain."""
    from collections import deque

    from games.uav.grid import MOVES
    from games.uav.world import PHOTO, ShortestPathPolicy

    the_map, human = params.load_map(), params.human_skill()
    fly, n = ShortestPathPolicy(the_map), the_map.n_waypoints
    full = 2 ** n - 1

    def outcomes(cell, mask, a, h):
        act = fly.plan(cell, tuple(mask >> i & 1 for i in range(n)))
        if act == PHOTO:
            q = human.p_good(h) if a == 0 else params.p_good_auto
            w = the_map.waypoint_at(cell)
            return [((cell, mask | 1 << w), q, -params.photo_cost),
                    ((cell, mask), 1 - q, -params.photo_cost)]
        return [(((cell[0] + MOVES[act][1], cell[1] + MOVES[act][2]), mask), 1.0,
                 -params.move_cost)]

    def fatigue(h, a):
        f, r = human.fatigue_rate, human.recovery
        if a == 0:
            return [(0, 1 - f), (1, f)] if h == 0 else [(1, 1.0)]
        return [(0, r), (1, 1 - r)] if h == 1 else [(0, 1.0)]

    states = [(c, m) for c in the_map.cells() for m in range(full + 1)]
    if reachable:
        seen, todo = {(the_map.start, 0)}, deque([(the_map.start, 0)])
        while todo:
            s = todo.popleft()
            for a in (0, 1):
                for s2, _, _ in ([] if s[1] == full else outcomes(*s, a, 0)):
                    if s2 not in seen:
                        seen.add(s2)
                        todo.append(s2)
        states = sorted(seen)
    label = {s: f"{the_map.cell_name(s[0])}|" + "".join(str(s[1] >> i & 1) for i in range(n))
             for s in states}
    out: dict = {}
    for a in (0, 1):
        for s in (s for s in states if s[1] != full):
            for h in (0, 1):
                for s2, p_env, r in outcomes(*s, a, h):
                    for h2, p_h in fatigue(h, a):
                        if p_env * p_h > 0:
                            key = (a, label[s], h, label[s2], h2, r)
                            out[key] = out.get(key, 0.0) + p_env * p_h
    return {(*k, round(p, 12)) for k, p in out.items()}


@pytest.mark.parametrize("params", [{"n_f": 5}, {"n_f": 1}, {"n_f": 13, "recovery": 0.1},
                                    {"n_f": 3, "p_good_auto": 0.5, "move_cost": 7}])
@pytest.mark.parametrize("reachable", [False, True])
def test_composed_model_equals_the_hand_built_one(params, reachable):
    """The SASystem composition gives the old hand-built model, transition by transition."""
    p = UAVParams(**params)
    m = build_momdp(p, reachable=reachable)
    got = set()
    for a in range(2):
        for x in range(m.n_obs):
            for h in range(2):
                s = m.entries(a, x, h)
                got.update((a, m.obs_labels[x], h, m.obs_labels[int(x2)], int(h2), float(r),
                            round(float(q), 12))
                           for x2, h2, q, r in zip(m.next_x[s], m.next_h[s], m.prob[s],
                                                   m.reward[s], strict=True))
    assert got == _hand_composed(p, reachable)
    assert m.obs_labels[m.x0] == "W1|0000" and m.b0.tolist() == [1.0, 0.0]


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
