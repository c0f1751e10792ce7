"""POMCP (Silver & Veness 2010) for SA-MOMDPs: UCT over action-observation histories.

MOMDP-aware: the observation is the next observable state x', so the history fixes x and a
simulation only has to sample the hidden state h. By default the root belief over h is the
exact Bayes posterior (no particle deprivation); ``particles=N`` keeps a particle belief
instead (rejection-sampling updates plus reinvigoration), for hidden spaces too large to
enumerate. Tabular models run in a compiled loop (``planners._pomcp_numba``); any other object
with the generative interface below runs in Python (``planners._pomcp_py``).

Generative protocol (duck-typed; ``TabularMOMDP`` satisfies it):
  ``n_actions: int``; ``x0`` (hashable observable state); ``step(x, h, a, rng) -> (x', h', r)``;
  a root belief: ``b0`` (probabilities over hidden states 0..H-1) or ``sample_hidden(rng)``;
  optional: ``terminal[x]`` or ``is_terminal(x)``, ``discount`` (1), ``horizon`` (None),
  ``reward_range() -> (lo, hi)`` (needed unless ``c`` is given), and
  ``update_belief(belief, x, a, x') -> belief`` for an exact belief (else particles).

Depth = the most steps one simulation takes (tree + rollout) from the current root, as in
Silver's code; with a model horizon the remaining horizon caps it.
"""

from __future__ import annotations

import math
import time

import numpy as np

from coop_sa.belief import ImpossibleObservation, update_belief
from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.momdp import TabularMOMDP
from planners import _pomcp_numba as K
from planners.rollout import TableRollout

ACCURACY = 0.01             # Silver's default: depth where discount^depth < ACCURACY
UNDISCOUNTED_DEPTH = 100    # Silver's default depth when discount = 1
REJECTION_ATTEMPTS = 100    # rejection-sampling attempts per wanted particle
INITIAL_NODES = 4096


class ParticleDeprivation(CoopSAError):
    """No particle of the belief explains what was observed."""


def default_depth(discount: float, horizon: int | None) -> int:
    """The search depth Silver's code uses: the horizon, else where discount^d < 1%."""
    if horizon is not None:
        return int(horizon)
    if discount >= 1.0:
        return UNDISCOUNTED_DEPTH
    if discount <= 0.0:
        return 1
    return max(1, math.ceil(math.log(ACCURACY) / math.log(discount)))


def _check_budget(sims, seconds) -> None:
    if sims is not None and (int(sims) != sims or sims <= 0):
        raise ParameterError(f"POMCP: sims must be a positive integer, got {sims!r}")
    if seconds is not None and not (seconds > 0 and math.isfinite(seconds)):
        raise ParameterError(f"POMCP: seconds must be a positive number, got {seconds!r}")


def _make_rng(seed) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    return np.random.default_rng(seed)


