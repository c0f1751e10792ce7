"""Generic model-based arbiters: MOMDP-POMCP, MDP value iteration, exact MOMDP and an oracle.

Why: any coop-sa game whose ``abstract_state()`` labels are the observable-state labels of a
model (a TOML spec of ``coop_sa.spec``, an ``SASystem`` or a ``TabularMOMDP``) can be played
by a planner on that model, from ``coop-sa play`` and from tournaments, with no game-specific
code. Give ``spec=PATH`` (or ``system=`` / ``model=`` from Python); without them a game
parameter ``spec`` (the model game's) is used.

Operators are matched by name: the game's operator agents (``known_0`` -> ``known``) are
mapped to the model's actions (operator names) in ``attach(env)``; without a match the game's
operator i is the model's action i.

Observations the model gives probability 0 (an estimated model has not seen everything):
``on_impossible="keep"`` (default) keeps the belief as it was, since the observation carries
no evidence the model can weigh, and re-roots the search at the new state; ``"prior"`` resets
the belief to the model's b0; ``"error"`` raises ``ImpossibleObservation``. An observed
transition with probability 0 under some hidden states but not all is ordinary Bayes (those
states get probability 0).
"""

from __future__ import annotations

import os
from functools import lru_cache
from typing import Any

import numpy as np

from coop_sa.agents import Arbiter
from coop_sa.belief import ImpossibleObservation, update_belief
from coop_sa.errors import ParameterError
from coop_sa.momdp import TabularMOMDP
from coop_sa.recording import operator_of
from coop_sa.sa_system import SASystem
from planners.exact import ExactSolution, solve_exact
from planners.pomcp import POMCP
from planners.value_iteration import VIResult, value_iteration

ON_IMPOSSIBLE = ("keep", "prior", "error")


# models, solved once per process and file version ---------------------------------------
@lru_cache(maxsize=16)
def _spec_system(path: str, mtime_ns: int) -> SASystem:
    from coop_sa.spec import load_spec

    return load_spec(path)


def load_system(spec: str | os.PathLike) -> SASystem:
    """The SASystem of a spec file (cached until the file changes)."""
    path = os.path.abspath(os.fspath(spec))
    try:
        mtime = os.stat(path).st_mtime_ns
    except FileNotFoundError:
        raise ParameterError(f"model spec {os.fspath(spec)!r}: no such file") from None
    return _spec_system(path, mtime)


_SOLVED: dict[int, tuple[SASystem, dict[str, Any]]] = {}


def _cached(kind: str, system: SASystem) -> Any:
    """Composed and solved models of one system object, built once (keyed by identity:
    systems are mutable dataclasses, not hashable)."""
    hit = _SOLVED.get(id(system))
    if hit is None or hit[0] is not system:
        hit = _SOLVED[id(system)] = (system, {})
    store = hit[1]
    if kind not in store:
        if kind == "momdp":
            store[kind] = system.to_momdp()
        elif kind == "merged":
            store[kind] = system.merged().to_momdp()
        elif kind == "merged-vi":
            store[kind] = value_iteration(_cached("merged", system))
        else:  # pragma: no cover
            raise ValueError(kind)
    return store[kind]


_EXACT: dict[int, tuple[TabularMOMDP, ExactSolution]] = {}
_ORACLE: dict[int, tuple[TabularMOMDP, VIResult]] = {}


def _exact(model: TabularMOMDP) -> ExactSolution:
    hit = _EXACT.get(id(model))
    if hit is None or hit[0] is not model:
        hit = _EXACT[id(model)] = (model, solve_exact(model))
    return hit[1]


def _oracle_vi(model: TabularMOMDP) -> tuple[TabularMOMDP, VIResult]:
    """VI on the fully observable MDP over (x, h) (the same for every initial h)."""
    hit = _ORACLE.get(id(model))
    if hit is None or hit[0] is not model:
        full = model.with_initial_hidden(0).fully_observable()
        hit = _ORACLE[id(model)] = (model, (full, value_iteration(full)))
    return hit[1]


