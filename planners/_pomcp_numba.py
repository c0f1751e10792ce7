"""Compiled inner loop of POMCP for tabular MOMDPs (see ``planners.pomcp``).

The kernels read four named tuples: ``Model`` (the tabular MOMDP), ``Search`` (the options,
fixed for a planner), ``Root`` (where one search starts) and ``Tree``; ``Scratch`` holds the
buffers of one simulation. The search tree lives in preallocated numpy arrays (struct of
arrays) so that numba can run whole batches of simulations without touching Python. Node 0 is
always the root.

V nodes (histories ending in an observation): ``v_x`` observable state, ``v_n`` visits,
``v_sib`` next sibling under the same Q node, ``v_phead``/``v_pcount`` particle list,
``v_val`` the leaf estimate it got when it was expanded, ``v_b[v*H:(v+1)*H]`` its exact belief
(with node beliefs on). Q nodes (history + action), index ``v * A + a``: ``q_n`` visits,
``q_v`` value (mean return, or the Bellman backup), ``q_head`` first child V node,
``q_o``/``q_k`` its outcome table (with node beliefs on; -1 = not built yet). Outcomes, one per
reachable next observable state: ``o_x``, ``o_p`` = P(x' | b, a), ``o_r`` = E[r | x'],
``o_child`` (V node or -1), ``o_b`` posterior belief, ``o_val`` QMDP value (nan if unused).
Particles (``p_h`` hidden state, ``p_next`` next in its node's list). ``counts = [n_v, n_p,
n_o]`` nodes, particles and outcomes used.

Every random draw comes from the ``numpy.random.Generator`` passed in (numba supports it
natively, so the Python and compiled draws share one stream). All functions are cached on
disk (``cache=True``) so the JIT cost is paid once per machine, not once per process.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

from coop_sa.formalism.belief import successor_beliefs_into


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
    field: about 40 us for ``simulate``'s, measured, a fifth of a 300-simulation UAV search.
    So a backend types its kernels once, from the arguments it builds, and calls them here."""
    return kernel.compile(tuple(nb.typeof(a) for a in args))


@nb.njit(cache=True, inline="always")
def _pick_entry(ptr, cum, k, u):
    """Index of the successor entry of key k that the uniform draw u selects. ``cum`` holds
    the cumulative probabilities within each run; counting the entries u has passed is
    branch-free, which is markedly faster than an early-exit scan on random data."""
    lo = ptr[k]
    last = ptr[k + 1] - 1
    n = 0
    for j in range(lo, last):
        n += u >= cum[j]
    return lo + n


def run_cumsum(ptr: np.ndarray, prob: np.ndarray) -> np.ndarray:
    """Cumulative probabilities within each (a, x, h) run, as ``_pick_entry`` reads them."""
    cum = np.cumsum(prob)
    starts = np.repeat(ptr[:-1], np.diff(ptr))
    before = np.concatenate([[0.0], cum])[starts]
    return cum - before


@nb.njit(cache=True)
def rollout(rng, model, search, x, h, steps):
    """Discounted return of at most ``steps`` steps of the rollout policy from (x, h).

    The uniform policy takes its action and the transition from one draw u: a = floor(u A)
    and the fractional part u A - a, which is again uniform and independent of a."""
    X, H, A = model.X, model.H, model.A
    cdf = search.rollout_cdf
    total = 0.0
    disc = 1.0
    full_state = cdf.shape[0] == X * H   # a table over (x, h), else over x
    for _ in range(steps):
        if search.use_table:
            row = x * H + h if full_state else x
            u = rng.random()
            a = A - 1
            for b in range(A - 1):
                if u < cdf[row, b]:
                    a = b
                    break
            u = rng.random()
        else:
            ua = rng.random() * A
            a = int(ua)
            if a >= A:
                a = A - 1
            u = ua - a
        j = _pick_entry(model.ptr, model.cum, (a * X + x) * H + h, u)
        total += disc * model.reward[j]
        disc *= search.discount
        x = model.next_x[j]
        h = model.next_h[j]
        if model.terminal[x]:
            break
    return total


