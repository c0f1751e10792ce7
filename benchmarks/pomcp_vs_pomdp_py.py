"""coop-sa's POMCP against pomdp_py's POMCP on the same problems, budgets and parameters.

Problems: Tiger (pomdp_py's own TigerProblem against our Tiger written as a MOMDP with one
hidden factor, the tiger's side; the observable state is the last growl heard), the simple
k-task SA-MOMDP and the UAV SA-MOMDP (both given to pomdp_py through a thin adapter over the
same tabular model: state (x, h), observation x', terminal states made absorbing with reward 0
since pomdp_py has none). Both planners get the same number of simulations per decision, the
same number of steps per simulation (pomdp_py's ``max_depth`` is set so that it takes as many
steps as our ``depth``), discount and exploration constant. Episodes are driven by the same
seeded environment (our ``TabularMOMDP.step`` with a per-episode seed), the two libraries
alternating repetition by repetition in one process.

Prints one JSON object per problem. Needs the ``bench`` extra (``pip install -e '.[bench]'``);
installs nothing itself. ``--quick`` runs in under a minute.
"""

from __future__ import annotations

import argparse
import bisect
import contextlib
import io
import json
import math
import random
import sys
import time

import numpy as np

from coop_sa.formalism.momdp import TabularMOMDP, from_dense
from planners.pomcp import POMCP


def tiger_momdp(noise: float = 0.15, discount: float = 0.95) -> TabularMOMDP:
    """Tiger as a MOMDP: hidden h = tiger side, observable x = the growl heard last."""
    H, X, A = 2, 3, 3  # h: tiger-left, tiger-right; x: start, heard-left, heard-right
    T = np.zeros((A, X, H, X, H))
    R = np.zeros((A, X, H))
    for x in range(X):
        for h in range(H):
            T[0, x, h, 1 + h, h] = 1 - noise          # listen: hear the right side
            T[0, x, h, 2 - h, h] = noise
            R[0, x, h] = -1.0
            for a in (1, 2):                          # open-left, open-right: reset
                T[a, x, h, 1:, :] = 0.25
                opened_tiger = (a == 1 and h == 0) or (a == 2 and h == 1)
                R[a, x, h] = -100.0 if opened_tiger else 10.0
    return from_dense(T, R, np.zeros(X, dtype=bool), np.array([0.5, 0.5]), discount=discount,
                      obs_labels=("start", "tiger-left", "tiger-right"),
                      hidden_labels=("tiger-left", "tiger-right"),
                      action_labels=("listen", "open-left", "open-right"), name="tiger")


def simple_momdp(k: int) -> TabularMOMDP:
    from games.simple.model import build
    return build(k=k).to_momdp()


def uav_momdp() -> TabularMOMDP:
    from games.uav.model import build_momdp
    return build_momdp(reachable=True)


# pomdp_py side ----------------------------------------------------------------------------
def _pomdp_py_values():
    """pomdp_py State, Observation and Action classes over our integers (hashable, and the
    state immutable: it spares pomdp_py its belief deep copies)."""
    import pomdp_py

    class S(pomdp_py.State):
        def __init__(self, xh):
            self.xh = xh
            self._hash = hash(xh)

        def __hash__(self):
            return self._hash

        def __eq__(self, other):
            return self.xh == other.xh

        def __deepcopy__(self, memo):
            return self

    class Obs(pomdp_py.Observation):
        def __init__(self, x):
            self.x = x

        def __hash__(self):
            return self.x

        def __eq__(self, other):
            return self.x == other.x

    class Act(pomdp_py.Action):
        def __init__(self, a):
            self.a = a

        def __hash__(self):
            return self.a

        def __eq__(self, other):
            return self.a == other.a

    return S, Obs, Act


def _successor_table(model: TabularMOMDP, states: dict) -> dict:
    """(a, x, h) -> (cumulative probabilities, successor states, rewards); a terminal x is
    absorbing with reward 0 (pomdp_py has no terminal states)."""
    table = {}
    for a in range(model.n_actions):
        for x in range(model.n_obs):
            for h in range(model.n_hidden):
                if model.terminal[x]:
                    table[(a, x, h)] = ([1.0], [states[(x, h)]], [0.0])
                    continue
                s = model.entries(a, x, h)
                table[(a, x, h)] = (list(np.cumsum(model.prob[s])),
                                    [states[(int(x2), int(h2))] for x2, h2 in
                                     zip(model.next_x[s], model.next_h[s], strict=True)],
                                    list(model.reward[s]))
    return table


