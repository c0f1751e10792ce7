"""The compiled path of ``planners.pomcp.POMCP``: the tree in numpy arrays, searched by
``planners._pomcp_numba``; exact (or particle) belief over integer hidden states.

The backend is given the model, the planner's config (``POMCPConfig``, resolved for the
model) and the rollout; the planner hands it the generator, the steps taken and the depth of
each call, since those are the planner's."""

from __future__ import annotations

import numpy as np

from coop_sa.errors import CoopSAError, ParameterError
from coop_sa.formalism.belief import ImpossibleObservation, update_belief
from coop_sa.formalism.momdp import TabularMOMDP
from planners import _pomcp_arrays as T
from planners import _pomcp_numba as K
from planners.rollout import TableRollout
from planners.value_iteration import fully_observable_values

INITIAL_NODES = 4096
REJECTION_ATTEMPTS = 100    # rejection-sampling attempts per wanted particle
LEAVES = {"rollout": K.LEAF_ROLLOUT, "fo-value": K.LEAF_FO_VALUE, "qmdp": K.LEAF_QMDP}


class ParticleDeprivation(CoopSAError):
    """No particle of the belief explains what was observed."""


def kernel_model(m: TabularMOMDP) -> T.Model:
    """The model as the kernels read it."""
    return T.Model(m.ptr, m.next_x, m.next_h, m.prob, K.run_cumsum(m.ptr, m.prob), m.reward,
                   np.ascontiguousarray(m.terminal, dtype=np.bool_), int(m.n_obs),
                   int(m.n_hidden), int(m.n_actions))


def kernel_search(m: TabularMOMDP, config, rollout, fan_out: int) -> T.Search:
    """The config (resolved for ``m``) and the rollout as the kernels read them: leaf kind,
    fully observable values where an estimate or a prior reads them, the rollout table."""
    leaf = config.leaf
    kind = LEAVES[leaf] if isinstance(leaf, str) else K.LEAF_CONSTANT
    if kind in (K.LEAF_FO_VALUE, K.LEAF_QMDP) or config.prior is not None:
        fo = fully_observable_values(m)
        v_fo, q_fo = fo.V, fo.Q
    else:
        v_fo, q_fo = np.zeros((1, 1)), np.zeros((1, 1, 1))
    if rollout is None:
        cdf = np.zeros((1, 1))
    else:
        table = rollout if isinstance(rollout, TableRollout) else TableRollout(rollout)
        cdf = table.for_model(m.n_obs, m.n_actions, m.n_hidden)
    return T.Search(float(config.c), float(config.discount), config.particles is not None,
                    rollout is not None, cdf, kind,
                    float(leaf) if kind == K.LEAF_CONSTANT else 0.0, v_fo, q_fo,
                    config.prior is not None, int(config.prior_count),
                    bool(config.node_beliefs), config.backup == "bellman", fan_out)


