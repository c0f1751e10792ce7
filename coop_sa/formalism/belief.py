"""The exact MOMDP belief over hidden states: the one Bayes update of the code base.

After (x, a, x'): b'(h') ∝ Σ_h b(h) P(x', h' | x, h, a). The observation is x' itself (Eq 5),
so the update is exact and needs no particles. ``successor_beliefs_into`` (compiled) computes,
for one (x, b, a), every reachable x' with its probability P(x' | b, x, a), the unnormalised
joint over h' and the expected reward; everything else here — the posterior for one observation,
the observation distribution, the arbiters' updater, the exact solver's belief tree, the
belief DP and the POMCP tree's node beliefs — reads it.

``BeliefUpdater`` is what arbiters hold: it keeps the belief across an episode and handles an
observation the model gives probability 0 (an operator the model did not foresee) by a rule
(see ``MISMATCH_RULES``), counting such *model mismatches* instead of stopping the episode.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.formalism.momdp import TabularMOMDP


class ImpossibleObservation(CoopSAError):
    """The model gives probability 0 to what was observed."""


@nb.njit(cache=True)
def successor_beliefs_into(ptr, next_x, next_h, prob, reward, X, H, a, x, belief, xs, joint,
                           rsum):
    """For (x, belief, a): the distinct next observable states ``xs[:m]`` (first-seen order),
    the unnormalised joint ``joint[k, h'] = Σ_h b(h) P(xs[k], h' | x, h, a)`` and ``rsum[k]``,
    the reward weighted by that joint (E[r | xs[k]] = rsum[k] / P(xs[k] | b); the expected
    reward is rsum.sum()), written into the given buffers (rows at least the number of
    successor entries); returns m. P(xs[k] | b) is ``joint[k].sum()``."""
    m = 0
    for h in range(H):
        w = belief[h]
        if w <= 0.0:
            continue
        k = (a * X + x) * H + h
        for j in range(ptr[k], ptr[k + 1]):
            p = w * prob[j]
            x2 = next_x[j]
            i = 0
            while i < m and xs[i] != x2:
                i += 1
            if i == m:
                xs[m] = x2
                joint[m, :] = 0.0
                rsum[m] = 0.0
                m += 1
            joint[i, next_h[j]] += p
            rsum[i] += p * reward[j]
    return m


@nb.njit(cache=True)
def successor_beliefs(ptr, next_x, next_h, prob, reward, X, H, a, x, belief):
    """``successor_beliefs_into`` with buffers of its own: returns (xs, joint, rsum)."""
    n = 0
    for h in range(H):
        if belief[h] > 0.0:
            k = (a * X + x) * H + h
            n += ptr[k + 1] - ptr[k]
    xs = np.empty(n, dtype=np.int64)
    joint = np.zeros((n, H))
    rsum = np.zeros(n)
    m = successor_beliefs_into(ptr, next_x, next_h, prob, reward, X, H, a, x, belief, xs,
                               joint, rsum)
    return xs[:m], joint[:m], rsum[:m]


class Successors(NamedTuple):
    """What can be observed after action a in (x, b): ``xs[k]`` with probability ``probs[k]``
    and posterior ``posteriors[k]``; ``reward`` is the expected immediate reward."""

    xs: np.ndarray
    probs: np.ndarray
    posteriors: np.ndarray
    reward: float


def successors(model: TabularMOMDP, belief: np.ndarray, x: int, a: int) -> Successors:
    """Every observation reachable from (x, belief) under a, with its posterior belief."""
    xs, joint, rsum = successor_beliefs(model.ptr, model.next_x, model.next_h, model.prob,
                                        model.reward, model.n_obs, model.n_hidden, int(a),
                                        int(x), np.asarray(belief, dtype=np.float64))
    probs = joint.sum(axis=1)
    keep = probs > 0
    xs, joint, probs = xs[keep], joint[keep], probs[keep]
    return Successors(xs, probs, joint / probs[:, None], float(rsum.sum()))


def observation_distribution(model: TabularMOMDP, belief: np.ndarray, x: int, a: int) -> dict:
    """P(x' | b, x, a) for every reachable x'."""
    s = successors(model, belief, x, a)
    return {int(x2): float(p) for x2, p in zip(s.xs, s.probs, strict=True)}


def update_belief(model: TabularMOMDP, belief: np.ndarray, x: int, a: int,
                  x_next: int) -> tuple[np.ndarray, float]:
    """The posterior over hidden states after (x, a, x'), and P(x' | b, x, a); raises
    ``ImpossibleObservation`` when that probability is 0."""
    s = successors(model, belief, x, a)
    hit = np.flatnonzero(s.xs == int(x_next))
    if len(hit) == 0:
        raise ImpossibleObservation(
            f"{model.name}: observing {model.obs_labels[x_next]!r} after "
            f"{model.action_labels[a]!r} in {model.obs_labels[x]!r} has probability 0 "
            "under the current belief")
    return s.posteriors[hit[0]].copy(), float(s.probs[hit[0]])


def predicted_hidden(model: TabularMOMDP, belief: np.ndarray, x: int, a: int) -> np.ndarray:
    """Σ_h b(h) P(h' | x, h, a): where the hidden profiles move, whatever is observed."""
    xs, joint, _ = successor_beliefs(model.ptr, model.next_x, model.next_h, model.prob,
                                     model.reward, model.n_obs, model.n_hidden, int(a), int(x),
                                     np.asarray(belief, dtype=np.float64))
    out = joint.sum(axis=0)
    total = out.sum()
    return out / total if total > 0 else np.asarray(belief, dtype=np.float64).copy()


# What to do when the model gives the observation probability 0 (a model mismatch).
MISMATCH_RULES = {
    "predict": "keep the evidence out and let the profiles move as the model says: "
               "b'(h') = Σ_h b(h) P(h' | x, h, a) (an equal likelihood floor for every h)",
    "prior": "restart from the model's initial belief b0",
    "keep": "keep the belief as it was",
    "error": "raise ImpossibleObservation (stop the episode)",
}


class BeliefUpdater:
    """The belief an arbiter keeps over an episode: exact Bayes after each observed step.

    An observation with probability 0 under the current belief (a *model mismatch*: the
    operator did something the model says it never does) is handled by ``on_mismatch``, one
    of ``MISMATCH_RULES`` (default ``"predict"``), and counted in ``mismatches``; an
    observation with probability 0 under some hidden states but not all is ordinary Bayes.
    """

    def __init__(self, model: TabularMOMDP, on_mismatch: str = "predict"):
        if on_mismatch not in MISMATCH_RULES:
            raise ParameterError(f"on_mismatch must be one of {sorted(MISMATCH_RULES)}, got "
                                 f"{on_mismatch!r}")
        self.model = model
        self.on_mismatch = on_mismatch
        self.reset()

    def reset(self, belief: np.ndarray | None = None) -> np.ndarray:
        """Start an episode at b0 (or ``belief``); returns the belief."""
        self.belief = (self.model.b0 if belief is None else np.asarray(belief)).astype(float)
        self.mismatches = 0
        return self.belief

    def update(self, x: int, a: int, x_next: int) -> np.ndarray:
        """The belief after observing x_next when action a was taken in x."""
        try:
            self.belief, _ = update_belief(self.model, self.belief, x, a, x_next)
        except ImpossibleObservation:
            self.mismatches += 1
            if self.on_mismatch == "error":
                raise
            if self.on_mismatch == "prior":
                self.belief = self.model.b0.astype(float)
            elif self.on_mismatch == "predict":
                self.belief = predicted_hidden(self.model, self.belief, x, a)
        return self.belief