def pomdp_py_tabular_agent(model: TabularMOMDP, n_particles: int):
    """A pomdp_py Agent over the same tabular model (state (x, h), observation x')."""
    import pomdp_py

    S, Obs, Act = _pomdp_py_values()
    X, H, A = model.n_obs, model.n_hidden, model.n_actions
    states = {(x, h): S((x, h)) for x in range(X) for h in range(H)}
    obs = [Obs(x) for x in range(X)]
    actions = [Act(a) for a in range(A)]
    table = _successor_table(model, states)
    last_reward = [0.0]

    class T(pomdp_py.TransitionModel):
        def sample(self, state, action):
            cum, succ, rew = table[(action.a, *state.xh)]
            i = min(bisect.bisect_right(cum, random.random() * cum[-1]), len(cum) - 1)
            last_reward[0] = rew[i]
            return succ[i]

    class Z(pomdp_py.ObservationModel):
        def sample(self, next_state, action):
            return obs[next_state.xh[0]]

    class Rw(pomdp_py.RewardModel):
        def sample(self, state, action, next_state):
            return last_reward[0]  # the reward of the transition just sampled

    class P(pomdp_py.RolloutPolicy):
        def sample(self, state):
            return random.choice(actions)

        def rollout(self, state, history=None):
            return random.choice(actions)

        def get_all_actions(self, state=None, history=None):
            return actions

    def initial_belief():
        hs = np.random.default_rng(0).choice(H, size=n_particles, p=model.b0)
        return pomdp_py.Particles([states[(model.x0, int(h))] for h in hs])

    agent = pomdp_py.Agent(initial_belief(), P(), T(), Z(), Rw())
    return agent, actions, obs, initial_belief


def pomdp_py_tiger_agent(n_particles: int):
    import pomdp_py
    from pomdp_py.problems.tiger.tiger_problem import (
        TigerAction,
        TigerObservation,
        TigerProblem,
    )

    problem = TigerProblem.create("tiger-left", 0.5, 0.15)

    def initial_belief():
        return pomdp_py.Particles.from_histogram(
            pomdp_py.Histogram({s: 0.5 for s in problem.agent.transition_model
                                .get_all_states()}), num_particles=n_particles)

    agent = problem.agent
    agent.set_belief(initial_belief(), prior=True)
    actions = [TigerAction(n) for n in ("listen", "open-left", "open-right")]
    obs = [None, TigerObservation("tiger-left"), TigerObservation("tiger-right")]
    return agent, actions, obs, initial_belief


def pomdp_py_steps_per_sim(depth: int) -> int:
    """pomdp_py's max_depth that gives ``depth`` steps per simulation (it takes
    max_depth + 1 steps in this version: depths 0..max_depth inclusive)."""
    return max(0, depth - 1)


# episodes ---------------------------------------------------------------------------------
def run_coop(model, seeds, steps, sims, depth, c, discount, preset="paper"):
    """Episodes with coop-sa's POMCP: returns, and (simulations, seconds) spent searching."""
    returns, sims_done, plan_time = [], 0, 0.0
    for seed in seeds:
        env = np.random.default_rng(10_000 + seed)
        planner = POMCP(model, sims=sims, depth=depth, c=c, discount=discount, seed=seed,
                        preset=preset)
        x, h = model.x0, int(env.choice(model.n_hidden, p=model.b0))
        g, disc = 0.0, 1.0
        for _ in range(steps):
            if model.terminal[x]:
                break
            t0 = time.perf_counter()
            a = planner.search()
            plan_time += time.perf_counter() - t0
            sims_done += planner.last_sims
            x, h, r = model.step(x, h, a, env)
            g += disc * r
            disc *= discount
            if not model.terminal[x]:
                planner.update(a, x)
        returns.append(g)
    return returns, (sims_done, plan_time)


