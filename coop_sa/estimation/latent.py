"""Learn an operator's hidden profile chain from logs without profile labels (EM).

Why: a real person's log has no profile in it (nobody labels the moment a pilot tires), but
the SA-MOMDP needs the profile chain. Per episode the operator's profile z_t is a hidden
Markov chain over the episode's operator steps t (Defs 5-6): on a step the operator controls
it emits the abstract transition x_t -> x'_t with probability T_{z_t}(x_t, x'_t) and its
profile then moves by the *active* matrix A; on a step another operator controls it emits
nothing of its own (the transition depends only on the acting operator's profile) and its
profile moves by the *dormant* matrix D. Other operators' profiles evolve independently, so
each latent operator is its own hidden Markov model.

The forward-backward pass and the M-step are written here, vectorised over episodes, because
the usual libraries do not fit: hmmlearn and pomegranate have one transition matrix for every
step (hmmlearn issue #521, pomegranate #416: no input-dependent transitions) and their
categorical emissions are over symbols, not conditional on the previous observed state.

- M-step: posterior-mean form, expected counts plus the prior as pseudo-counts on every
  entry of the row's support (the MAP under a Dirichlet(1 + prior)).
- Convergence: EM stops when one iteration raises the log-likelihood by less than ``tol``
  (default 1e-6) per emitted step, or after ``max_iter`` iterations (reported).
- Restarts: ``restarts`` random starts (seeded from ``seed``); the highest likelihood wins.
- Profile order (so labels do not switch between runs): by the initial profile probability,
  highest first, rounded to 0.01; ties by the expected step reward over the operator's own
  state visits, highest first.
- Intervals: percentile bootstrap over episodes (``bootstrap`` resamples, each refitted by
  EM from the point estimate and ordered by the same rule).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numba as nb
import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.estimation.counts import ChainEstimate, Estimate, TransitionCounts
from coop_sa.estimation.dynamics import ProfileDynamics

DEFAULT_RESTARTS = 5
DEFAULT_BOOTSTRAP = 200
DEFAULT_TOL = 1e-6
DEFAULT_MAX_ITER = 1000
ORDER_RULE = ("profiles ordered by initial probability (highest first, rounded to 0.01), "
              "ties by expected step reward over the operator's state visits (highest first)")
CONVERGENCE = ("log-likelihood gain per iteration below {tol:g} per emitted step, "
               "at most {max_iter} iterations")


@dataclass
class LatentData:
    """One operator's view of the episodes, padded to the longest: (N, T) arrays."""

    x: np.ndarray        # state index before each operator step
    y: np.ndarray        # state index after
    active: np.ndarray   # True where this operator controlled the step
    valid: np.ndarray    # False on padding
    support: np.ndarray  # (S, S) bool: successors with prior mass
    reward: np.ndarray   # (S, S) mean step reward of s -> s' (0 where unseen)

    @cached_property
    def lengths(self) -> np.ndarray:
        """Steps per episode (computed once: every E-step reads it)."""
        return self.valid.sum(axis=1).astype(np.int64)

    @property
    def n_episodes(self) -> int:
        return self.x.shape[0]

    @property
    def emitted(self) -> int:
        return int((self.active & self.valid).sum())

    def take(self, rows: np.ndarray) -> LatentData:
        return LatentData(self.x[rows], self.y[rows], self.active[rows], self.valid[rows],
                          self.support, self.reward)


def latent_data(sequences: Sequence[Sequence[tuple[bool, int, int]]], n_states: int,
                support: np.ndarray, reward: np.ndarray | None = None) -> LatentData:
    """``sequences[n]`` lists episode n's operator steps as (this operator acted, x, x')."""
    if not sequences:
        raise ParameterError("no episode to learn a latent profile chain from")
    T = max(1, max(len(s) for s in sequences))
    N = len(sequences)
    x, y = np.zeros((N, T), np.int64), np.zeros((N, T), np.int64)
    active, valid = np.zeros((N, T), bool), np.zeros((N, T), bool)
    for n, seq in enumerate(sequences):
        for t, (act, a, b) in enumerate(seq):
            x[n, t], y[n, t], active[n, t], valid[n, t] = a, b, act, True
    rew = np.zeros((n_states, n_states)) if reward is None else np.asarray(reward, float)
    return LatentData(x, y, active, valid, np.asarray(support, bool), rew)


