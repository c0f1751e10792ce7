"""Rollout policies for POMCP: what plays beyond the search tree.

Three forms are accepted by ``planners.pomcp.POMCP``:

* ``None`` - uniform random over actions (the default of Silver & Veness), compiled;
* a ``TableRollout`` (or an array it accepts) - a fixed action distribution per observable
  state x of a tabular model, or (``full_state=True``) per simulated state (x, h), compiled.
  A rollout runs on a state sampled from the belief, so a policy of the full state, such as
  the optimal policy of the fully observed MDP (``oracle_rollout``), is as legal a rollout
  policy as any; it makes rollout values optimistic about what is not yet known;
* any callable ``policy(x, rng) -> action`` - run in Python (the generative path; slower).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.markov import ROW_TOLERANCE

RolloutCallable = Callable[[object, np.random.Generator], int]


@dataclass
class TableRollout:
    """pi[x, a]: probability of action a in observable state x. A 1-D integer array is read as
    a deterministic policy (one action per observable state)."""

    pi: np.ndarray
    full_state: bool = False   # rows are (x, h) states, x * n_hidden + h, not x

    def __post_init__(self) -> None:
        pi = np.asarray(self.pi)
        if pi.ndim == 1:
            if not np.issubdtype(pi.dtype, np.integer):
                raise ParameterError("a 1-D rollout table must hold one integer action per "
                                     "observable state")
            n_actions = int(pi.max()) + 1 if len(pi) else 1
            if pi.min(initial=0) < 0:
                raise ParameterError("rollout table has a negative action")
            table = np.zeros((len(pi), n_actions))
            table[np.arange(len(pi)), pi] = 1.0
            pi = table
        pi = np.asarray(pi, dtype=np.float64)
        if pi.ndim != 2:
            raise ParameterError(f"rollout table must be (states, actions), got shape {pi.shape}")
        if np.any(pi < 0) or np.any(np.abs(pi.sum(axis=1) - 1) > ROW_TOLERANCE):
            bad = int(np.flatnonzero(np.any(pi < 0, axis=1)
                                     | (np.abs(pi.sum(axis=1) - 1) > ROW_TOLERANCE))[0])
            raise ParameterError(f"rollout table row {bad} is not a distribution: {pi[bad]}")
        self.pi = pi

    def for_model(self, n_obs: int, n_actions: int, n_hidden: int = 1) -> np.ndarray:
        """The cumulative table (rows, n_actions) the compiled rollout reads."""
        pi = self.pi
        rows = n_obs * n_hidden if self.full_state else n_obs
        if pi.shape[0] != rows or pi.shape[1] > n_actions:
            what = "(observable, hidden) states" if self.full_state else "observable states"
            raise ParameterError(f"rollout table has shape {pi.shape}; the model has {rows} "
                                 f"{what} and {n_actions} actions")
        if pi.shape[1] < n_actions:
            pi = np.hstack([pi, np.zeros((rows, n_actions - pi.shape[1]))])
        return np.ascontiguousarray(np.cumsum(pi, axis=1))

    def __call__(self, x: int, rng: np.random.Generator) -> int:
        cdf = np.cumsum(self.pi[x])
        return int(min(np.searchsorted(cdf, rng.random(), side="right"), len(cdf) - 1))


def uniform_rollout(n_actions: int) -> RolloutCallable:
    """The uniform random rollout as a Python callable (for generative models)."""

    def policy(x: object, rng: np.random.Generator) -> int:
        a = int(rng.random() * n_actions)
        return min(a, n_actions - 1)

    return policy


def oracle_rollout(model) -> TableRollout:
    """The optimal policy of the fully observed MDP over (x, h), as a full-state rollout."""
    from planners.value_iteration import value_iteration

    h0 = int(np.argmax(model.b0))
    solved = value_iteration(model.with_initial_hidden(h0).fully_observable())
    policy = solved.policy if solved.horizon is None else solved.policy[0]
    return TableRollout(np.where(policy < 0, 0, policy).astype(np.int64), full_state=True)