@nb.njit(cache=True, inline="always")
def _ucb(rng, v, A, c, tree):
    """UCB1 over the actions of V node v; untried actions first; ties broken at random."""
    base = v * A
    best = -np.inf
    choice = 0
    ties = 0
    log_n = np.log(tree.v_n[v]) if tree.v_n[v] > 0 else 0.0
    for a in range(A):
        n = tree.q_n[base + a]
        if n == 0:
            score = np.inf
        else:
            score = tree.q_v[base + a] + c * np.sqrt(log_n / n)
        if score > best:
            best = score
            choice = a
            ties = 1
        elif score == best:
            ties += 1
            if rng.random() * ties < 1.0:
                choice = a
    return choice


@nb.njit(cache=True, inline="always")
def _new_vnode(x, A, tree):
    v = tree.counts[0]
    tree.counts[0] = v + 1
    tree.v_x[v] = x
    tree.v_n[v] = 0
    tree.v_sib[v] = -1
    tree.v_phead[v] = -1
    tree.v_pcount[v] = 0
    for a in range(A):
        tree.q_n[v * A + a] = 0
        tree.q_v[v * A + a] = 0.0
        tree.q_head[v * A + a] = -1
        tree.q_o[v * A + a] = -1
    return v


@nb.njit(cache=True)
def init_root(x, A, tree):
    """An empty tree: node 0 at observable state x."""
    tree.counts[0] = 0
    tree.counts[1] = 0
    tree.counts[2] = 0
    _new_vnode(x, A, tree)


# leaf value estimates (``POMCPConfig.leaf``)
LEAF_ROLLOUT, LEAF_CONSTANT, LEAF_FO_VALUE, LEAF_QMDP = 0, 1, 2, 3


@nb.njit(cache=True, inline="always")
def _fo_row(t, n_rows):
    """Row of the time-indexed fully observable tables for t steps taken (one row if the
    model has no horizon)."""
    return t if t < n_rows else n_rows - 1


@nb.njit(cache=True, inline="always")
def _qmdp_value(b, b_off, x, t, H, v_fo):
    """Σ_h b(h) V_FO(x, h) at time t: the QMDP value of belief b (read at b[b_off:])."""
    row = _fo_row(t, v_fo.shape[0])
    total = 0.0
    for h in range(H):
        w = b[b_off + h]
        if w > 0.0:
            total += w * v_fo[row, x * H + h]
    return total


@nb.njit(cache=True, inline="always")
def _init_priors(v, x, t, b, b_off, H, A, prior_n, q_fo, tree):
    """Action priors of a new V node from QMDP: Q(b, a) = Σ_h b(h) Q_FO(x, h, a), with
    pseudo-count ``prior_n`` (POMDPs.jl's init_V / init_N)."""
    row = _fo_row(t, q_fo.shape[0])
    for a in range(A):
        total = 0.0
        for h in range(H):
            w = b[b_off + h]
            if w > 0.0:
                total += w * q_fo[row, a, x * H + h]
        tree.q_v[v * A + a] = total
        tree.q_n[v * A + a] = prior_n


@nb.njit(cache=True, inline="always")
def _node_value(v, A, use_prior, tree):
    """V(v) = max over the actions that have a value (tried, or given a prior); the node's
    leaf estimate while none has."""
    best = -np.inf
    for a in range(A):
        if tree.q_n[v * A + a] > 0 or use_prior:
            if tree.q_v[v * A + a] > best:
                best = tree.q_v[v * A + a]
    return best if best > -np.inf else tree.v_val[v]


@nb.njit(cache=True, inline="always")
def _bellman_q(q, A, discount, terminal, use_prior, tree):
    """DP-UCT / MaxUCT backup (Keller & Helmert 2013) over the known outcome distribution:
    Q = Σ_k p_k (r_k + γ V_k) / Σ_k p_k over the outcomes that have a value (terminal: 0;
    expanded: the child's V; unexpanded: the leaf estimate where it is known, i.e. QMDP)."""
    num = 0.0
    den = 0.0
    for k in range(tree.q_o[q], tree.q_o[q] + tree.q_k[q]):
        child = tree.o_child[k]
        if terminal[tree.o_x[k]]:
            val = 0.0
        elif child != -1:
            val = _node_value(child, A, use_prior, tree)
        elif not np.isnan(tree.o_val[k]):
            val = tree.o_val[k]
        else:
            continue
        num += tree.o_p[k] * (tree.o_r[k] + discount * val)
        den += tree.o_p[k]
    return num / den if den > 0.0 else tree.q_v[q]


