"""Random small MOMDPs and SA systems for property tests."""

from __future__ import annotations

import numpy as np

from coop_sa.formalism.momdp import from_dense
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem


def random_rows(rng: np.random.Generator, shape: tuple[int, ...], sparsity: float = 0.3):
    """Row-stochastic arrays with some zeros."""
    m = rng.random(shape) * (rng.random(shape) > sparsity)
    m[..., 0] += (m.sum(axis=-1) == 0)  # no empty rows
    return m / m.sum(axis=-1, keepdims=True)


def random_momdp(rng: np.random.Generator, X: int = 3, H: int = 2, A: int = 2,
                 acyclic: bool = True, discount: float = 1.0, horizon: int | None = None):
    """A random MOMDP; acyclic ones move x forward only (last state terminal)."""
    T = random_rows(rng, (A, X, H, X * H)).reshape(A, X, H, X, H)
    if acyclic:
        for x in range(X):
            T[:, x, :, : x + 1, :] = 0.0
        T[:, X - 1] = 0.0
        empty = T[:, : X - 1].sum(axis=(-1, -2)) == 0
        T[:, : X - 1, :, X - 1, 0] += empty  # a row with no forward move goes to the end
        live = T[:, : X - 1].sum(axis=(-1, -2), keepdims=True)
        T[:, : X - 1] /= live
    terminal = np.zeros(X, dtype=bool)
    if acyclic:
        terminal[X - 1] = True
    R = rng.normal(size=(A, X, H, X, H)).round(3)
    b0 = rng.dirichlet(np.ones(H))
    return from_dense(T, R, terminal, b0, discount=discount, horizon=horizon)


def random_system(rng: np.random.Generator, n_env: int = 3, profiles=(2, 1, 2),
                  hidden=(True, False, False)) -> SASystem:
    """A random SA system whose operators all have profile dynamics."""
    ops = []
    for i, (L, hid) in enumerate(zip(profiles, hidden, strict=True)):
        init = rng.dirichlet(np.ones(L)) if hid else np.eye(L)[rng.integers(L)]
        ops.append(OperatorModel(
            name=f"op{i}", profiles=tuple(f"p{j}" for j in range(L)),
            performance=random_rows(rng, (L, n_env, n_env)), initial=init, hidden=hid,
            active_profile=random_rows(rng, (n_env, L, L)), dormant=random_rows(rng, (L, L))))
    return SASystem(env_states=tuple(f"e{s}" for s in range(n_env)), initial_env=0,
                    operators=ops, terminal=np.zeros(n_env, dtype=bool),
                    enter_reward=rng.normal(size=n_env),
                    action_reward=rng.normal(size=(n_env, len(ops))),
                    transition_reward=rng.normal(size=(n_env, n_env)), discount=0.9, horizon=3)
