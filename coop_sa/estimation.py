"""Estimate the profile Markov chains of each (operator, profile) from recorded episodes.

Why: the paper builds the Angry Birds SA-MOMDP from chains estimated on recorded games. Every
operator step of a recording is one abstract transition (state before -> state after) of the
acting operator in its true profile at that moment (from the episode's metadata). Counts
n_ij of each row i get a symmetric Dirichlet(alpha) prior over the row's support; the point
estimate is the posterior mean (n_ij + alpha) / (n_i + K_i alpha), and the 95% interval of
each entry is the equal-tailed interval of its Beta(n_ij + alpha, n_i + K_i alpha - n_ij -
alpha) marginal posterior, with the boundary fix of the Jeffreys interval (lower bound 0 when
n_ij = 0, upper bound 1 when n_ij = n_i).

The support of row i is, by default, every successor of state i observed under any operator
and profile ("observed"); "all" puts prior mass on every state. A transition never observed
from i by anyone gets probability 0 under "observed" (a structural zero, interval [0, 0]).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import stats

from coop_sa.errors import ParameterError, SpecError
from coop_sa.log_reader import EpisodeLog
from coop_sa.operator_model import OperatorModel
from coop_sa.recording import operator_of
from coop_sa.sa_system import SASystem

DEFAULT_PRIOR = 0.5
DEFAULT_LEVEL = 0.95
SUPPORTS = ("observed", "all")
DEFAULT_PROFILE = "default"
INTERVAL_METHOD = ("equal-tailed Beta marginal of the Dirichlet posterior, lower bound 0 for "
                   "unseen entries, upper bound 1 for entries that took the whole row")


@dataclass
class TransitionCounts:
    """Raw counts from episodes: per (operator, profile) an |S| x |S| matrix."""

    states: list[str] = field(default_factory=list)
    counts: dict[tuple[str, str], Counter] = field(default_factory=dict)
    initial_states: Counter = field(default_factory=Counter)
    initial_profiles: dict[str, Counter] = field(default_factory=dict)
    end_states: Counter = field(default_factory=Counter)       # where terminated episodes end
    episodes: int = 0
    skipped_incomplete: int = 0
    transitions: int = 0

    def _state(self, label: Any) -> str:
        label = str(label)
        if label not in self._index:
            self._index[label] = len(self.states)
            self.states.append(label)
        return label

    def __post_init__(self) -> None:
        self._index: dict[str, int] = {s: i for i, s in enumerate(self.states)}

    def add(self, episode: EpisodeLog) -> None:
        self.episodes += 1
        self.initial_states[self._state(episode.header["initial_state"])] += 1
        for op, prof in (episode.header.get("profiles") or {}).items():
            name = DEFAULT_PROFILE if prof is None else str(prof)
            self.initial_profiles.setdefault(op, Counter())[name] += 1
        for step in episode.operator_steps:
            prof = episode.profile_before(step)
            key = (operator_of(step["agent"]), DEFAULT_PROFILE if prof is None else str(prof))
            a, b = self._state(step["state_before"]), self._state(step["state_after"])
            self.counts.setdefault(key, Counter())[(a, b)] += 1
            self.transitions += 1
        if episode.end is not None and episode.end.get("terminated", True):
            last = (episode.operator_steps[-1]["state_after"] if episode.operator_steps
                    else episode.header["initial_state"])
            self.end_states[self._state(last)] += 1

    def matrix(self, key: tuple[str, str], states: Sequence[str]) -> np.ndarray:
        idx = {s: i for i, s in enumerate(states)}
        m = np.zeros((len(states), len(states)))
        for (a, b), n in self.counts.get(key, Counter()).items():
            m[idx[a], idx[b]] += n
        return m


def count_transitions(episodes: Sequence[EpisodeLog],
                      include_incomplete: bool = False) -> TransitionCounts:
    """Counts over ``episodes``; episodes without an ``/episode_end`` (salvaged from a killed
    run) are skipped unless ``include_incomplete``."""
    out = TransitionCounts()
    for ep in episodes:
        if not ep.complete and not include_incomplete:
            out.skipped_incomplete += 1
            continue
        out.add(ep)
    return out


@dataclass
class ChainEstimate:
    """The estimated MC of one (operator, profile), with counts and intervals."""

    operator: str
    profile: str
    counts: np.ndarray       # (S, S)
    support: np.ndarray      # (S, S) bool: entries with prior mass
    mean: np.ndarray         # (S, S) posterior mean; rows of terminal states are zero
    lower: np.ndarray
    upper: np.ndarray


@dataclass
class Estimate:
    states: tuple[str, ...]
    initial: str
    terminal: np.ndarray
    prior: float
    level: float
    support: str
    chains: dict[tuple[str, str], ChainEstimate]
    initial_profiles: dict[str, Counter]
    episodes: int
    transitions: int
    skipped_incomplete: int
    notes: list[str] = field(default_factory=list)

    def operators(self) -> dict[str, list[str]]:
        """Operator -> its profiles, in first-seen order."""
        out: dict[str, list[str]] = {}
        for op, counter in self.initial_profiles.items():
            out.setdefault(op, []).extend(p for p in counter if p not in out.get(op, []))
        for op, prof in self.chains:
            if prof not in out.setdefault(op, []):
                out[op].append(prof)
        return out

    # model spec --------------------------------------------------------------------------
    def to_system(self, template: SASystem | None = None,
                  hidden: Sequence[str] | None = None, name: str = "estimated") -> SASystem:
        """The estimated chains as an SASystem (dump it with ``coop_sa.spec.dumps_spec``).

        Without ``template`` the states, initial state and terminal flags come from the logs,
        rewards are zero, every operator with more than one profile is hidden (or those named
        in ``hidden``), its initial belief is the empirical frequency of its profiles at the
        start of episodes, and profile dynamics are the identity. With ``template`` its states,
        terminal flags, rewards and profile dynamics are kept and only the performance rows
        with data are replaced.
        """
        if template is not None:
            return self._into_template(template)
        ops = []
        for op, profiles in self.operators().items():
            perf = np.stack([self._chain_or_prior(op, p).mean for p in profiles])
            init_counts = self.initial_profiles.get(op, Counter())
            init = np.array([init_counts.get(p, 0) for p in profiles], dtype=float)
            init = init / init.sum() if init.sum() > 0 else np.full(len(profiles),
                                                                     1 / len(profiles))
            is_hidden = (op in hidden) if hidden is not None else len(profiles) > 1
            ops.append(OperatorModel(name=op, profiles=tuple(profiles), performance=perf,
                                     initial=init, hidden=is_hidden))
        return SASystem(env_states=self.states, initial_env=self.states.index(self.initial),
                        operators=ops, terminal=self.terminal, name=name,
                        meta={"estimate": self.meta()})

    def _chain_or_prior(self, op: str, prof: str) -> ChainEstimate:
        if (op, prof) in self.chains:
            return self.chains[(op, prof)]
        return _posterior(op, prof, np.zeros((len(self.states),) * 2), self._support_mask,
                          self.terminal, self.prior, self.level)

    def _into_template(self, template: SASystem) -> SASystem:
        tstates = list(template.env_states)
        unknown = [s for s in self.states if s not in tstates]
        if unknown:
            raise SpecError(f"template {template.name!r} has no state(s) {unknown} seen in "
                            f"the logs; its states are {tstates}")
        pos = [tstates.index(s) for s in self.states]
        ops = []
        for op in template.operators:
            perf = op.performance.copy()
            for j, prof in enumerate(op.profiles):
                chain = self.chains.get((op.name, prof))
                if chain is None:
                    continue
                for i, s in enumerate(pos):
                    if template.terminal[s] or chain.counts[i].sum() == 0:
                        continue
                    row = np.zeros(len(tstates))
                    row[pos] = chain.mean[i]
                    perf[j, s] = row
            ops.append(OperatorModel(name=op.name, profiles=op.profiles, performance=perf,
                                     initial=op.initial, hidden=op.hidden,
                                     active_profile=op.active_profile, dormant=op.dormant))
        return SASystem(env_states=template.env_states, initial_env=template.initial_env,
                        operators=ops, terminal=template.terminal,
                        enter_reward=template.enter_reward, action_reward=template.action_reward,
                        transition_reward=template.transition_reward,
                        discount=template.discount, horizon=template.horizon,
                        name=f"{template.name}[estimated]",
                        meta={**template.meta, "estimate": self.meta()})

    @property
    def _support_mask(self) -> np.ndarray:
        any_chain = next(iter(self.chains.values()), None)
        if any_chain is None:
            return ~np.zeros((len(self.states),) * 2, dtype=bool)
        return any_chain.support

    def meta(self) -> dict:
        return {"prior": self.prior, "prior_kind": "symmetric Dirichlet over each row's support",
                "support": self.support, "interval": INTERVAL_METHOD, "level": self.level,
                "episodes": self.episodes, "transitions": self.transitions}

    def to_json(self) -> dict:
        """Counts, estimates and intervals of every row, for the companion JSON file."""
        st = self.states
        ops: dict[str, Any] = {}
        for (op, prof), ch in self.chains.items():
            rows = {}
            for i, s in enumerate(st):
                if self.terminal[i]:
                    continue
                succ = {st[j]: {"count": int(ch.counts[i, j]), "p": float(ch.mean[i, j]),
                                "lo": float(ch.lower[i, j]), "hi": float(ch.upper[i, j])}
                        for j in np.flatnonzero(ch.support[i] | (ch.counts[i] > 0))}
                rows[s] = {"n": int(ch.counts[i].sum()), "successors": succ}
            entry = ops.setdefault(op, {"initial_counts": dict(self.initial_profiles.get(
                op, Counter())), "profiles": {}})
            entry["profiles"][prof] = {"transitions": int(ch.counts.sum()), "rows": rows}
        return {"format": "coop-sa-estimate/1", **self.meta(),
                "skipped_incomplete": self.skipped_incomplete, "states": list(st),
                "initial": self.initial, "terminal": [s for s, t in zip(st, self.terminal,
                                                                        strict=True) if t],
                "notes": self.notes, "operators": ops}


def _posterior(op: str, prof: str, counts: np.ndarray, support: np.ndarray,
               terminal: np.ndarray, prior: float, level: float) -> ChainEstimate:
    S = counts.shape[0]
    alpha = np.where(support, prior, 0.0)
    mean, lo, hi = np.zeros((S, S)), np.zeros((S, S)), np.zeros((S, S))
    tail = (1 - level) / 2
    for i in range(S):
        if terminal[i]:
            continue
        a = counts[i] + alpha[i]
        total = a.sum()
        mean[i] = a / total
        live = a > 0
        lo[i, live] = stats.beta.ppf(tail, a[live], total - a[live])
        hi[i, live] = stats.beta.ppf(1 - tail, a[live], total - a[live])
        # Boundary fix (as for the Jeffreys interval): an entry never seen has lower bound 0,
        # an entry that took every transition of its row has upper bound 1; a lone
        # successor has probability exactly 1.
        n = counts[i].sum()
        lo[i, counts[i] == 0] = 0.0
        if n > 0:
            hi[i, counts[i] == n] = 1.0
        lo[i, live & (a == total)] = 1.0
        hi[i, live & (a == total)] = 1.0
    return ChainEstimate(operator=op, profile=prof, counts=counts, support=support, mean=mean,
                         lower=lo, upper=hi)


def estimate(counts: TransitionCounts, prior: float = DEFAULT_PRIOR,
             level: float = DEFAULT_LEVEL, support: str = "observed") -> Estimate:
    """Posterior means and intervals of every (operator, profile) chain in ``counts``."""
    if not prior > 0:
        raise ParameterError(f"the Dirichlet prior must be > 0, got {prior}")
    if not 0 < level < 1:
        raise ParameterError(f"the interval level must be in (0, 1), got {level}")
    if support not in SUPPORTS:
        raise ParameterError(f"support must be one of {SUPPORTS}, got {support!r}")
    if counts.episodes == 0:
        raise ParameterError("no complete episode to estimate from")
    states = tuple(counts.states)
    S = len(states)
    mats = {key: counts.matrix(key, states) for key in counts.counts}
    pooled = sum(mats.values(), np.zeros((S, S)))
    left = pooled.sum(axis=1) > 0
    notes: list[str] = []
    terminal = np.zeros(S, dtype=bool)
    for i, s in enumerate(states):
        ended = counts.end_states.get(s, 0) > 0
        if not left[i]:
            terminal[i] = True
            if not ended:
                notes.append(f"state {s!r} was never left and no episode terminated there; "
                             "it is marked terminal")
        elif ended:
            notes.append(f"episodes terminated in state {s!r}, but it was also left; it is "
                         "kept non-terminal")
    mask = (pooled > 0) if support == "observed" else np.ones((S, S), dtype=bool)
    mask &= ~terminal[:, None]
    initial, n_init = counts.initial_states.most_common(1)[0]
    if n_init != counts.episodes:
        notes.append(f"episodes start in {len(counts.initial_states)} different states; "
                     f"the most common, {initial!r}, is the initial state")
    chains = {key: _posterior(key[0], key[1], m, mask, terminal, prior, level)
              for key, m in mats.items()}
    return Estimate(states=states, initial=initial, terminal=terminal, prior=prior, level=level,
                    support=support, chains=chains, initial_profiles=counts.initial_profiles,
                    episodes=counts.episodes, transitions=counts.transitions,
                    skipped_incomplete=counts.skipped_incomplete, notes=notes)


def estimate_episodes(episodes: Sequence[EpisodeLog], prior: float = DEFAULT_PRIOR,
                      level: float = DEFAULT_LEVEL, support: str = "observed",
                      include_incomplete: bool = False) -> Estimate:
    """``estimate(count_transitions(episodes))`` in one call."""
    return estimate(count_transitions(episodes, include_incomplete), prior=prior, level=level,
                    support=support)