@nb.njit(cache=True)
def _outcomes(q, v, x, a, t, model, search, tree, scratch):
    """The outcome table of Q node q = (v, a): every next observable state with P(x' | b_v, a),
    E[r | x'], its posterior belief (the one Bayes update, coop_sa.formalism.belief) and, for
    QMDP leaves, its QMDP value."""
    H = model.H
    n_x = successor_beliefs_into(model.ptr, model.next_x, model.next_h, model.prob,
                                 model.reward, model.X, H, a, x, tree.v_b[v * H:(v + 1) * H],
                                 scratch.s_x, scratch.s_joint, scratch.s_r)
    xs, joint, rsum = scratch.s_x, scratch.s_joint, scratch.s_r
    start = tree.counts[2]
    n = 0
    for i in range(n_x):
        p = joint[i].sum()
        if p <= 0.0:
            continue
        k = start + n
        tree.o_x[k] = xs[i]
        tree.o_p[k] = p
        tree.o_r[k] = rsum[i] / p
        tree.o_child[k] = -1
        for h in range(H):
            tree.o_b[k * H + h] = joint[i, h] / p
        tree.o_val[k] = (_qmdp_value(tree.o_b, k * H, xs[i], t + 1, H, search.v_fo)
                         if search.leaf_kind == LEAF_QMDP else np.nan)
        n += 1
    tree.q_o[q] = start
    tree.q_k[q] = n
    tree.counts[2] = start + n


@nb.njit(cache=True, inline="always")
def _full(search, root, tree):
    """True when one more simulation might not fit the node, particle or outcome arrays."""
    return (tree.counts[0] + 1 > tree.v_x.shape[0]
            or (search.use_particles and tree.counts[1] + 1 > tree.p_h.shape[0])
            or (search.node_beliefs
                and tree.counts[2] + root.max_depth * search.fan_out > tree.o_x.shape[0]))


@nb.njit(cache=True, inline="always")
def _root_hidden(rng, root, H, use_particles):
    """A hidden state from the root belief: a root particle, or h ~ b by its cdf."""
    if use_particles:
        n_p = root.particles.shape[0]
        i = int(rng.random() * n_p)
        return root.particles[i if i < n_p else n_p - 1]
    u = rng.random()
    for hh in range(H - 1):
        if u < root.belief_cdf[hh]:
            return hh
    return H - 1


@nb.njit(cache=True, inline="always")
def _child(q, x2, A, H, node_beliefs, tree):
    """The child V node of Q node q for x2, and whether it was added now (with its exact
    belief copied from the outcome table, with node beliefs on)."""
    child = tree.q_head[q]
    while child != -1 and tree.v_x[child] != x2:
        child = tree.v_sib[child]
    if child != -1:
        return child, False
    child = _new_vnode(x2, A, tree)
    tree.v_sib[child] = tree.q_head[q]
    tree.q_head[q] = child
    if node_beliefs:
        for k in range(tree.q_o[q], tree.q_o[q] + tree.q_k[q]):
            if tree.o_x[k] == x2:
                tree.o_child[k] = child
                tree.v_b[child * H:(child + 1) * H] = tree.o_b[k * H:(k + 1) * H]
    return child, True


@nb.njit(cache=True, inline="always")
def _add_particle(child, h2, tree):
    p = tree.counts[1]
    tree.counts[1] = p + 1
    tree.p_h[p] = h2
    tree.p_next[p] = tree.v_phead[child]
    tree.v_phead[child] = p
    tree.v_pcount[child] += 1


