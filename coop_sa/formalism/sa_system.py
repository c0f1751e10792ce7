"""A shared-autonomy system and its composition into an SA-MDP (Def 7) or SA-MOMDP (Def 8).

Action a_i puts operator i in control: the environment and operator i's profile move by its
active model (Eq 1) and every other operator's profile by its dormant MC (Eq 2). The
observable state is the environment state with the visible operators' profiles; the hidden
state is the joint profile of the hidden operators (Eqs 3-5, for any split).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from coop_sa.errors import SpecError
from coop_sa.formalism.markov import ROW_TOLERANCE
from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.limits import check_model_size


@dataclass
class SASystem:
    """Operators over a shared environment MC state space, with rewards and an ending.

    ``enter_reward[s']`` is paid on entering s' (the simple example's failure states);
    ``action_reward[s, i]`` is R(s, a_i), paid when operator i acts in s;
    ``transition_reward[s, s']`` is paid on the move s -> s' (Angry Birds: pigs killed).
    """

    env_states: tuple[str, ...]
    initial_env: int
    operators: list[OperatorModel]
    terminal: np.ndarray
    enter_reward: np.ndarray | None = None
    action_reward: np.ndarray | None = None
    transition_reward: np.ndarray | None = None
    discount: float = 1.0
    horizon: int | None = None
    name: str = "sa-system"
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.env_states = tuple(self.env_states)
        n = len(self.env_states)
        if len(set(self.env_states)) != n:
            raise SpecError("environment state names must be unique")
        if not self.operators:
            raise SpecError("an SA system needs at least one operator")
        names = [op.name for op in self.operators]
        if len(set(names)) != len(names):
            raise SpecError(f"operator names must be unique, got {names}")
        self.terminal = np.asarray(self.terminal, dtype=bool)
        if self.terminal.shape != (n,):
            raise SpecError(f"terminal flags need one entry per environment state ({n})")
        self.enter_reward = (np.zeros(n) if self.enter_reward is None
                             else np.asarray(self.enter_reward, dtype=float))
        self.action_reward = (np.zeros((n, len(self.operators))) if self.action_reward is None
                              else np.asarray(self.action_reward, dtype=float))
        self.transition_reward = (np.zeros((n, n)) if self.transition_reward is None
                                  else np.asarray(self.transition_reward, dtype=float))
        if self.transition_reward.shape != (n, n):
            raise SpecError("transition_reward needs shape (environment states, states)")
        if self.enter_reward.shape != (n,):
            raise SpecError("enter_reward needs one entry per environment state")
        if self.action_reward.shape != (n, len(self.operators)):
            raise SpecError("action_reward needs shape (environment states, operators)")
        if not 0 <= self.initial_env < n:
            raise SpecError(f"initial environment state index {self.initial_env} out of range")
        for op in self.operators:
            if op.performance.shape[1] != n:
                raise SpecError(f"operator {op.name!r}: performance tables are over "
                                f"{op.performance.shape[1]} states, the system has {n}")
            op.validate(self.env_states, self.terminal)
        if not 0 <= self.discount <= 1:
            raise SpecError(f"discount {self.discount} is not in [0, 1]")

    def operator(self, name: str) -> OperatorModel:
        for op in self.operators:
            if op.name == name:
                return op
        raise SpecError(f"unknown operator {name!r}; operators are "
                        f"{[o.name for o in self.operators]}")

    # composition ---------------------------------------------------------------------------
    def to_momdp(self, hidden: Sequence[str] | None = None) -> TabularMOMDP:
        """Compose the SA-MOMDP. ``hidden`` names the hidden operators (default: those whose
        ``hidden`` flag is set); ``hidden=[]`` gives the SA-MDP of Def 7."""
        split = self._split(hidden)
        ptr, nx, nh, pr, rw = self._transition_table(split)
        obs_labels, hidden_labels = self._labels(split)
        x0, b0 = self._start(split)
        terminal = np.repeat(self.terminal, len(split.vis_combos))
        return TabularMOMDP(
            obs_labels=tuple(obs_labels), hidden_labels=hidden_labels,
            action_labels=tuple(op.name for op in self.operators), x0=x0, b0=b0,
            ptr=np.array(ptr), next_x=np.array(nx, dtype=np.int64),
            next_h=np.array(nh, dtype=np.int64), prob=np.array(pr, dtype=float),
            reward=np.array(rw, dtype=float), terminal=terminal,
            discount=self.discount, horizon=self.horizon, name=self.name)

    def _split(self, hidden: Sequence[str] | None) -> _ProfileSplit:
        """Which operators are hidden, and every joint profile of each side, size-checked
        before anything is enumerated."""
        hidden_names = ([op.name for op in self.operators if op.hidden] if hidden is None
                        else list(hidden))
        for name in hidden_names:
            self.operator(name)
        hid = [i for i, op in enumerate(self.operators) if op.name in hidden_names]
        vis = [i for i, op in enumerate(self.operators) if op.name not in hidden_names]
        vis_sizes = [self.operators[i].n_profiles for i in vis]
        hid_sizes = [self.operators[i].n_profiles for i in hid]
        check_model_size(len(self.env_states) * math.prod(vis_sizes), math.prod(hid_sizes),
                         len(self.operators), f"SA system {self.name!r}")
        vis_combos = list(itertools.product(*[range(n) for n in vis_sizes]))
        hid_combos = list(itertools.product(*[range(n) for n in hid_sizes]))
        return _ProfileSplit(vis, hid, vis_combos, hid_combos,
                             {c: k for k, c in enumerate(vis_combos)},
                             {c: k for k, c in enumerate(hid_combos)})

    def _transition_table(self, split: _ProfileSplit) -> tuple[list, list, list, list, list]:
        """The CSR rows (ptr, next x, next h, probability, reward), one row per (a, x, h)
        in that order; a terminal state's rows are empty."""
        n_vis = len(split.vis_combos)
        ptr, nx, nh, pr, rw = [0], [], [], [], []
        for a in range(len(self.operators)):
            for s in range(len(self.env_states)):
                for vc in split.vis_combos:
                    for hc in split.hid_combos:
                        if not self.terminal[s]:
                            succ = self._successors(s, a, split.profiles_of(vc, hc))
                            for (s2, prof2), p in succ.items():
                                vis2 = tuple(prof2[i] for i in split.vis)
                                nx.append(s2 * n_vis + split.vis_index[vis2])
                                nh.append(split.hid_index[tuple(prof2[i] for i in split.hid)])
                                pr.append(p)
                                rw.append(self.action_reward[s, a] + self.enter_reward[s2]
                                          + self.transition_reward[s, s2])
                        ptr.append(len(nx))
        return ptr, nx, nh, pr, rw

    def _labels(self, split: _ProfileSplit) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """Observable labels ("state|op=profile,..." or the bare state when every profile is
        hidden) and hidden labels ("op=profile,..." or "-")."""
        ops = self.operators
        if len(split.vis_combos) == 1:
            obs_labels = self.env_states
        else:
            obs_labels = tuple(
                f"{s}|" + ",".join(f"{ops[i].name}={ops[i].profiles[p]}"
                                   for i, p in zip(split.vis, vc, strict=True))
                for s in self.env_states for vc in split.vis_combos)
        hidden_labels = tuple(
            ",".join(f"{ops[i].name}={ops[i].profiles[p]}"
                     for i, p in zip(split.hid, hc, strict=True))
            or "-" for hc in split.hid_combos)
        return obs_labels, hidden_labels

    def _start(self, split: _ProfileSplit) -> tuple[int, np.ndarray]:
        """Initial state: visible profiles must be known; the belief is the product of priors."""
        ops = self.operators
        x0_vis = []
        for i in split.vis:
            init = ops[i].initial
            if np.count_nonzero(init) != 1:
                raise SpecError(f"operator {ops[i].name!r} is visible but its initial profile "
                                f"is uncertain ({init}); make it hidden or give one profile")
            x0_vis.append(int(np.argmax(init)))
        x0 = self.initial_env * len(split.vis_combos) + split.vis_index[tuple(x0_vis)]
        b0 = np.array([np.prod([ops[i].initial[p] for i, p in zip(split.hid, hc, strict=True)])
                       for hc in split.hid_combos])
        return x0, b0

    def merged(self) -> SASystem:
        """The same system with each hidden operator's profiles merged into one, weighted by
        its initial belief: the single-model MDP baseline (what the paper's SA-MDP for Angry
        Birds does). Profile dynamics of a merged operator are trivial."""
        ops = []
        for op in self.operators:
            if not op.hidden:
                ops.append(op)
                continue
            perf = np.einsum("j,jst->st", op.initial, op.performance)[None]
            ops.append(OperatorModel(name=op.name, profiles=("merged",), performance=perf,
                                     initial=np.ones(1), hidden=False))
        return SASystem(env_states=self.env_states, initial_env=self.initial_env, operators=ops,
                        terminal=self.terminal, enter_reward=self.enter_reward,
                        action_reward=self.action_reward,
                        transition_reward=self.transition_reward, discount=self.discount,
                        horizon=self.horizon, name=f"{self.name}[merged]", meta=dict(self.meta))

    def to_mdp(self) -> TabularMOMDP:
        """The SA-MDP (Def 7): every profile observable."""
        return self.to_momdp(hidden=[])

    def _successors(self, s: int, a: int, prof: list[int]) -> dict:
        """Eq 2: distribution over (s', profiles') when operator a acts in (s, profiles)."""
        act = self.operators[a]
        x = prof[a]
        env_row = act.performance[x, s]
        prof_row = act.active_profile[s, x]
        # Other operators move by their dormant MCs, independently.
        others = [(k, self.operators[k].dormant[prof[k]]) for k in range(len(self.operators))
                  if k != a]
        out: dict = {}
        for s2 in np.flatnonzero(env_row):
            for x2 in np.flatnonzero(prof_row):
                base = env_row[s2] * prof_row[x2]
                choices = [np.flatnonzero(row) for _, row in others]
                for combo in itertools.product(*choices):
                    p = base
                    prof2 = list(prof)
                    prof2[a] = int(x2)
                    for (k, row), y in zip(others, combo, strict=True):
                        p *= row[y]
                        prof2[k] = int(y)
                    if p > 0:
                        key = (int(s2), tuple(prof2))
                        out[key] = out.get(key, 0.0) + p
        total = sum(out.values())
        if abs(total - 1) > ROW_TOLERANCE:  # pragma: no cover - validation catches this
            raise SpecError(f"transitions from state {self.env_states[s]!r} sum to {total}")
        return out


@dataclass(frozen=True)
class _ProfileSplit:
    """The operators split into visible and hidden ones, with each side's joint profiles
    (``vis_combos``, ``hid_combos``) and their indices."""

    vis: list[int]
    hid: list[int]
    vis_combos: list[tuple[int, ...]]
    hid_combos: list[tuple[int, ...]]
    vis_index: dict
    hid_index: dict

    def profiles_of(self, vc: tuple[int, ...], hc: tuple[int, ...]) -> list[int]:
        """Every operator's profile, from the visible and the hidden joint profile."""
        prof = [0] * (len(self.vis) + len(self.hid))
        for i, p in zip(self.vis, vc, strict=True):
            prof[i] = p
        for i, p in zip(self.hid, hc, strict=True):
            prof[i] = p
        return prof
