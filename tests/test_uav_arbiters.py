"""The model-based UAV arbiters: MDP-VI, oracle, the exact belief DP, the exact belief tree
and POMCP, in the game and against exact values."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from coop_sa.errors import ParameterError
from coop_sa.play.episode import policy_rngs, run_episode
from games.uav.arbiters import (
    solved_belief_dp,
    uav_exact_arbiter,
    uav_mdp_vi_arbiter,
    uav_momdp_dp_arbiter,
    uav_oracle_arbiter,
    uav_pomcp_arbiter,
    uav_qmdp_arbiter,
)
from games.uav.env import raw_env
from games.uav.model import UAVParams, cached_momdp
from operators.uav import UAVAuto, UAVHuman
from planners.exact import solve_exact
from planners.value_iteration import fully_observable_values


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
    arb = uav_mdp_vi_arbiter(game_params=gp)
    for seed in range(30):
        r = run_episode(raw_env(**gp), arb, ops(gp), seed)
        steps = [s for s in r.steps if s.agent != "arbiter_0"]
        human_photos = [i for i, c in enumerate(r.choices) if c == 0 and steps[i].action == 4]
        assert len(human_photos) <= 1
    arb.reset(np.random.default_rng(0), 2)
    assert arb.act("W2|10") == 0


def test_oracle_reads_the_privileged_truth():
    """The oracle acts on the game's current_profiles() (handed over by attach_privileged);
    a host that does not hand the game over gets a line saying the truth is missing."""
    gp = {"n_f": 3}
    arb = uav_oracle_arbiter(game_params=gp)
    e = raw_env(**gp)
    r = run_episode(e, arb, ops(gp), 5)
    assert r.info["completed"] and arb.belief is None
    assert arb.updater.true_hidden() == ["normal", "fatigued"].index(r.info["final_fatigue"])
    lone = uav_oracle_arbiter(game_params=gp)
    lone.reset(policy_rngs(5, ["arbiter_0", "human_0", "auto_0"])["arbiter_0"], 2)
    with pytest.raises(ParameterError, match="does not tell the true profile"):
        lone.act("W1|0000")


def test_oracle_and_belief_dp_values_match_simulation():
    """Exact expected petrol (oracle VI; the belief DP) against 2000 simulated episodes: the
    exact value must lie in a 99.9% CI of the simulated mean (two checks)."""
    gp = {"n_f": 4}
    p = UAVParams(n_f=4)
    model = cached_momdp(p)
    oracle_vi = fully_observable_values(model)
    dp = solved_belief_dp(p)
    exact = {"oracle": -oracle_vi.V[0, model.x0 * 2], "dp": -dp.value(dp.m.x0, 1.0)}
    e = raw_env(**gp)
    for name, arb in (("oracle", uav_oracle_arbiter(game_params=gp)),
                      ("dp", uav_momdp_dp_arbiter(game_params=gp))):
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
    arb = uav_exact_arbiter(game_params=gp, horizon=24)
    dp_arb = uav_momdp_dp_arbiter(game_params=gp)
    e = raw_env(**gp)
    for seed in range(20):
        a = run_episode(e, arb, ops(gp), seed)
        b = run_episode(e, dp_arb, ops(gp), seed)
        assert a.choices == b.choices
        assert set(arb.belief) == {"human=normal", "human=fatigued"}


def test_pomcp_arbiter_runs_and_keeps_the_exact_belief():
    gp = {"n_f": 3}
    arb = uav_pomcp_arbiter(game_params=gp, sims=50, c=300.0, rollout="photo-human")
    e = raw_env(**gp)
    r1 = run_episode(e, arb, ops(gp), 11)
    r2 = run_episode(e, arb, ops(gp), 11)
    assert r1.choices == r2.choices and r1.info["completed"]     # seeded, reset per episode
    b = arb.belief
    assert b["human=normal"] + b["human=fatigued"] == pytest.approx(1.0)


def test_pomcp_matches_the_exact_value_on_the_tiny_map(tiny):
    """Where the exact solver runs: POMCP's mean petrol is within the 95% CI of the exact
    optimal expected petrol (2000 episodes)."""
    gp = {"map": tiny, "n_f": 3}
    dp = solved_belief_dp(UAVParams(map=tiny, n_f=3))
    exact = -dp.value(dp.m.x0, 1.0)
    arb = uav_pomcp_arbiter(game_params=gp, sims=1000, c=300.0, rollout="photo-human")
    e = raw_env(**gp)
    petrol = [run_episode(e, arb, ops(gp), s).info["petrol"] for s in range(2000)]
    m, half = mean_ci(petrol)
    assert abs(m - exact) <= half, (m, half, exact)


# Values of the hand-built UAV model this SASystem composition replaced (commit 9b2e85b), on
# the default map: the belief DP's V and Q at the start (b = normal), Q at W2 with W1 done
# and P(normal) = 0.7, the oracle's V_FO(start, normal) and Feng's counter MDP's V(start).
OLD_VALUES = {
    1: (-1203.333333333333, (-1203.333333333333, -1203.3333333333333),
        (-755.9999999999999, -756.0)),
    2: (-1196.5325763892588, (-1196.5325763892588, -1197.0220472304482),
        (-753.4533181899345, -753.9556000102034)),
    5: (-1185.8134865535874, (-1185.8134865535874, -1188.3671822632787),
        (-749.0876310996142, -750.9736901813269)),
    13: (-1177.1638847323811, (-1177.1638847323811, -1181.7009121994724),
         (-746.8013358100714, -749.473106782156)),
}
OLD_ORACLE_AND_COUNTER = {1: (-1194.3402316843278, -1203.3333333333326),
                          5: (-1177.9882559206824, -1169.8943333333332),
                          13: (-1172.8026292399434, -1168.8888891349834)}


@pytest.mark.parametrize("n_f", [1, 2, 5, pytest.param(13, marks=pytest.mark.slow)])
def test_belief_dp_values_unchanged_by_the_sasystem_model(n_f):
    p = UAVParams(n_f=n_f)
    dp = solved_belief_dp(p)
    v, q0, qm = OLD_VALUES[n_f]
    x0 = dp.m.x0
    assert dp.value(x0, 1.0) == pytest.approx(v, abs=1e-9)
    np.testing.assert_allclose(dp.q(x0, 1.0), q0, atol=1e-9, rtol=0)
    np.testing.assert_allclose(dp.q(dp.m.obs_index("W2|1000"), 0.7), qm, atol=1e-9, rtol=0)
    if n_f in OLD_ORACLE_AND_COUNTER:
        from games.uav.arbiters import CounterMDPPolicy

        oracle, counter = OLD_ORACLE_AND_COUNTER[n_f]
        assert fully_observable_values(dp.m).V[0, x0 * 2] == pytest.approx(oracle, abs=1e-9)
        c = CounterMDPPolicy(p)
        assert c.solution.V[c.mdp.x0] == pytest.approx(counter, abs=1e-9)


def test_qmdp_arbiter_plays_and_lies_between_the_mdp_and_the_oracle_at_its_start():
    """QMDP's Q at the start is the prior-weighted Q_FO (b0 = normal: the oracle's Q)."""
    gp = {"n_f": 5}
    arb = uav_qmdp_arbiter(game_params=gp)
    r = run_episode(raw_env(**gp), arb, ops(gp), 2)
    assert r.info["completed"] and r.info["model_mismatches"] == 0
    m = cached_momdp(UAVParams(n_f=5))
    fo = fully_observable_values(m).Q[0]
    _, q = arb.policy.act(m.x0, np.array([1.0, 0.0]), 0)
    np.testing.assert_allclose(q, fo[:, m.x0 * 2])
    _, q = arb.policy.act(m.x0, np.array([0.25, 0.75]), 0)
    np.testing.assert_allclose(q, 0.25 * fo[:, m.x0 * 2] + 0.75 * fo[:, m.x0 * 2 + 1])


def test_arbiter_arguments_reach_the_arbiter(tiny):
    """--arbiter-arg on_mismatch=keep reaches the updater, not the UAV parameter check; an
    unknown keyword is refused naming the arbiter."""
    from coop_sa.errors import PluginError
    from coop_sa.play import registry

    arb = registry.build("arbiters", "uav-pomcp", {"on_mismatch": "keep", "sims": 20},
                         {"n_f": 3})
    arb.reset(np.random.default_rng(0), 2)
    assert arb.updater.on_mismatch == "keep"
    for name in ("uav-qmdp", "uav-mdp-vi", "uav-momdp-dp", "uav-exact"):
        built = registry.build("arbiters", name, {"on_mismatch": "prior"},
                               {"n_f": 3, "map": tiny})
        assert built.make_updater(built.model).on_mismatch == "prior"
    with pytest.raises(PluginError, match="uav-mdp-vi.*rejected.*bogus"):
        registry.build("arbiters", "uav-mdp-vi", {"bogus": 1}, {"n_f": 3})
    with pytest.raises(ParameterError, match="on_mismatch must be one of"):
        registry.build("arbiters", "uav-pomcp", {"on_mismatch": "ignore"}, {"n_f": 3})