def _permute(order: Sequence[int], initial: np.ndarray, active: np.ndarray,
             dormant: np.ndarray, emission: np.ndarray) -> tuple[np.ndarray, ...]:
    """Per-profile arrays (initial, active, dormant, emission) with the profiles in ``order``."""
    o = np.asarray(order)
    return initial[o], active[np.ix_(o, o)], dormant[np.ix_(o, o)], emission[o]


@dataclass
class LatentParams:
    initial: np.ndarray   # (K,)
    active: np.ndarray    # (K, K)
    dormant: np.ndarray   # (K, K)
    emission: np.ndarray  # (K, S, S), rows over the support (zero rows where no support)

    def copy(self) -> LatentParams:
        return LatentParams(self.initial.copy(), self.active.copy(), self.dormant.copy(),
                            self.emission.copy())

    def permuted(self, order: Sequence[int]) -> LatentParams:
        return LatentParams(*_permute(order, self.initial, self.active, self.dormant,
                                      self.emission))


@dataclass
class Expected:
    """What an E-step returns: the log-likelihood and expected counts."""

    loglik: float
    initial: np.ndarray    # (K,)
    active: np.ndarray     # (K, K)
    dormant: np.ndarray    # (K, K)
    emission: np.ndarray   # (K, S, S)

    def permuted(self, order: Sequence[int]) -> Expected:
        return Expected(self.loglik, *_permute(order, self.initial, self.active, self.dormant,
                                               self.emission))


@nb.njit(cache=True)
def _emissions(x, y, active, n, L, E, em):  # pragma: no cover - compiled
    """em[t, k]: the probability of step t's transition under profile k (1 where another
    operator acted: the step says nothing of this operator's profile)."""
    K = E.shape[0]
    for t in range(L):
        for k in range(K):
            em[t, k] = E[k, x[n, t], y[n, t]] if active[n, t] else 1.0


@nb.njit(cache=True)
def _forward(active, n, L, pi, A, D, em, alpha, scale):  # pragma: no cover - compiled
    """Scaled forward pass of episode n into alpha and scale; False if a step after the
    first has probability 0."""
    K = pi.shape[0]
    tot = 0.0
    for k in range(K):
        alpha[0, k] = pi[k] * em[0, k]
        tot += alpha[0, k]
    scale[0] = tot
    for k in range(K):
        alpha[0, k] /= tot
    for t in range(1, L):
        M = A if active[n, t - 1] else D
        tot = 0.0
        for j in range(K):
            acc = 0.0
            for k in range(K):
                acc += alpha[t - 1, k] * M[k, j]
            alpha[t, j] = acc * em[t, j]
            tot += alpha[t, j]
        scale[t] = tot
        if tot <= 0.0:
            return False
        for j in range(K):
            alpha[t, j] /= tot
    return True


@nb.njit(cache=True)
def _backward(active, n, L, A, D, em, scale, beta):  # pragma: no cover - compiled
    """Backward pass of episode n into beta, scaled by the forward pass's scale."""
    K = beta.shape[1]
    for k in range(K):
        beta[L - 1, k] = 1.0
    for t in range(L - 2, -1, -1):
        M = A if active[n, t] else D
        for k in range(K):
            acc = 0.0
            for j in range(K):
                acc += M[k, j] * em[t + 1, j] * beta[t + 1, j]
            beta[t, k] = acc / scale[t + 1]


