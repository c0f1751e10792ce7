"""One model-based arbiter, three parts: a model, a belief updater and a policy.

Why: every model-based arbiter does the same bookkeeping (map the game's observations and
operator agents to the model's states and actions, keep a belief over the hidden profiles,
respect the action mask) and differs only in how it picks an action from (x, belief, t). So
``BeliefArbiter(model, policy, updater)`` does the bookkeeping once:

* the **model** is a ``TabularMOMDP`` from a game's model factory (a spec file, an
  ``SASystem``, the UAV parameters), or, when none is given, the ``SASystem`` the game
  offers (``GameFacts.system``, given to ``setup``);
* the **updater** is ``coop_sa.formalism.belief.BeliefUpdater`` (exact Bayes, the one update of the
  code base, with its rule for observations the model calls impossible), or, for the
  oracle (``OracleArbiter``, the one arbiter here that reads the world), ``TrueProfiles``,
  which reads the game's true profiles;
* the **policy** (``planners.policies``) maps (x, belief, t) to a model action.

Built-in arbiter names are thin factories over these parts (``planners.model_arbiters`` for
any spec-described game, ``games.uav.arbiters`` for the UAV game).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.belief import MISMATCH_RULES, BeliefUpdater
from coop_sa.formalism.momdp import TabularMOMDP
from coop_sa.formalism.sa_system import SASystem
from coop_sa.play.agents import Arbiter, GameFacts, operator_of
from planners.model_sources import composed
from planners.policies import Policy


class TrueProfiles:
    """The oracle's "updater": the belief is the truth, read from the game's
    ``current_profiles()`` after ``attach_privileged(env)`` (or from ``profiles={operator:
    profile}`` for hosts that do not hand the game over; the game's answer wins where it
    has one)."""

    mismatches = 0

    def __init__(self, model: TabularMOMDP, profiles: dict | None = None):
        self.model = model
        self.profiles = dict(profiles or {})
        self.env = None

    def attach_privileged(self, env) -> None:
        self.env = getattr(env, "unwrapped", env)

    def reset(self, belief: np.ndarray | None = None) -> None:
        """Nothing to forget; the truth is read when the policy acts."""

    def update(self, x: int, a: int, x_next: int) -> np.ndarray:
        return self.belief

    @property
    def belief(self) -> np.ndarray:
        return np.eye(self.model.n_hidden)[self.true_hidden()]

    def true_hidden(self) -> int:
        """Index of the true hidden state (hidden labels look like ``op=prof`` or
        ``op1=p1,op2=p2``)."""
        m = self.model
        if m.n_hidden == 1:
            return 0
        getter = getattr(self.env, "current_profiles", None)
        profiles = {**self.profiles, **(dict(getter()) if getter is not None else {})}
        ops = [part.split("=", 1)[0] for part in m.hidden_labels[0].split(",")]
        missing = [op for op in ops if profiles.get(op) is None]
        if missing:
            raise ParameterError(f"oracle: the game does not tell the true profile of hidden "
                                 f"operator(s) {missing} (current_profiles() gave "
                                 f"{profiles}); attach_privileged(env) to a game that knows, "
                                 "or give profiles={operator: profile}")
        label = ",".join(f"{op}={profiles[op]}" for op in ops)
        if label not in m.hidden_labels:
            raise ParameterError(f"oracle: true profiles {label!r} are not among the model's "
                                 f"hidden states {list(m.hidden_labels)}")
        return m.hidden_labels.index(label)


Updater = BeliefUpdater | TrueProfiles
UpdaterFactory = Callable[[TabularMOMDP], Updater]


def bayes(on_mismatch: str = "predict") -> UpdaterFactory:
    """The exact Bayes updater with the given mismatch rule (``coop_sa.formalism.belief``)."""
    if on_mismatch not in MISMATCH_RULES:
        raise ParameterError(f"on_mismatch must be one of {sorted(MISMATCH_RULES)}, got "
                             f"{on_mismatch!r}")
    return partial(BeliefUpdater, on_mismatch=on_mismatch)


class BeliefArbiter(Arbiter):
    """A model, a belief updater and a policy, behind the ``coop_sa.play.agents.Arbiter`` interface.

    ``model`` may be None: it is then taken from the game at ``setup`` (the SASystem it
    offers). ``updater`` makes the updater once the model is known (default: exact Bayes,
    mismatch rule ``predict``). Operators are matched by name: the game's agents (``known_0``
    -> ``known``) are mapped to the model's actions at ``setup``; without a match the game's
    operator i is the model's action i. ``model_mismatches`` counts this episode's
    observations of probability 0 (recorded in the episode's info).
    """

    def __init__(self, model: TabularMOMDP | None, policy: Policy,
                 updater: UpdaterFactory | None = None, *, system: SASystem | None = None,
                 name: str = "belief-arbiter"):
        self.name = name
        self.policy = policy
        self.make_updater = updater or bayes()
        self.system = system
        self.model: TabularMOMDP | None = None
        self.updater: Updater | None = None
        self.t = 0
        if model is not None:
            self._use(system, model)

    def _use(self, system: SASystem | None, model: TabularMOMDP) -> None:
        self.system, self.model = system, model
        self.to_model: list[int] = list(range(model.n_actions))
        self.updater = self.make_updater(model)
        self.policy.prepare(model, system)
        self.x = model.x0

    # the game ------------------------------------------------------------------------------
    def setup(self, game: GameFacts) -> None:
        """Take the model from the game if none was given; match operators by name."""
        if self.model is None:
            if not isinstance(game.system, SASystem):
                raise ParameterError(f"{self.name}: no model; give spec=PATH (a TOML model "
                                     "spec), or play a game that exposes its SASystem")
            self._use(game.system, composed(game.system))
        names = [operator_of(a) for a in game.operators]
        labels = list(self.model.action_labels)
        if sorted(names) == sorted(labels):
            self.to_model = [labels.index(n) for n in names]
        elif len(names) == len(labels):
            self.to_model = list(range(len(labels)))
        else:
            raise ParameterError(f"{self.name}: the game has operators {names}, the model "
                                 f"{labels}")

    def reset(self, rng: np.random.Generator, n_operators: int) -> None:
        super().reset(rng, n_operators)
        if self.model is None:
            raise ParameterError(f"{self.name}: no model; give spec=PATH (a TOML model spec)")
        if n_operators != self.model.n_actions:
            raise ParameterError(f"{self.name}: the game has {n_operators} operators, the "
                                 f"model {self.model.n_actions} ({list(self.model.action_labels)})")
        if len(self.to_model) != n_operators:
            self.to_model = list(range(n_operators))
        self.to_game = {m: g for g, m in enumerate(self.to_model)}
        self.x = self.model.x0
        self.t = 0
        self.policy.reset(self.x, self.updater.reset(), rng)

    # decisions -----------------------------------------------------------------------------
    def x_of(self, state: Any) -> int:
        return self.model.obs_index(str(state))

    def act(self, state: Any, mask: np.ndarray | None = None) -> int:
        self.x = self.x_of(state)
        preferred, scores = self.policy.act(self.x, self.updater.belief, self.t)
        return self.pick(scores, int(preferred), mask)

    def pick(self, scores: np.ndarray, preferred: int, mask: np.ndarray | None) -> int:
        """The game index of model action ``preferred``, or of the allowed one with the
        highest score if the mask forbids it."""
        if mask is None or mask[self.to_game[preferred]]:
            return self.to_game[preferred]
        allowed = [m for m in range(self.model.n_actions) if mask[self.to_game[m]]]
        if not allowed:
            raise ParameterError(f"{self.name}: the action mask allows no operator")
        q = np.nan_to_num(np.asarray(scores, dtype=float), nan=-np.inf)
        return self.to_game[max(allowed, key=lambda m: q[m])]

    def observe(self, action: int, state: Any) -> None:
        a, x2 = self.to_model[int(action)], self.x_of(state)
        before = self.updater.mismatches
        belief = self.updater.update(self.x, a, x2)
        self.policy.observe(a, x2, belief, self.updater.mismatches > before)
        self.x = x2
        self.t += 1

    # what is recorded ----------------------------------------------------------------------
    @property
    def model_mismatches(self) -> int:
        """Observations of probability 0 under the model, this episode."""
        return int(self.updater.mismatches) if self.updater is not None else 0

    @property
    def belief(self) -> dict[str, float] | None:
        if self.model is None or self.model.n_hidden <= 1 or isinstance(self.updater,
                                                                        TrueProfiles):
            return None
        return {h: float(p) for h, p in zip(self.model.hidden_labels, self.updater.belief,
                                            strict=True)}


class OracleArbiter(BeliefArbiter):
    """A ``BeliefArbiter`` whose belief is the truth (``TrueProfiles``): an upper bound, and
    the one arbiter here that reads the world. ``attach_privileged(env)`` (which
    ``run_episode`` and tournament workers call after each reset) hands it the game whose
    ``current_profiles()`` it reads; ``profiles={operator: profile}`` stands in for a host
    that does not."""

    def __init__(self, model: TabularMOMDP | None, policy: Policy, *,
                 profiles: dict | None = None, system: SASystem | None = None,
                 name: str = "oracle"):
        super().__init__(model, policy, partial(TrueProfiles, profiles=profiles),
                         system=system, name=name)

    def attach_privileged(self, env) -> None:
        """The game whose true profiles the belief is."""
        if self.updater is None:
            raise ParameterError(f"{self.name}: no model; give spec=PATH (a TOML model spec)")
        self.updater.attach_privileged(env)
