"""``coop-sa policy``: print the optimal history-dependent policy as a tree."""

from __future__ import annotations

from coop_sa.play import registry
from coop_sa.play.models import add_model_arguments, load_model


def register(sub) -> None:
    p = sub.add_parser("policy", help="print the exact optimal history-dependent policy",
                       description="Solve MODEL exactly and print its optimal policy as a tree "
                                   "of observations, beliefs and actions (Figure 4 for "
                                   "'simple --k 2').")
    add_model_arguments(p)
    p.add_argument("--horizon", type=int, default=None, help="override the model's horizon")
    p.add_argument("--max-depth", type=int, default=None,
                   help="print the tree to this depth only")
    p.set_defaults(func=run)


def run(args) -> int:
    exact = registry.resolve("planners", "exact")
    model = load_model(args.model, args.k, args.param).to_momdp()
    sol = exact.solve_exact(model, horizon=args.horizon)
    print(f"{model.name}: optimal value {sol.value:.6g}")
    for line in exact.format_policy(model, sol.policy(args.max_depth)):
        print(line)
    return 0
