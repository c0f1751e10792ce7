"""SA systems as TOML model specs: load with full validation, dump in the same format.

The format is documented in docs/spec-format.md. Every error names where it is: the operator,
the profile, the state and the row. A free-form ``[meta]`` table is kept, not checked.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import SpecError
from coop_sa.formalism.markov import ROW_TOLERANCE
from coop_sa.formalism.operator_model import OperatorModel
from coop_sa.formalism.sa_system import SASystem
from coop_sa.limits import (
    MAX_ENV_STATES,
    MAX_HORIZON,
    MAX_SPEC_BYTES,
    MAX_TABLE_ENTRIES,
    check_integer,
    read_user_text,
)

_TOP_KEYS = {"system", "rewards", "operators", "meta"}
_SYSTEM_KEYS = {"name", "states", "initial", "terminal", "discount", "horizon"}
_REWARD_KEYS = {"enter", "action", "transition"}
_OPERATOR_KEYS = {"hidden", "profiles", "initial", "performance", "active", "dormant"}


def check_keys(table: dict, allowed: set[str], where: str) -> None:
    """A SpecError naming ``where`` if ``table`` has keys outside ``allowed`` (typos)."""
    extra = sorted(set(table) - allowed)
    if extra:
        raise SpecError(f"{where}: unknown key(s) {extra}; allowed: {sorted(allowed)}")


def expect_table(value: Any, where: str) -> dict:
    """``value`` if it is a TOML table, else a SpecError naming ``where``."""
    if not isinstance(value, dict):
        raise SpecError(f"{where}: expected a table, got {type(value).__name__} {value!r}")
    return value



def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SpecError(f"{where}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise SpecError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def _row(row: Any, names: list[str], where: str, check_sum: bool = True) -> np.ndarray:
    """A {name: probability} table as a vector over ``names``, every entry checked."""
    row = expect_table(row, where)
    vec = np.zeros(len(names))
    index = {n: i for i, n in enumerate(names)}
    for name, p in row.items():
        if name not in index:
            raise SpecError(f"{where}: unknown state {name!r}; known: {names}")
        p = _number(p, f"{where} -> {name!r}")
        if p < 0:
            raise SpecError(f"{where} -> {name!r}: negative probability {p}")
        vec[index[name]] = p
    if check_sum and abs(vec.sum() - 1) > ROW_TOLERANCE:
        raise SpecError(f"{where}: probabilities sum to {float(vec.sum())!r}, not 1")
    return vec


def _profile_rows(table: Any, profiles: list[str], where: str) -> np.ndarray:
    """A {profile: {profile': p}} table as an (L, L) matrix; missing rows stay put."""
    table = expect_table(table, where)
    mat = np.eye(len(profiles))
    for prof, row in table.items():
        if prof not in profiles:
            raise SpecError(f"{where}: unknown profile {prof!r}; profiles are {profiles}")
        mat[profiles.index(prof)] = _row(row, profiles, f"{where}, row {prof!r}")
    return mat


def _profile_names(tab: dict, where: str) -> tuple[bool, list[str]]:
    """The operator's ``hidden`` flag and its profile names, both checked."""
    hidden = tab.get("hidden", False)
    if not isinstance(hidden, bool):
        raise SpecError(f"{where}: 'hidden' must be true or false")
    profiles = tab.get("profiles")
    if (not isinstance(profiles, list) or not profiles
            or not all(isinstance(p, str) for p in profiles)):
        raise SpecError(f"{where}: 'profiles' must be a non-empty list of names")
    if len(set(profiles)) != len(profiles):
        raise SpecError(f"{where}: profile names are not unique: {profiles}")
    return hidden, profiles


def _initial_profile(tab: dict, profiles: list[str], hidden: bool, where: str) -> np.ndarray:
    """``initial``: a profile name, or a distribution over profiles (a hidden one's prior)."""
    init = tab.get("initial", profiles[0] if len(profiles) == 1 else None)
    if init is None:
        raise SpecError(f"{where}: 'initial' is missing (a profile name or a distribution)")
    if isinstance(init, str) and hidden and len(profiles) > 1:
        raise SpecError(f"{where}: a hidden operator's 'initial' must be a distribution over "
                        f"its profiles (the arbiter's prior), e.g. "
                        f"{{ {profiles[0]} = 0.5, {profiles[1]} = 0.5 }}; got {init!r}")
    if isinstance(init, str):
        if init not in profiles:
            raise SpecError(f"{where}: initial profile {init!r} is not one of {profiles}")
        return np.eye(len(profiles))[profiles.index(init)]
    initial = _row(init, profiles, f"{where}, initial belief", check_sum=False)
    if abs(initial.sum() - 1) > ROW_TOLERANCE:
        raise SpecError(f"{where}: initial belief sums to {float(initial.sum())!r}, not 1")
    return initial


def _performance(tab: dict, profiles: list[str], states: list[str], terminal: np.ndarray,
                 where: str) -> np.ndarray:
    """The (L, S, S) performance MCs: one row per non-terminal state for every profile."""
    perf_tab = expect_table(tab.get("performance", {}), f"{where}, performance")
    for prof in perf_tab:
        if prof not in profiles:
            raise SpecError(f"{where}: performance given for unknown profile {prof!r}; "
                            f"profiles are {profiles}")
    if len(profiles) * len(states) ** 2 > MAX_TABLE_ENTRIES:
        raise SpecError(f"{where}: {len(profiles)} profiles x {len(states)}^2 states exceeds "
                        f"the limit of {MAX_TABLE_ENTRIES} table entries")
    perf = np.zeros((len(profiles), len(states), len(states)))
    for j, prof in enumerate(profiles):
        if prof not in perf_tab:
            raise SpecError(f"{where}: missing performance MC for profile {prof!r}")
        rows = expect_table(perf_tab[prof], f"{where}, profile {prof!r}")
        for sname, row in rows.items():
            if sname not in states:
                raise SpecError(f"{where}, profile {prof!r}: row for unknown state {sname!r}; "
                                f"states are {states}")
            perf[j, states.index(sname)] = _row(row, states,
                                                f"{where}, profile {prof!r}, row {sname!r}")
        for s, sname in enumerate(states):
            if not terminal[s] and sname not in rows:
                raise SpecError(f"{where}, profile {prof!r}: missing row for non-terminal "
                                f"state {sname!r}")
    return perf


def _active_dynamics(tab: dict, profiles: list[str], states: list[str],
                     where: str) -> np.ndarray:
    """The (S, L, L) active-profile dynamics: per-profile rows, optionally overridden per state."""
    active = np.broadcast_to(np.eye(len(profiles)),
                             (len(states), len(profiles), len(profiles))).copy()
    act_tab = dict(expect_table(tab.get("active", {}), f"{where}, active"))
    by_state = expect_table(act_tab.pop("by_state", {}), f"{where}, active.by_state")
    if act_tab:
        active[:] = _profile_rows(act_tab, profiles, f"{where}, active")
    for sname, rows in by_state.items():
        if sname not in states:
            raise SpecError(f"{where}, active.by_state: unknown state {sname!r}")
        s = states.index(sname)
        base = active[s].copy()
        override = _profile_rows(rows, profiles, f"{where}, active in state {sname!r}")
        for prof in expect_table(rows, where):
            base[profiles.index(prof)] = override[profiles.index(prof)]
        active[s] = base
    return active


def _operator(name: str, tab: dict, states: list[str], terminal: np.ndarray) -> OperatorModel:
    """One ``[operators.NAME]`` table as an OperatorModel, checked in the order written."""
    where = f"operator {name!r}"
    check_keys(tab, _OPERATOR_KEYS, where)
    hidden, profiles = _profile_names(tab, where)
    initial = _initial_profile(tab, profiles, hidden, where)
    perf = _performance(tab, profiles, states, terminal, where)
    active = _active_dynamics(tab, profiles, states, where)
    dormant = _profile_rows(tab.get("dormant", {}), profiles, f"{where}, dormant")
    return OperatorModel(name=name, profiles=tuple(profiles), performance=perf, initial=initial,
                         hidden=hidden, active_profile=active, dormant=dormant)


def _system_states(system: dict, source: str) -> list[str]:
    """``[system] states``: a non-empty list of unique names within the size limit."""
    states = system.get("states")
    if (not isinstance(states, list) or not states
            or not all(isinstance(s, str) for s in states)):
        raise SpecError(f"{source}: [system] states must be a non-empty list of names")
    if len(set(states)) != len(states):
        raise SpecError(f"{source}: [system] state names are not unique")
    if len(states) > MAX_ENV_STATES:
        raise SpecError(f"{source}: [system] {len(states)} states; the limit is "
                        f"{MAX_ENV_STATES}")
    return states


def _system_table(data: dict, source: str) -> tuple[dict, list[str], str, np.ndarray, float,
                                                    int | None]:
    """The ``[system]`` table checked: (table, states, initial, terminal, discount, horizon)."""
    system = expect_table(data.get("system"), f"{source}: [system]") if "system" in data else None
    if system is None:
        raise SpecError(f"{source}: missing [system] table")
    check_keys(system, _SYSTEM_KEYS, f"{source}: [system]")
    states = _system_states(system, source)
    initial = system.get("initial", states[0])
    if initial not in states:
        raise SpecError(f"{source}: [system] initial state {initial!r} is not a state")
    terminal = np.zeros(len(states), dtype=bool)
    for t in system.get("terminal", []):
        if t not in states:
            raise SpecError(f"{source}: [system] terminal state {t!r} is not a state")
        terminal[states.index(t)] = True
    discount = _number(system.get("discount", 1.0), f"{source}: [system] discount")
    if not 0 <= discount <= 1:
        raise SpecError(f"{source}: [system] discount {discount} is not in [0, 1]")
    horizon = system.get("horizon")
    if horizon is not None:
        check_integer(horizon, f"{source}: [system] horizon", 1, MAX_HORIZON, SpecError)
    return system, states, initial, terminal, discount, horizon


def _enter_rewards(rewards: dict, states: list[str], source: str) -> np.ndarray:
    """``[rewards.enter]``: the reward for entering each state."""
    enter = np.zeros(len(states))
    for sname, r in expect_table(rewards.get("enter", {}), "[rewards.enter]").items():
        if sname not in states:
            raise SpecError(f"{source}: [rewards.enter] unknown state {sname!r}")
        enter[states.index(sname)] = _number(r, f"[rewards.enter] {sname!r}")
    return enter


def _action_rewards(rewards: dict, states: list[str], names: list[str],
                    source: str) -> np.ndarray:
    """``[rewards.action.OP]``: per state (or ``"*"`` for all) the cost of picking operator OP."""
    action = np.zeros((len(states), len(names)))
    for opname, rows in expect_table(rewards.get("action", {}), "[rewards.action]").items():
        if opname not in names:
            raise SpecError(f"{source}: [rewards.action] unknown operator {opname!r}")
        for sname, r in expect_table(rows, f"[rewards.action.{opname}]").items():
            value = _number(r, f"[rewards.action.{opname}] {sname!r}")
            if sname == "*":
                action[:, names.index(opname)] += value
            elif sname in states:
                action[states.index(sname), names.index(opname)] += value
            else:
                raise SpecError(f"{source}: [rewards.action.{opname}] unknown state {sname!r}")
    return action


def _transition_rewards(rewards: dict, states: list[str], source: str) -> np.ndarray:
    """``[rewards.transition]``: the reward of each state-to-state move."""
    move = np.zeros((len(states), len(states)))
    for sname, row in expect_table(rewards.get("transition", {}), "[rewards.transition]").items():
        if sname not in states:
            raise SpecError(f"{source}: [rewards.transition] unknown state {sname!r}")
        for s2, r in expect_table(row, f"[rewards.transition] {sname!r}").items():
            if s2 not in states:
                raise SpecError(f"{source}: [rewards.transition] {sname!r} -> unknown state "
                                f"{s2!r}")
            move[states.index(sname), states.index(s2)] = _number(
                r, f"[rewards.transition] {sname!r} -> {s2!r}")
    return move


def parse_spec(data: dict, source: str = "spec") -> SASystem:
    """Build and validate an SASystem from the parsed TOML tables."""
    check_keys(data, _TOP_KEYS, source)
    system, states, initial, terminal, discount, horizon = _system_table(data, source)
    ops_tab = expect_table(data.get("operators", {}), f"{source}: [operators]")
    if not ops_tab:
        raise SpecError(f"{source}: no operators; add [operators.NAME] tables")
    operators = [_operator(name, expect_table(tab, f"operator {name!r}"), states, terminal)
                 for name, tab in ops_tab.items()]
    rewards = expect_table(data.get("rewards", {}), f"{source}: [rewards]")
    check_keys(rewards, _REWARD_KEYS, f"{source}: [rewards]")
    enter = _enter_rewards(rewards, states, source)
    action = _action_rewards(rewards, states, [op.name for op in operators], source)
    move = _transition_rewards(rewards, states, source)
    return SASystem(env_states=tuple(states), initial_env=states.index(initial),
                    operators=operators, terminal=terminal, enter_reward=enter,
                    action_reward=action, transition_reward=move, discount=discount,
                    horizon=horizon,
                    name=str(system.get("name", source)), meta=dict(data.get("meta", {})))


def load_spec(path: str | Path) -> SASystem:
    """Read and validate a TOML model spec."""
    path = Path(path)
    text = read_user_text(path, "spec", MAX_SPEC_BYTES, SpecError)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{path}: not valid TOML: {exc}") from None
    return parse_spec(data, source=str(path))


# writing ---------------------------------------------------------------------------------
_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def _k(key: str) -> str:
    return key if _BARE.match(key) else json.dumps(key)


def _v(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        short = float(f"{float(value):.15g}")  # 1 - 0.55 prints as 0.45, not 0.44999999999999996
        return repr(short if abs(short - value) < 1e-15 else float(value))
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_v(v) for v in value) + "]"
    if isinstance(value, dict):  # TOML has no null: keys without a value are left out
        return "{ " + ", ".join(f"{_k(k)} = {_v(v)}" for k, v in value.items()
                                if v is not None) + " }"
    raise TypeError(f"cannot write {value!r} to TOML")


def _sparse(vec: np.ndarray, names) -> dict:
    return {names[i]: float(vec[i]) for i in np.flatnonzero(vec)}


def _dump_system(system: SASystem, st: list[str]) -> list[str]:
    """The ``[system]`` table's lines."""
    out = ["[system]"]
    out.append(f"name = {_v(system.name)}")
    out.append(f"states = {_v(st)}")
    out.append(f"initial = {_v(st[system.initial_env])}")
    out.append(f"terminal = {_v([s for s, t in zip(st, system.terminal, strict=True) if t])}")
    out.append(f"discount = {_v(float(system.discount))}")
    if system.horizon is not None:
        out.append(f"horizon = {int(system.horizon)}")
    return out


def _dump_rewards(system: SASystem, st: list[str]) -> list[str]:
    """The ``[rewards.*]`` tables' lines; all-zero tables are left out."""
    out: list[str] = []
    enter = _sparse(system.enter_reward, st)
    if enter:
        out += ["", "[rewards.enter]"] + [f"{_k(k)} = {_v(v)}" for k, v in enter.items()]
    moves = [(s, _sparse(system.transition_reward[s], st)) for s in range(len(st))
             if system.transition_reward[s].any()]
    if moves:
        out += ["", "[rewards.transition]"] + [f"{_k(st[s])} = {_v(row)}" for s, row in moves]
    for i, op in enumerate(system.operators):
        col = system.action_reward[:, i]
        if np.any(col):
            out += ["", f"[rewards.action.{_k(op.name)}]"]
            out += [f"{_k(st[s])} = {_v(float(col[s]))}" for s in np.flatnonzero(col)]
    return out


def _dump_active(op: OperatorModel, st: list[str], base: str) -> list[str]:
    """An operator's ``active`` table: one table if every state agrees, else ``by_state``."""
    profs = list(op.profiles)
    eye = np.eye(len(profs))
    act = op.active_profile
    if np.allclose(act, eye):
        return []
    common = act[0]
    out = ["", f"[{base}.active]"]
    if np.allclose(act, common):
        return out + [f"{_k(p)} = {_v(_sparse(common[j], profs))}" for j, p in enumerate(profs)]
    for s in range(len(st)):
        if not np.allclose(act[s], eye):
            out += ["", f"[{base}.active.by_state.{_k(st[s])}]"]
            out += [f"{_k(p)} = {_v(_sparse(act[s, j], profs))}" for j, p in enumerate(profs)]
    return out


def _dump_operator(op: OperatorModel, st: list[str]) -> list[str]:
    """One ``[operators.NAME]`` table with its performance, active and dormant sub-tables."""
    profs = list(op.profiles)
    base = f"operators.{_k(op.name)}"
    out = ["", f"[{base}]", f"hidden = {_v(op.hidden)}", f"profiles = {_v(profs)}"]
    if np.count_nonzero(op.initial) == 1 and not op.hidden:
        out.append(f"initial = {_v(profs[int(np.argmax(op.initial))])}")
    else:
        dist = {p: float(v) for p, v in zip(profs, op.initial, strict=True)}
        out.append(f"initial = {_v(dist)}")
    for j, prof in enumerate(profs):
        out += ["", f"[{base}.performance.{_k(prof)}]"]
        for s in range(len(st)):
            row = op.performance[j, s]
            if row.any():
                out.append(f"{_k(st[s])} = {_v(_sparse(row, st))}")
    out += _dump_active(op, st, base)
    if not np.allclose(op.dormant, np.eye(len(profs))):
        out += ["", f"[{base}.dormant]"]
        out += [f"{_k(p)} = {_v(_sparse(op.dormant[j], profs))}" for j, p in enumerate(profs)]
    return out


def dumps_spec(system: SASystem, header: str | None = None) -> str:
    """The spec of ``system`` as TOML text that ``load_spec`` reads back to the same system."""
    st = list(system.env_states)
    out: list[str] = []
    if header:
        out += [f"# {line}" for line in header.splitlines()] + [""]
    out += _dump_system(system, st)
    out += _dump_rewards(system, st)
    for op in system.operators:
        out += _dump_operator(op, st)
    if system.meta:
        out += ["", "[meta]"] + [f"{_k(k)} = {_v(v)}" for k, v in system.meta.items()]
    return "\n".join(out) + "\n"