@nb.njit(cache=True)
def _accumulate(x, y, active, n, L, A, D, em, alpha, beta, scale, loglik,
                c_init, c_act, c_dor, c_em):  # pragma: no cover - compiled
    """Add episode n's expected counts; returns ``loglik`` plus its log-likelihood."""
    K = alpha.shape[1]
    for t in range(L):
        loglik += np.log(scale[t])
        for k in range(K):
            g = alpha[t, k] * beta[t, k]
            if t == 0:
                c_init[k] += g
            if active[n, t]:
                c_em[k, x[n, t], y[n, t]] += g
    for t in range(L - 1):
        act = active[n, t]
        M = A if act else D
        for k in range(K):
            for j in range(K):
                xi = (alpha[t, k] * M[k, j] * em[t + 1, j] * beta[t + 1, j]
                      / scale[t + 1])
                if act:
                    c_act[k, j] += xi
                else:
                    c_dor[k, j] += xi
    return loglik


@nb.njit(cache=True)
def _forward_backward(x, y, active, lengths, pi, A, D, E):  # pragma: no cover - compiled
    """Scaled forward-backward per episode; returns the log-likelihood and expected counts
    (initial, active transitions, dormant transitions, emissions)."""
    N = x.shape[0]
    K = pi.shape[0]
    T = x.shape[1]
    c_init = np.zeros(K)
    c_act = np.zeros((K, K))
    c_dor = np.zeros((K, K))
    c_em = np.zeros((K, E.shape[1], E.shape[2]))
    alpha = np.zeros((T, K))
    beta = np.zeros((T, K))
    scale = np.zeros(T)
    em = np.zeros((T, K))
    loglik = 0.0
    for n in range(N):
        L = lengths[n]
        if L == 0:
            continue
        _emissions(x, y, active, n, L, E, em)
        if not _forward(active, n, L, pi, A, D, em, alpha, scale) or scale[0] <= 0.0:
            return -np.inf, c_init, c_act, c_dor, c_em
        _backward(active, n, L, A, D, em, scale, beta)
        loglik = _accumulate(x, y, active, n, L, A, D, em, alpha, beta, scale, loglik,
                             c_init, c_act, c_dor, c_em)
    return loglik, c_init, c_act, c_dor, c_em


def e_step(data: LatentData, p: LatentParams) -> Expected:
    """Scaled forward-backward over every episode (compiled)."""
    ll, c0, ca, cd, ce = _forward_backward(data.x, data.y, data.active, data.lengths,
                                           p.initial, p.active, p.dormant, p.emission)
    if not np.isfinite(ll):
        raise FloatingPointError("an episode has probability 0 under the current parameters")
    return Expected(loglik=float(ll), initial=c0, active=ca, dormant=cd, emission=ce)


def _normalise(counts: np.ndarray, prior_mask: np.ndarray, prior: float) -> np.ndarray:
    a = counts + prior * prior_mask
    tot = a.sum(axis=-1, keepdims=True)
    return np.divide(a, tot, out=np.zeros_like(a), where=tot > 0)


def m_step(ex: Expected, support: np.ndarray, prior: float) -> LatentParams:
    K = len(ex.initial)
    ones = np.ones((K, K))
    return LatentParams(initial=_normalise(ex.initial, np.ones(K), prior),
                        active=_normalise(ex.active, ones, prior),
                        dormant=_normalise(ex.dormant, ones, prior),
                        emission=_normalise(ex.emission, support[None].astype(float), prior))


def random_start(data: LatentData, K: int, rng: np.random.Generator) -> LatentParams:
    """Emission rows drawn around the operator's pooled transitions; the profile chain from
    a random sticky matrix (profiles tend to persist); initial probabilities uniform-random."""
    S = data.support.shape[0]
    pooled = np.zeros((S, S))
    m = data.active & data.valid
    np.add.at(pooled, (data.x[m], data.y[m]), 1.0)
    emission = np.zeros((K, S, S))
    for k in range(K):
        for s in np.flatnonzero(data.support.any(axis=1)):
            cols = np.flatnonzero(data.support[s])
            conc = 1.0 + 10.0 * pooled[s, cols] / max(pooled[s, cols].sum(), 1.0)
            emission[k, s, cols] = rng.dirichlet(conc)

    def sticky() -> np.ndarray:
        mat = rng.dirichlet(np.ones(K), size=K)
        return 0.5 * np.eye(K) + 0.5 * mat

    return LatentParams(initial=rng.dirichlet(np.ones(K)), active=sticky(), dormant=sticky(),
                        emission=emission)


