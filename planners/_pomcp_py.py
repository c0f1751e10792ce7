"""The generative (pure Python) path of ``planners.pomcp.POMCP``.

Used for models that are not a ``TabularMOMDP`` (any object with the generative protocol the
``pomcp`` module documents) and for tabular models with a Python rollout policy. Same
algorithm as the compiled loop: one new node per simulation, UCB1 with untried actions first
and random ties, float statistics, terminal states end a simulation.
"""

from __future__ import annotations

import math

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.belief import update_belief
from coop_sa.formalism.momdp import TabularMOMDP
from planners.rollout import TableRollout, uniform_rollout

REJECTION_ATTEMPTS = 100


class _Node:
    __slots__ = ("x", "n", "qn", "qv", "children", "particles")

    def __init__(self, x, n_actions: int) -> None:
        self.x = x
        self.n = 0
        self.qn = [0] * n_actions
        self.qv = [0.0] * n_actions
        self.children: list[dict | None] = [None] * n_actions
        self.particles: list = []


class GenerativeBackend:
    """The Python path: a tree of ``_Node`` objects over any generative model; given the
    model, the planner's config (resolved for the model: ``particles`` is None exactly when
    the belief is exact) and the rollout; the planner hands it the generator per call."""

    def __init__(self, model, config, rollout, rng: np.random.Generator) -> None:
        self.cfg = config
        self.m = m = model
        self.A = int(m.n_actions)
        if rollout is None:
            self.rollout = uniform_rollout(self.A)
        elif isinstance(rollout, np.ndarray):
            self.rollout = TableRollout(rollout)
        elif callable(rollout):
            self.rollout = rollout
        else:
            raise ParameterError(f"POMCP: rollout must be None, a TableRollout, an array or a "
                                 f"callable (x, rng) -> action, got {type(rollout).__name__}")
        if hasattr(m, "is_terminal"):
            self.is_terminal = m.is_terminal
        elif getattr(m, "terminal", None) is not None:
            term = m.terminal
            self.is_terminal = lambda x: bool(term[x])
        else:
            self.is_terminal = lambda x: False
        if config.particles is not None:
            self.exact = None
        elif isinstance(m, TabularMOMDP):
            self.exact = lambda b, x, a, x2: update_belief(m, b, x, a, x2)[0]
        else:
            self.exact = m.update_belief
        if not hasattr(m, "b0") and not hasattr(m, "sample_hidden"):
            raise ParameterError("POMCP: the model needs b0 or sample_hidden(rng) for its "
                                 "root belief")
        self.reset(None, None, rng)

    # belief ----------------------------------------------------------------------------
    @staticmethod
    def _draw(b: np.ndarray, rng: np.random.Generator) -> int:
        u = rng.random()
        cdf = np.cumsum(b)
        return int(min(np.searchsorted(cdf, u * cdf[-1], side="right"), len(b) - 1))

    def reset(self, x, belief, rng: np.random.Generator) -> None:
        m, n = self.m, self.cfg.particles
        self.x = m.x0 if x is None else x
        if belief is not None:
            b = np.asarray(belief, dtype=np.float64)
        elif hasattr(m, "b0"):
            b = np.asarray(m.b0, dtype=np.float64)
        else:
            b = None
        self.b = b
        if self.exact is None:
            if b is not None:
                self.particles = [self._draw(b, rng) for _ in range(n)]
            else:
                self.particles = [m.sample_hidden(rng) for _ in range(n)]
        self.root = _Node(self.x, self.A)

    def belief(self) -> np.ndarray:
        if self.exact is not None:
            return np.asarray(self.b, dtype=np.float64).copy()
        if hasattr(self.m, "b0"):
            return (np.bincount(np.asarray(self.particles, dtype=np.int64),
                                minlength=len(self.m.b0)) / len(self.particles))
        out = np.empty(len(self.particles), dtype=object)
        out[:] = self.particles
        return out

    def _sample_root(self, rng: np.random.Generator):
        if self.exact is not None:
            return self._draw(self.b, rng)
        i = int(rng.random() * len(self.particles))
        return self.particles[min(i, len(self.particles) - 1)]

    # search ----------------------------------------------------------------------------
    def root_terminal(self) -> bool:
        return bool(self.is_terminal(self.x))

    def tree_size(self) -> int:
        return _count(self.root)

    def _ucb(self, v: _Node, rng: np.random.Generator) -> int:
        c = self.cfg.c
        log_n = math.log(v.n) if v.n > 0 else 0.0
        best, choice, ties = -math.inf, 0, 0
        for a in range(self.A):
            n = v.qn[a]
            score = math.inf if n == 0 else v.qv[a] + c * math.sqrt(log_n / n)
            if score > best:
                best, choice, ties = score, a, 1
            elif score == best:
                ties += 1
                if rng.random() * ties < 1.0:
                    choice = a
        return choice

    def _rollout(self, x, h, steps: int, rng: np.random.Generator) -> float:
        m, gamma = self.m, self.cfg.discount
        total, disc = 0.0, 1.0
        for _ in range(steps):
            a = int(self.rollout(x, rng))
            x, h, r = m.step(x, h, a, rng)
            total += disc * float(r)
            disc *= gamma
            if self.is_terminal(x):
                break
        return total

    def run(self, n: int, depth: int, t: int, rng: np.random.Generator) -> int:
        """n simulations of at most ``depth`` steps (``t``, the steps taken, is for the
        compiled path's time-indexed tables); returns n."""
        m, gamma = self.m, self.cfg.discount
        use_p = self.exact is None
        for _ in range(n):
            h = self._sample_root(rng)
            x, v = self.root.x, self.root
            path: list[tuple[_Node, int, float]] = []
            leaf = 0.0
            d = 0
            while d < depth:
                a = self._ucb(v, rng)
                x2, h2, r = m.step(x, h, a, rng)
                path.append((v, a, float(r)))
                d += 1
                if self.is_terminal(x2):
                    break
                kids = v.children[a]
                if kids is None:
                    kids = v.children[a] = {}
                child = kids.get(x2)
                expanded = child is None
                if expanded:
                    child = kids[x2] = _Node(x2, self.A)
                if use_p and d == 1:
                    child.particles.append(h2)
                if expanded:
                    leaf = self._rollout(x2, h2, depth - d, rng)
                    break
                v, x, h = child, x2, h2
            g = leaf
            for node, a, r in reversed(path):
                g = r + gamma * g
                node.qn[a] += 1
                node.qv[a] += (g - node.qv[a]) / node.qn[a]
                node.n += 1
        return n

    def root_q(self) -> tuple[list, list]:
        return list(self.root.qv), list(self.root.qn)

    # real step -------------------------------------------------------------------------
    def update(self, a: int, x2, belief, rng: np.random.Generator) -> None:
        kids = self.root.children[a]
        child = kids.get(x2) if (kids is not None and self.cfg.reuse) else None
        if self.exact is not None:
            b = self.exact(self.b, self.x, a, x2) if belief is None else belief
            self.b = np.asarray(b, dtype=np.float64)
        else:
            self.particles = self._particle_update(a, x2, child.particles if child else [],
                                                   rng)
        self.x = x2
        if child is None:
            self.root = _Node(x2, self.A)
        else:
            self.root = child
            self.root.particles = []  # now the root belief; only depth-1 nodes keep particles

    def _particle_update(self, a: int, x2, kept: list, rng: np.random.Generator) -> list:
        """Kept search particles, rejection-sampling top-up, then reinvigoration: the model's
        ``reinvigorate(x, h, rng)`` local transformation of resampled particles if it has one
        (Silver & Veness, section 4), else plain resampling."""
        from planners._pomcp_tabular import ParticleDeprivation

        m, want = self.m, self.cfg.particles
        out = list(kept)
        if len(out) >= want:
            idx = rng.permutation(len(out))[:want]
            return [out[i] for i in idx]
        src = self.particles
        for _ in range(REJECTION_ATTEMPTS * want):
            if len(out) >= want:
                break
            h = src[min(int(rng.random() * len(src)), len(src) - 1)]
            y, h2, _ = m.step(self.x, h, a, rng)
            if y == x2:
                out.append(h2)
        if not out:
            raise ParticleDeprivation(f"POMCP: no particle explains observing {x2!r} after "
                                      f"action {a} in {self.x!r}")
        base = len(out)
        transform = getattr(m, "reinvigorate", None)
        while len(out) < want:
            h = out[min(int(rng.random() * base), base - 1)]
            out.append(transform(x2, h, rng) if transform is not None else h)
        return out


def _walk(node: _Node):
    stack = [node]
    while stack:
        v = stack.pop()
        yield v
        for kids in v.children:
            if kids:
                stack.extend(kids.values())


def _count(node: _Node) -> int:
    return sum(1 for _ in _walk(node))
