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
from coop_sa.estimation.dynamics import ProfileDynamics, dirichlet_rows, from_labels
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.play.agents import operator_of
from coop_sa.play.contract import ARBITER
from coop_sa.recording.reader import EpisodeLog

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
    # profile transitions from the privileged per-step truth: operator -> Counter of
    # ("active" | "dormant", profile before, profile after)
    profile_moves: dict[str, Counter] = field(default_factory=dict)
    reward_sum: Counter = field(default_factory=Counter)       # (s, s') -> sum of step rewards
    reward_n: Counter = field(default_factory=Counter)
    reward_by_operator: dict[tuple[str, str], set] = field(default_factory=dict)
    arbiter_rewards: int = 0                                  # arbiter steps with a reward
    sequences: list[list[tuple[str, str, str]]] = field(default_factory=list)  # (op, s, s')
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
        seq: list[tuple[str, str, str]] = []
        for step in episode.steps:
            if step["agent"] == ARBITER:
                self.arbiter_rewards += bool(step.get("reward"))
                continue
            actor = operator_of(step["agent"])
            known = episode.true_profiles(step)
            prof = episode.profile_given(known, actor)
            key = (actor, DEFAULT_PROFILE if prof is None else str(prof))
            a, b = self._state(step["state_before"]), self._state(step["state_after"])
            self.counts.setdefault(key, Counter())[(a, b)] += 1
            self.transitions += 1
            seq.append((actor, a, b))
            reward = float(step.get("reward", 0.0))
            self.reward_sum[(a, b)] += reward
            self.reward_n[(a, b)] += 1
            self.reward_by_operator.setdefault((a, b), set()).add((actor, reward))
            if known is not None:
                before, after = known
                for op in before.keys() & after.keys():
                    if before[op] is None or after[op] is None:
                        continue
                    mode = "active" if op == actor else "dormant"
                    self.profile_moves.setdefault(op, Counter())[
                        (mode, str(before[op]), str(after[op]))] += 1
        self.sequences.append(seq)
        if episode.end is not None and episode.end.get("terminated", True):
            last = seq[-1][2] if seq else episode.header["initial_state"]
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
    dynamics: dict[str, ProfileDynamics] = field(default_factory=dict)
    reward: np.ndarray | None = None          # (S, S) mean logged step reward of s -> s'
    action_reward: np.ndarray | None = None   # (S, operators) R(s, a) if the logs fit it
    replicates: dict[str, list[np.ndarray]] = field(default_factory=dict)  # EM bootstrap (K,S,S)

    def operators(self) -> dict[str, list[str]]:
        """Operator -> its profiles (the profile chain's order, else first-seen order)."""
        out: dict[str, list[str]] = {op: list(d.profiles) for op, d in self.dynamics.items()}
        for op, counter in self.initial_profiles.items():
            out.setdefault(op, []).extend(p for p in counter if p not in out.get(op, []))
        for op, prof in self.chains:
            if prof not in out.setdefault(op, []):
                out[op].append(prof)
        return out

    # model spec --------------------------------------------------------------------------
    def to_system(self, template: SASystem | None = None,
                  hidden: Sequence[str] | None = None, name: str = "estimated") -> SASystem:
        """The estimated model as an SASystem (dump it with ``coop_sa.formalism.spec.dumps_spec``).

        Without ``template`` the states, initial state and terminal flags come from the logs;
        rewards from the logged step rewards (R(s, a) if they fit it, else per transition
        s -> s', see ``_rewards``); every operator
        with more than one profile is hidden (or those named in ``hidden``); its initial
        belief and its active and dormant profile matrices are the estimated ones. With
        ``template`` its states, terminal flags, rewards and initial beliefs are kept;
        performance rows with data and the estimated active and dormant profile matrices of
        operators whose profiles match replace the template's.
        """
        if template is not None:
            return self._into_template(template)
        ops = []
        S = len(self.states)
        for op, profiles in self.operators().items():
            perf = np.stack([self._chain_or_prior(op, p).mean for p in profiles])
            dyn = self.dynamics[op]   # estimate() gives every operator its profile chain
            is_hidden = (op in hidden) if hidden is not None else len(profiles) > 1
            active = np.broadcast_to(dyn.active, (S, *dyn.active.shape)).copy()
            ops.append(OperatorModel(name=op, profiles=tuple(profiles), performance=perf,
                                     initial=dyn.initial, hidden=is_hidden,
                                     active_profile=active, dormant=dyn.dormant))
        return SASystem(env_states=self.states, initial_env=self.states.index(self.initial),
                        operators=ops, terminal=self.terminal, name=name,
                        action_reward=self.action_reward,
                        transition_reward=self.reward if self.action_reward is None else None,
                        meta={"estimate": {**self.meta(), "rewards": "logs"}})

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
            initial, active, dormant = op.initial, op.active_profile, op.dormant
            dyn = self.dynamics.get(op.name)
            if dyn is not None and dyn.profiles == op.profiles and dyn.counts["active"].any():
                dormant = dyn.dormant   # the template's initial belief (a prior) is kept
                active = np.broadcast_to(dyn.active, active.shape).copy()
            ops.append(OperatorModel(name=op.name, profiles=op.profiles, performance=perf,
                                     initial=initial, hidden=op.hidden,
                                     active_profile=active, dormant=dormant))
        return SASystem(env_states=template.env_states, initial_env=template.initial_env,
                        operators=ops, terminal=template.terminal,
                        enter_reward=template.enter_reward, action_reward=template.action_reward,
                        transition_reward=template.transition_reward,
                        discount=template.discount, horizon=template.horizon,
                        name=f"{template.name}[estimated]",
                        meta={**template.meta, "estimate": {**self.meta(),
                                                            "rewards": "template"}})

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
                succ = {st[j]: {"count": _num(ch.counts[i, j]), "p": float(ch.mean[i, j]),
                                "lo": float(ch.lower[i, j]), "hi": float(ch.upper[i, j])}
                        for j in np.flatnonzero(ch.support[i] | (ch.counts[i] > 0))}
                rows[s] = {"n": _num(ch.counts[i].sum()), "successors": succ}
            entry = ops.setdefault(op, {"initial_counts": dict(self.initial_profiles.get(
                op, Counter())), "profiles": {}})
            entry["profiles"][prof] = {"transitions": _num(ch.counts.sum()), "rows": rows}
        for op, dyn in self.dynamics.items():
            entry = ops.setdefault(op, {"profiles": {}})
            entry["labels"] = list(dyn.profiles)
            entry["latent"] = dyn.method == "em"
            if entry["latent"]:
                entry.pop("initial_counts", None)   # the labels in the log were not used
            entry["dynamics"] = dyn.to_json()
            entry["loglik"] = dyn.loglik
        return {"format": "coop-sa-estimate/1", **self.meta(),
                "skipped_incomplete": self.skipped_incomplete, "states": list(st),
                "initial": self.initial, "terminal": [s for s, t in zip(st, self.terminal,
                                                                        strict=True) if t],
                "reward_form": ("R(s, a) per state and operator" if self.action_reward
                                is not None else "mean reward per transition s -> s'"),
                "notes": self.notes, "operators": ops}


