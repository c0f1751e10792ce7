"""The tabular MOMDP that every planner works on, in a sparse layout numba can read.

States are (x, h): x the observable state (what the arbiter sees, Eq 5), h the hidden state.
For every (a, x, h) the successors (x', h') are stored as one run of flat arrays with their
probability and reward (R(s, a) plus the reward for entering s'). The same object serves the
explicit interface (``dense_transition``) and the generative one (``step``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from coop_sa.errors import SpecError
from coop_sa.formalism.markov import ROW_TOLERANCE


@dataclass
class TabularMOMDP:
    obs_labels: tuple[str, ...]
    hidden_labels: tuple[str, ...]
    action_labels: tuple[str, ...]
    x0: int
    b0: np.ndarray
    ptr: np.ndarray          # int64, (A*X*H + 1,): entries of (a, x, h) are ptr[k]:ptr[k+1]
    next_x: np.ndarray       # int64
    next_h: np.ndarray       # int64
    prob: np.ndarray         # float64
    reward: np.ndarray       # float64, reward of that transition
    terminal: np.ndarray     # bool, (X,): an episode ends on entering a terminal x
    discount: float = 1.0
    horizon: int | None = None
    name: str = "momdp"
    _obs_index: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        self.b0 = np.asarray(self.b0, dtype=np.float64)
        self.ptr = np.asarray(self.ptr, dtype=np.int64)
        self.next_x = np.asarray(self.next_x, dtype=np.int64)
        self.next_h = np.asarray(self.next_h, dtype=np.int64)
        self.prob = np.asarray(self.prob, dtype=np.float64)
        self.reward = np.asarray(self.reward, dtype=np.float64)
        self.terminal = np.asarray(self.terminal, dtype=bool)
        self._obs_index = {lab: i for i, lab in enumerate(self.obs_labels)}
        self.validate()

    # sizes -------------------------------------------------------------------------------
    @property
    def n_obs(self) -> int:
        return len(self.obs_labels)

    @property
    def n_hidden(self) -> int:
        return len(self.hidden_labels)

    @property
    def n_actions(self) -> int:
        return len(self.action_labels)

    def key(self, a: int, x: int, h: int) -> int:
        return (a * self.n_obs + x) * self.n_hidden + h

    def entries(self, a: int, x: int, h: int) -> slice:
        k = self.key(a, x, h)
        return slice(int(self.ptr[k]), int(self.ptr[k + 1]))

    def obs_index(self, label: str) -> int:
        try:
            return self._obs_index[label]
        except KeyError:
            raise SpecError(f"{self.name}: unknown observable state {label!r}") from None

    # checks ------------------------------------------------------------------------------
    def validate(self) -> None:
        X, H, A = self.n_obs, self.n_hidden, self.n_actions
        if self.ptr.shape != (A * X * H + 1,):
            raise SpecError(f"{self.name}: ptr must have {A * X * H + 1} entries")
        if self.b0.shape != (H,) or np.any(self.b0 < 0) or abs(self.b0.sum() - 1) > ROW_TOLERANCE:
            raise SpecError(f"{self.name}: initial belief {self.b0} is not a distribution over "
                            f"{H} hidden states")
        if not 0 <= self.x0 < X:
            raise SpecError(f"{self.name}: initial observable state {self.x0} out of range")
        if not 0 <= self.discount <= 1:
            raise SpecError(f"{self.name}: discount {self.discount} is not in [0, 1]")
        if self.horizon is not None and self.horizon < 1:
            raise SpecError(f"{self.name}: horizon must be >= 1, got {self.horizon}")
        if np.any(np.diff(self.ptr) < 0) or self.ptr[0] != 0 or self.ptr[-1] != len(self.prob):
            raise SpecError(f"{self.name}: ptr is not a valid offset table")
        if np.any(self.prob < 0):
            raise SpecError(f"{self.name}: negative transition probability")
        csum = np.concatenate([[0.0], np.cumsum(self.prob)])
        sums = csum[self.ptr[1:]] - csum[self.ptr[:-1]]
        live = ~np.broadcast_to(self.terminal[None, :, None], (A, X, H)).reshape(-1)
        bad = live & (np.abs(sums - 1) > ROW_TOLERANCE)
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            a, rest = divmod(k, X * H)
            x, h = divmod(rest, H)
            raise SpecError(
                f"{self.name}: transitions from ({self.obs_labels[x]!r}, "
                f"{self.hidden_labels[h]!r}) under {self.action_labels[a]!r} sum to "
                f"{float(sums[k])!r}")

    # explicit interface ------------------------------------------------------------------
    def dense_transition(self) -> np.ndarray:
        """T[a, x, h, x', h'] as a dense array (small models only)."""
        X, H, A = self.n_obs, self.n_hidden, self.n_actions
        t = np.zeros((A, X, H, X, H))
        for k in range(A * X * H):
            a, rest = divmod(k, X * H)
            x, h = divmod(rest, H)
            s = slice(self.ptr[k], self.ptr[k + 1])
            np.add.at(t[a, x, h], (self.next_x[s], self.next_h[s]), self.prob[s])
        return t

    def expected_reward(self) -> np.ndarray:
        """R[a, x, h] = E[r | a, x, h]."""
        X, H, A = self.n_obs, self.n_hidden, self.n_actions
        r = np.zeros(A * X * H)
        for k in range(A * X * H):
            s = slice(self.ptr[k], self.ptr[k + 1])
            r[k] = float(np.dot(self.prob[s], self.reward[s]))
        return r.reshape(A, X, H)

    def reward_range(self) -> tuple[float, float]:
        if len(self.reward) == 0:
            return 0.0, 0.0
        return float(self.reward.min()), float(self.reward.max())

    # generative interface ----------------------------------------------------------------
    def sample_hidden(self, belief: np.ndarray, rng: np.random.Generator) -> int:
        return int(rng.choice(self.n_hidden, p=belief))

    def step(self, x: int, h: int, a: int, rng: np.random.Generator) -> tuple[int, int, float]:
        """Sample (x', h', r) from (x, h) under action a."""
        if self.terminal[x]:
            raise ValueError(f"{self.name}: step from terminal state {self.obs_labels[x]!r}")
        s = self.entries(a, x, h)
        u = rng.random()
        cum = np.cumsum(self.prob[s])
        i = min(int(np.searchsorted(cum, u * cum[-1], side="right")), len(cum) - 1)
        j = s.start + i
        return int(self.next_x[j]), int(self.next_h[j]), float(self.reward[j])

    # views -------------------------------------------------------------------------------
    def fully_observable(self) -> TabularMOMDP:
        """The underlying MDP over (x, h), with nothing hidden (what an oracle plans on)."""
        _X, H, _A = self.n_obs, self.n_hidden, self.n_actions
        labels = tuple(f"{xl}|{hl}" if H > 1 else xl
                       for xl in self.obs_labels for hl in self.hidden_labels)
        # (a, x, h) keys already run over a, then x*H + h: the same order as the new states.
        if H == 1:
            x0 = self.x0
        else:
            if np.count_nonzero(self.b0) != 1:
                raise ValueError("fully_observable() needs a known initial hidden state; "
                                 "use with_initial_hidden(h) first")
            x0 = self.x0 * H + int(np.argmax(self.b0))
        return TabularMOMDP(
            obs_labels=labels, hidden_labels=("-",), action_labels=self.action_labels, x0=x0,
            b0=np.ones(1), ptr=self.ptr.copy(), next_x=self.next_x * H + self.next_h,
            next_h=np.zeros_like(self.next_h), prob=self.prob.copy(), reward=self.reward.copy(),
            terminal=np.repeat(self.terminal, H), discount=self.discount, horizon=self.horizon,
            name=f"{self.name}[observed]")

    def with_initial_hidden(self, h: int) -> TabularMOMDP:
        b0 = np.zeros(self.n_hidden)
        b0[h] = 1.0
        return self.with_belief(b0)

    def with_belief(self, b0: Sequence[float]) -> TabularMOMDP:
        return TabularMOMDP(
            obs_labels=self.obs_labels, hidden_labels=self.hidden_labels,
            action_labels=self.action_labels, x0=self.x0, b0=np.asarray(b0, dtype=float),
            ptr=self.ptr, next_x=self.next_x, next_h=self.next_h, prob=self.prob,
            reward=self.reward, terminal=self.terminal, discount=self.discount,
            horizon=self.horizon, name=self.name)


def from_dense(T: np.ndarray, R: np.ndarray, terminal: np.ndarray, b0: np.ndarray, x0: int = 0,
               discount: float = 1.0, horizon: int | None = None,
               obs_labels: Sequence[str] | None = None, hidden_labels: Sequence[str] | None = None,
               action_labels: Sequence[str] | None = None, name: str = "momdp") -> TabularMOMDP:
    """Build from dense T[a, x, h, x', h'] and a transition reward R[a, x, h, x', h']
    (or R[a, x, h], paid whatever the successor)."""
    T = np.asarray(T, dtype=float)
    A, X, H = T.shape[:3]
    R = np.asarray(R, dtype=float)
    if R.shape == (A, X, H):
        R = np.broadcast_to(R[..., None, None], T.shape)
    ptr, nx, nh, p, r = [0], [], [], [], []
    for a in range(A):
        for x in range(X):
            for h in range(H):
                if not terminal[x]:
                    xs, hs = np.nonzero(T[a, x, h])
                    nx.extend(xs)
                    nh.extend(hs)
                    p.extend(T[a, x, h][xs, hs])
                    r.extend(R[a, x, h][xs, hs])
                ptr.append(len(nx))
    return TabularMOMDP(
        obs_labels=tuple(obs_labels or (f"x{i}" for i in range(X))),
        hidden_labels=tuple(hidden_labels or (f"h{i}" for i in range(H))),
        action_labels=tuple(action_labels or (f"a{i}" for i in range(A))),
        x0=x0, b0=b0, ptr=np.array(ptr), next_x=np.array(nx, dtype=np.int64),
        next_h=np.array(nh, dtype=np.int64), prob=np.array(p, dtype=float),
        reward=np.array(r, dtype=float), terminal=np.asarray(terminal, dtype=bool),
        discount=discount, horizon=horizon, name=name)
