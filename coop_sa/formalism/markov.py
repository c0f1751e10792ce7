"""Markov chains (paper Def 1) and the checks every probability table gets."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from coop_sa.errors import SpecError

ROW_TOLERANCE = 1e-9


def check_stochastic(matrix: np.ndarray, where: str, row_names: Sequence[str] | None = None,
                     allow_empty_rows: np.ndarray | None = None) -> None:
    """Raise SpecError unless every row of ``matrix`` is a probability distribution.

    ``where`` names the table (operator, profile) for the message; ``row_names`` names rows.
    Rows flagged in ``allow_empty_rows`` may be all zero (terminal states have no successor).
    """
    m = np.asarray(matrix, dtype=float)
    if m.ndim != 2:
        raise SpecError(f"{where}: expected a 2-d table, got shape {m.shape}")
    for i, row in enumerate(m):
        name = row_names[i] if row_names is not None else str(i)
        if not np.all(np.isfinite(row)):
            raise SpecError(f"{where}, row {name!r}: probabilities must be finite numbers")
        if np.any(row < 0):
            j = int(np.argmin(row))
            raise SpecError(f"{where}, row {name!r}: negative probability {float(row[j])} "
                            f"at column {j}")
        total = row.sum()
        if allow_empty_rows is not None and allow_empty_rows[i] and total == 0:
            continue
        if abs(total - 1.0) > ROW_TOLERANCE:
            raise SpecError(f"{where}, row {name!r}: probabilities sum to {float(total)!r}, not 1")


@dataclass(frozen=True)
class MarkovChain:
    """A discrete-time Markov chain <S, s0, T> (Def 1) over named states."""

    states: tuple[str, ...]
    initial: int
    transition: np.ndarray  # (|S|, |S|), row-stochastic

    def __post_init__(self) -> None:
        t = np.asarray(self.transition, dtype=float)
        n = len(self.states)
        if len(set(self.states)) != n:
            raise SpecError(f"Markov chain states are not unique: {self.states}")
        if t.shape != (n, n):
            raise SpecError(f"Markov chain over {n} states needs a {n}x{n} table, got {t.shape}")
        if not 0 <= self.initial < n:
            raise SpecError(f"Markov chain initial state index {self.initial} out of range")
        check_stochastic(t, "Markov chain", self.states)
        object.__setattr__(self, "transition", t)

    def index(self, state: str) -> int:
        try:
            return self.states.index(state)
        except ValueError:
            raise SpecError(f"unknown state {state!r}; states are {list(self.states)}") from None

    def sample_path(self, steps: int, rng: np.random.Generator) -> list[int]:
        """A trajectory of ``steps`` transitions from the initial state."""
        path = [self.initial]
        for _ in range(steps):
            path.append(int(rng.choice(len(self.states), p=self.transition[path[-1]])))
        return path