@nb.njit(cache=True, inline="always")
def _leaf(rng, child, x2, h2, depth, model, search, root, tree, root_b):
    """A new node's priors (with QMDP priors) and its leaf estimate, stored in v_val."""
    H, A = model.H, model.A
    t = root.t0 + depth
    bsrc = tree.v_b if search.node_beliefs else root_b
    boff = child * H if search.node_beliefs else 0
    if search.use_prior:
        _init_priors(child, x2, t, bsrc, boff, H, A, search.prior_n, search.q_fo, tree)
        tree.v_n[child] = A * search.prior_n
    if search.leaf_kind == LEAF_ROLLOUT:
        leaf = rollout(rng, model, search, x2, h2, root.max_depth - depth)
    elif search.leaf_kind == LEAF_CONSTANT:
        leaf = search.leaf_constant
    elif search.leaf_kind == LEAF_FO_VALUE:
        leaf = search.v_fo[_fo_row(t, search.v_fo.shape[0]), x2 * H + h2]
    else:
        leaf = _qmdp_value(bsrc, boff, x2, t, H, search.v_fo)
    tree.v_val[child] = leaf
    return leaf


@nb.njit(cache=True, inline="always")
def _descend(rng, h, model, search, root, tree, scratch, root_b):
    """One simulation down the tree from the root with hidden state h: UCB1 actions, model
    steps, the path into ``scratch``, and at most one new node, valued by its leaf estimate.
    Returns (steps on the path, leaf value)."""
    X, H, A = model.X, model.H, model.A
    x = tree.v_x[0]
    v = 0
    depth = 0
    while depth < root.max_depth:
        a = _ucb(rng, v, A, search.c, tree)
        q = v * A + a
        if search.node_beliefs and tree.q_o[q] == -1:
            _outcomes(q, v, x, a, root.t0 + depth, model, search, tree, scratch)
        j = _pick_entry(model.ptr, model.cum, (a * X + x) * H + h, rng.random())
        x2 = model.next_x[j]
        h2 = model.next_h[j]
        scratch.path_v[depth] = v
        scratch.path_q[depth] = q
        scratch.path_r[depth] = model.reward[j]
        depth += 1
        if model.terminal[x2]:
            break
        child, expanded = _child(q, x2, A, H, search.node_beliefs, tree)
        if search.use_particles and depth == 1:
            _add_particle(child, h2, tree)
        if expanded:
            return depth, _leaf(rng, child, x2, h2, depth, model, search, root, tree, root_b)
        v = child
        x = x2
        h = h2
    return depth, 0.0


@nb.njit(cache=True, inline="always")
def _backup(length, leaf, model, search, tree, scratch):
    """The return, discounted, into every (node, action) of the path: a running mean, or
    the Bellman backup over the (node, action)'s outcome table."""
    g = leaf
    for i in range(length - 1, -1, -1):
        g = scratch.path_r[i] + search.discount * g
        q = scratch.path_q[i]
        tree.q_n[q] += 1
        tree.v_n[scratch.path_v[i]] += 1
        if search.bellman:
            tree.q_v[q] = _bellman_q(q, model.A, search.discount, model.terminal,
                                     search.use_prior, tree)
        else:
            tree.q_v[q] += (g - tree.q_v[q]) / tree.q_n[q]


@nb.njit(cache=True)
def simulate(n_sims, rng, model, search, root, tree, scratch):
    """Run up to n_sims simulations from the root (node 0). Stops early, returning the number
    done, when the node, outcome or particle arrays are full (the caller grows them and calls
    again)."""
    root_b = tree.v_b[0:model.H].copy()
    for sim in range(n_sims):
        if _full(search, root, tree):
            return sim
        h = _root_hidden(rng, root, model.H, search.use_particles)
        length, leaf = _descend(rng, h, model, search, root, tree, scratch, root_b)
        _backup(length, leaf, model, search, tree, scratch)
    return n_sims


@nb.njit(cache=True)
def find_child(v, a, x, A, v_x, v_sib, q_head):
    child = q_head[v * A + a]
    while child != -1 and v_x[child] != x:
        child = v_sib[child]
    return child


@nb.njit(cache=True)
def node_particles(v, v_phead, v_pcount, p_h, p_next):
    out = np.empty(v_pcount[v], dtype=np.int64)
    p = v_phead[v]
    i = 0
    while p != -1:
        out[i] = p_h[p]
        p = p_next[p]
        i += 1
    return out


