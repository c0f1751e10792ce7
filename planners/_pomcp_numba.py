"""Compiled inner loop of POMCP for tabular MOMDPs (see ``planners.pomcp``).

The search tree lives in preallocated numpy arrays (struct of arrays) so that numba can run
whole batches of simulations without touching Python. Node 0 is always the root.

V nodes (histories ending in an observation): ``v_x`` observable state, ``v_n`` visits,
``v_sib`` next sibling under the same Q node, ``v_phead``/``v_pcount`` particle list.
Q nodes (history + action), index ``v * A + a``: ``q_n`` visits, ``q_v`` mean return
(float64), ``q_head`` first child V node. ``counts = [n_v, n_p]`` nodes and particles used.

Every random draw comes from the ``numpy.random.Generator`` passed in (numba supports it
natively, so the Python and compiled draws share one stream). All functions are cached on
disk (``cache=True``) so the JIT cost is paid once per machine, not once per process.
"""

from __future__ import annotations

import numba as nb
import numpy as np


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
def rollout(rng, ptr, next_x, next_h, cum, reward, terminal, X, H, A, discount, x, h,
            steps, use_table, rollout_cdf):
    """Discounted return of at most ``steps`` steps of the rollout policy from (x, h).

    The uniform policy takes its action and the transition from one draw u: a = floor(u A)
    and the fractional part u A - a, which is again uniform and independent of a."""
    total = 0.0
    disc = 1.0
    full_state = rollout_cdf.shape[0] == X * H   # a table over (x, h), else over x
    for _ in range(steps):
        if use_table:
            row = x * H + h if full_state else x
            u = rng.random()
            a = A - 1
            for b in range(A - 1):
                if u < rollout_cdf[row, b]:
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
def _new_vnode(x, A, counts, v_x, v_n, v_sib, v_phead, v_pcount, q_n, q_v, q_head):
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
    return v


@nb.njit(cache=True)
def init_root(x, A, counts, v_x, v_n, v_sib, v_phead, v_pcount, q_n, q_v, q_head):
    counts[0] = 0
    counts[1] = 0
    _new_vnode(x, A, counts, v_x, v_n, v_sib, v_phead, v_pcount, q_n, q_v, q_head)


@nb.njit(cache=True)
def simulate(n_sims, rng, ptr, next_x, next_h, cum, reward, terminal, X, H, A,
             c, discount, max_depth, belief_cdf, root_particles, use_particles,
             use_table, rollout_cdf,
             counts, v_x, v_n, v_sib, v_phead, v_pcount, q_n, q_v, q_head, p_h, p_next,
             path_v, path_q, path_r):
    """Run up to n_sims simulations from the root (node 0). Stops early, returning the number
    done, when the node or particle arrays are full (the caller grows them and calls again)."""
    cap_v = v_x.shape[0]
    cap_p = p_h.shape[0]
    root_x = v_x[0]
    n_root_p = root_particles.shape[0]
    for sim in range(n_sims):
        if counts[0] + 1 > cap_v or (use_particles and counts[1] + 1 > cap_p):
            return sim
        # state sampled from the root belief: x is known, h ~ b (exact) or a root particle
        if use_particles:
            i = int(rng.random() * n_root_p)
            h = root_particles[i if i < n_root_p else n_root_p - 1]
        else:
            u = rng.random()
            h = H - 1
            for hh in range(H - 1):
                if u < belief_cdf[hh]:
                    h = hh
                    break
        x = root_x
        v = 0
        depth = 0
        length = 0
        leaf = 0.0
        while depth < max_depth:
            a = _ucb(rng, v, A, c, v_n, q_n, q_v)
            q = v * A + a
            j = _pick_entry(ptr, cum, (a * X + x) * H + h, rng.random())
            x2 = next_x[j]
            h2 = next_h[j]
            path_v[length] = v
            path_q[length] = q
            path_r[length] = reward[j]
            length += 1
            depth += 1
            if terminal[x2]:
                break
            child = q_head[q]
            while child != -1 and v_x[child] != x2:
                child = v_sib[child]
            expanded = False
            if child == -1:
                child = _new_vnode(x2, A, counts, v_x, v_n, v_sib, v_phead, v_pcount,
                                   q_n, q_v, q_head)
                v_sib[child] = q_head[q]
                q_head[q] = child
                expanded = True
            if use_particles and depth == 1:
                p = counts[1]
                counts[1] = p + 1
                p_h[p] = h2
                p_next[p] = v_phead[child]
                v_phead[child] = p
                v_pcount[child] += 1
            if expanded:
                leaf = rollout(rng, ptr, next_x, next_h, cum, reward, terminal, X, H, A,
                               discount, x2, h2, max_depth - depth, use_table, rollout_cdf)
                break
            v = child
            x = x2
            h = h2
        g = leaf
        for i in range(length - 1, -1, -1):
            g = path_r[i] + discount * g
            q = path_q[i]
            q_n[q] += 1
            q_v[q] += (g - q_v[q]) / q_n[q]
            v_n[path_v[i]] += 1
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
def compact(new_root, A, counts, v_x, v_n, v_sib, q_n, q_v, q_head,
            d_x, d_n, d_sib, d_phead, d_pcount, d_qn, d_qv, d_qhead):
    """Copy the subtree under ``new_root`` into the destination arrays, breadth first, with
    ``new_root`` at index 0. Particles are dropped (the caller keeps the root's). Returns the
    number of nodes copied."""
    order = np.empty(counts[0], dtype=np.int64)
    order[0] = new_root
    n = 1
    i = 0
    while i < n:
        old = order[i]
        d_x[i] = v_x[old]
        d_n[i] = v_n[old]
        d_phead[i] = -1
        d_pcount[i] = 0
        if i == 0:
            d_sib[i] = -1
        for a in range(A):
            qo = old * A + a
            qn = i * A + a
            d_qn[qn] = q_n[qo]
            d_qv[qn] = q_v[qo]
            child = q_head[qo]
            prev = -1
            d_qhead[qn] = -1
            while child != -1:
                order[n] = child
                if prev == -1:
                    d_qhead[qn] = n
                else:
                    d_sib[prev] = n
                d_sib[n] = -1
                prev = n
                n += 1
                child = v_sib[child]
        i += 1
    return n


@nb.njit(cache=True)
def rejection_particles(rng, ptr, next_x, next_h, cum, X, H, a, x, x_next, source, want,
                        max_attempts):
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
        j = _pick_entry(ptr, cum, (a * X + x) * H + h, rng.random())
        if next_x[j] == x_next:
            out[got] = next_h[j]
            got += 1
    return out[:got]


@nb.njit(cache=True)
def exact_update(ptr, next_x, next_h, prob, X, H, a, x, x_next, belief):
    """Bayes: b'(h') ∝ Σ_h b(h) P(x_next, h' | x, h, a). Returns (b', P(x_next | b, x, a));
    b' is all zero when the observation has probability 0."""
    post = np.zeros(H)
    for h in range(H):
        w = belief[h]
        if w == 0.0:
            continue
        k = (a * X + x) * H + h
        for j in range(ptr[k], ptr[k + 1]):
            if next_x[j] == x_next:
                post[next_h[j]] += w * prob[j]
    total = post.sum()
    if total > 0.0:
        post /= total
    return post, total
