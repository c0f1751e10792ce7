"""Exact solver for small MOMDPs: search over the tree of reachable beliefs.

Because the observation is the observable state itself (Eq 5), a belief node is (x, b) with b
over hidden states only, and after action a the tree branches on x' with the exact Bayes
posterior. Nodes with the same (x, b, steps left) are solved once (memoised; beliefs rounded to
``decimals`` places for the key). The result is the optimal value at b0, the Q of every action
at the root, and the optimal history-dependent policy as a tree.

Horizon: the model's horizon (or ``horizon=``); without one, a discount < 1 gives the
eps-horizon after which every return is below ``eps``; with neither, the observable graph must
be acyclic (every path ends in a terminal state) or a ParameterError says to give a horizon.
Ties between actions go to the lowest action index.
"""

from __future__ import annotations

import math
import sys
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.belief import successors
from coop_sa.formalism.momdp import TabularMOMDP


@dataclass
class PolicyNode:
    """One decision of the optimal policy: at observable ``x`` with ``belief``, take ``action``."""

    x: int
    belief: np.ndarray
    action: int
    q: np.ndarray
    steps: int
    children: dict[int, tuple[float, PolicyNode]] = field(default_factory=dict)

    @property
    def value(self) -> float:
        return float(self.q[self.action])


@dataclass
class ExactSolution:
    model: TabularMOMDP
    value: float
    q: np.ndarray
    first_action: int
    horizon: int | None
    n_nodes: int
    _solver: _BeliefTree = field(repr=False)

    def policy(self, max_depth: int | None = None) -> PolicyNode:
        """The optimal policy tree from the root (built on demand; bounded by ``max_depth``)."""
        return self._solver.policy_tree(self.model.x0, self.model.b0, max_depth)

    def q_values(self, x: int, belief: np.ndarray, steps: int = 0) -> np.ndarray:
        """The optimal Q of every action at any (x, belief) after ``steps`` steps (solved on
        demand below nodes the root's solution did not reach)."""
        return self._solver.q_values(x, np.asarray(belief, dtype=float), steps)

    def action(self, x: int, belief: np.ndarray, steps: int = 0) -> int:
        """The optimal action at any (x, belief) after ``steps`` steps."""
        return int(np.argmax(self.q_values(x, belief, steps)))


def _is_acyclic(model: TabularMOMDP) -> bool:
    """True if no path of observable states (under any action) returns to a state."""
    X = model.n_obs
    succ: list[set[int]] = [set() for _ in range(X)]
    K = model.n_actions * X * model.n_hidden
    for k in range(K):
        x = (k // model.n_hidden) % X
        if model.terminal[x]:
            continue
        succ[x].update(int(v) for v in model.next_x[model.ptr[k]:model.ptr[k + 1]])
    color = [0] * X  # 0 new, 1 on stack, 2 done
    for start in range(X):
        if color[start]:
            continue
        stack = [(start, iter(succ[start]))]
        color[start] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                color[node] = 2
                stack.pop()
            elif color[nxt] == 1:
                return False
            elif color[nxt] == 0:
                color[nxt] = 1
                stack.append((nxt, iter(succ[nxt])))
    return True


class _BeliefTree:
    """The belief tree, solved on demand. With ``policy(x, belief, steps) -> action`` it scores
    that policy instead of maximising (the memo then holds values, not Q arrays)."""

    def __init__(self, model: TabularMOMDP, horizon: int | None, decimals: int, max_nodes: int,
                 policy=None):
        self.m = model
        self.horizon = horizon
        self.decimals = decimals
        self.max_nodes = max_nodes
        self.policy = policy
        self.memo: dict[tuple, Any] = {}

    def _key(self, x: int, b: np.ndarray, steps: int) -> tuple:
        left = None if self.horizon is None else self.horizon - steps
        return (x, left, np.round(b, self.decimals).tobytes())

    def value(self, x: int, b: np.ndarray, steps: int) -> float:
        if self.m.terminal[x] or (self.horizon is not None and steps >= self.horizon):
            return 0.0
        if self.policy is None:
            return float(np.max(self.q_values(x, b, steps)))
        key = self._key(x, b, steps)
        v = self.memo.get(key)
        if v is None:
            self._room()
            v = self.memo[key] = self.backup(x, b, steps, int(self.policy(x, b, steps)))
        return v

    def q_values(self, x: int, b: np.ndarray, steps: int) -> np.ndarray:
        key = self._key(x, b, steps)
        q = self.memo.get(key)
        if q is None:
            self._room()
            q = self.memo[key] = np.array([self.backup(x, b, steps, a)
                                           for a in range(self.m.n_actions)])
        return q

    def backup(self, x: int, b: np.ndarray, steps: int, a: int) -> float:
        """Q(x, b, a): the expected reward plus the discounted value of every next belief."""
        s = successors(self.m, b, x, a)
        future = 0.0
        for x2, p, post in zip(s.xs, s.probs, s.posteriors, strict=True):
            future += p * self.value(int(x2), post, steps + 1)
        return s.reward + self.m.discount * future

    def _room(self) -> None:
        if len(self.memo) >= self.max_nodes:
            raise ParameterError(f"exact solver: more than {self.max_nodes} belief nodes; the "
                                 "model is too large for exact solution (use POMCP)")

    def policy_tree(self, x: int, b: np.ndarray, max_depth: int | None,
                    steps: int = 0) -> PolicyNode:
        q = self.q_values(x, b, steps)
        a = int(np.argmax(q))
        node = PolicyNode(x=x, belief=b, action=a, q=q, steps=steps)
        if max_depth is not None and steps >= max_depth:
            return node
        s = successors(self.m, b, x, a)
        for k in np.argsort(s.xs, kind="stable"):
            x2 = int(s.xs[k])
            if self.m.terminal[x2]:
                continue
            if self.horizon is not None and steps + 1 >= self.horizon:
                continue
            node.children[x2] = (float(s.probs[k]),
                                 self.policy_tree(x2, s.posteriors[k], max_depth, steps + 1))
        return node


@contextmanager
def _deep_recursion(depth: int):
    """The tree is searched recursively, one frame per step: allow ``depth`` steps."""
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 10_000 + 4 * depth))
    try:
        yield
    finally:
        sys.setrecursionlimit(old)


