"""The exact MOMDP belief over hidden states and its Bayes update.

After (x, a, x'): b'(h') ∝ Σ_h b(h) P(x', h' | x, h, a). The observation is x' itself (Eq 5),
so the update is exact and needs no particles.
"""

from __future__ import annotations

import numpy as np

from coop_sa.errors import CoopSAError
from coop_sa.momdp import TabularMOMDP


class ImpossibleObservation(CoopSAError):
    """The model gives probability 0 to what was observed."""


def observation_distribution(model: TabularMOMDP, belief: np.ndarray, x: int, a: int) -> dict:
    """P(x' | b, x, a) for every reachable x'."""
    out: dict[int, float] = {}
    for h in np.flatnonzero(belief):
        s = model.entries(a, x, int(h))
        for x2, p in zip(model.next_x[s], model.prob[s], strict=True):
            out[int(x2)] = out.get(int(x2), 0.0) + belief[h] * p
    return out


def update_belief(model: TabularMOMDP, belief: np.ndarray, x: int, a: int,
                  x_next: int) -> tuple[np.ndarray, float]:
    """The posterior over hidden states after (x, a, x'), and P(x' | b, x, a)."""
    belief = np.asarray(belief, dtype=np.float64)
    post = np.zeros(model.n_hidden)
    for h in np.flatnonzero(belief):
        s = model.entries(a, x, int(h))
        hit = model.next_x[s] == x_next
        np.add.at(post, model.next_h[s][hit], belief[h] * model.prob[s][hit])
    total = post.sum()
    if total <= 0:
        raise ImpossibleObservation(
            f"{model.name}: observing {model.obs_labels[x_next]!r} after "
            f"{model.action_labels[a]!r} in {model.obs_labels[x]!r} has probability 0 "
            "under the current belief")
    return post / total, float(total)
