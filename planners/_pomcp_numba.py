"""Compiled inner loop of POMCP for tabular MOMDPs (see ``planners.pomcp``).

The kernels read the named tuples of ``planners._pomcp_arrays`` (the model, the search
options, the root of one search, the tree and one simulation's scratch buffers; that module
names every array). The search tree lives in preallocated numpy arrays (struct of arrays) so
that numba can run whole batches of simulations without touching Python. Node 0 is always
the root.

Every random draw comes from the ``numpy.random.Generator`` passed in (numba supports it
natively, so the Python and compiled draws share one stream). All functions are cached on
disk (``cache=True``) so the JIT cost is paid once per machine, not once per process.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from coop_sa.formalism.belief import successor_beliefs_into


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


@nb.njit(cache=True, inline="always")
def rollout(rng, model, search, x, h, steps):
    """Discounted return of at most ``steps`` steps of the rollout policy from (x, h). (Like
    every kernel here it takes the arrays out of the tuples before its loop: see
    ``simulate``.)

    The uniform policy takes its action and the transition from one draw u: a = floor(u A)
    and the fractional part u A - a, which is again uniform and independent of a."""
    ptr, next_x, next_h, _, cum, reward, terminal, X, H, A = model
    cdf, discount, use_table = search.rollout_cdf, search.discount, search.use_table
    total = 0.0
    disc = 1.0
    full_state = cdf.shape[0] == X * H   # a table over (x, h), else over x
    for _ in range(steps):
        if use_table:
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
        j = _pick_entry(ptr, cum, (a * X + x) * H + h, u)
        total += disc * reward[j]
        disc *= discount
        x = next_x[j]
        h = next_h[j]
        if terminal[x]:
            break
    return total


@nb.njit(cache=True, inline="always")
def _ucb(rng, v, A, c, v_n, q_n, q_v):
    """UCB1 over the actions of V node v; untried actions first; ties broken at random."""
    base = v * A
    best = -np.inf
    choice = 0
    ties = 0
    log_n = np.log(v_n[v]) if v_n[v] > 0 else 0.0
    for a in range(A):
        n = q_n[base + a]
        if n == 0:
            score = np.inf
        else:
            score = q_v[base + a] + c * np.sqrt(log_n / n)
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
def _new_vnode(x, A, counts, v_x, v_n, v_sib, v_phead, v_pcount, q_n, q_v, q_head, q_o):
    v = counts[0]
    counts[0] = v + 1
    v_x[v] = x
    v_n[v] = 0
    v_sib[v] = -1
    v_phead[v] = -1
    v_pcount[v] = 0
    for a in range(A):
        q_n[v * A + a] = 0
        q_v[v * A + a] = 0.0
        q_head[v * A + a] = -1
        q_o[v * A + a] = -1
    return v


@nb.njit(cache=True)
def init_root(x, A, tree):
    """An empty tree: node 0 at observable state x."""
    tree.counts[:] = 0
    _new_vnode(x, A, tree.counts, tree.v_x, tree.v_n, tree.v_sib, tree.v_phead, tree.v_pcount,
               tree.q_n, tree.q_v, tree.q_head, tree.q_o)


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
def _init_priors(v, x, t, b, b_off, H, A, prior_n, q_fo, q_n, q_v):
    """Action priors of a new V node from QMDP: Q(b, a) = Σ_h b(h) Q_FO(x, h, a), with
    pseudo-count ``prior_n`` (POMDPs.jl's init_V / init_N)."""
    row = _fo_row(t, q_fo.shape[0])
    for a in range(A):
        total = 0.0
        for h in range(H):
            w = b[b_off + h]
            if w > 0.0:
                total += w * q_fo[row, a, x * H + h]
        q_v[v * A + a] = total
        q_n[v * A + a] = prior_n


@nb.njit(cache=True, inline="always")
def _node_value(v, A, use_prior, q_n, q_v, v_val):
    """V(v) = max over the actions that have a value (tried, or given a prior); the node's
    leaf estimate while none has."""
    best = -np.inf
    for a in range(A):
        if q_n[v * A + a] > 0 or use_prior:
            if q_v[v * A + a] > best:
                best = q_v[v * A + a]
    return best if best > -np.inf else v_val[v]


@nb.njit(cache=True, inline="always")
def _bellman_q(q, A, discount, terminal, use_prior, q_n, q_v, v_val, q_o, q_k, o_x, o_p,
               o_r, o_child, o_val):
    """DP-UCT / MaxUCT backup (Keller & Helmert 2013) over the known outcome distribution:
    Q = Σ_k p_k (r_k + γ V_k) / Σ_k p_k over the outcomes that have a value (terminal: 0;
    expanded: the child's V; unexpanded: the leaf estimate where it is known, i.e. QMDP)."""
    num = 0.0
    den = 0.0
    for k in range(q_o[q], q_o[q] + q_k[q]):
        child = o_child[k]
        if terminal[o_x[k]]:
            val = 0.0
        elif child != -1:
            val = _node_value(child, A, use_prior, q_n, q_v, v_val)
        elif not np.isnan(o_val[k]):
            val = o_val[k]
        else:
            continue
        num += o_p[k] * (o_r[k] + discount * val)
        den += o_p[k]
    return num / den if den > 0.0 else q_v[q]


@nb.njit(cache=True)
def _outcomes(q, v, x, a, t, model, leaf_kind, v_fo, counts, v_b, q_o, q_k, o_x, o_p, o_r,
              o_child, o_b, o_val, scratch):
    """The outcome table of Q node q = (v, a): every next observable state with P(x' | b_v, a),
    E[r | x'], its posterior belief (the one Bayes update, coop_sa.formalism.belief) and, for
    QMDP leaves, its QMDP value."""
    H = model.H
    xs, joint, rsum = scratch.s_x, scratch.s_joint, scratch.s_r
    n_x = successor_beliefs_into(model.ptr, model.next_x, model.next_h, model.prob,
                                 model.reward, model.X, H, a, x, v_b[v * H:(v + 1) * H], xs,
                                 joint, rsum)
    start = counts[2]
    n = 0
    for i in range(n_x):
        p = joint[i].sum()
        if p <= 0.0:
            continue
        k = start + n
        o_x[k] = xs[i]
        o_p[k] = p
        o_r[k] = rsum[i] / p
        o_child[k] = -1
        for h in range(H):
            o_b[k * H + h] = joint[i, h] / p
        o_val[k] = (_qmdp_value(o_b, k * H, xs[i], t + 1, H, v_fo) if leaf_kind == LEAF_QMDP
                    else np.nan)
        n += 1
    q_o[q] = start
    q_k[q] = n
    counts[2] = start + n


@nb.njit(cache=True)
def simulate(n_sims, rng, model, search, root, tree, scratch):
    """Run up to n_sims simulations from the root (node 0). Stops early, returning the number
    done, when the node, outcome or particle arrays are full (the caller grows them and calls
    again).

    One function of about 100 lines, on purpose (measured on the simple model, one process,
    best of 30 alternating batches): a version split into inlined helpers that took the tree
    tuple (descend, expand, leaf, backup) ran 13-20x slower, since numba counts references to
    every array of a tuple it hands to a helper, per call, inside the loop; helpers taking the
    arrays instead would need 20-40 arguments each; and even the two small helpers of the
    root draw and the particle list cost 2-4 %. So the tuples are unpacked once, here, and
    the loop calls only helpers of a few arrays."""
    ptr, next_x, next_h, prob, cum, reward, terminal, X, H, A = model
    (c, discount, use_particles, _, _, leaf_kind, leaf_constant, v_fo, q_fo, use_prior,
     prior_n, node_beliefs, bellman, fan_out) = search
    t0, max_depth, belief_cdf, root_particles = root
    (counts, v_x, v_n, v_sib, v_phead, v_pcount, v_val, v_b, q_n, q_v, q_head, q_o, q_k, o_x,
     o_p, o_r, o_child, o_b, o_val, p_h, p_next) = tree
    path_v, path_q, path_r = scratch.path_v, scratch.path_q, scratch.path_r
    root_b = v_b[0:H].copy()
    for sim in range(n_sims):
        if counts[0] + 1 > v_x.shape[0] or (use_particles and counts[1] + 1 > p_h.shape[0]) or (
                node_beliefs and counts[2] + max_depth * fan_out > o_x.shape[0]):
            return sim
        if use_particles:      # h from the root belief: a root particle, or h ~ b
            n_root_p = root_particles.shape[0]
            i = int(rng.random() * n_root_p)
            h = root_particles[i if i < n_root_p else n_root_p - 1]
        else:
            u = rng.random()
            h = H - 1
            for hh in range(H - 1):
                if u < belief_cdf[hh]:
                    h = hh
                    break
        x = v_x[0]
        v = 0
        depth = 0
        leaf = 0.0
        while depth < max_depth:
            a = _ucb(rng, v, A, c, v_n, q_n, q_v)
            q = v * A + a
            if node_beliefs and q_o[q] == -1:
                _outcomes(q, v, x, a, t0 + depth, model, leaf_kind, v_fo, counts, v_b, q_o, q_k,
                          o_x, o_p, o_r, o_child, o_b, o_val, scratch)
            j = _pick_entry(ptr, cum, (a * X + x) * H + h, rng.random())
            x2 = next_x[j]
            h2 = next_h[j]
            path_v[depth] = v
            path_q[depth] = q
            path_r[depth] = reward[j]
            depth += 1
            if terminal[x2]:
                break
            child = q_head[q]
            while child != -1 and v_x[child] != x2:
                child = v_sib[child]
            expanded = child == -1
            if expanded:
                child = _new_vnode(x2, A, counts, v_x, v_n, v_sib, v_phead, v_pcount,
                                   q_n, q_v, q_head, q_o)
                v_sib[child] = q_head[q]
                q_head[q] = child
                if node_beliefs:
                    for k in range(q_o[q], q_o[q] + q_k[q]):
                        if o_x[k] == x2:
                            o_child[k] = child
                            v_b[child * H:(child + 1) * H] = o_b[k * H:(k + 1) * H]
            if use_particles and depth == 1:
                p = counts[1]
                counts[1] = p + 1
                p_h[p] = h2
                p_next[p] = v_phead[child]
                v_phead[child] = p
                v_pcount[child] += 1
            if expanded:
                bsrc = v_b if node_beliefs else root_b
                boff = child * H if node_beliefs else 0
                if use_prior:
                    _init_priors(child, x2, t0 + depth, bsrc, boff, H, A, prior_n, q_fo, q_n,
                                 q_v)
                    v_n[child] = A * prior_n
                if leaf_kind == LEAF_ROLLOUT:
                    leaf = rollout(rng, model, search, x2, h2, max_depth - depth)
                elif leaf_kind == LEAF_CONSTANT:
                    leaf = leaf_constant
                elif leaf_kind == LEAF_FO_VALUE:
                    leaf = v_fo[_fo_row(t0 + depth, v_fo.shape[0]), x2 * H + h2]
                else:
                    leaf = _qmdp_value(bsrc, boff, x2, t0 + depth, H, v_fo)
                v_val[child] = leaf
                break
            v = child
            x = x2
            h = h2
        g = leaf
        for i in range(depth - 1, -1, -1):
            g = path_r[i] + discount * g
            q = path_q[i]
            q_n[q] += 1
            v_n[path_v[i]] += 1
            if bellman:
                q_v[q] = _bellman_q(q, A, discount, terminal, use_prior, q_n, q_v, v_val, q_o,
                                    q_k, o_x, o_p, o_r, o_child, o_val)
            else:
                q_v[q] += (g - q_v[q]) / q_n[q]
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


@nb.njit(cache=True)
def _copy_nodes(new_root, A, H, src, dst, order, new_index):
    """The V and Q nodes of the subtree under ``new_root``, breadth first into ``dst``
    (``order[i]`` the source of node i, ``new_index`` the inverse); returns their number.
    (The arrays are taken out of the tuples before the loops, as in ``simulate``.)"""
    s_x, s_n, s_sib, s_val, s_b, s_qn, s_qv, s_qhead = (
        src.v_x, src.v_n, src.v_sib, src.v_val, src.v_b, src.q_n, src.q_v, src.q_head)
    d_x, d_n, d_sib, d_phead, d_pcount, d_val, d_b, d_qn, d_qv, d_qhead = (
        dst.v_x, dst.v_n, dst.v_sib, dst.v_phead, dst.v_pcount, dst.v_val, dst.v_b, dst.q_n,
        dst.q_v, dst.q_head)
    order[0] = new_root
    new_index[new_root] = 0
    n = 1
    i = 0
    while i < n:
        old = order[i]
        d_x[i] = s_x[old]
        d_n[i] = s_n[old]
        d_val[i] = s_val[old]
        if d_b.shape[0] >= (i + 1) * H and s_b.shape[0] >= (old + 1) * H:
            d_b[i * H:(i + 1) * H] = s_b[old * H:(old + 1) * H]   # node beliefs
        d_phead[i] = -1
        d_pcount[i] = 0
        if i == 0:
            d_sib[i] = -1
        for a in range(A):
            qo = old * A + a
            qn = i * A + a
            d_qn[qn] = s_qn[qo]
            d_qv[qn] = s_qv[qo]
            child = s_qhead[qo]
            prev = -1
            d_qhead[qn] = -1
            while child != -1:
                order[n] = child
                new_index[child] = n
                if prev == -1:
                    d_qhead[qn] = n
                else:
                    d_sib[prev] = n
                d_sib[n] = -1
                prev = n
                n += 1
                child = s_sib[child]
        i += 1
    return n


@nb.njit(cache=True)
def _copy_outcomes(n, A, H, src, dst, order, new_index):
    """The outcome tables of the n copied nodes, child links renumbered; returns their
    number."""
    s_qo, s_qk, s_ox, s_op, s_or, s_ochild, s_ob, s_oval = (
        src.q_o, src.q_k, src.o_x, src.o_p, src.o_r, src.o_child, src.o_b, src.o_val)
    d_qo, d_qk, d_ox, d_op, d_or, d_ochild, d_ob, d_oval = (
        dst.q_o, dst.q_k, dst.o_x, dst.o_p, dst.o_r, dst.o_child, dst.o_b, dst.o_val)
    m = 0
    for i in range(n):
        old = order[i]
        for a in range(A):
            qo = old * A + a
            qn = i * A + a
            if s_qo[qo] == -1:
                d_qo[qn] = -1
                d_qk[qn] = 0
                continue
            d_qo[qn] = m
            d_qk[qn] = s_qk[qo]
            for k in range(s_qo[qo], s_qo[qo] + s_qk[qo]):
                d_ox[m] = s_ox[k]
                d_op[m] = s_op[k]
                d_or[m] = s_or[k]
                d_ochild[m] = new_index[s_ochild[k]] if s_ochild[k] != -1 else -1
                d_ob[m * H:(m + 1) * H] = s_ob[k * H:(k + 1) * H]
                d_oval[m] = s_oval[k]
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
    ptr, cum, next_x, next_h, X, H = model.ptr, model.cum, model.next_x, model.next_h, model.X, \
        model.H
    out = np.empty(want, dtype=np.int64)
    got = 0
    n_src = source.shape[0]
    for _ in range(max_attempts):
        if got >= want:
            break
        i = int(rng.random() * n_src)
        h = source[i if i < n_src else n_src - 1]
        j = _pick_entry(ptr, cum, (a * X + x) * H + h, rng.random())
        if next_x[j] == x_next:
            out[got] = next_h[j]
            got += 1
    return out[:got]
