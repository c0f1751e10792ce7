"""The generic model-based arbiters (``pomcp``, ``qmdp``, ``mdp-vi``, ``exact``, ``oracle``):
thin factories of a ``BeliefArbiter`` (model, updater, policy) for any game whose
``abstract_state()`` labels are the observable-state labels of a model.

The model is ``spec=PATH`` (a TOML spec of ``coop_sa.formalism.spec``), ``system=`` (an
``SASystem``) or ``model=`` (a ``TabularMOMDP``); without them the game parameter ``spec``
(the model game's), and failing that the SASystem the game offers (given at ``setup``).
``on_mismatch`` picks the updater's rule for observations of probability 0
(``coop_sa.formalism.belief.MISMATCH_RULES``).
"""

from __future__ import annotations

from typing import Any

from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.formalism.sa_system import SASystem
from planners.belief_arbiter import BeliefArbiter, OracleArbiter, bayes
from planners.model_sources import resolve_model
from planners.policies import (
    ExactPolicy,
    MergedMDPPolicy,
    Policy,
    POMCPPolicy,
    QMDPPolicy,
)


def _arbiter(name: str, policy: Policy, spec, system, model, game_params,
             updater=None) -> BeliefArbiter:
    sysm, m = resolve_model(spec, system, model, game_params, name)
    return BeliefArbiter(m, policy, updater, system=sysm, name=name)


def pomcp_arbiter(spec: str | None = None, *, system: SASystem | None = None,
                  model: TabularMOMDP | None = None, sims: int | None = 2000,
                  seconds: float | None = None, on_mismatch: str = "predict",
                  game_params: dict | None = None, **options: Any) -> BeliefArbiter:
    """MOMDP-POMCP: ``sims`` (2000) or ``seconds`` per decision; every other keyword (``c``,
    ``c_scale``, ``depth``, ``particles``, ``reuse``, ...) goes to ``planners.pomcp.POMCP``."""
    if seconds is not None and sims == 2000:
        sims = None
    policy = POMCPPolicy(sims=sims, seconds=seconds, **options)
    return _arbiter("pomcp", policy, spec, system, model, game_params, bayes(on_mismatch))


def qmdp_arbiter(spec: str | None = None, *, system: SASystem | None = None,
                 model: TabularMOMDP | None = None, on_mismatch: str = "predict",
                 game_params: dict | None = None) -> BeliefArbiter:
    """QMDP on the exact belief."""
    return _arbiter("qmdp", QMDPPolicy(), spec, system, model, game_params,
                    bayes(on_mismatch))


def exact_arbiter(spec: str | None = None, *, system: SASystem | None = None,
                  model: TabularMOMDP | None = None, horizon: int | None = None,
                  max_nodes: int = 2_000_000, on_mismatch: str = "predict",
                  game_params: dict | None = None) -> BeliefArbiter:
    """The optimal history-dependent MOMDP policy (belief tree), for small models."""
    return _arbiter("exact", ExactPolicy(horizon, max_nodes), spec, system, model,
                    game_params, bayes(on_mismatch))


def mdp_vi_arbiter(spec: str | None = None, *, system: SASystem | None = None,
                   on_mismatch: str = "predict",
                   game_params: dict | None = None) -> BeliefArbiter:
    """The SA-MDP baseline (merged profiles, value iteration); keeps the exact belief only
    to record it."""
    return _arbiter("mdp-vi", MergedMDPPolicy(), spec, system, None, game_params,
                    bayes(on_mismatch))


def oracle_arbiter(spec: str | None = None, *, system: SASystem | None = None,
                   model: TabularMOMDP | None = None, profiles: dict | None = None,
                   game_params: dict | None = None) -> OracleArbiter:
    """An upper bound: the true profiles (``current_profiles()`` of the game handed over by
    ``attach_privileged``, or ``profiles={operator: profile}``) and the fully observable
    MDP's optimal action."""
    sysm, m = resolve_model(spec, system, model, game_params, "oracle")
    return OracleArbiter(m, QMDPPolicy(), profiles=profiles, system=sysm)