def pooled_rate(est: Estimate, operator: str, pairs: Sequence[tuple[str, str]]
                ) -> dict[str, dict[str, float]]:
    """Per profile of ``operator``: the probability of the listed transitions s -> s' given
    their source states, pooled over the sources (weighted by the operator's observed or, for
    EM, expected visits), with a ``level`` interval: the Beta posterior of the pooled counts
    (labels) or the percentile bootstrap with the point estimate's weights (EM). The UAV's
    photo success is the pooled rate of W_i|flags -> W_i|flags+photo."""
    idx = {s: i for i, s in enumerate(est.states)}
    for a, b in pairs:
        if a not in idx or b not in idx:
            raise ParameterError(f"rate {a!r} -> {b!r}: state not in the logs")
    src = sorted({idx[a] for a, _ in pairs})
    out: dict[str, dict[str, float]] = {}
    tail = (1 - est.level) / 2
    for k, prof in enumerate(est.operators().get(operator, [])):
        ch = est.chains.get((operator, prof))
        if ch is None:
            continue
        visits = ch.counts[src].sum(axis=1)
        hits = sum(ch.counts[idx[a], idx[b]] for a, b in pairs)
        n = float(visits.sum())
        if n == 0:
            continue
        w = dict(zip(src, visits / n, strict=True))

        def rate(mat: np.ndarray, w: dict = w) -> float:
            return float(sum(w[idx[a]] * mat[idx[a], idx[b]] for a, b in pairs))

        if operator in est.replicates:
            reps = [rate(r[k]) for r in est.replicates[operator]]
            lo, hi = (np.percentile(reps, [100 * tail, 100 * (1 - tail)]) if reps
                      else (0.0, 1.0))
            p = rate(ch.mean)
        else:
            a_, b_ = hits + est.prior, n - hits + est.prior
            p = a_ / (a_ + b_)
            lo, hi = stats.beta.ppf([tail, 1 - tail], a_, b_)
        out[prof] = {"p": p, "ci95_low": float(lo), "ci95_high": float(hi), "n": _num(n),
                     "hits": _num(hits)}
    return out


