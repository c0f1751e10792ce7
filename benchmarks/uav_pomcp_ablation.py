"""What carries the MOMDP-POMCP result on UAV: each search ingredient switched on in turn.

Settings (``SETTINGS``): Silver & Veness's POMCP (random rollouts, sample-mean backups), then
leaf value estimates (the fully observable value of the sampled state, QMDP at the root
belief, QMDP at the node's exact belief), QMDP action priors, and DP-UCT Bellman backups over
the known outcome distribution. Every setting, Feng's counter-MDP policy and the exact MOMDP
policy (the belief DP) fly the same episodes: episode i of every policy starts its world
generator from seed (seed, i), in the UAV SA-MOMDP itself (the game's model: the same
distribution as ``games.uav.env``).

Figures per setting and n_f: mean petrol, the paired difference to the MDP policy and to the
exact policy (95% CI over episodes), the *regret* (Σ over decisions of Q*(b, a*) - Q*(b, a)
with the exact Q: an unbiased, low-variance estimate of the shortfall from the optimum), and
ms per episode. Prints one JSON object per (setting, n_f), then a Markdown table.

    python benchmarks/uav_pomcp_ablation.py --episodes 1000 --n-f 2 5 8
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict, replace

import numpy as np

from games.uav.arbiters import solved_belief_dp, solved_counter_mdp
from games.uav.model import HUMAN, UAVParams, cached_momdp, counter_label
from planners.pomcp import POMCP, PRESETS

# (label, POMCPConfig): each ingredient on top of Silver & Veness's search (preset "paper");
# c for the paper setting is the Figure 6 config's.
PAPER, QMDP_DP = PRESETS["paper"], PRESETS["qmdp-dp"]
SETTINGS = [
    ("paper: rollout, mean", replace(PAPER, sims=300, c=300.0)),
    ("+ leaf fo-value", replace(PAPER, sims=300, c=3.0, leaf="fo-value")),
    ("+ leaf qmdp, root belief", replace(PAPER, sims=300, c=3.0, leaf="qmdp",
                                         node_beliefs=False)),
    ("+ leaf qmdp, node beliefs", replace(PAPER, sims=300, c=3.0, leaf="qmdp")),
    ("+ leaf qmdp + priors", replace(PAPER, sims=300, c=3.0, leaf="qmdp", prior="qmdp")),
    ("rollout + bellman", replace(PAPER, sims=300, c=3.0, backup="bellman")),
    ("leaf qmdp + bellman", replace(PAPER, sims=300, c=3.0, leaf="qmdp", backup="bellman")),
    ("qmdp-dp (leaf, priors, bellman)", replace(QMDP_DP, sims=300, c=3.0)),
    ("qmdp-dp, 200 sims", replace(QMDP_DP, sims=200, c=3.0)),
    ("qmdp-dp, 100 sims", replace(QMDP_DP, sims=100, c=3.0)),
    ("qmdp-dp, 30 sims", replace(QMDP_DP, sims=30, c=3.0)),
]


def fly(model, policy, dp, seed: int, episode: int):
    """One episode: (petrol, regret). ``policy(x, b, count) -> action``; ``observe`` hooks
    are inside the policy objects."""
    rng = np.random.default_rng([seed, episode])
    x, h, b, count = model.x0, 0, model.b0.copy(), 0
    petrol = regret = 0.0
    policy.reset()
    from coop_sa.formalism.belief import update_belief
    while not model.terminal[x]:
        a = policy.act(x, b, count)
        q = dp.q(x, float(b[0]))
        regret += float(q.max() - q[a])
        x2, h, r = model.step(x, h, a, rng)
        petrol -= r
        b, _ = update_belief(model, b, x, a, x2)
        count += a == HUMAN
        if not model.terminal[x2]:
            policy.observe(a, x2, b)
        x = x2
    return petrol, regret


class _Exact:
    def __init__(self, dp):
        self.dp = dp

    def reset(self):
        pass

    def act(self, x, b, count):
        return self.dp.action(x, float(b[0]))

    def observe(self, a, x2, b):
        pass


class _MDP:
    def __init__(self, params):
        self.model, self.solution = solved_counter_mdp(params)
        self.n_f = int(params.n_f)
        self.labels = cached_momdp(params).obs_labels

    def reset(self):
        pass

    def act(self, x, b, count):
        label = counter_label(self.labels[x], min(count, self.n_f))
        return int(self.solution.policy[self.model.obs_index(label)])

    def observe(self, a, x2, b):
        pass


class _Search:
    def __init__(self, model, seed, opts):
        self.p = POMCP(model, opts, seed=seed)

    def reset(self):
        self.p.restart()

    def act(self, x, b, count):
        return self.p.search()

    def observe(self, a, x2, b):
        self.p.update(a, x2, belief=b)


def ci95(d: np.ndarray) -> list[float]:
    half = 1.96 * d.std(ddof=1) / np.sqrt(len(d))
    return [float(d.mean() - half), float(d.mean() + half)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=300)
    ap.add_argument("--n-f", type=int, nargs="+", default=[2, 8])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--only", nargs="*", help="setting labels to run (default: all)")
    args = ap.parse_args()
    rows = []
    for n_f in args.n_f:
        params = UAVParams(n_f=n_f)
        model = cached_momdp(params)
        dp = solved_belief_dp(params)
        base = {}
        for name, pol in (("mdp", _MDP(params)), ("exact", _Exact(dp))):
            base[name] = np.array([fly(model, pol, dp, args.seed, i)[0]
                                   for i in range(args.episodes)])
        for label, opts in SETTINGS:
            if args.only and label not in args.only:
                continue
            pol = _Search(model, args.seed, opts)
            t0 = time.perf_counter()
            out = np.array([fly(model, pol, dp, args.seed, i) for i in range(args.episodes)])
            ms = 1000 * (time.perf_counter() - t0) / args.episodes
            petrol, regret = out[:, 0], out[:, 1]
            row = {"setting": label, "options": asdict(opts), "n_f": n_f, "episodes": args.episodes,
                   "petrol": float(petrol.mean()),
                   "vs_mdp": float((petrol - base["mdp"]).mean()),
                   "vs_mdp_ci95": ci95(petrol - base["mdp"]),
                   "vs_exact": float((petrol - base["exact"]).mean()),
                   "vs_exact_ci95": ci95(petrol - base["exact"]),
                   "regret": float(regret.mean()), "regret_ci95": ci95(regret),
                   "ms_per_episode": ms, "mdp_petrol": float(base["mdp"].mean()),
                   "exact_petrol": float(base["exact"].mean())}
            rows.append(row)
            print(json.dumps(row), flush=True)
    print("\n| setting | sims | n_f | petrol vs MDP | vs exact | regret | ms/episode |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r['setting']} | {r['options']['sims']} | {r['n_f']} | "
              f"{r['vs_mdp']:+.2f} [{r['vs_mdp_ci95'][0]:+.2f}, {r['vs_mdp_ci95'][1]:+.2f}] | "
              f"{r['vs_exact']:+.2f} [{r['vs_exact_ci95'][0]:+.2f}, "
              f"{r['vs_exact_ci95'][1]:+.2f}] | {r['regret']:.2f} | "
              f"{r['ms_per_episode']:.1f} |")


if __name__ == "__main__":
    main()