def resolve_system(spec: str | os.PathLike | None, system: SASystem | None,
                   game_params: dict | None, who: str) -> SASystem | None:
    """The SASystem named by ``spec``/``system`` (or the game parameter ``spec``)."""
    if spec is not None and system is not None:
        raise ParameterError(f"{who}: give spec= or system=, not both")
    if system is not None:
        return system
    if spec is None:
        spec = (game_params or {}).get("spec")
    return load_system(spec) if spec is not None else None


def resolve_model(spec, system, model, game_params, who: str
                  ) -> tuple[SASystem | None, TabularMOMDP | None]:
    """(system, MOMDP) from whichever was given; (None, None) if nothing was."""
    if model is not None:
        if spec is not None or system is not None:
            raise ParameterError(f"{who}: give one of spec=, system=, model=")
        if not isinstance(model, TabularMOMDP):
            raise ParameterError(f"{who}: model= must be a TabularMOMDP, got "
                                 f"{type(model).__name__}")
        return None, model
    sysm = resolve_system(spec, system, game_params, who)
    return (sysm, _cached("momdp", sysm)) if sysm is not None else (None, None)


# the common part ------------------------------------------------------------------------
class ModelArbiter(Arbiter):
    """Maps game observations and operator indices to the model's, keeps the exact belief.

    The model comes from ``spec``/``system``/``model`` (or the game parameter ``spec``);
    if none is given, from the game itself at ``attach(env)`` when it exposes its
    ``SASystem`` as ``.system`` (the model game does)."""

    name = "model"

    def __init__(self, spec: str | None = None, system: SASystem | None = None,
                 model: TabularMOMDP | None = None, game_params: dict | None = None,
                 on_impossible: str = "keep"):
        if on_impossible not in ON_IMPOSSIBLE:
            raise ParameterError(f"{self.name}: on_impossible must be one of {ON_IMPOSSIBLE}, "
                                 f"got {on_impossible!r}")
        self.on_impossible = on_impossible
        self.system: SASystem | None = None
        self.model: TabularMOMDP | None = None
        self.impossible = 0          # observations with probability 0, this episode
        self.steps = 0
        sysm, m = resolve_model(spec, system, model, game_params, self.name)
        if m is not None:
            self._use(sysm, m)

    def _use(self, system: SASystem | None, model: TabularMOMDP) -> None:
        self.system, self.model = system, model
        self.to_model: list[int] = list(range(model.n_actions))
        self._b = model.b0.copy()
        self._x = model.x0
        self.setup()

    def setup(self) -> None:
        """Solve or prepare the planner once the model is known (subclasses)."""

    def attach(self, env) -> None:
        """Match the game's operator agents to the model's actions by operator name."""
        if self.model is None:
            game_system = getattr(getattr(env, "unwrapped", env), "system", None)
            if not isinstance(game_system, SASystem):
                raise ParameterError(f"{self.name}: no model; give spec=PATH (a TOML model "
                                     "spec), or play a game that exposes its SASystem")
            self._use(game_system, _cached("momdp", game_system))
        agents = list(getattr(env, "possible_agents", []))[1:]
        names = [operator_of(a) for a in agents]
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
        self._b = self.model.b0.copy()
        self._x = self.model.x0
        self.steps = 0
        self.impossible = 0

    @property
    def belief(self) -> dict[str, float] | None:
        if self.model.n_hidden <= 1:
            return None
        return {h: float(p) for h, p in zip(self.model.hidden_labels, self._b, strict=True)}

    def x_of(self, observation: Any) -> int:
        return self.model.obs_index(str(observation))

    def pick(self, q: np.ndarray, preferred: int, mask: np.ndarray | None) -> int:
        """The game index of the model action ``preferred``, or of the allowed one with the
        highest ``q`` if the mask forbids it."""
        if mask is None or mask[self.to_game[preferred]]:
            return self.to_game[preferred]
        allowed = [m for m in range(self.model.n_actions) if mask[self.to_game[m]]]
        if not allowed:
            raise ParameterError(f"{self.name}: the action mask allows no operator")
        return self.to_game[max(allowed, key=lambda m: q[m])]

    def bayes(self, a: int, x2: int) -> np.ndarray:
        """The belief after (x, a, x'), with the ``on_impossible`` rule."""
        try:
            post, _ = update_belief(self.model, self._b, self._x, a, x2)
        except ImpossibleObservation:
            self.impossible += 1
            if self.on_impossible == "error":
                raise
            post = self.model.b0.copy() if self.on_impossible == "prior" else self._b
        return post

    def observe(self, action: int, observation: Any) -> None:
        a, x2 = self.to_model[int(action)], self.x_of(observation)
        self._b = self.bayes(a, x2)
        self._x = x2
        self.steps += 1


