"""The simple k-task SA system of the paper (section 4.6), as a model generator.

Environment states: ``t1`` (the first task), then ``s_i`` / ``f_i`` for success / failure of
task i. The outcome state of task i is also where task i+1 is decided, so the arbiter
chooses at t1, s1/f1, ..., s_{k-1}/f_{k-1}; s_k and f_k are terminal. Entering f_i pays
``fail_reward`` (i < k) or ``final_fail_reward`` (i = k). The robot has one profile; the
human is hidden, novice or expert, with no profile transitions.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.limits import MAX_ENV_STATES, check_integer
from coop_sa.play.models import parse_params


@dataclass(frozen=True)
class SimpleTaskParams:
    k: int = 2
    robot: float = 0.7            # success probability on tasks 1..k-1
    robot_last: float = 0.65      # on task k
    novice: float = 0.6
    novice_last: float = 0.55
    expert: float = 0.8
    expert_last: float = 0.75
    prior_expert: float = 0.5
    fail_reward: float = -5.0
    final_fail_reward: float = -20.0

    def __post_init__(self) -> None:
        check_integer(self.k, "k", 1, (MAX_ENV_STATES - 1) // 2)
        for name, value in asdict(self).items():
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ParameterError(f"{name} must be a number, got {value!r}")
            if name in ("k", "fail_reward", "final_fail_reward"):
                continue
            if not 0 <= value <= 1:
                raise ParameterError(f"{name} must be a probability in [0, 1], got {value}")


def env_states(k: int) -> tuple[str, ...]:
    return ("t1",) + tuple(f"{o}{i}" for i in range(1, k + 1) for o in ("s", "f"))


def _performance(k: int, p: float, p_last: float) -> np.ndarray:
    names = env_states(k)
    idx = {n: i for i, n in enumerate(names)}
    t = np.zeros((len(names), len(names)))
    for i in range(1, k + 1):
        q = p_last if i == k else p
        sources = ["t1"] if i == 1 else [f"s{i - 1}", f"f{i - 1}"]
        for src in sources:
            t[idx[src], idx[f"s{i}"]] = q
            t[idx[src], idx[f"f{i}"]] = 1 - q
    return t


def build(params: SimpleTaskParams | None = None, **overrides) -> SASystem:
    """The simple k-task SA system; keyword overrides replace fields of the params."""
    p = params or SimpleTaskParams()
    if overrides:
        p = SimpleTaskParams(**{**asdict(p), **overrides})
    names = env_states(p.k)
    terminal = np.array([n in (f"s{p.k}", f"f{p.k}") for n in names])
    enter = np.array([p.final_fail_reward if n == f"f{p.k}" else
                      p.fail_reward if n.startswith("f") else 0.0 for n in names])
    human = OperatorModel(
        name="human", profiles=("novice", "expert"), hidden=True,
        performance=np.stack([_performance(p.k, p.novice, p.novice_last),
                              _performance(p.k, p.expert, p.expert_last)]),
        initial=np.array([1 - p.prior_expert, p.prior_expert]))
    robot = OperatorModel(
        name="robot", profiles=("default",), hidden=False,
        performance=_performance(p.k, p.robot, p.robot_last)[None], initial=np.ones(1))
    return SASystem(env_states=names, initial_env=0, operators=[human, robot],
                    terminal=terminal, enter_reward=enter, name=f"simple-k{p.k}",
                    meta={"params": asdict(p)})


def from_cli(k: int | None = None, params: list[str] | None = None) -> SASystem:
    """The model ``simple`` of ``coop-sa solve/spec/policy/analyze``: ``--k`` and
    ``--param NAME=VALUE`` overrides of ``SimpleTaskParams``."""
    overrides = parse_params(params)
    if k is not None:
        overrides["k"] = k
    known = set(SimpleTaskParams.__dataclass_fields__)
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise ParameterError(f"unknown parameter(s) {unknown} of model 'simple'; "
                             f"parameters: {sorted(known)}")
    return build(**overrides)
