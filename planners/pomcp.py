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

from coop_sa.errors import ParameterError
from coop_sa.formalism.momdp import TabularMOMDP
from planners import _pomcp_numba as K  # noqa: F401 - the compiled kernels, for inspection
from planners._pomcp_tabular import LEAVES, ParticleDeprivation, TabularBackend
from planners.rollout import TableRollout

__all__ = ["POMCP", "PRESETS", "ParticleDeprivation", "default_depth"]

ACCURACY = 0.01             # Silver's default: depth where discount^depth < ACCURACY
UNDISCOUNTED_DEPTH = 100    # Silver's default depth when discount = 1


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


PRIORS = (None, "qmdp")
BACKUPS = ("mean", "bellman")
# Named settings: "paper" is Silver & Veness's POMCP (random rollouts, sample-mean backups);
# "qmdp-dp" is the best setting measured on UAV (docs/pomcp.md): QMDP leaf values and action
# priors at exact node beliefs, with DP-UCT Bellman backups over the known outcomes.
PRESETS = {"paper": {"leaf": "rollout", "prior": None, "backup": "mean"},
           "qmdp-dp": {"leaf": "qmdp", "prior": "qmdp", "backup": "bellman"}}


def _check_estimates(leaf, prior, backup, prior_count):
    if isinstance(leaf, bool) or not (isinstance(leaf, int | float) or leaf in LEAVES):
        raise ParameterError(f"POMCP: leaf must be a number or one of {sorted(LEAVES)}, got "
                             f"{leaf!r}")
    if isinstance(leaf, int | float) and not math.isfinite(leaf):
        raise ParameterError(f"POMCP: a constant leaf value must be finite, got {leaf!r}")
    if prior not in PRIORS:
        raise ParameterError(f"POMCP: prior must be one of {PRIORS}, got {prior!r}")
    if backup not in BACKUPS:
        raise ParameterError(f"POMCP: backup must be one of {BACKUPS}, got {backup!r}")
    if isinstance(prior_count, bool) or int(prior_count) != prior_count or prior_count < 0:
        raise ParameterError(f"POMCP: prior_count must be an integer >= 0, got "
                             f"{prior_count!r}")
    return leaf, prior, backup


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
                 c_scale: float | None = None, leaf: str | float = "rollout",
                 prior: str | None = None, prior_count: int = 1, backup: str = "mean",
                 node_beliefs: bool | None = None, preset: str | None = None) -> None:
        if preset is not None:
            if preset not in PRESETS:
                raise ParameterError(f"POMCP: unknown preset {preset!r}; presets are "
                                     f"{sorted(PRESETS)}")
            leaf, prior, backup = (PRESETS[preset][k] for k in ("leaf", "prior", "backup"))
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
        self.leaf, self.prior, self.backup = _check_estimates(leaf, prior, backup, prior_count)
        self.prior_count = int(prior_count)
        compiled = isinstance(model, TabularMOMDP) and (
            rollout is None or isinstance(rollout, TableRollout | np.ndarray))
        if compiled:
            self.node_beliefs = self._node_beliefs(node_beliefs)
            self._backend = TabularBackend(self, rollout)
        else:
            if self.leaf != "rollout" or self.prior is not None or self.backup != "mean":
                raise ParameterError("POMCP: value estimates, priors and Bellman backups need "
                                     "a TabularMOMDP with a table rollout (the compiled path)")
            self.node_beliefs = False
            from planners._pomcp_py import GenerativeBackend
            self._backend = GenerativeBackend(self, rollout)
        self.x = self._backend.x

    def _node_beliefs(self, wanted: bool | None) -> bool:
        """Exact beliefs at tree nodes: on by default wherever a QMDP estimate or a Bellman
        backup reads them, which needs the exact (not the particle) belief."""
        needed = self.backup == "bellman"
        useful = needed or self.leaf == "qmdp" or self.prior is not None
        on = useful if wanted is None else bool(wanted)
        if on and self.particles is not None:
            if wanted or needed:
                raise ParameterError("POMCP: node beliefs and Bellman backups need the exact "
                                     "belief; drop particles=")
            on = False
        if needed and not on:
            raise ParameterError("POMCP: backup='bellman' needs node_beliefs=True")
        return on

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

    def update(self, action: int, next_x, belief=None) -> None:
        """The real step (action, observed next_x) and, with reuse, the (action, next_x)
        subtree as the new root. ``belief`` is the new root belief when the caller keeps it
        (an arbiter's ``coop_sa.formalism.belief.BeliefUpdater``); without it POMCP updates its own
        (exact Bayes, raising ``ImpossibleObservation`` on a probability-0 observation, or the
        particle filter). A subtree whose belief differs from the given one is not reused."""
        if not 0 <= int(action) < self.n_actions:
            raise ParameterError(f"POMCP: action {action!r} out of range "
                                 f"0..{self.n_actions - 1}")
        self._backend.update(int(action), next_x, belief)
        self.x = self._backend.x
        self.t += 1

    @property
    def tree_size(self) -> int:
        return self._backend.tree_size()