# the arbiters ---------------------------------------------------------------------------
class POMCPArbiter(ModelArbiter):
    """MOMDP-POMCP: a POMCP search from the exact belief per decision, the tree reused after
    each real step. ``sims`` (default 2000) or ``seconds`` per decision; ``c`` (default: the
    reward range), ``depth``, ``particles``, ``reuse`` as in ``planners.pomcp.POMCP``."""

    name = "pomcp"

    def __init__(self, spec: str | None = None, *, system: SASystem | None = None,
                 model: TabularMOMDP | None = None, sims: int | None = 2000,
                 seconds: float | None = None, c: float | None = None,
                 c_scale: float | None = None, depth: int | None = None,
                 particles: int | None = None, reuse: bool = True,
                 on_impossible: str = "keep", game_params: dict | None = None):
        if seconds is not None and sims == 2000:
            sims = None
        self.search_params = {"sims": sims, "seconds": seconds, "c": c, "c_scale": c_scale,
                              "depth": depth, "particles": particles, "reuse": reuse}
        super().__init__(spec, system, model, game_params, on_impossible)

    def setup(self) -> None:
        self.planner = POMCP(self.model, seed=0, **self.search_params)

    def reset(self, rng, n_operators):
        super().reset(rng, n_operators)
        self.planner.rng = rng
        self.planner.reset()

    @property
    def belief(self):
        if self.model.n_hidden <= 1:
            return None
        b = self.planner.belief
        return {h: float(p) for h, p in zip(self.model.hidden_labels, b, strict=True)}

    def act(self, observation, mask=None) -> int:
        x = self.x_of(observation)
        if x != self.planner.x:  # the game is elsewhere than the tree: start a tree there
            self.planner.reset(x, self.planner.belief)
            self.planner.t = self.steps
        a = self.planner.search()
        q = np.nan_to_num(np.array(self.planner.root_stats()["q"]), nan=-np.inf)
        return self.pick(q, a, mask)

    def observe(self, action, observation):
        a, x2 = self.to_model[int(action)], self.x_of(observation)
        self._x = self.planner.x
        self._b = self.planner.belief
        try:
            self.planner.update(a, x2)
        except ImpossibleObservation:
            b = self.bayes(a, x2)   # counts it; raises if on_impossible == "error"
            self.planner.reset(x2, b)
        self.steps += 1
        self.planner.t = self.steps
        self._x = x2
        self._b = self.planner.belief


class ExactArbiter(ModelArbiter):
    """The optimal history-dependent policy of the MOMDP (``planners.exact``), for small
    models: the belief-tree solution is computed once per process and model."""

    name = "exact"

    def __init__(self, spec: str | None = None, *, system: SASystem | None = None,
                 model: TabularMOMDP | None = None, on_impossible: str = "keep",
                 game_params: dict | None = None):
        super().__init__(spec, system, model, game_params, on_impossible)

    def setup(self) -> None:
        self.solution = _exact(self.model)

    def act(self, observation, mask=None) -> int:
        x = self.x_of(observation)
        q = self.solution._solver.q_values(x, self._b, self.steps)
        return self.pick(q, int(np.argmax(q)), mask)


