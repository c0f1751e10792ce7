"""Value iteration for SA-MDPs (fully observable tabular models, n_hidden == 1).

With a finite horizon T it is backward induction and the policy is time-indexed
(``V[t, x]`` is the value with t steps taken, ``V[T] = 0``); otherwise it iterates the Bellman
backup to a fixed point, with terminal states worth 0 (an undiscounted model must have every
policy reach a terminal state; ``max_iter`` stops it otherwise). A model with hidden states is
refused: use ``model.fully_observable()`` (what an oracle plans on) or compose the SA-MDP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.momdp import TabularMOMDP


@dataclass
class VIResult:
    V: np.ndarray        # (X,) or (T+1, X)
    Q: np.ndarray        # (A, X) or (T, A, X)
    policy: np.ndarray   # (X,) or (T, X); -1 at terminal states
    iterations: int
    horizon: int | None

    def action(self, x: int, t: int = 0) -> int:
        return int(self.policy[t, x] if self.horizon is not None else self.policy[x])


def vi_scores(solution: VIResult, x: int, t: int) -> np.ndarray:
    """Q values of every action at x (time-indexed when the MDP has a horizon)."""
    if solution.horizon is None:
        return solution.Q[:, x]
    return solution.Q[min(t, solution.Q.shape[0] - 1)][:, x]


def _backup(model: TabularMOMDP, V: np.ndarray, key_of_entry: np.ndarray) -> np.ndarray:
    vals = model.prob * (model.reward + model.discount * V[model.next_x])
    K = model.n_actions * model.n_obs
    return np.bincount(key_of_entry, weights=vals, minlength=K).reshape(model.n_actions,
                                                                         model.n_obs)


def _greedy(Q: np.ndarray, terminal: np.ndarray) -> np.ndarray:
    pol = np.argmax(Q, axis=0)
    pol[terminal] = -1
    return pol


def value_iteration(model: TabularMOMDP, horizon: int | None = None, tol: float = 1e-9,
                    max_iter: int = 100_000) -> VIResult:
    if model.n_hidden != 1:
        raise ParameterError(f"{model.name}: value iteration needs a fully observable model "
                             f"(it has {model.n_hidden} hidden states); use fully_observable()")
    if tol <= 0:
        raise ParameterError(f"tol must be > 0, got {tol}")
    hz = horizon if horizon is not None else model.horizon
    key_of_entry = np.repeat(np.arange(model.n_actions * model.n_obs), np.diff(model.ptr))
    term = model.terminal
    if hz is not None:
        if hz < 1:
            raise ParameterError(f"horizon must be >= 1, got {hz}")
        V = np.zeros((hz + 1, model.n_obs))
        Q = np.zeros((hz, model.n_actions, model.n_obs))
        for t in range(hz - 1, -1, -1):
            Q[t] = _backup(model, V[t + 1], key_of_entry)
            Q[t][:, term] = 0.0
            V[t] = Q[t].max(axis=0)
        policy = np.stack([_greedy(Q[t], term) for t in range(hz)])
        return VIResult(V=V, Q=Q, policy=policy, iterations=hz, horizon=hz)
    V = np.zeros(model.n_obs)
    for it in range(1, max_iter + 1):
        Q = _backup(model, V, key_of_entry)
        Q[:, term] = 0.0
        V_new = Q.max(axis=0)
        delta = float(np.max(np.abs(V_new - V))) if V.size else 0.0
        V = V_new
        if delta < tol:
            return VIResult(V=V, Q=Q, policy=_greedy(Q, term), iterations=it, horizon=None)
    raise ParameterError(f"{model.name}: value iteration did not converge in {max_iter} "
                         "iterations (is there a policy that never terminates with discount 1?)")


@dataclass
class FullyObservableValues:
    """V_FO and Q_FO of the fully observable MDP over (x, h) (what QMDP and the oracle read),
    as time-indexed tables: ``V[t, x * H + h]`` and ``Q[t, a, x * H + h]`` with t steps taken
    (one row, t ignored, when the model has no horizon; with a horizon T, row T is 0)."""

    V: np.ndarray
    Q: np.ndarray

    def row(self, t: int) -> int:
        return min(t, self.V.shape[0] - 1)

    def qmdp_q(self, x: int, belief: np.ndarray, t: int = 0) -> np.ndarray:
        """Q_QMDP(b, a) = Σ_h b(h) Q_FO(x, h, a) for every action."""
        H = len(belief)
        return self.Q[self.row(t)][:, x * H:(x + 1) * H] @ np.asarray(belief, dtype=float)


_FO_CACHE: dict[int, tuple[TabularMOMDP, FullyObservableValues]] = {}


def fully_observable_values(model: TabularMOMDP) -> FullyObservableValues:
    """Value iteration on ``model.fully_observable()``, once per model object."""
    hit = _FO_CACHE.get(id(model))
    if hit is not None and hit[0] is model:
        return hit[1]
    full = model.with_initial_hidden(0).fully_observable() if model.n_hidden > 1 else model
    vi = value_iteration(full)
    if vi.horizon is None:
        V, Q = vi.V[None, :], vi.Q[None, :, :]
    else:
        V, Q = vi.V, np.concatenate([vi.Q, np.zeros_like(vi.Q[:1])])
    out = FullyObservableValues(V=np.ascontiguousarray(V), Q=np.ascontiguousarray(Q))
    _FO_CACHE[id(model)] = (model, out)
    return out


def evaluate_markov_policy(model: TabularMOMDP, policy: VIResult, horizon: int | None = None,
                           tol: float = 1e-9, max_iter: int = 100_000) -> float:
    """Expected return at b0 in ``model`` (hidden states included) of a policy that looks only
    at the observable state (and the step, for a finite horizon), such as an SA-MDP's VI
    policy on the same observable states. Why no belief tree: under such a policy (x, h) is a
    Markov chain, so its value is policy evaluation over (x, h), exact to ``tol`` even for
    cyclic undiscounted models (the UAV's photo retries) that a belief tree cannot unroll."""
    H = model.n_hidden
    full = model.with_initial_hidden(0).fully_observable()
    key_of_entry = np.repeat(np.arange(full.n_actions * full.n_obs), np.diff(full.ptr))
    term = full.terminal
    states = np.arange(full.n_obs)
    hz = horizon if horizon is not None else (policy.horizon if policy.horizon is not None
                                              else model.horizon)

    def step_value(V: np.ndarray, t: int) -> np.ndarray:
        Q = _backup(full, V, key_of_entry)
        table = policy.policy if policy.horizon is None else policy.policy[
            min(t, policy.horizon - 1)]
        acts = table[states // H]
        return np.where(term, 0.0, Q[np.maximum(acts, 0), states])

    V = np.zeros(full.n_obs)
    if hz is not None:
        for t in range(hz - 1, -1, -1):
            V = step_value(V, t)
    else:
        for _ in range(max_iter):
            V_new = step_value(V, 0)
            delta = float(np.max(np.abs(V_new - V))) if V.size else 0.0
            V = V_new
            if delta < tol:
                break
        else:
            raise ParameterError(f"{model.name}: policy evaluation did not converge in "
                                 f"{max_iter} iterations (does the policy reach a terminal "
                                 "state?)")
    return float(sum(model.b0[h] * V[model.x0 * H + h] for h in range(H)))
