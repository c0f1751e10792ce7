"""Policies of a ``BeliefArbiter``: each maps (x, belief, t) to a model action.

A policy is prepared once per model (``prepare``: solve, build a planner), reset per episode,
asked for an action with ``act(x, belief, t) -> (action, scores)`` (the scores rank the other
actions when the game's mask forbids the preferred one) and told each real step with
``observe(a, x', belief, mismatch)``, after the arbiter's updater has computed the new belief.
Solutions are computed once per model object and process (``solved``).

* ``ExactPolicy``: the optimal history-dependent policy of the belief tree (``planners.exact``);
* ``MergedMDPPolicy``: value iteration on the SA-MDP with merged hidden profiles (the paper's
  single-model baseline), acting on x alone;
* ``QMDPPolicy``: argmax_a Σ_h b(h) Q_FO(x, h, a), Q_FO from value iteration on the fully
  observable MDP over (x, h); with the true profiles as belief it is the oracle;
* ``POMCPPolicy``: a POMCP search (``planners.pomcp``) from (x, belief), tree reused.

UAV-specific policies (Feng's counter MDP, the belief DP) live in ``games.uav.arbiters``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.formalism.sa_system import SASystem
from planners.exact import ExactSolution, solve_exact
from planners.model_sources import composed, solved
from planners.pomcp import POMCP, ParticleDeprivation, POMCPConfig, configure
from planners.value_iteration import fully_observable_values, value_iteration, vi_scores


class Policy:
    """The interface; the hooks a policy does not need do nothing."""

    name = "policy"

    def prepare(self, model: TabularMOMDP, system: SASystem | None) -> None:
        """Called once the model is known."""
        self.model = model

    def reset(self, x: int, belief: np.ndarray | None, rng: np.random.Generator) -> None:
        """Start of an episode at x with the updater's initial belief (None for the oracle,
        whose belief is read when it acts)."""

    def act(self, x: int, belief: np.ndarray, t: int) -> tuple[int, np.ndarray]:
        """The model action to take after t steps, and a score per action."""
        raise NotImplementedError

    def observe(self, a: int, x2: int, belief: np.ndarray, mismatch: bool) -> None:
        """The real step: action a led to x2; ``belief`` is the updater's new belief and
        ``mismatch`` says the model gave x2 probability 0."""


class ExactPolicy(Policy):
    """The optimal policy of the belief tree (``planners.exact``), solved once per model;
    ``horizon`` (default: the model's, or none for acyclic models) bounds the steps. An
    episode that outlasts the horizon (an operator the model did not foresee, or a long run
    of failures) is not stopped: from then on the policy plans from the current (x, belief)
    with the whole horizon ahead again (a receding horizon)."""

    name = "exact"

    def __init__(self, horizon: int | None = None, max_nodes: int = 2_000_000):
        self.horizon = horizon
        self.max_nodes = int(max_nodes)

    def prepare(self, model, system):
        super().prepare(model, system)
        self.solution: ExactSolution = solved(
            model, ("exact", self.horizon, self.max_nodes),
            lambda: solve_exact(model, horizon=self.horizon, max_nodes=self.max_nodes))

    def act(self, x, belief, t):
        hz = self.solution.horizon
        q = self.solution.q_values(x, belief, t if hz is None or t < hz else 0)
        return int(np.argmax(q)), q


class MergedMDPPolicy(Policy):
    """The SA-MDP baseline: each hidden operator's profiles merged into one chain by the prior
    (``SASystem.merged()``), solved by value iteration; acts on the observable state alone."""

    name = "mdp-vi"

    def prepare(self, model, system):
        super().prepare(model, system)
        if system is None:
            raise ParameterError("mdp-vi: needs an SASystem (spec= or system=) to merge the "
                                 "hidden profiles")
        mdp = composed(system, merged=True)
        if mdp.obs_labels != model.obs_labels:
            raise ParameterError("mdp-vi: the merged MDP's states differ from the MOMDP's "
                                 "observable states")
        self.solution = solved(mdp, "vi", lambda: value_iteration(mdp))

    def act(self, x, belief, t):
        q = vi_scores(self.solution, x, t)
        return int(np.argmax(q)), q


class QMDPPolicy(Policy):
    """QMDP: argmax_a Σ_h b(h) Q_FO(x, h, a). Acting as if the hidden state became known after
    one step, it ignores the value of information, but it weighs each profile's consequences
    by the exact belief. With a one-hot belief (the oracle's) it is the fully observable
    optimum."""

    name = "qmdp"

    def prepare(self, model, system):
        super().prepare(model, system)
        self.values = fully_observable_values(model)

    def act(self, x, belief, t):
        q = self.values.qmdp_q(x, belief, t)
        return int(np.argmax(q)), q


class POMCPPolicy(Policy):
    """MOMDP-POMCP: a search from (x, belief) at every decision; after each real step the
    (action, x') subtree becomes the root with the updater's belief (POMCP does no Bayes
    update of its own at the root); where there is no such subtree (a model mismatch) the
    search starts afresh at x'. The options make the planner's config as ``POMCP`` makes it
    (``planners.pomcp.configure``): ``config``, else the preset named ``preset`` (default
    ``planners.pomcp.DEFAULT_PRESET``, the best setting measured, docs/pomcp.md), with the
    other options (sims, seconds, c, c_scale, depth, particles, reuse, leaf, prior, ...)
    replacing its fields; ``preset="paper"`` is Silver & Veness's POMCP. ``rollout`` goes to
    ``POMCP`` as it is."""

    name = "pomcp"

    def __init__(self, config: POMCPConfig | None = None, *, rollout: Any = None,
                 preset: str | None = None, **options: Any):
        self.config = configure(preset, config, **options)
        self.rollout = rollout

    def prepare(self, model, system):
        super().prepare(model, system)
        self.planner = POMCP(model, self.config, rollout=self.rollout, seed=0)

    def reset(self, x, belief, rng):
        self.planner.restart(x, belief, rng=rng)
        self.t = 0

    def act(self, x, belief, t):
        p = self.planner
        if x != p.x:            # the game is elsewhere than the tree: start a tree there
            p.restart(x, belief, t)
        a = p.search()
        return a, np.array(p.root_stats()["q"])

    def observe(self, a, x2, belief, mismatch):
        self.t += 1
        if self.model.terminal[x2]:
            return
        try:
            self.planner.update(a, x2, belief=belief)
        except ParticleDeprivation:    # particle mode: no particle explains x'
            self.planner.restart(x2, belief, self.t)
