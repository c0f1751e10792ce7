"""What knowing the operator is worth, for any SA system: exact values of the policies that
know less or more about the hidden profiles.

- ``momdp``: the optimal SA-MOMDP policy (``planners.exact``): plans on the belief;
- ``merged_mdp``: the paper's MDP baseline, hidden profiles merged into one chain by the
  prior (``SASystem.merged``) and solved by value iteration, scored in the true MOMDP;
- ``oracle``: observes every profile at every step (value iteration on the MDP over
  (state, profile)), an upper bound;
- ``alone``: each operator in control at every step.

Two differences matter: ``oracle - merged_mdp``, what perfect knowledge of the profiles would
add to the baseline, and ``momdp - merged_mdp``, how much of it the belief captures.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.formalism.sa_system import SASystem
from planners.exact import evaluate_policy, solve_exact
from planners.value_iteration import value_iteration, vi_scores


def oracle_values(model: TabularMOMDP, horizon: int | None = None) -> dict[str, dict]:
    """Per hidden start profile with prior mass: its prior, the value and root Q values of
    value iteration on the fully observable MDP (the oracle's value is the prior-weighted
    sum)."""
    out = {}
    for h, p in enumerate(model.b0):
        if p == 0:
            continue
        obs = model.with_initial_hidden(h).fully_observable()
        q = vi_scores(value_iteration(obs, horizon=horizon), obs.x0, 0)
        out[model.hidden_labels[h]] = {"prior": float(p), "value": float(q.max()),
                                       "first_action": model.action_labels[int(np.argmax(q))],
                                       "q": q}
    return out


@dataclass
class Analysis:
    model: str
    momdp: float                 # optimal SA-MOMDP value at b0
    merged_mdp: float            # the merged-profile MDP policy's value in the MOMDP
    merged_mdp_own: float        # what the merged MDP believes its policy is worth
    oracle: float                # sees every profile
    alone: dict[str, float]      # each operator in control throughout
    oracle_gain: float           # oracle - merged_mdp
    momdp_gain: float            # momdp - merged_mdp
    captured: float | None       # momdp_gain / oracle_gain (None when the gain is ~0)
    belief_nodes: int

    def to_json(self) -> dict:
        return asdict(self)


def analyze(system: SASystem, horizon: int | None = None) -> Analysis:
    """Exact values of the MOMDP, merged-MDP, oracle and single-operator policies."""
    model = system.to_momdp()
    exact = solve_exact(model, horizon=horizon)
    mdp = system.merged().to_mdp()
    vi = value_iteration(mdp, horizon=horizon)
    merged = evaluate_policy(model, lambda x, b, t: vi.action(x, t), horizon=horizon)
    oracle = sum(d["prior"] * d["value"] for d in oracle_values(model, horizon).values())
    alone = {model.action_labels[a]: evaluate_policy(model, lambda x, b, t, a=a: a,
                                                     horizon=horizon)
             for a in range(model.n_actions)}
    gain = oracle - merged
    return Analysis(model=system.name, momdp=float(exact.value), merged_mdp=float(merged),
                    merged_mdp_own=float(vi_scores(vi, mdp.x0, 0).max()), oracle=float(oracle),
                    alone={k: float(v) for k, v in alone.items()}, oracle_gain=float(gain),
                    momdp_gain=float(exact.value - merged),
                    captured=float((exact.value - merged) / gain) if abs(gain) > 1e-9
                    else None, belief_nodes=exact.n_nodes)


def format_analysis(a: Analysis) -> str:
    """The analysis as a small table."""
    rows = [("SA-MOMDP (exact)", a.momdp), ("merged-profile MDP policy, in the MOMDP",
                                           a.merged_mdp),
            ("oracle (observes every profile)", a.oracle)]
    rows += [(f"{op} alone", v) for op, v in a.alone.items()]
    width = max(len(r[0]) for r in rows)
    lines = [f"{a.model}: expected return at the initial belief (exact)"]
    lines += [f"  {name:<{width}}  {value:10.4f}" for name, value in rows]
    captured = "n/a" if a.captured is None else f"{100 * a.captured:.0f}%"
    lines += [f"  {'oracle - merged MDP (worth of knowing)':<{width}}  {a.oracle_gain:+10.4f}",
              f"  {'MOMDP - merged MDP (captured)':<{width}}  {a.momdp_gain:+10.4f}"
              f"  ({captured} of it)",
              f"  (the merged MDP believes its policy is worth {a.merged_mdp_own:.4f})"]
    return "\n".join(lines)