@dataclass
class FitResult:
    params: LatentParams
    loglik: float
    iterations: int
    converged: bool
    expected: Expected
    restarts: list[float] = field(default_factory=list)   # final log-likelihood of each


def run_em(data: LatentData, start: LatentParams, prior: float, tol: float = DEFAULT_TOL,
           max_iter: int = DEFAULT_MAX_ITER) -> FitResult:
    """EM from ``start`` until the per-emitted-step gain falls below ``tol``."""
    p = start
    ex = e_step(data, p)
    per_step = max(data.emitted, 1)
    for it in range(1, max_iter + 1):
        p = m_step(ex, data.support, prior)
        new = e_step(data, p)
        gain = new.loglik - ex.loglik
        ex = new
        if gain < tol * per_step:
            return FitResult(p, ex.loglik, it, True, ex)
    return FitResult(p, ex.loglik, max_iter, False, ex)


def expected_reward(data: LatentData, p: LatentParams) -> np.ndarray:
    """Per profile: the mean step reward over the operator's own state visits."""
    visits = np.zeros(data.support.shape[0])
    m = data.active & data.valid
    np.add.at(visits, data.x[m], 1.0)
    w = visits / max(visits.sum(), 1.0)
    return np.einsum("s,kst,st->k", w, p.emission, data.reward)


def order_profiles(data: LatentData, p: LatentParams) -> list[int]:
    """The stated profile order (module docstring)."""
    rew = expected_reward(data, p)
    return sorted(range(len(p.initial)), key=lambda k: (-round(float(p.initial[k]), 2),
                                                        -float(rew[k]), k))


def fit(data: LatentData, K: int, seed: int = 0, restarts: int = DEFAULT_RESTARTS,
        prior: float = 0.5, tol: float = DEFAULT_TOL, max_iter: int = DEFAULT_MAX_ITER,
        progress: Callable[[], None] | None = None) -> FitResult:
    """The best of ``restarts`` EM runs, its profiles in the stated order."""
    if K < 1:
        raise ParameterError(f"the number of latent profiles must be >= 1, got {K}")
    if restarts < 1:
        raise ParameterError(f"restarts must be >= 1, got {restarts}")
    if data.emitted == 0:
        raise ParameterError("the operator never acted in these episodes; nothing to learn")
    best: FitResult | None = None
    finals = []
    for r in range(restarts):
        rng = np.random.default_rng([seed, r])
        res = run_em(data, random_start(data, K, rng), prior, tol, max_iter)
        finals.append(res.loglik)
        if best is None or res.loglik > best.loglik:
            best = res
        if progress is not None:
            progress()
    assert best is not None
    order = order_profiles(data, best.params)
    best.params = best.params.permuted(order)
    best.expected = best.expected.permuted(order)
    best.restarts = finals
    return best


def bootstrap(data: LatentData, point: LatentParams, n: int, seed: int, prior: float,
              tol: float = DEFAULT_TOL, max_iter: int = DEFAULT_MAX_ITER,
              progress: Callable[[], None] | None = None) -> list[LatentParams]:
    """``n`` refits on episodes resampled with replacement, warm-started at ``point``."""
    rng = np.random.default_rng([seed, 104729])
    out = []
    for _ in range(n):
        rows = rng.integers(data.n_episodes, size=data.n_episodes)
        sample = data.take(rows)
        res = run_em(sample, point.copy(), prior, tol, max_iter)
        out.append(res.params.permuted(order_profiles(sample, res.params)))
        if progress is not None:
            progress()
    return out


