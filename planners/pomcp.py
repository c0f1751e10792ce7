"""POMCP (Silver & Veness 2010) for SA-MOMDPs: UCT over action-observation histories.

MOMDP-aware: the observation is the next observable state x', so the history fixes x and a
simulation only has to sample the hidden state h. By default the root belief over h is the
exact Bayes posterior (no particle deprivation); ``particles=N`` keeps a particle belief
instead (rejection-sampling updates plus reinvigoration), for hidden spaces too large to
enumerate. Tabular models run in a compiled loop (``planners._pomcp_numba``); any other object
with the generative interface below runs in Python (``planners._pomcp_py``).

As in POMDPs.jl's BasicPOMCP (``POMCPSolver`` holds the options, ``POMCPPlanner`` the
search), the options are one frozen, validated ``POMCPConfig``; the named settings are configs
(``PRESETS``; ``POMCPConfig()`` itself is ``DEFAULT_PRESET``), and a user's options replace
fields of one (``dataclasses.replace``). The planner ``POMCP`` holds the model, the tree, its
generator, its position x and its clock t (``restart`` moves all three).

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

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.momdp import TabularMOMDP
from planners import _pomcp_arrays as T  # noqa: F401 - the kernels' named tuples, for inspection
from planners import _pomcp_numba as K  # noqa: F401 - the compiled kernels, for inspection
from planners._pomcp_py import GenerativeBackend
from planners._pomcp_tabular import LEAVES, ParticleDeprivation, TabularBackend
from planners.rollout import TableRollout

__all__ = ["DEFAULT_PRESET", "POMCP", "POMCPConfig", "PRESETS", "ParticleDeprivation",
           "configure", "default_depth"]

ACCURACY = 0.01             # Silver's default: depth where discount^depth < ACCURACY
UNDISCOUNTED_DEPTH = 100    # Silver's default depth when discount = 1
GENERATIVE_PARTICLES = 1000  # particles of a generative model without update_belief
PRIORS = (None, "qmdp")
BACKUPS = ("mean", "bellman")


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


def _check_estimates(leaf, prior, backup, prior_count) -> None:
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


@dataclass(frozen=True)
class POMCPConfig:
    """Every option of a POMCP search, checked once, when the config is made.

    ``sims``/``seconds``: the default budget of ``search()`` (a planner needs one of them).
    ``c``: the UCB1 constant (None: the model's reward range R_hi - R_lo, times ``c_scale``
    when given). ``depth``: most steps per simulation (None: ``default_depth``). ``discount``:
    None: the model's. ``particles``: None for the exact belief, else N particles. ``reuse``:
    keep the (action, x') subtree after a real step. ``leaf``: a new node's value,
    ``"rollout"``, a number, ``"fo-value"`` or ``"qmdp"``; ``prior``: None or ``"qmdp"``
    action priors with pseudo-count ``prior_count``; ``backup``: ``"mean"`` or ``"bellman"``;
    ``node_beliefs``: exact beliefs at tree nodes (None: wherever a QMDP estimate, a prior or
    a Bellman backup reads them). The field defaults are the ``qmdp-dp`` setting, the best
    measured (docs/pomcp.md), and the default of everything that runs POMCP."""

    sims: int | None = None
    seconds: float | None = None
    c: float | None = None
    c_scale: float | None = None
    depth: int | None = None
    discount: float | None = None
    particles: int | None = None
    reuse: bool = True
    leaf: str | float = "qmdp"
    prior: str | None = "qmdp"
    prior_count: int = 1
    backup: str = "bellman"
    node_beliefs: bool | None = None

    def __post_init__(self) -> None:
        _check_budget(self.sims, self.seconds)
        if self.c is not None and not (self.c >= 0 and math.isfinite(self.c)):
            raise ParameterError(f"POMCP: exploration constant c must be >= 0, got {self.c!r}")
        if self.c_scale is not None and not (self.c_scale >= 0 and math.isfinite(self.c_scale)):
            raise ParameterError(f"POMCP: c_scale must be >= 0, got {self.c_scale!r}")
        if self.c is not None and self.c_scale is not None:
            raise ParameterError("POMCP: give c or c_scale, not both")
        if self.depth is not None and (int(self.depth) != self.depth or self.depth <= 0):
            raise ParameterError(f"POMCP: depth must be a positive integer, got {self.depth!r}")
        if self.particles is not None and (int(self.particles) != self.particles
                                           or self.particles < 1):
            raise ParameterError(f"POMCP: particles must be a positive integer, got "
                                 f"{self.particles!r}")
        if self.discount is not None and not 0.0 <= self.discount <= 1.0:
            raise ParameterError(f"POMCP: discount must be in [0, 1], got {self.discount!r}")
        _check_estimates(self.leaf, self.prior, self.backup, self.prior_count)
        if self.particles is not None and (self.node_beliefs or self.backup == "bellman"):
            raise ParameterError("POMCP: node beliefs and Bellman backups need the exact "
                                 "belief; drop particles= (or take preset='paper')")
        if self.backup == "bellman" and self.node_beliefs is False:
            raise ParameterError("POMCP: backup='bellman' needs node_beliefs=True")

    @property
    def paper(self) -> bool:
        """Silver & Veness's search: rollout leaves, no priors, running-mean backups."""
        return self.leaf == "rollout" and self.prior is None and self.backup == "mean"

    def for_model(self, model, compiled: bool) -> POMCPConfig:
        """This config with what ``model`` decides filled in: the discount, c (from its
        reward range), the depth, node beliefs, and the particles of a generative model with
        no exact belief update. ``compiled``: the model runs in the compiled loop."""
        discount = float(getattr(model, "discount", 1.0) if self.discount is None
                         else self.discount)
        cfg = dataclasses.replace(self, discount=discount)     # checks the model's discount
        horizon = getattr(model, "horizon", None)
        _check_bounded(model, discount, horizon)
        c = self.c
        if c is None:
            if not hasattr(model, "reward_range"):
                raise ParameterError("POMCP: the model has no reward_range(); give c")
            lo, hi = model.reward_range()
            c = float(hi - lo) * (1.0 if self.c_scale is None else float(self.c_scale))
        depth = int(self.depth) if self.depth is not None else default_depth(discount, horizon)
        particles, node_beliefs = self.particles, False
        if compiled:
            _check_fo_discount(self, model, discount)
            useful = self.backup == "bellman" or self.leaf == "qmdp" or self.prior is not None
            wanted = useful if self.node_beliefs is None else self.node_beliefs
            node_beliefs = bool(wanted) and particles is None
        elif not self.paper:
            raise ParameterError("POMCP: value estimates, priors and Bellman backups need "
                                 "a TabularMOMDP with a table rollout (the compiled path); "
                                 "take preset='paper'")
        elif particles is None and not (isinstance(model, TabularMOMDP)
                                        or hasattr(model, "update_belief")):
            particles = GENERATIVE_PARTICLES
        return dataclasses.replace(cfg, c=float(c), c_scale=None, depth=depth,
                                   particles=particles, node_beliefs=node_beliefs)


def _check_fo_discount(config: POMCPConfig, model, discount: float) -> None:
    """The fully observable values behind QMDP and fo-value estimates and QMDP priors are the
    model's, at the model's discount: a search at another discount cannot use them."""
    reads_fo = config.leaf in ("qmdp", "fo-value") or config.prior is not None
    if reads_fo and discount != float(model.discount):
        raise ParameterError(f"POMCP: QMDP and fo-value estimates and priors use the model's "
                             f"discount {model.discount}, not discount={discount}; take "
                             "preset='paper' (or leaf='rollout', prior=None, backup='mean')")


def _check_bounded(model, discount: float, horizon) -> None:
    if discount < 1.0 or horizon is not None:
        return
    term = getattr(model, "terminal", None)
    if term is not None and np.any(np.asarray(term, dtype=bool)):
        return
    if term is None and hasattr(model, "is_terminal"):
        return  # a generative model that can end episodes
    raise ParameterError(
        f"POMCP: model {getattr(model, 'name', '')!r} has no terminal states, discount 1 and "
        "no horizon, so returns are unbounded; give discount < 1 or a model horizon")


# The named settings. "paper" is Silver & Veness's POMCP (random rollouts, sample-mean
# backups); "qmdp-dp" (the field defaults) is the best measured on UAV (docs/pomcp.md): QMDP
# leaf values and action priors at exact node beliefs, with DP-UCT Bellman backups over the
# known outcomes.
PRESETS = {"paper": POMCPConfig(leaf="rollout", prior=None, backup="mean"),
           "qmdp-dp": POMCPConfig()}
DEFAULT_PRESET = "qmdp-dp"   # the name of POMCPConfig(): what runs when no preset is named
FIELDS = tuple(f.name for f in dataclasses.fields(POMCPConfig))


def configure(preset: str | None = None, config: POMCPConfig | None = None,
              **options) -> POMCPConfig:
    """The config ``config``, else the preset named ``preset`` (default ``DEFAULT_PRESET``),
    with ``options`` replacing its fields: how ``POMCP`` and the arbiters read options."""
    if config is None:
        name = DEFAULT_PRESET if preset is None else preset
        if name not in PRESETS:
            raise ParameterError(f"POMCP: unknown preset {preset!r}; presets are "
                                 f"{sorted(PRESETS)}")
        config = PRESETS[name]
    elif preset is not None:
        raise ParameterError("POMCP: give a config or a preset, not both")
    unknown = sorted(set(options) - set(FIELDS))
    if unknown:
        raise ParameterError(f"POMCP: unknown option {unknown[0]!r}; options are "
                             f"{', '.join(FIELDS)}, rollout, seed, preset")
    return dataclasses.replace(config, **options) if options else config


def _make_rng(seed) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    return np.random.default_rng(seed)


class POMCP:
    """Monte-Carlo tree search over histories, from the current root belief.

    ``POMCP(model, config=None, *, rollout=None, seed=0, preset=None, **options)``: the search
    options are ``configure(preset, config, **options)``, resolved for the model
    (``self.config``); ``rollout`` is the rollout policy (``planners.rollout``); ``seed`` an
    int, None or a ``numpy.random.Generator`` (used as is). ``search()`` runs the budget and
    returns the best tried action; ``update(a, x')`` makes the real step: the (a, x') subtree
    becomes the root (with reuse) and the belief is updated; ``restart`` starts afresh.
    """

    def __init__(self, model, config: POMCPConfig | None = None, *, rollout=None, seed=0,
                 preset: str | None = None, **options) -> None:
        given = configure(preset, config, **options)
        if given.sims is None and given.seconds is None:
            raise ParameterError("POMCP: no budget; give sims=N or seconds=S")
        compiled = isinstance(model, TabularMOMDP) and (
            rollout is None or isinstance(rollout, TableRollout | np.ndarray))
        self.model = model
        self.config = given.for_model(model, compiled)
        self.n_actions = int(model.n_actions)
        self.last_sims = 0
        self._t = 0
        self._rng = _make_rng(seed)
        backend = TabularBackend if compiled else GenerativeBackend
        self._backend = backend(model, self.config, rollout, self._rng)

    # the planner's own state -----------------------------------------------------------
    @property
    def x(self):
        """The observable state at the root."""
        return self._backend.x

    @property
    def t(self) -> int:
        """Real steps taken since the last ``restart`` (or the one given to it)."""
        return self._t

    @property
    def rng(self) -> np.random.Generator:
        """The generator every draw of the search comes from."""
        return self._rng

    @property
    def belief(self) -> np.ndarray:
        """The hidden-state belief at the root (a histogram of the particles in particle
        mode; the particle array itself for generative models without ``b0``)."""
        return self._backend.belief()

    def restart(self, x=None, belief=None, t: int = 0, *,
                rng: np.random.Generator | None = None) -> None:
        """An empty tree at x (default the model's x0) with belief (default b0), ``t`` real
        steps in (it caps the depth by the horizon left and picks the rows of time-indexed
        values); ``rng``, when given, is the generator from now on. Buffers are kept, so an
        arbiter can call this every episode, or whenever the game is elsewhere than the tree."""
        if rng is not None:
            self._rng = rng
        self._t = int(t)
        self._backend.reset(x, belief, self._rng)

    # search ----------------------------------------------------------------------------
    def max_depth(self) -> int:
        horizon = getattr(self.model, "horizon", None)
        if horizon is None:
            return self.config.depth
        return min(self.config.depth, int(horizon) - self._t)

    def search(self, sims: int | None = None, seconds: float | None = None) -> int:
        """Run the budget (default: the config's) from the root; return the best tried
        action (highest mean return, ties at random)."""
        if sims is None and seconds is None:
            sims, seconds = self.config.sims, self.config.seconds
        _check_budget(sims, seconds)
        if self._backend.root_terminal():
            raise ParameterError(f"POMCP: the root state {self.x!r} is terminal; nothing to "
                                 "plan")
        depth = self.max_depth()
        if depth <= 0:
            raise ParameterError(f"POMCP: the model horizon {self.model.horizon} is used up "
                                 f"after {self._t} steps")
        if seconds is None:
            self.last_sims = self._backend.run(int(sims), depth, self._t, self._rng)
        else:
            self.last_sims = self._timed(sims, seconds, depth)
        return self.best_action()

    def _timed(self, sims: int | None, seconds: float, depth: int) -> int:
        """Simulations in chunks sized from the measured rate until the deadline (or sims)."""
        deadline = time.perf_counter() + seconds
        done, chunk = 0, 16
        while True:
            if sims is not None:
                chunk = min(chunk, int(sims) - done)
                if chunk <= 0:
                    break
            t1 = time.perf_counter()
            done += self._backend.run(chunk, depth, self._t, self._rng)
            now = time.perf_counter()
            if now >= deadline:
                break
            rate = chunk / max(now - t1, 1e-9)
            chunk = int(max(1, min(rate * (deadline - now) * 0.5, rate * 0.02)))
        return done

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
        return int(ties[int(self._rng.random() * len(ties)) % len(ties)])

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
        (an arbiter's ``coop_sa.formalism.belief.BeliefUpdater``); without it POMCP updates
        its own (exact Bayes, raising ``ImpossibleObservation`` on a probability-0
        observation, or the particle filter). A subtree whose belief differs from the given
        one is not reused."""
        if not 0 <= int(action) < self.n_actions:
            raise ParameterError(f"POMCP: action {action!r} out of range "
                                 f"0..{self.n_actions - 1}")
        self._backend.update(int(action), next_x, belief, self._rng)
        self._t += 1

    @property
    def tree_size(self) -> int:
        return self._backend.tree_size()
