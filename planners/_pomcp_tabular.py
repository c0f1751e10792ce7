"""The compiled path of ``planners.pomcp.POMCP``: the tree in numpy arrays, searched by
``planners._pomcp_numba``; exact (or particle) belief over integer hidden states."""

from __future__ import annotations

import numpy as np

from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.formalism.belief import ImpossibleObservation, update_belief
from coop_sa.formalism.momdp import TabularMOMDP
from planners import _pomcp_numba as K
from planners.rollout import TableRollout
from planners.value_iteration import fully_observable_values

INITIAL_NODES = 4096
REJECTION_ATTEMPTS = 100    # rejection-sampling attempts per wanted particle
LEAVES = {"rollout": K.LEAF_ROLLOUT, "fo-value": K.LEAF_FO_VALUE, "qmdp": K.LEAF_QMDP}


class ParticleDeprivation(CoopSAError):
    """No particle of the belief explains what was observed."""


class TabularBackend:
    """The compiled path: tree in numpy arrays, exact or particle belief over int hidden."""

    def __init__(self, owner, rollout) -> None:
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
        self._estimates(owner)
        self._alloc(INITIAL_NODES if owner.sims is None else
                    max(64, min(int(owner.sims) + 2, 1 << 20)))
        self.path_v = np.zeros(1, dtype=np.int64)
        self.path_q = np.zeros(1, dtype=np.int64)
        self.path_r = np.zeros(1)
        self._no_particles = np.zeros(1, dtype=np.int64)
        self.reset(None, None)

    def _estimates(self, o) -> None:
        """The kernel's view of the leaf estimate, priors and backups."""
        self.leaf_kind = LEAVES.get(o.leaf, K.LEAF_CONSTANT) if isinstance(o.leaf, str) \
            else K.LEAF_CONSTANT
        self.leaf_constant = float(o.leaf) if self.leaf_kind == K.LEAF_CONSTANT else 0.0
        if self.leaf_kind in (K.LEAF_FO_VALUE, K.LEAF_QMDP) or o.prior is not None:
            fo = fully_observable_values(self.m)
            self.v_fo, self.q_fo = fo.V, fo.Q
        else:
            self.v_fo, self.q_fo = np.zeros((1, 1)), np.zeros((1, 1, 1))
        # most distinct next observable states of any (a, x): bounds one outcome table
        keys = np.repeat(np.arange(len(self.m.ptr) - 1) // self.H, np.diff(self.m.ptr))
        pairs = np.unique(keys * self.X + self.m.next_x)
        self.fan_out = int(np.bincount(pairs // self.X).max()) if len(pairs) else 1
        rows = self.H * max(1, int(np.diff(self.m.ptr).max(initial=1)))
        self.scratch = (np.zeros(rows, np.int64), np.zeros((rows, self.H)), np.zeros(rows))

    def _alloc(self, cap: int) -> None:
        self.bufs = [self._arrays(cap), self._arrays(cap)]
        self.cap = cap
        n_p = cap if self.o.particles is not None else 1
        self.p_h = np.zeros(n_p, dtype=np.int64)
        self.p_next = np.zeros(n_p, dtype=np.int64)
        self.counts = np.zeros(3, dtype=np.int64)

    def _arrays(self, cap: int) -> dict:
        A, H = self.A, self.H
        n_o = cap * min(self.fan_out, 4) if self.o.node_beliefs else 1
        n_b = cap if self.o.node_beliefs else 1
        return {"v_x": np.zeros(cap, np.int64), "v_n": np.zeros(cap, np.int64),
                "v_sib": np.zeros(cap, np.int64), "v_phead": np.zeros(cap, np.int64),
                "v_pcount": np.zeros(cap, np.int64), "v_val": np.zeros(cap),
                "v_b": np.zeros(n_b * H), "q_n": np.zeros(cap * A, np.int64),
                "q_v": np.zeros(cap * A), "q_head": np.zeros(cap * A, np.int64),
                "q_o": np.full(cap * A, -1, np.int64), "q_k": np.zeros(cap * A, np.int64),
                **self._outcome_arrays(n_o)}

    def _outcome_arrays(self, n: int) -> dict:
        return {"o_x": np.zeros(n, np.int64), "o_p": np.zeros(n), "o_r": np.zeros(n),
                "o_child": np.zeros(n, np.int64), "o_b": np.zeros(n * self.H),
                "o_val": np.zeros(n)}

    @property
    def t(self) -> dict:
        return self.bufs[0]

    def _grow(self) -> None:
        """Double whatever is full: nodes, outcomes, particles (the live tree is copied)."""
        cur = self.t
        nodes_full = self.counts[0] + 1 > self.cap
        for i, buf in enumerate(self.bufs):
            grown = {k: arr for k, arr in buf.items()}
            if nodes_full:
                grown = self._arrays(self.cap * 2)
                for k in grown:
                    if k.startswith("o_"):
                        grown[k] = buf[k]
            if self.o.node_beliefs and (self.counts[2] + self.o.max_depth() * self.fan_out
                                        > len(buf["o_x"])):
                bigger = self._outcome_arrays(2 * len(buf["o_x"]) + self.o.max_depth()
                                              * self.fan_out)
                grown.update(bigger)
            if i == 0:
                for k, arr in cur.items():
                    if grown[k] is not arr:
                        grown[k][:len(arr)] = arr
            self.bufs[i] = grown
        if nodes_full:
            self.cap *= 2
        if self.o.particles is not None and self.counts[1] + 1 > len(self.p_h):
            for name in ("p_h", "p_next"):
                arr = getattr(self, name)
                grown = np.zeros(len(arr) * 2, dtype=np.int64)
                grown[:len(arr)] = arr
                setattr(self, name, grown)

    def _init_root(self, x: int) -> None:
        t = self.t
        K.init_root(x, self.A, self.counts, t["v_x"], t["v_n"], t["v_sib"], t["v_phead"],
                    t["v_pcount"], t["q_n"], t["q_v"], t["q_head"], t["q_o"])
        self._set_root_belief()

    def _set_root_belief(self) -> None:
        if self.o.node_beliefs or len(self.t["v_b"]) >= self.H:
            self.t["v_b"][:self.H] = self.b

    def reset(self, x, belief) -> None:
        m = self.m
        self.x = int(m.x0 if x is None else x)
        if not 0 <= self.x < self.X:
            raise ParameterError(f"POMCP: observable state {self.x} out of range")
        self.b = self._check_belief(m.b0 if belief is None else belief)
        self.cdf = np.cumsum(self.b)
        if self.o.particles is not None:
            self.root_particles = self._sample_from(self.b, self.o.particles)
        else:
            self.root_particles = self._no_particles
        self._init_root(self.x)

    def _check_belief(self, belief) -> np.ndarray:
        b = np.asarray(belief, dtype=np.float64)
        if b.shape != (self.H,) or np.any(b < 0) or not abs(b.sum() - 1) < 1e-9:
            raise ParameterError(f"POMCP: belief {b} is not a distribution over {self.H} "
                                 "hidden states")
        return b / b.sum()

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
        if not o.node_beliefs and len(self.t["v_b"]) >= self.H:
            self.t["v_b"][:self.H] = self.b if not use_p else self.belief()
        done = 0
        while done < n:
            t = self.t
            k = K.simulate(n - done, o.rng, m.ptr, m.next_x, m.next_h, m.prob, self.cum,
                           m.reward, self.terminal, self.X, self.H, self.A, o.c, o.discount,
                           depth, o.t, self.cdf, self.root_particles, use_p, self.use_table,
                           self.rollout_cdf, self.leaf_kind, self.leaf_constant, self.v_fo,
                           self.q_fo, o.prior is not None, o.prior_count, o.node_beliefs,
                           o.backup == "bellman", self.fan_out, self.counts, t["v_x"],
                           t["v_n"], t["v_sib"], t["v_phead"], t["v_pcount"], t["v_val"],
                           t["v_b"], t["q_n"], t["q_v"], t["q_head"], t["q_o"], t["q_k"],
                           t["o_x"], t["o_p"], t["o_r"], t["o_child"], t["o_b"], t["o_val"],
                           self.p_h, self.p_next, self.path_v, self.path_q, self.path_r,
                           *self.scratch)
            done += k
            if done < n:
                self._grow()
        return done

    def root_q(self) -> tuple[list, list]:
        t = self.t
        return t["q_v"][:self.A].tolist(), t["q_n"][:self.A].tolist()

    def update(self, a: int, next_x, belief) -> None:
        x2 = int(next_x)
        if not 0 <= x2 < self.X:
            raise ParameterError(f"POMCP: observable state {next_x!r} out of range")
        t = self.t
        child = (K.find_child(0, a, x2, self.A, t["v_x"], t["v_sib"], t["q_head"])
                 if self.o.reuse else -1)
        if self.o.particles is None:
            post = (update_belief(self.m, self.b, self.x, a, x2)[0] if belief is None
                    else self._check_belief(belief))
            if (child != -1 and self.o.node_beliefs
                    and not np.allclose(t["v_b"][child * self.H:(child + 1) * self.H], post,
                                        atol=1e-9)):
                child = -1     # the caller's belief is not the model's: start afresh
            self.b = post
            self.cdf = np.cumsum(post)
        else:
            kept = (K.node_particles(child, t["v_phead"], t["v_pcount"], self.p_h, self.p_next)
                    if child != -1 else np.zeros(0, dtype=np.int64))
            self.root_particles = self._particle_update(a, x2, kept)
        self.x = x2
        if child != -1:
            self._compact(child)
        else:
            self._init_root(x2)

    def _compact(self, child: int) -> None:
        """The subtree of ``child`` becomes the tree (into the spare buffer set)."""
        s, d = self.t, self.bufs[1]
        names = ("x", "n", "sib", "val", "b")
        qnames = ("n", "v", "head", "o", "k")
        onames = ("x", "p", "r", "child", "b", "val")
        n, n_o = K.compact(child, self.A, self.H, self.counts,
                           *(s[f"v_{k}"] for k in names), *(s[f"q_{k}"] for k in qnames),
                           *(s[f"o_{k}"] for k in onames),
                           d["v_x"], d["v_n"], d["v_sib"], d["v_phead"], d["v_pcount"],
                           d["v_val"], d["v_b"], *(d[f"q_{k}"] for k in qnames),
                           *(d[f"o_{k}"] for k in onames))
        self.bufs.reverse()
        self.counts[:] = (n, 0, n_o)
        self._set_root_belief()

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