def _num(x: float) -> int | float:
    """A count for JSON: an int when whole (labelled counts), else expected counts (EM)."""
    return int(x) if float(x).is_integer() else round(float(x), 4)


def _posterior(op: str, prof: str, counts: np.ndarray, support: np.ndarray,
               terminal: np.ndarray, prior: float, level: float) -> ChainEstimate:
    live = support & ~terminal[:, None]
    mean, lo, hi = dirichlet_rows(np.where(terminal[:, None], 0.0, counts), live, prior, level)
    return ChainEstimate(operator=op, profile=prof, counts=counts, support=support, mean=mean,
                         lower=lo, upper=hi)


def estimate_counts(counts: TransitionCounts, prior: float = DEFAULT_PRIOR,
                    level: float = DEFAULT_LEVEL, support: str = "observed"
                    ) -> tuple[Estimate, np.ndarray]:
    """Posterior means and intervals of every (operator, profile) chain in ``counts``, each
    operator's profile chain from the per-step labels, and rewards from the step rewards;
    with the support mask of the chains (the transitions a chain may take)."""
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
    est = Estimate(states=states, initial=initial, terminal=terminal, prior=prior, level=level,
                   support=support, chains=chains, initial_profiles=counts.initial_profiles,
                   episodes=counts.episodes, transitions=counts.transitions,
                   skipped_incomplete=counts.skipped_incomplete, notes=notes)
    est.reward, est.action_reward = _rewards(counts, states, list(est.operators()), notes)
    for op, profiles in est.operators().items():
        est.dynamics[op] = from_labels(op, profiles, counts.profile_moves.get(op, Counter()),
                                       counts.initial_profiles.get(op, Counter()), support,
                                       prior, level, INTERVAL_METHOD)
        if op not in counts.profile_moves and len(profiles) > 1:
            notes.append(f"operator {op!r}: no per-step profiles in the logs; its profile "
                         "chain is the identity (profiles fixed for an episode)")
    return est, mask


def _rewards(counts: TransitionCounts, states: tuple[str, ...], operators: list[str],
             notes: list[str]) -> tuple[np.ndarray, np.ndarray | None]:
    """The logged step rewards as the spec's rewards: R(s, a) (``action``, the paper's form)
    when each (state, operator) was always paid the same, else a reward per transition s -> s'
    (its mean, with a note when operators were paid differently for the same transition).
    Returns (per-transition mean, R(s, a) or None)."""
    idx = {s: i for i, s in enumerate(states)}
    reward = np.zeros((len(states),) * 2)
    for (a, b), n in counts.reward_n.items():
        reward[idx[a], idx[b]] = counts.reward_sum[(a, b)] / n
    by_state_op: dict[tuple[str, str], set] = {}
    for (a, _), seen in counts.reward_by_operator.items():
        for actor, r in seen:
            by_state_op.setdefault((a, actor), set()).add(r)
    action = None
    if all(len(v) == 1 for v in by_state_op.values()) and {
            op for _, op in by_state_op} <= set(operators):
        action = np.zeros((len(states), len(operators)))
        for (a, op), v in by_state_op.items():
            action[idx[a], operators.index(op)] = next(iter(v))
    else:
        varied = [k for k, seen in counts.reward_by_operator.items()
                  if len({r for _, r in seen}) > 1]
        if varied:
            notes.append(f"{len(varied)} transition(s) were paid different rewards (e.g. "
                         f"{varied[0][0]!r} -> {varied[0][1]!r}); the spec has their mean")
    if counts.arbiter_rewards:
        notes.append(f"{counts.arbiter_rewards} arbiter step(s) carried a reward; a spec pays "
                     "rewards on operator steps only, so they are left out")
    return reward, action