def effective_horizon(model: TabularMOMDP, horizon: int | None = None,
                      eps: float = 1e-9) -> int | None:
    """The horizon the exact solver uses (None: acyclic, solved to the terminal states)."""
    h = horizon if horizon is not None else model.horizon
    if h is not None:
        if h < 1:
            raise ParameterError(f"horizon must be >= 1, got {h}")
        return int(h)
    if _is_acyclic(model):
        return None
    if model.discount < 1:
        lo, hi = model.reward_range()
        rmax = max(abs(lo), abs(hi), 1e-300)
        # gamma^d * rmax / (1 - gamma) < eps
        return max(1, math.ceil(math.log(eps * (1 - model.discount) / rmax)
                                / math.log(model.discount)))
    raise ParameterError(f"{model.name}: the model has cycles, no horizon and discount 1; "
                         "give a horizon (or a discount < 1) for the exact solver")


def solve_exact(model: TabularMOMDP, horizon: int | None = None, decimals: int = 12,
                max_nodes: int = 2_000_000) -> ExactSolution:
    """Optimal value, root Q values and history-dependent policy of a small MOMDP."""
    hz = effective_horizon(model, horizon)
    tree = _BeliefTree(model, hz, decimals, max_nodes)
    with _deep_recursion(hz or model.n_obs):
        if model.terminal[model.x0]:
            q = np.zeros(model.n_actions)
        else:
            q = tree.q_values(model.x0, model.b0, 0).copy()
    return ExactSolution(model=model, value=float(q.max()), q=q, first_action=int(np.argmax(q)),
                         horizon=hz, n_nodes=len(tree.memo), _solver=tree)


def evaluate_policy(model: TabularMOMDP, policy, horizon: int | None = None,
                    decimals: int = 12, max_nodes: int = 2_000_000) -> float:
    """Expected return at b0 of ``policy(x, belief, steps) -> action``, computed exactly over
    the same belief tree (so a fixed policy, e.g. an MDP's, is scored in the true MOMDP)."""
    hz = effective_horizon(model, horizon)
    tree = _BeliefTree(model, hz, decimals, max_nodes, policy=policy)
    with _deep_recursion(hz or model.n_obs):
        return tree.value(model.x0, model.b0, 0)


def format_policy(model: TabularMOMDP, node: PolicyNode, prefix: str = "",
                  label: str | None = None) -> list[str]:
    """Lines of a readable policy tree (the paper's Figure 4 for the simple example)."""
    belief = ", ".join(f"{hl} {p:.3f}" for hl, p in zip(model.hidden_labels, node.belief,
                                                          strict=True))
    qs = ", ".join(f"{al} {q:.3f}" for al, q in zip(model.action_labels, node.q, strict=True))
    head = label if label is not None else f"{model.obs_labels[node.x]}"
    lines = [f"{head}: {model.action_labels[node.action]}   [belief {belief}; Q {qs}]"]
    items = list(node.children.items())
    for i, (x2, (p, child)) in enumerate(items):
        last = i == len(items) - 1
        branch, cont = ("└─ ", "   ") if last else ("├─ ", "│  ")
        sub = format_policy(model, child, "",
                            f"after {model.obs_labels[x2]} (p={p:.3f})")
        lines.append(prefix + branch + sub[0])
        lines.extend(prefix + cont + s for s in sub[1:])
    return [(prefix + lines[0]) if not prefix else lines[0]] + lines[1:]
