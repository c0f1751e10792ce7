"""``coop-sa solve``: solve a model at its initial belief with one of the planners."""

from __future__ import annotations

import json
import time

import numpy as np

from coop_sa.limits import MAX_HORIZON, check_integer, seed_argument
from coop_sa.play import registry
from coop_sa.play.models import add_model_arguments, load_model


def register(sub) -> None:
    p = sub.add_parser("solve", help="solve a model (exact, value iteration or POMCP)",
                       description="Solve MODEL at its initial belief and print the value, the "
                                   "first action and the Q value of every action.")
    add_model_arguments(p)
    p.add_argument("--planner", choices=["exact", "vi", "pomcp"], default="exact",
                   help="exact belief-tree solver (default), value iteration on the SA-MDP, "
                        "or POMCP")
    p.add_argument("--mdp", choices=["merged", "observed"], default="merged",
                   help="vi only: which SA-MDP — hidden profiles merged into one by the prior "
                        "(the paper's MDP baseline; default) or observed (Def 7; an oracle)")
    p.add_argument("--horizon", type=int, default=None,
                   help="exact/vi: override the model's horizon")
    p.add_argument("--sims", type=int, default=None,
                   help="pomcp: simulations (default 10000 if --seconds is not given)")
    p.add_argument("--seconds", type=float, default=None, help="pomcp: time budget")
    p.add_argument("--seed", type=seed_argument, default=0,
                   help="pomcp: random seed (default 0)")
    p.add_argument("--c", type=float, default=None,
                   help="pomcp: UCB1 exploration constant (default: the reward range)")
    p.add_argument("--depth", type=int, default=None,
                   help="pomcp: maximum search depth (default: horizon or discount-based)")
    p.add_argument("--preset", choices=["paper", "qmdp-dp"], default=None,
                   help="pomcp: search setting — qmdp-dp (QMDP leaves and priors, Bellman "
                        "backups; default, as for the POMCP arbiters: docs/pomcp.md) or "
                        "paper (Silver & Veness: rollouts, mean backups)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _q_dict(model, q) -> dict:
    return {lab: (None if not np.isfinite(v) else float(v))
            for lab, v in zip(model.action_labels, q, strict=True)}


def run(args) -> int:
    if args.horizon is not None:
        check_integer(args.horizon, "--horizon", 1, MAX_HORIZON)
    system = load_model(args.model, args.k, args.param)
    model = system.to_momdp()
    start = time.perf_counter()
    if args.planner == "exact":
        sol = registry.resolve("planners", "exact").solve_exact(model, horizon=args.horizon)
        out = {"planner": "exact", "model": model.name, "value": sol.value,
               "first_action": model.action_labels[sol.first_action], "q": _q_dict(model, sol.q),
               "belief_nodes": sol.n_nodes}
    elif args.planner == "vi":
        out = _solve_vi(system, model, args)
    else:
        pomcp = registry.resolve("planners", "pomcp")
        preset = pomcp.DEFAULT_PRESET if args.preset is None else args.preset
        sims = args.sims if (args.sims is not None or args.seconds is not None) else 10_000
        planner = pomcp.POMCP(model, sims=sims, seconds=args.seconds, seed=args.seed, c=args.c,
                              depth=args.depth, preset=preset)
        action = planner.search()
        stats = planner.root_stats()
        out = {"planner": "pomcp", "model": model.name, "first_action": model.action_labels[action],
               "value": float(stats["q"][action]), "q": _q_dict(model, stats["q"]),
               "visits": {lab: int(n) for lab, n in zip(model.action_labels, stats["visits"],
                                                        strict=True)},
               "sims": int(stats["sims"]), "seed": args.seed, "preset": preset}
    out["seconds"] = round(time.perf_counter() - start, 6)
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{out['model']} ({out['planner']}): value {out['value']:.6g}, "
              f"first action {out['first_action']}")
        for lab, q in out["q"].items():
            extra = f"  visits {out['visits'][lab]}" if "visits" in out else ""
            print(f"  Q({lab}) = {'untried' if q is None else f'{q:.6g}'}{extra}")
        if "value_in_momdp" in out:
            print(f"  this MDP policy's expected return in the MOMDP: {out['value_in_momdp']:.6g}")
    return 0


def _solve_vi(system, model, args) -> dict:
    vi = registry.resolve("planners", "vi")
    if args.mdp == "merged":
        mdp = system.merged().to_mdp()
        res = vi.value_iteration(mdp, horizon=args.horizon)
        q = vi.vi_scores(res, mdp.x0, 0)
        out = {"planner": "vi", "mdp": "merged", "model": mdp.name, "value": float(q.max()),
               "first_action": mdp.action_labels[int(np.argmax(q))], "q": _q_dict(mdp, q),
               "iterations": res.iterations}
        if mdp.n_obs == model.n_obs:  # same observable states: score the policy in the MOMDP
            out["value_in_momdp"] = vi.evaluate_markov_policy(model, res, horizon=args.horizon)
        return out
    # observed: Def 7, every profile visible; the value at b0 is the oracle's expectation
    analysis = registry.resolve("planners", "analysis")
    per_profile = analysis.oracle_values(model, horizon=args.horizon)
    for d in per_profile.values():
        d["q"] = _q_dict(model, d["q"])
    total = sum(d["prior"] * d["value"] for d in per_profile.values())
    best = max(per_profile.values(), key=lambda d: d["prior"])
    return {"planner": "vi", "mdp": "observed", "model": f"{model.name}[observed]",
            "value": total, "first_action": best["first_action"], "q": best["q"],
            "per_profile": per_profile}