class POMCP:
    """Monte-Carlo tree search over histories, from the current root belief.

    ``search()`` runs the budget and returns the best tried action; ``update(a, x')`` makes
    the real step: the (a, x') subtree becomes the root (``reuse=True``) and the belief is
    updated. ``seed`` may be an int, None or a ``numpy.random.Generator`` (used as is).
    ``c`` defaults to the reward range R_hi - R_lo (Silver's choice), or ``c_scale`` times it.
    """

    def __init__(self, model, *, sims: int | None = None, seconds: float | None = None,
                 c: float | None = None, depth: int | None = None,
                 discount: float | None = None, rollout=None, seed=0,
                 particles: int | None = None, reuse: bool = True,
                 c_scale: float | None = None) -> None:
        _check_budget(sims, seconds)
        if sims is None and seconds is None:
            raise ParameterError("POMCP: no budget; give sims=N or seconds=S")
        if c is not None and not (c >= 0 and math.isfinite(c)):
            raise ParameterError(f"POMCP: exploration constant c must be >= 0, got {c!r}")
        if depth is not None and (int(depth) != depth or depth <= 0):
            raise ParameterError(f"POMCP: depth must be a positive integer, got {depth!r}")
        if particles is not None and (int(particles) != particles or particles < 1):
            raise ParameterError(f"POMCP: particles must be a positive integer, got "
                                 f"{particles!r}")
        gamma = float(getattr(model, "discount", 1.0) if discount is None else discount)
        if not 0.0 <= gamma <= 1.0:
            raise ParameterError(f"POMCP: discount must be in [0, 1], got {gamma!r}")
        self.model = model
        self.horizon = getattr(model, "horizon", None)
        self.discount = gamma
        self._check_bounded()
        if c_scale is not None and not (c_scale >= 0 and math.isfinite(c_scale)):
            raise ParameterError(f"POMCP: c_scale must be >= 0, got {c_scale!r}")
        if c is not None and c_scale is not None:
            raise ParameterError("POMCP: give c or c_scale, not both")
        if c is None:
            if not hasattr(model, "reward_range"):
                raise ParameterError("POMCP: the model has no reward_range(); give c")
            lo, hi = model.reward_range()
            c = float(hi - lo) * (1.0 if c_scale is None else float(c_scale))
        self.c = float(c)
        self.depth = int(depth) if depth is not None else default_depth(gamma, self.horizon)
        self.sims, self.seconds = sims, seconds
        self.rng = _make_rng(seed)
        self.reuse = bool(reuse)
        self.particles = None if particles is None else int(particles)
        self.n_actions = int(model.n_actions)
        self.last_sims = 0
        self.t = 0
        compiled = isinstance(model, TabularMOMDP) and (
            rollout is None or isinstance(rollout, TableRollout | np.ndarray))
        if compiled:
            self._backend = _TabularBackend(self, rollout)
        else:
            from planners._pomcp_py import GenerativeBackend
            self._backend = GenerativeBackend(self, rollout)
        self.x = self._backend.x

    def _check_bounded(self) -> None:
        m = self.model
        if self.discount < 1.0 or self.horizon is not None:
            return
        term = getattr(m, "terminal", None)
        if term is not None and np.any(np.asarray(term, dtype=bool)):
            return
        if term is None and hasattr(m, "is_terminal"):
            return  # a generative model that can end episodes
        raise ParameterError(
            f"POMCP: model {getattr(m, 'name', '')!r} has no terminal states, discount 1 and "
            "no horizon, so returns are unbounded; give discount < 1 or a model horizon")

    # public interface ------------------------------------------------------------------
    @property
    def belief(self) -> np.ndarray:
        """The hidden-state belief at the root (a histogram of the particles in particle
        mode; the particle array itself for generative models without ``b0``)."""
        return self._backend.belief()

    def reset(self, x=None, belief=None) -> None:
        """Start a new episode: empty tree at x (default the model's x0) with belief (default
        b0). Buffers are kept, so an arbiter can call this every episode cheaply."""
        self.t = 0
        self._backend.reset(x, belief)
        self.x = self._backend.x

    def max_depth(self) -> int:
        if self.horizon is None:
            return self.depth
        return min(self.depth, int(self.horizon) - self.t)

    def search(self, sims: int | None = None, seconds: float | None = None) -> int:
        """Run the budget (default: the constructor's) from the root; return the best tried
        action (highest mean return, ties at random)."""
        if sims is None and seconds is None:
            sims, seconds = self.sims, self.seconds
        _check_budget(sims, seconds)
        if self._backend.root_terminal():
            raise ParameterError(f"POMCP: the root state {self.x!r} is terminal; nothing to "
                                 "plan")
        depth = self.max_depth()
        if depth <= 0:
            raise ParameterError(f"POMCP: the model horizon {self.horizon} is used up "
                                 f"after {self.t} steps")
        done = 0
        if seconds is None:
            done = self._backend.run(int(sims), depth)
        else:
            deadline = time.perf_counter() + seconds
            chunk = 16
            while True:
                if sims is not None:
                    chunk = min(chunk, int(sims) - done)
                    if chunk <= 0:
                        break
                t1 = time.perf_counter()
                done += self._backend.run(chunk, depth)
                now = time.perf_counter()
                if now >= deadline:
                    break
                rate = chunk / max(now - t1, 1e-9)
                chunk = int(max(1, min(rate * (deadline - now) * 0.5, rate * 0.02)))
        self.last_sims = done
        return self.best_action()

    def best_action(self) -> int:
        q, n = self._backend.root_q()
        best, ties = -math.inf, []
        for a in range(self.n_actions):  # plain Python: A is small and this runs per decision
            if n[a] > 0:
                if q[a] > best:
                    best, ties = q[a], [a]
                elif q[a] == best:
                    ties.append(a)
        if not ties:
            raise ParameterError("POMCP: no action was tried at the root; run search() "
                                 "with a larger budget")
        if len(ties) == 1:
            return int(ties[0])
        return int(ties[int(self.rng.random() * len(ties)) % len(ties)])

    def root_stats(self) -> dict:
        """Root Q estimates (nan for untried actions), visit counts, simulations of the last
        search and visits of the root (which include those kept by tree reuse)."""
        q, n = self._backend.root_q()
        return {"q": [float(v) if k > 0 else math.nan for v, k in zip(q, n, strict=True)],
                "visits": [int(k) for k in n], "sims": int(self.last_sims),
                "root_visits": int(sum(n))}

    def update(self, action: int, next_x) -> None:
        """The real step (action, observed next_x): exact (or particle) belief update and,
        with reuse, the (action, next_x) subtree as the new root."""
        if not 0 <= int(action) < self.n_actions:
            raise ParameterError(f"POMCP: action {action!r} out of range "
                                 f"0..{self.n_actions - 1}")
        self._backend.update(int(action), next_x)
        self.x = self._backend.x
        self.t += 1

    @property
    def tree_size(self) -> int:
        return self._backend.tree_size()


