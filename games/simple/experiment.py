"""The paper's simple k-task example (section 4.6, Figure 4), top to bottom, returning data.

For k = 2, 3, 4: the exact solver's value and Q values at b0, and POMCP's first action and Q
values at a fixed budget (Silver & Veness's search, preset "paper"); for k = 2 also the
optimal history-dependent policy tree (Figure 4: human first; after s1 human, after f1
robot).
"""

from __future__ import annotations

from games.simple.model import build
from planners.exact import format_policy, solve_exact
from planners.pomcp import POMCP

KS = (2, 3, 4)
SIMS = 300_000   # about a second per model; enough to pick the exact first action
SEED = 0


def run(ks: tuple[int, ...] = KS, sims: int = SIMS, seed: int = SEED) -> dict:
    """Exact and POMCP results per k, the action labels and the k = 2 policy tree."""
    rows = {}
    labels: list[str] = []
    for k in ks:
        model = build(k=k).to_momdp()
        labels = list(model.action_labels)
        sol = solve_exact(model)
        planner = POMCP(model, sims=sims, seed=seed, preset="paper")
        a = planner.search()
        q = planner.root_stats()["q"]
        rows[k] = {"value": sol.value, "q": list(map(float, sol.q)),
                   "first_action": model.action_labels[sol.first_action],
                   "pomcp_first_action": model.action_labels[a], "pomcp_q": list(map(float, q))}
    model = build(k=2).to_momdp()
    tree = format_policy(model, solve_exact(model).policy())
    return {"rows": rows, "actions": labels, "sims": sims, "seed": seed, "policy_k2": tree}