class MDPVIArbiter(ModelArbiter):
    """The paper's SA-MDP baseline: each hidden operator's profiles merged into one chain by
    the prior (``SASystem.merged()``), solved by value iteration; acts on the observable state
    alone. Keeps the exact belief only to record it (it does not use it)."""

    name = "mdp-vi"

    def __init__(self, spec: str | None = None, *, system: SASystem | None = None,
                 on_impossible: str = "keep", game_params: dict | None = None):
        super().__init__(spec, system, None, game_params, on_impossible)

    def setup(self) -> None:
        if self.system is None:
            raise ParameterError(f"{self.name}: needs an SASystem (spec= or system=) to "
                                 "merge the hidden profiles")
        self.mdp = _cached("merged", self.system)
        self.solution = _cached("merged-vi", self.system)
        if self.mdp.obs_labels != self.model.obs_labels:
            raise ParameterError(f"{self.name}: the merged MDP's states differ from the "
                                 "MOMDP's observable states")

    def act(self, observation, mask=None) -> int:
        x = self.x_of(observation)
        s = self.solution
        t = min(self.steps, s.Q.shape[0] - 1) if s.horizon is not None else None
        q = s.Q[t][:, x] if t is not None else s.Q[:, x]
        return self.pick(q, int(np.argmax(q)), mask)


class OracleArbiter(ModelArbiter):
    """An upper bound: knows the hidden profiles (read from the game's ``current_profiles()``,
    privileged, via ``attach``) and follows the value-iteration policy of the fully
    observable MDP over (observable state, hidden profiles). ``profiles={operator: profile}``
    gives the truth instead, for hosts that do not call ``attach`` (or games that cannot
    tell); the game's answer wins where it has one."""

    name = "oracle"

    def __init__(self, spec: str | None = None, *, system: SASystem | None = None,
                 model: TabularMOMDP | None = None, profiles: dict | None = None,
                 game_params: dict | None = None):
        self.profiles = dict(profiles or {})
        self._env = None
        super().__init__(spec, system, model, game_params, "keep")

    def setup(self) -> None:
        self.full, self.solution = _oracle_vi(self.model)

    def attach(self, env) -> None:
        super().attach(env)
        self._env = getattr(env, "unwrapped", env)

    def true_hidden(self) -> int:
        """Index of the true hidden state, from the game's current profiles."""
        m = self.model
        if m.n_hidden == 1:
            return 0
        getter = getattr(self._env, "current_profiles", None)
        profiles = {**self.profiles, **(dict(getter()) if getter is not None else {})}
        # hidden labels look like "op=prof" or "op1=p1,op2=p2"
        first = m.hidden_labels[0]
        ops = [part.split("=", 1)[0] for part in first.split(",")]
        missing = [op for op in ops if profiles.get(op) is None]
        if missing:
            raise ParameterError(f"{self.name}: the game does not tell the true profile of "
                                 f"hidden operator(s) {missing} (current_profiles() gave "
                                 f"{profiles}); attach(env) to a game that knows, or "
                                 "give profiles={operator: profile}")
        label = ",".join(f"{op}={profiles[op]}" for op in ops)
        if label not in m.hidden_labels:
            raise ParameterError(f"{self.name}: true profiles {label!r} are not among the "
                                 f"model's hidden states {list(m.hidden_labels)}")
        return m.hidden_labels.index(label)

    def act(self, observation, mask=None) -> int:
        x = self.x_of(observation)
        h = self.true_hidden()
        self._b = np.eye(self.model.n_hidden)[h]
        xf = x * self.model.n_hidden + h
        s = self.solution
        t = min(self.steps, s.Q.shape[0] - 1) if s.horizon is not None else None
        q = s.Q[t][:, xf] if t is not None else s.Q[:, xf]
        return self.pick(q, int(np.argmax(q)), mask)

    def observe(self, action, observation):
        self._x = self.x_of(observation)
        self.steps += 1

    @property
    def belief(self):
        return None
