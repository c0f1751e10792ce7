"""The model-based UAV arbiters: MDP-VI, oracle, the exact belief DP, the exact belief tree
and POMCP, in the game and against exact values."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from coop_sa.episode import policy_rngs, run_episode
from games.uav import raw_env
from games.uav_model import UAVParams, cached_momdp
from operators.uav import UAVAuto, UAVHuman
from planners.arbiters import (
    BeliefDPArbiter,
    ExactArbiter,
    MDPVIArbiter,
    OracleArbiter,
    OracleOutOfSync,
    POMCPArbiter,
    solved_belief_dp,
    solved_oracle_mdp,
)
from planners.exact import solve_exact


@pytest.fixture()
def tiny(tmp_path):
    path = tmp_path / "tiny.txt"
    path.write_text("start: W1\n1.2\n")
    return str(path)


def ops(params):
    return {"human_0": UAVHuman(game_params=params), "auto_0": UAVAuto(game_params=params)}


def mean_ci(values):
    v = np.asarray(values, dtype=float)
    return v.mean(), stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))


def test_mdp_vi_arbiter_counts_human_steps(tiny):
    """n_f = 1 on W1 . W2: after the human's one fresh step the counter says fatigued, so the
    human takes at most one photo (where the MDP is indifferent, e.g. moves once c = n_f,
    value iteration's tie-break may still pick the human); at W2 with c = 0 it is the
    human's turn."""
    gp = {"map": tiny, "n_f": 1}
    arb = MDPVIArbiter(game_params=gp)
    for seed in range(30):
        r = run_episode(raw_env(**gp), arb, ops(gp), seed)
        steps = [s for s in r.steps if s.agent != "arbiter_0"]
        human_photos = [i for i, c in enumerate(r.choices) if c == 0 and steps[i].action == 4]
        assert len(human_photos) <= 1
    arb.reset(np.random.default_rng(0), 2)
    assert arb.act("W2|10") == 0


def test_oracle_shadow_world_equals_the_attached_truth():
    gp = {"n_f": 3}
    e = raw_env(**gp)
    shadow, attached = OracleArbiter(game_params=gp), OracleArbiter(game_params=gp)
    attached.attach(e)
    for seed in range(40):
        a = run_episode(e, shadow, ops(gp), seed)
        b = run_episode(e, attached, ops(gp), seed)
        assert a.choices == b.choices and a.info == b.info


def test_oracle_detects_a_world_it_does_not_know():
    gp = {"n_f": 3}
    arb = OracleArbiter(game_params=gp)
    arb.reset(policy_rngs(5, ["arbiter_0", "human_0", "auto_0"])["arbiter_0"], 2)
    with pytest.raises(OracleOutOfSync):
        arb.act("W2|1000")


def test_oracle_and_belief_dp_values_match_simulation():
    """Exact expected petrol (oracle VI; the belief DP) against 2000 simulated episodes: the
    exact value must lie in a 99.9% CI of the simulated mean (two checks)."""
    gp = {"n_f": 4}
    p = UAVParams(n_f=4)
    model, oracle_vi = solved_oracle_mdp(p)
    dp = solved_belief_dp(p)
    exact = {"oracle": -oracle_vi.V[model.x0], "dp": -dp.value(dp.m.x0, 1.0)}
    e = raw_env(**gp)
    for name, arb in (("oracle", OracleArbiter(game_params=gp)),
                      ("dp", BeliefDPArbiter(game_params=gp))):
        petrol = [run_episode(e, arb, ops(gp), s).info["petrol"] for s in range(2000)]
        m, _ = mean_ci(petrol)
        half = stats.t.ppf(0.9995, len(petrol) - 1) * np.std(petrol, ddof=1) / np.sqrt(2000)
        assert abs(m - exact[name]) <= half, (name, m, exact[name], half)
    assert exact["oracle"] < exact["dp"]           # knowing the fatigue can only help


def test_belief_dp_equals_the_exact_belief_tree(tiny):
    """On W1 . W2 the generic exact solver (planners.exact, horizon 24) gives the belief DP's
    value up to the horizon truncation (which can only make the value higher)."""
    for n_f in (1, 2, 5):
        p = UAVParams(map=tiny, n_f=n_f)
        dp = solved_belief_dp(p)
        tree = solve_exact(cached_momdp(p, True), horizon=24)
        v = dp.value(dp.m.x0, 1.0)
        assert 0 <= tree.value - v <= 1e-3, (n_f, tree.value, v)
        assert tree.q == pytest.approx(dp.q(dp.m.x0, 1.0), abs=1e-3)


def test_exact_arbiter_plays_the_tiny_map(tiny):
    gp = {"map": tiny, "n_f": 2}
    arb = ExactArbiter(game_params=gp, horizon=24)
    dp_arb = BeliefDPArbiter(game_params=gp)
    e = raw_env(**gp)
    for seed in range(20):
        a = run_episode(e, arb, ops(gp), seed)
        b = run_episode(e, dp_arb, ops(gp), seed)
        assert a.choices == b.choices
        assert set(arb.belief) == {"normal", "fatigued"}


def test_pomcp_arbiter_runs_and_keeps_the_exact_belief():
    gp = {"n_f": 3}
    arb = POMCPArbiter(game_params=gp, sims=50, c=300.0, rollout="photo-human")
    e = raw_env(**gp)
    r1 = run_episode(e, arb, ops(gp), 11)
    r2 = run_episode(e, arb, ops(gp), 11)
    assert r1.choices == r2.choices and r1.info["completed"]     # seeded, reset per episode
    b = arb.belief
    assert b["normal"] + b["fatigued"] == pytest.approx(1.0)


def test_pomcp_matches_the_exact_value_on_the_tiny_map(tiny):
    """Where the exact solver runs: POMCP's mean petrol is within the 95% CI of the exact
    optimal expected petrol (2000 episodes)."""
    gp = {"map": tiny, "n_f": 3}
    dp = solved_belief_dp(UAVParams(map=tiny, n_f=3))
    exact = -dp.value(dp.m.x0, 1.0)
    arb = POMCPArbiter(game_params=gp, sims=1000, c=300.0, rollout="photo-human")
    e = raw_env(**gp)
    petrol = [run_episode(e, arb, ops(gp), s).info["petrol"] for s in range(2000)]
    m, half = mean_ci(petrol)
    assert abs(m - exact) <= half, (m, half, exact)