def direct_rate(model, sims, depth, c, discount, preset="paper", seconds=1.0) -> float:
    """Simulations per second of repeated searches from the initial belief, timed over at
    least ``seconds``: the planner alone, as a user timing ``search()`` would see it."""
    planner = POMCP(model, sims=sims, depth=depth, c=c, discount=discount, seed=0,
                    preset=preset)
    planner.search()
    done, spent = 0, 0.0
    while spent < seconds:
        planner.restart()
        t0 = time.perf_counter()
        planner.search()
        spent += time.perf_counter() - t0
        done += planner.last_sims
    return done / spent


def run_pomdp_py(model, make_agent, seeds, steps, sims, depth, c, discount):
    import pomdp_py

    returns, sims_done, plan_time = [], 0, 0.0
    agent, actions, obs, initial_belief = make_agent()
    for seed in seeds:
        random.seed(seed)
        env = np.random.default_rng(10_000 + seed)
        agent.set_belief(initial_belief(), prior=True)
        agent.tree = None
        agent._history = ()  # a fresh episode (pomdp_py keeps the history on the agent)
        planner = pomdp_py.POMCP(max_depth=pomdp_py_steps_per_sim(depth),
                                 discount_factor=discount, num_sims=sims, planning_time=-1,
                                 exploration_const=c, rollout_policy=agent.policy_model)
        x, h = model.x0, int(env.choice(model.n_hidden, p=model.b0))
        g, disc = 0.0, 1.0
        for _ in range(steps):
            if model.terminal[x]:
                break
            t0 = time.perf_counter()
            action = planner.plan(agent)
            plan_time += time.perf_counter() - t0
            sims_done += planner.last_num_sims
            a = actions.index(action)
            x, h, r = model.step(x, h, a, env)
            g += disc * r
            disc *= discount
            agent.update_history(action, obs[x])
            try:
                with contextlib.redirect_stdout(io.StringIO()):  # its reinvigoration notices
                    planner.update(agent, action, obs[x])
            except ValueError:  # pomdp_py's particle deprivation: start a fresh tree
                agent.tree = None
                agent.set_belief(initial_belief(), prior=True)
        returns.append(g)
    return returns, (sims_done, plan_time)


def mean_ci(xs) -> tuple[float, float]:
    a = np.asarray(xs, dtype=float)
    if len(a) < 2:
        return float(a.mean()), float("nan")
    return float(a.mean()), float(1.96 * a.std(ddof=1) / math.sqrt(len(a)))


