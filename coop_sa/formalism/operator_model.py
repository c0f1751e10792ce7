"""Operators and their performance profiles (paper Defs 4-6, Eq 1).

An operator has L profiles. In profile j it moves the environment by the performance
profile MC T_j (Def 4). While active its profile moves by P(x' | s, x) (Def 5); while
dormant by P(x' | x) (Def 6). Env and profile transitions are independent given (s, x), so
T_active((s, x), (s', x')) = T_x(s, s') * P(x' | s, x)   (Eq 1).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from coop_sa.errors import SpecError
from coop_sa.formalism.markov import check_stochastic


@dataclass
class OperatorModel:
    """One operator: its profiles, their MCs over environment states, and profile dynamics.

    ``performance[j]`` is T_j, shape (|S^E|, |S^E|); rows of terminal states may be zero.
    ``active_profile[s]`` is P(x' | s, x), shape (|S^E|, L, L); defaults to the identity.
    ``dormant`` is P(x' | x), shape (L, L); defaults to the identity.
    ``initial`` is the initial profile distribution (a one-hot for a known profile).
    ``hidden`` says whether the arbiter can observe the profile.
    """

    name: str
    profiles: tuple[str, ...]
    performance: np.ndarray
    initial: np.ndarray
    hidden: bool = False
    active_profile: np.ndarray | None = None
    dormant: np.ndarray | None = None
    env_states: Sequence[str] | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.profiles = tuple(self.profiles)
        n_prof = len(self.profiles)
        self.performance = np.asarray(self.performance, dtype=float)
        if self.performance.ndim != 3 or self.performance.shape[0] != n_prof:
            raise SpecError(
                f"operator {self.name!r}: performance must have shape (profiles, S, S); "
                f"got {self.performance.shape} for {n_prof} profiles")
        n_env = self.performance.shape[1]
        if self.performance.shape[2] != n_env:
            raise SpecError(f"operator {self.name!r}: performance tables must be square")
        if self.active_profile is None:
            self.active_profile = np.broadcast_to(np.eye(n_prof), (n_env, n_prof, n_prof)).copy()
        self.active_profile = np.asarray(self.active_profile, dtype=float)
        if self.active_profile.shape != (n_env, n_prof, n_prof):
            raise SpecError(f"operator {self.name!r}: active profile transitions must have shape "
                            f"{(n_env, n_prof, n_prof)}, got {self.active_profile.shape}")
        if self.dormant is None:
            self.dormant = np.eye(n_prof)
        self.dormant = np.asarray(self.dormant, dtype=float)
        if self.dormant.shape != (n_prof, n_prof):
            raise SpecError(f"operator {self.name!r}: dormant MC must be {n_prof}x{n_prof}")
        self.initial = np.asarray(self.initial, dtype=float)
        if self.initial.shape != (n_prof,):
            raise SpecError(f"operator {self.name!r}: initial profile distribution needs "
                            f"{n_prof} entries, got shape {self.initial.shape}")

    @property
    def n_profiles(self) -> int:
        return len(self.profiles)

    def validate(self, env_states: Sequence[str], terminal: np.ndarray) -> None:
        """Check every row; ``terminal`` marks env states whose rows may be empty."""
        for j, prof in enumerate(self.profiles):
            check_stochastic(self.performance[j], f"operator {self.name!r}, profile {prof!r}",
                             env_states, allow_empty_rows=terminal)
            empty = self.performance[j].sum(axis=1) == 0
            for s in np.flatnonzero(empty & ~terminal):
                raise SpecError(f"operator {self.name!r}, profile {prof!r}, state "
                                f"{env_states[s]!r}: no outgoing row for a non-terminal state")
        for s, sname in enumerate(env_states):
            check_stochastic(self.active_profile[s],
                             f"operator {self.name!r}, active profile transitions in state "
                             f"{sname!r}", self.profiles)
        check_stochastic(self.dormant, f"operator {self.name!r}, dormant MC", self.profiles)
        check_stochastic(self.initial[None, :], f"operator {self.name!r}, initial profile "
                         "distribution", ["initial"])

    def active_transition(self) -> np.ndarray:
        """Eq 1 as an explicit table: T[(s, x), (s', x')], shape (S, L, S, L)."""
        # T_x(s, s') * P(x' | s, x)
        return np.einsum("xst,sxy->sxty", self.performance, self.active_profile)