def percentile_interval(samples: list[np.ndarray], level: float
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Equal-tailed percentile interval of bootstrap replicates (stacked on axis 0)."""
    arr = np.stack(samples)
    tail = 100 * (1 - level) / 2
    return np.percentile(arr, tail, axis=0), np.percentile(arr, 100 - tail, axis=0)


def estimate_latent(est: Estimate, counts: TransitionCounts, operator: str, labels: list[str],
                    support: np.ndarray, seed: int = 0, restarts: int = DEFAULT_RESTARTS,
                    bootstrap_samples: int = DEFAULT_BOOTSTRAP, tol: float = DEFAULT_TOL,
                    max_iter: int = DEFAULT_MAX_ITER,
                    progress: Callable[[], None] | None = None) -> FitResult:
    """Replace ``operator``'s chains and profile chain in ``est`` (a
    ``coop_sa.estimation.counts.Estimate`` from ``counts``) by the EM estimate with len(labels)
    profiles, with bootstrap intervals; any profile labels in the log are ignored."""
    if bootstrap_samples < 0:
        raise ParameterError(f"bootstrap samples must be >= 0, got {bootstrap_samples}")
    index = {s: i for i, s in enumerate(est.states)}
    seqs = [[(op == operator, index[a], index[b]) for op, a, b in seq]
            for seq in counts.sequences]
    data = latent_data(seqs, len(est.states), support, est.reward)
    K = len(labels)
    res = fit(data, K, seed=seed, restarts=restarts, prior=est.prior, tol=tol,
              max_iter=max_iter, progress=progress)
    reps = bootstrap(data, res.params, bootstrap_samples, seed, est.prior, tol, max_iter,
                     progress)
    p = res.params
    if reps:
        lo_e, hi_e = percentile_interval([r.emission for r in reps], est.level)
        lo_0, hi_0 = percentile_interval([r.initial for r in reps], est.level)
        lo_a, hi_a = percentile_interval([r.active for r in reps], est.level)
        lo_d, hi_d = percentile_interval([r.dormant for r in reps], est.level)
    else:  # no bootstrap: no interval
        lo_e, hi_e = np.zeros_like(p.emission), np.ones_like(p.emission)
        lo_0, hi_0 = np.zeros(K), np.ones(K)
        lo_a = lo_d = np.zeros((K, K))
        hi_a = hi_d = np.ones((K, K))
    est.chains = {key: ch for key, ch in est.chains.items() if key[0] != operator}
    for k, label in enumerate(labels):
        est.chains[(operator, label)] = ChainEstimate(
            operator=operator, profile=label, counts=res.expected.emission[k],
            support=support, mean=p.emission[k], lower=lo_e[k], upper=hi_e[k])
    est.initial_profiles = {op: c for op, c in est.initial_profiles.items() if op != operator}
    interval = (f"percentile bootstrap over episodes ({len(reps)} resamples, each refitted "
                "by EM from the point estimate)")
    est.dynamics[operator] = ProfileDynamics(
        operator=operator, profiles=tuple(labels), method="em", initial=p.initial,
        initial_lo=lo_0, initial_hi=hi_0,
        matrices={"active": p.active, "dormant": p.dormant},
        lower={"active": lo_a, "dormant": lo_d}, upper={"active": hi_a, "dormant": hi_d},
        counts={"active": res.expected.active, "dormant": res.expected.dormant},
        interval=interval, loglik=res.loglik,
        fit={"profiles": K, "seed": seed, "restarts": restarts,
             "restart_logliks": res.restarts, "iterations": res.iterations,
             "converged": res.converged,
             "convergence": CONVERGENCE.format(tol=tol, max_iter=max_iter),
             "order": ORDER_RULE, "bootstrap": len(reps), "emitted_steps": data.emitted})
    est.replicates[operator] = [r.emission for r in reps]
    if not res.converged:
        est.notes.append(f"operator {operator!r}: EM stopped after {max_iter} iterations "
                         "without meeting its convergence criterion")
    return res