def bench(name, model, make_agent, *, sims, depth, steps, episodes, reps, discount, c,
          min_seconds):
    """Alternating repetitions of both libraries on the same seeds; coop-sa with Silver &
    Veness's setting (preset "paper", what pomdp_py implements) for the comparison, and the
    default (preset "qmdp-dp", ``planners.pomcp.DEFAULT_PRESET``) for its own speed and
    return. Rates are total simulations over total search time, with repetitions added until
    each side has searched for at least ``min_seconds``."""
    for preset in ("paper", "qmdp-dp"):  # load the JIT cache
        POMCP(model, sims=1, depth=depth, c=c, discount=discount, preset=preset).search()
    per_rep = max(1, episodes // reps)
    ret = {"coop": [], "pp": [], "dp": []}
    spent = {k: [0, 0.0] for k in ret}
    for rep in range(reps):
        seeds = list(range(rep * per_rep, (rep + 1) * per_rep))
        order = ("coop", "pp", "dp") if rep % 2 == 0 else ("pp", "dp", "coop")
        for who in order:
            if who == "pp":
                r, (n, t) = run_pomdp_py(model, make_agent, seeds, steps, sims, depth, c,
                                         discount)
            else:
                r, (n, t) = run_coop(model, seeds, steps, sims, depth, c, discount,
                                     "paper" if who == "coop" else "qmdp-dp")
            ret[who] += r
            spent[who][0] += n
            spent[who][1] += t
    rep = reps
    while min(spent["coop"][1], spent["dp"][1]) < min_seconds:  # coop-sa is the fast side:
        seeds = list(range(rep * per_rep, (rep + 1) * per_rep))  # more episodes, timed only
        for who, preset in (("coop", "paper"), ("dp", "qmdp-dp")):
            _, (n, t) = run_coop(model, seeds, steps, sims, depth, c, discount, preset)
            spent[who][0] += n
            spent[who][1] += t
        rep += 1
    rate = {k: n / t for k, (n, t) in spent.items()}
    direct = direct_rate(model, sims, depth, c, discount, "paper", min_seconds)
    direct_dp = direct_rate(model, sims, depth, c, discount, "qmdp-dp", min_seconds)
    cm, cci = mean_ci(ret["coop"])
    pm, pci = mean_ci(ret["pp"])
    dm, dci = mean_ci(ret["dp"])
    return {"problem": name, "sims_per_decision": sims, "depth": depth, "discount": discount,
            "c": c, "episodes": len(ret["coop"]), "steps_per_episode": steps, "reps": reps,
            "timed_seconds": {k: round(t, 2) for k, (_, t) in spent.items()},
            "coop_sa_sims_per_s": round(rate["coop"], 1),
            "coop_sa_direct_sims_per_s": round(direct, 1),
            "pomdp_py_sims_per_s": round(rate["pp"], 1),
            "sims_per_s_ratio": round(rate["coop"] / rate["pp"], 2),
            "coop_sa_ms_per_search": round(1e3 * sims / rate["coop"], 4),
            "pomdp_py_ms_per_search": round(1e3 * sims / rate["pp"], 4),
            "coop_sa_return": round(cm, 4), "coop_sa_return_ci95": round(cci, 4),
            "pomdp_py_return": round(pm, 4), "pomdp_py_return_ci95": round(pci, 4),
            "returns_overlap_ci95": bool(abs(cm - pm) <= cci + pci),
            "qmdp_dp_sims_per_s": round(rate["dp"], 1),
            "qmdp_dp_direct_sims_per_s": round(direct_dp, 1),
            "qmdp_dp_vs_paper_sims_ratio": round(rate["dp"] / rate["coop"], 3),
            "qmdp_dp_return": round(dm, 4), "qmdp_dp_return_ci95": round(dci, 4)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small budgets, under a minute")
    ap.add_argument("--problems", default="tiger,simple,uav",
                    help="comma-separated: tiger, simple, uav (default all)")
    ap.add_argument("--sims", type=int, default=None, help="simulations per decision")
    ap.add_argument("--episodes", type=int, default=None)
    ap.add_argument("--reps", type=int, default=None, help="alternating repetitions")
    ap.add_argument("--k", type=int, default=3, help="tasks of the simple SA-MOMDP")
    ap.add_argument("--particles", type=int, default=1000, help="pomdp_py's particles")
    ap.add_argument("--min-seconds", type=float, default=None,
                    help="least search time per side and problem (default 2; --quick: 0.5)")
    args = ap.parse_args(argv)
    try:
        import pomdp_py  # noqa: F401
    except ImportError:
        print("pomdp_py is not installed: pip install -e '.[bench]'", file=sys.stderr)
        return 2
    quick = args.quick
    sims = args.sims or (200 if quick else 1000)
    episodes = args.episodes or (8 if quick else 40)
    reps = args.reps or (2 if quick else 4)
    min_seconds = args.min_seconds or (0.5 if quick else 2.0)
    for name in args.problems.split(","):
        name = name.strip()
        if name == "tiger":
            model = tiger_momdp()
            row = bench("tiger", model, lambda: pomdp_py_tiger_agent(args.particles),
                        sims=sims, depth=20, steps=5, episodes=episodes,
                        reps=reps, discount=0.95, c=110.0, min_seconds=min_seconds)
        elif name == "simple":
            model = simple_momdp(args.k)
            lo, hi = model.reward_range()
            row = bench(f"simple-k{args.k}", model,
                        lambda m=model: pomdp_py_tabular_agent(m, args.particles),
                        sims=sims, depth=args.k, steps=args.k, episodes=episodes * 4,
                        reps=reps, discount=1.0, c=hi - lo, min_seconds=min_seconds)
        elif name == "uav":
            try:
                model = uav_momdp()
            except ImportError as exc:  # pragma: no cover - the UAV model is optional
                print(json.dumps({"problem": "uav", "skipped": str(exc)}))
                continue
            lo, hi = model.reward_range()
            depth = 40
            row = bench("uav", model, lambda m=model: pomdp_py_tabular_agent(m, args.particles),
                        sims=sims, depth=depth, steps=5 if quick else 10,
                        episodes=max(2, episodes // 8), reps=reps, discount=1.0, c=hi - lo,
                        min_seconds=min_seconds)
        else:
            print(f"unknown problem {name!r}", file=sys.stderr)
            return 2
        print(json.dumps(row), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