def outcome_bounds(m: TabularMOMDP) -> tuple[int, int]:
    """(most distinct next observable states of any (a, x): the rows one outcome table can
    take; most successor entries of any key: the rows of one table's scratch, per h)."""
    keys = np.repeat(np.arange(len(m.ptr) - 1) // m.n_hidden, np.diff(m.ptr))
    pairs = np.unique(keys * m.n_obs + m.next_x)
    fan_out = int(np.bincount(pairs // m.n_obs).max()) if len(pairs) else 1
    return fan_out, max(1, int(np.diff(m.ptr).max(initial=1)))


class TabularBackend:
    """The compiled path: tree in numpy arrays, exact or particle belief over int hidden."""

    def __init__(self, model: TabularMOMDP, config, rollout, rng: np.random.Generator) -> None:
        self.m = model
        self.cfg = config
        self.X, self.H, self.A = model.n_obs, model.n_hidden, model.n_actions
        fan_out, entries = outcome_bounds(model)
        self.kmodel = kernel_model(model)
        self.ksearch = kernel_search(model, config, rollout, fan_out)
        rows = self.H * entries
        self.scratch = T.Scratch(np.zeros(1, np.int64), np.zeros(1, np.int64), np.zeros(1),
                                 np.zeros(rows, np.int64), np.zeros((rows, self.H)),
                                 np.zeros(rows))
        cap = INITIAL_NODES if config.sims is None else max(64, min(int(config.sims) + 2,
                                                                    1 << 20))
        self.cap = cap
        n_p = cap if config.particles is not None else 1
        shared = (np.zeros(3, np.int64), np.zeros(n_p, np.int64), np.zeros(n_p, np.int64))
        self.bufs = [self._tree(cap, *shared), self._tree(cap, *shared)]
        self._no_particles = np.zeros(1, dtype=np.int64)
        root = T.Root(0, 1, np.ones(1), self._no_particles)   # the types of every Root
        self._simulate = T.typed(K.simulate, 1, rng, self.kmodel, self.ksearch, root,
                                 self.tree, self.scratch)
        self._compact = T.typed(K.compact, 0, self.A, self.H, self.tree, self.tree)
        self._init = T.typed(K.init_root, 0, self.A, self.tree)
        self.reset(None, None, rng)

    def _tree(self, cap: int, counts, p_h, p_next) -> T.Tree:
        """Node and Q arrays for ``cap`` nodes, outcomes for its share of them; the counts
        and the particles are shared by both buffers."""
        A, H = self.A, self.H
        beliefs = self.cfg.node_beliefs
        n_o = cap * min(self.ksearch.fan_out, 4) if beliefs else 1
        return T.Tree(counts, np.zeros(cap, np.int64), np.zeros(cap, np.int64),
                      np.zeros(cap, np.int64), np.zeros(cap, np.int64), np.zeros(cap, np.int64),
                      np.zeros(cap), np.zeros((cap if beliefs else 1) * H),
                      np.zeros(cap * A, np.int64), np.zeros(cap * A),
                      np.zeros(cap * A, np.int64), np.full(cap * A, -1, np.int64),
                      np.zeros(cap * A, np.int64), *self._outcome_arrays(n_o), p_h, p_next)

    def _outcome_arrays(self, n: int) -> tuple:
        return (np.zeros(n, np.int64), np.zeros(n), np.zeros(n), np.zeros(n, np.int64),
                np.zeros(n * self.H), np.zeros(n))

    @property
    def tree(self) -> T.Tree:
        """The live tree (``bufs[1]`` is the spare that tree reuse compacts into)."""
        return self.bufs[0]

    def _grow(self, depth: int) -> None:
        """Double whatever is full: nodes, outcomes, particles (what the live tree holds is
        copied; the counts are shared)."""
        cur, counts, fan_out = self.tree, self.tree.counts, self.ksearch.fan_out
        nodes_full = counts[0] + 1 > self.cap
        p_h, p_next = cur.p_h, cur.p_next
        if self.cfg.particles is not None and counts[1] + 1 > len(p_h):
            p_h, p_next = np.zeros(len(p_h) * 2, np.int64), np.zeros(len(p_h) * 2, np.int64)
        for i, buf in enumerate(self.bufs):
            grown = buf._replace(p_h=p_h, p_next=p_next)
            if nodes_full:
                grown = self._tree(self.cap * 2, counts, p_h, p_next)._replace(
                    **{k: getattr(buf, k) for k in T.Tree._fields if k.startswith("o_")})
            if self.cfg.node_beliefs and counts[2] + depth * fan_out > len(buf.o_x):
                o_names = [k for k in T.Tree._fields if k.startswith("o_")]
                bigger = self._outcome_arrays(2 * len(buf.o_x) + depth * fan_out)
                grown = grown._replace(**dict(zip(o_names, bigger, strict=True)))
            if i == 0:
                for new, old in zip(grown, cur, strict=True):
                    if new is not old:
                        new[:len(old)] = old
            self.bufs[i] = grown
        if nodes_full:
            self.cap *= 2

    def _init_root(self, x: int) -> None:
        self._init(x, self.A, self.tree)
        self._set_root_belief()

    def _set_root_belief(self) -> None:
        if self.cfg.node_beliefs or len(self.tree.v_b) >= self.H:
            self.tree.v_b[:self.H] = self.b

    def reset(self, x, belief, rng: np.random.Generator) -> None:
        m = self.m
        self.x = int(m.x0 if x is None else x)
        if not 0 <= self.x < self.X:
            raise ParameterError(f"POMCP: observable state {self.x} out of range")
        self.b = self._check_belief(m.b0 if belief is None else belief)
        self.cdf = np.cumsum(self.b)
        if self.cfg.particles is not None:
            self.root_particles = self._sample_from(self.b, self.cfg.particles, rng)
        else:
            self.root_particles = self._no_particles
        self._init_root(self.x)

    def _check_belief(self, belief) -> np.ndarray:
        b = np.asarray(belief, dtype=np.float64)
        if b.shape != (self.H,) or np.any(b < 0) or not abs(b.sum() - 1) < 1e-9:
            raise ParameterError(f"POMCP: belief {b} is not a distribution over {self.H} "
                                 "hidden states")
        return b / b.sum()

    def _sample_from(self, b: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
        cdf = np.cumsum(b)
        idx = np.searchsorted(cdf, rng.random(n) * cdf[-1], side="right")
        return np.minimum(idx, self.H - 1).astype(np.int64)

    def belief(self) -> np.ndarray:
        if self.cfg.particles is None:
            return self.b.copy()
        return np.bincount(self.root_particles, minlength=self.H) / len(self.root_particles)

    def root_terminal(self) -> bool:
        return bool(self.kmodel.terminal[self.x])

    def tree_size(self) -> int:
        return int(self.tree.counts[0])

    def run(self, n: int, depth: int, t: int, rng: np.random.Generator) -> int:
        """Up to n simulations of at most ``depth`` steps, ``t`` real steps in; returns n."""
        if len(self.scratch.path_v) < depth:
            self.scratch = self.scratch._replace(
                path_v=np.zeros(depth, np.int64), path_q=np.zeros(depth, np.int64),
                path_r=np.zeros(depth))
        if not self.cfg.node_beliefs and len(self.tree.v_b) >= self.H:
            self.tree.v_b[:self.H] = self.belief()
        root = T.Root(t, depth, self.cdf, self.root_particles)
        done = 0
        while done < n:
            done += self._simulate(n - done, rng, self.kmodel, self.ksearch, root, self.tree,
                                   self.scratch)
            if done < n:
                self._grow(depth)
        return done

    def root_q(self) -> tuple[list, list]:
        return self.tree.q_v[:self.A].tolist(), self.tree.q_n[:self.A].tolist()

    def update(self, a: int, next_x, belief, rng: np.random.Generator) -> None:
        x2 = int(next_x)
        if not 0 <= x2 < self.X:
            raise ParameterError(f"POMCP: observable state {next_x!r} out of range")
        t = self.tree
        child = (K.find_child(0, a, x2, self.A, t.v_x, t.v_sib, t.q_head)
                 if self.cfg.reuse else -1)
        if self.cfg.particles is None:
            post = (update_belief(self.m, self.b, self.x, a, x2)[0] if belief is None
                    else self._check_belief(belief))
            if (child != -1 and self.cfg.node_beliefs
                    and not np.allclose(t.v_b[child * self.H:(child + 1) * self.H], post,
                                        atol=1e-9)):
                child = -1     # the caller's belief is not the model's: start afresh
            self.b = post
            self.cdf = np.cumsum(post)
        else:
            kept = (K.node_particles(child, t.v_phead, t.v_pcount, t.p_h, t.p_next)
                    if child != -1 else np.zeros(0, dtype=np.int64))
            self.root_particles = self._particle_update(a, x2, kept, rng)
        self.x = x2
        if child != -1:
            self._compact_into_spare(child)
        else:
            self._init_root(x2)

    def _compact_into_spare(self, child: int) -> None:
        """The subtree of ``child`` becomes the tree (into the spare buffer set)."""
        n, n_o = self._compact(child, self.A, self.H, self.bufs[0], self.bufs[1])
        self.bufs.reverse()
        self.tree.counts[:] = (n, 0, n_o)
        self._set_root_belief()

    def _particle_update(self, a: int, x2: int, kept: np.ndarray,
                         rng: np.random.Generator) -> np.ndarray:
        """Particles after (x, a, x2): those the search saw reach (a, x2), topped up by
        rejection sampling from the root particles, then reinvigorated from the exact
        posterior of the particle histogram if rejection sampling falls short."""
        m, want = self.m, self.cfg.particles
        if len(kept) >= want:
            return rng.permutation(kept)[:want].astype(np.int64)
        extra = K.rejection_particles(rng, self.kmodel, a, self.x, x2, self.root_particles,
                                      want - len(kept), REJECTION_ATTEMPTS * want)
        out = np.concatenate([kept, extra]).astype(np.int64)
        if len(out) < want:
            prior = np.bincount(self.root_particles, minlength=self.H) / len(self.root_particles)
            try:
                post, _ = update_belief(m, prior, self.x, a, x2)
            except ImpossibleObservation as exc:
                raise ParticleDeprivation(
                    f"POMCP: no particle explains observing {m.obs_labels[x2]!r} after "
                    f"{m.action_labels[a]!r} in {m.obs_labels[self.x]!r}") from exc
            out = np.concatenate([out, self._sample_from(post, want - len(out), rng)])
        return out
