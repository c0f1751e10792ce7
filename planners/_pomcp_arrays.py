"""The named tuples the compiled POMCP kernels (``planners._pomcp_numba``) read, and the
one way the backend calls a kernel (``typed``).

``Model`` is the tabular MOMDP, ``Search`` the options (fixed for a planner), ``Root`` where
one search starts, ``Tree`` the search tree and ``Scratch`` one simulation's buffers. Node 0
of the tree is always the root.

V nodes (histories ending in an observation): ``v_x`` observable state, ``v_n`` visits,
``v_sib`` next sibling under the same Q node, ``v_phead``/``v_pcount`` particle list,
``v_val`` the leaf estimate it got when it was expanded, ``v_b[v*H:(v+1)*H]`` its exact belief
(with node beliefs on). Q nodes (history + action), index ``v * A + a``: ``q_n`` visits,
``q_v`` value (mean return, or the Bellman backup), ``q_head`` first child V node,
``q_o``/``q_k`` its outcome table (with node beliefs on; -1 = not built yet). Outcomes, one per
reachable next observable state: ``o_x``, ``o_p`` = P(x' | b, a), ``o_r`` = E[r | x'],
``o_child`` (V node or -1), ``o_b`` posterior belief, ``o_val`` QMDP value (nan if unused).
Particles: ``p_h`` hidden state, ``p_next`` the next in its node's list. ``counts = [n_v, n_p,
n_o]`` nodes, particles and outcomes used.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np


class Model(NamedTuple):
    """A ``TabularMOMDP`` as the kernels read it: the successor entries of key
    (a * X + x) * H + h are ``ptr[key]:ptr[key + 1]`` of ``next_x``, ``next_h``, ``prob`` and
    ``reward``; ``cum`` holds their cumulative probabilities within each key (``run_cumsum``)."""

    ptr: np.ndarray
    next_x: np.ndarray
    next_h: np.ndarray
    prob: np.ndarray
    cum: np.ndarray
    reward: np.ndarray
    terminal: np.ndarray
    X: int
    H: int
    A: int


class Search(NamedTuple):
    """The options of ``planners.pomcp.POMCPConfig`` as numbers, fixed for a planner."""

    c: float                 # UCB1 exploration constant
    discount: float
    use_particles: bool      # root belief as particles (else the exact cdf)
    use_table: bool          # rollouts from rollout_cdf (else uniform)
    rollout_cdf: np.ndarray  # (X, A) or (X * H, A) cumulative rollout policy
    leaf_kind: int           # LEAF_*
    leaf_constant: float
    v_fo: np.ndarray         # fully observable V (time rows, X * H)
    q_fo: np.ndarray         # fully observable Q (time rows, A, X * H)
    use_prior: bool          # QMDP action priors
    prior_n: int             # their pseudo-count
    node_beliefs: bool
    bellman: bool            # Bellman backups (else running means)
    fan_out: int             # most outcomes of one (node, action)


class Root(NamedTuple):
    """Where one search starts: the real steps taken (rows of the time-indexed tables), the
    most steps one simulation takes, and the root belief as a cdf or as particles."""

    t0: int
    max_depth: int
    belief_cdf: np.ndarray
    particles: np.ndarray


class Tree(NamedTuple):
    """The search tree (the module docstring names each array)."""

    counts: np.ndarray
    v_x: np.ndarray
    v_n: np.ndarray
    v_sib: np.ndarray
    v_phead: np.ndarray
    v_pcount: np.ndarray
    v_val: np.ndarray
    v_b: np.ndarray
    q_n: np.ndarray
    q_v: np.ndarray
    q_head: np.ndarray
    q_o: np.ndarray
    q_k: np.ndarray
    o_x: np.ndarray
    o_p: np.ndarray
    o_r: np.ndarray
    o_child: np.ndarray
    o_b: np.ndarray
    o_val: np.ndarray
    p_h: np.ndarray
    p_next: np.ndarray


class Scratch(NamedTuple):
    """One simulation's path (V node, Q node, reward per step) and one outcome table's
    buffers (rows >= H x the most successor entries of any key)."""

    path_v: np.ndarray
    path_q: np.ndarray
    path_r: np.ndarray
    s_x: np.ndarray
    s_joint: np.ndarray
    s_r: np.ndarray


def typed(kernel, *args):
    """The machine code of ``kernel`` for the types of ``args`` (from the disk cache, else
    compiled now), to be called with arguments of exactly those types. A call through the
    dispatcher types every argument first, and it types a named tuple in Python, field by
    field: measured, 57 us a call for ``simulate``'s tuples (18 us for the same arrays as
    flat arguments), a seventh of a 300-simulation UAV search. So a backend types its
    kernels once, from the arguments it builds, and calls the machine code (18-20 us)."""
    return kernel.compile(tuple(nb.typeof(a) for a in args))
