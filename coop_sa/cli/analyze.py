"""``coop-sa analyze``: what knowing the operator is worth in a model (the ``analysis``
planner of the registry)."""

from __future__ import annotations

import json

from coop_sa.play import registry
from coop_sa.play.models import add_model_arguments, load_model


def register(sub) -> None:
    p = sub.add_parser(
        "analyze", help="exact values of the MOMDP, merged-MDP, oracle and single operators",
        description="Exact expected return at the initial belief of the SA-MOMDP's optimal "
                    "policy, of the merged-profile MDP policy (value iteration) scored in the "
                    "MOMDP, of the oracle that observes every profile, and of each operator "
                    "alone; and the differences oracle - merged MDP (what knowing the "
                    "profiles is worth) and MOMDP - merged MDP (how much of it the belief "
                    "captures).")
    add_model_arguments(p)
    p.add_argument("--horizon", type=int, default=None, help="override the model's horizon")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    analysis = registry.resolve("planners", "analysis")
    result = analysis.analyze(load_model(args.model, args.k, args.param), horizon=args.horizon)
    print(json.dumps(result.to_json()) if args.json else analysis.format_analysis(result))
    return 0