class _TabularBackend:
    """The compiled path: tree in numpy arrays, exact or particle belief over int hidden."""

    def __init__(self, owner: POMCP, rollout) -> None:
        m: TabularMOMDP = owner.model
        self.o = owner
        self.m = m
        self.X, self.H, self.A = m.n_obs, m.n_hidden, m.n_actions
        if rollout is None:
            self.use_table = False
            self.rollout_cdf = np.zeros((1, 1))
        else:
            table = rollout if isinstance(rollout, TableRollout) else TableRollout(rollout)
            self.use_table = True
            self.rollout_cdf = table.for_model(self.X, self.A, self.H)
        self.terminal = np.ascontiguousarray(m.terminal, dtype=np.bool_)
        self.cum = K.run_cumsum(m.ptr, m.prob)
        self._alloc(INITIAL_NODES if owner.sims is None else
                    max(64, min(int(owner.sims) + 2, 1 << 20)))
        self.path_v = np.zeros(1, dtype=np.int64)
        self.path_q = np.zeros(1, dtype=np.int64)
        self.path_r = np.zeros(1)
        self._no_particles = np.zeros(1, dtype=np.int64)
        self.reset(None, None)

    def _alloc(self, cap: int) -> None:
        self.bufs = [self._arrays(cap), self._arrays(cap)]
        self.cap = cap
        n_p = cap if self.o.particles is not None else 1
        self.p_h = np.zeros(n_p, dtype=np.int64)
        self.p_next = np.zeros(n_p, dtype=np.int64)
        self.counts = np.zeros(2, dtype=np.int64)

    def _arrays(self, cap: int) -> dict:
        A = self.A
        return {"v_x": np.zeros(cap, np.int64), "v_n": np.zeros(cap, np.int64),
                "v_sib": np.zeros(cap, np.int64), "v_phead": np.zeros(cap, np.int64),
                "v_pcount": np.zeros(cap, np.int64), "q_n": np.zeros(cap * A, np.int64),
                "q_v": np.zeros(cap * A), "q_head": np.zeros(cap * A, np.int64)}

    @property
    def t(self) -> dict:
        return self.bufs[0]

    def _grow(self) -> None:
        new = self.cap * 2
        for i, buf in enumerate(self.bufs):
            grown = self._arrays(new)
            if i == 0:
                for k, arr in buf.items():
                    grown[k][:len(arr)] = arr
            self.bufs[i] = grown
        if self.o.particles is not None:
            for name in ("p_h", "p_next"):
                arr = getattr(self, name)
                grown = np.zeros(len(arr) * 2, dtype=np.int64)
                grown[:len(arr)] = arr
                setattr(self, name, grown)
        self.cap = new

    def _init_root(self, x: int) -> None:
        t, A = self.t, self.A
        self.counts[0] = 1
        self.counts[1] = 0
        t["v_x"][0] = x
        t["v_n"][0] = 0
        t["v_sib"][0] = -1
        t["v_phead"][0] = -1
        t["v_pcount"][0] = 0
        t["q_n"][:A] = 0
        t["q_v"][:A] = 0.0
        t["q_head"][:A] = -1

    def reset(self, x, belief) -> None:
        m = self.m
        self.x = int(m.x0 if x is None else x)
        if not 0 <= self.x < self.X:
            raise ParameterError(f"POMCP: observable state {self.x} out of range")
        if belief is None:
            self.b = m.b0 / m.b0.sum()  # validated by TabularMOMDP
        else:
            b = np.asarray(belief, dtype=np.float64)
            if b.shape != (self.H,) or np.any(b < 0) or not abs(b.sum() - 1) < 1e-9:
                raise ParameterError(f"POMCP: belief {b} is not a distribution over {self.H} "
                                     "hidden states")
            self.b = b / b.sum()
        self.cdf = np.cumsum(self.b)
        if self.o.particles is not None:
            self.root_particles = self._sample_from(self.b, self.o.particles)
        else:
            self.root_particles = self._no_particles
        self._init_root(self.x)

    def _sample_from(self, b: np.ndarray, n: int) -> np.ndarray:
        cdf = np.cumsum(b)
        idx = np.searchsorted(cdf, self.o.rng.random(n) * cdf[-1], side="right")
        return np.minimum(idx, self.H - 1).astype(np.int64)

    def belief(self) -> np.ndarray:
        if self.o.particles is None:
            return self.b.copy()
        return np.bincount(self.root_particles, minlength=self.H) / len(self.root_particles)

    def root_terminal(self) -> bool:
        return bool(self.terminal[self.x])

    def tree_size(self) -> int:
        return int(self.counts[0])

    def run(self, n: int, depth: int) -> int:
        if len(self.path_v) < depth:
            self.path_v = np.zeros(depth, dtype=np.int64)
            self.path_q = np.zeros(depth, dtype=np.int64)
            self.path_r = np.zeros(depth)
        m, o = self.m, self.o
        use_p = o.particles is not None
        cdf = self.cdf
        done = 0
        while done < n:
            t = self.t
            k = K.simulate(n - done, o.rng, m.ptr, m.next_x, m.next_h, self.cum, m.reward,
                           self.terminal, self.X, self.H, self.A, o.c, o.discount, depth, cdf,
                           self.root_particles, use_p, self.use_table, self.rollout_cdf,
                           self.counts, t["v_x"], t["v_n"], t["v_sib"], t["v_phead"],
                           t["v_pcount"], t["q_n"], t["q_v"], t["q_head"], self.p_h,
                           self.p_next, self.path_v, self.path_q, self.path_r)
            done += k
            if done < n:
                self._grow()
        return done

    def root_q(self) -> tuple[list, list]:
        t = self.t
        return t["q_v"][:self.A].tolist(), t["q_n"][:self.A].tolist()

    def update(self, a: int, next_x) -> None:
        x2 = int(next_x)
        if not 0 <= x2 < self.X:
            raise ParameterError(f"POMCP: observable state {next_x!r} out of range")
        t = self.t
        child = (K.find_child(0, a, x2, self.A, t["v_x"], t["v_sib"], t["q_head"])
                 if self.o.reuse else -1)
        if self.o.particles is None:
            m = self.m
            post, total = K.exact_update(m.ptr, m.next_x, m.next_h, m.prob, self.X, self.H, a,
                                         self.x, x2, self.b)
            if total <= 0.0:
                update_belief(m, self.b, self.x, a, x2)  # raises ImpossibleObservation
            self.b = post
            self.cdf = np.cumsum(post)
        else:
            kept = (K.node_particles(child, t["v_phead"], t["v_pcount"], self.p_h, self.p_next)
                    if child != -1 else np.zeros(0, dtype=np.int64))
            self.root_particles = self._particle_update(a, x2, kept)
        self.x = x2
        if child != -1:
            d = self.bufs[1]
            n = K.compact(child, self.A, self.counts, t["v_x"], t["v_n"], t["v_sib"], t["q_n"],
                          t["q_v"], t["q_head"], d["v_x"], d["v_n"], d["v_sib"], d["v_phead"],
                          d["v_pcount"], d["q_n"], d["q_v"], d["q_head"])
            self.bufs.reverse()
            self.counts[0] = n
            self.counts[1] = 0
        else:
            self._init_root(x2)

    def _particle_update(self, a: int, x2: int, kept: np.ndarray) -> np.ndarray:
        """Particles after (x, a, x2): those the search saw reach (a, x2), topped up by
        rejection sampling from the root particles, then reinvigorated from the exact
        posterior of the particle histogram if rejection sampling falls short."""
        o, m = self.o, self.m
        want = o.particles
        rng = o.rng
        if len(kept) >= want:
            return rng.permutation(kept)[:want].astype(np.int64)
        extra = K.rejection_particles(rng, m.ptr, m.next_x, m.next_h, self.cum, self.X, self.H,
                                      a, self.x, x2, self.root_particles, want - len(kept),
                                      REJECTION_ATTEMPTS * want)
        out = np.concatenate([kept, extra]).astype(np.int64)
        if len(out) < want:
            prior = np.bincount(self.root_particles, minlength=self.H) / len(self.root_particles)
            try:
                post, _ = update_belief(m, prior, self.x, a, x2)
            except ImpossibleObservation as exc:
                raise ParticleDeprivation(
                    f"POMCP: no particle explains observing {m.obs_labels[x2]!r} after "
                    f"{m.action_labels[a]!r} in {m.obs_labels[self.x]!r}") from exc
            out = np.concatenate([out, self._sample_from(post, want - len(out))])
        return out