@nb.njit(cache=True, inline="always")
def _copy_nodes(new_root, A, H, src, dst, order, new_index):
    """The V and Q nodes of the subtree under ``new_root``, breadth first into ``dst``
    (``order[i]`` the source of node i, ``new_index`` the inverse); returns their number."""
    order[0] = new_root
    new_index[new_root] = 0
    n = 1
    i = 0
    while i < n:
        old = order[i]
        dst.v_x[i] = src.v_x[old]
        dst.v_n[i] = src.v_n[old]
        dst.v_val[i] = src.v_val[old]
        if dst.v_b.shape[0] >= (i + 1) * H and src.v_b.shape[0] >= (old + 1) * H:
            dst.v_b[i * H:(i + 1) * H] = src.v_b[old * H:(old + 1) * H]   # node beliefs
        dst.v_phead[i] = -1
        dst.v_pcount[i] = 0
        if i == 0:
            dst.v_sib[i] = -1
        for a in range(A):
            qo = old * A + a
            qn = i * A + a
            dst.q_n[qn] = src.q_n[qo]
            dst.q_v[qn] = src.q_v[qo]
            child = src.q_head[qo]
            prev = -1
            dst.q_head[qn] = -1
            while child != -1:
                order[n] = child
                new_index[child] = n
                if prev == -1:
                    dst.q_head[qn] = n
                else:
                    dst.v_sib[prev] = n
                dst.v_sib[n] = -1
                prev = n
                n += 1
                child = src.v_sib[child]
        i += 1
    return n


@nb.njit(cache=True, inline="always")
def _copy_outcomes(n, A, H, src, dst, order, new_index):
    """The outcome tables of the n copied nodes, child links renumbered; returns their
    number."""
    m = 0
    for i in range(n):
        old = order[i]
        for a in range(A):
            qo = old * A + a
            qn = i * A + a
            if src.q_o[qo] == -1:
                dst.q_o[qn] = -1
                dst.q_k[qn] = 0
                continue
            dst.q_o[qn] = m
            dst.q_k[qn] = src.q_k[qo]
            for k in range(src.q_o[qo], src.q_o[qo] + src.q_k[qo]):
                dst.o_x[m] = src.o_x[k]
                dst.o_p[m] = src.o_p[k]
                dst.o_r[m] = src.o_r[k]
                dst.o_child[m] = new_index[src.o_child[k]] if src.o_child[k] != -1 else -1
                dst.o_b[m * H:(m + 1) * H] = src.o_b[k * H:(k + 1) * H]
                dst.o_val[m] = src.o_val[k]
                m += 1
    return m


@nb.njit(cache=True)
def compact(new_root, A, H, src, dst):
    """Copy the subtree under ``new_root`` from ``src`` into ``dst``, breadth first, with
    ``new_root`` at index 0, outcome tables included (their child links renumbered).
    Particles are dropped (the caller keeps the root's). Returns (nodes, outcomes) copied."""
    order = np.empty(src.counts[0], dtype=np.int64)
    new_index = np.full(src.counts[0], -1, dtype=np.int64)
    n = _copy_nodes(new_root, A, H, src, dst, order, new_index)
    return n, _copy_outcomes(n, A, H, src, dst, order, new_index)


@nb.njit(cache=True)
def rejection_particles(rng, model, a, x, x_next, source, want, max_attempts):
    """Up to ``want`` posterior particles after (x, a, x_next): draw h from ``source``, step,
    keep h' when the observation matches. Returns the accepted particles."""
    out = np.empty(want, dtype=np.int64)
    got = 0
    n_src = source.shape[0]
    for _ in range(max_attempts):
        if got >= want:
            break
        i = int(rng.random() * n_src)
        h = source[i if i < n_src else n_src - 1]
        j = _pick_entry(model.ptr, model.cum, (a * model.X + x) * model.H + h, rng.random())
        if model.next_x[j] == x_next:
            out[got] = model.next_h[j]
            got += 1
    return out[:got]
