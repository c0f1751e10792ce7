"""Play one episode of any coop-sa AEC game with an arbiter and operator policies.

A coop-sa game is a PettingZoo AEC environment whose first agent (``arbiter_0``) picks, each
round, which operator acts next, and whose unwrapped env has ``abstract_state() -> str``: the
observable state the arbiter plans on (the label of the MOMDP's observable state). Optional:
``episode_info() -> dict`` (results, true profiles) and ``current_profiles() -> {operator:
profile}`` (the true, possibly hidden profiles now; recorded, and read by oracles). An
arbiter with an ``attach(env)`` method is handed the env after each reset (privileged: an
oracle), and so is an operator with one (a person-operator reads the game's window); a game
with ``watch(arbiter)`` is shown the arbiter (its window's panel draws the arbiter's belief).
An arbiter with a ``model_mismatches`` count (observations its model gives probability 0, see
``coop_sa.formalism.belief``) has it copied into the episode's info. This runner knows no particular
game; ``play``, tournaments and the recorder all go
through it.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from coop_sa.errors import CoopSAError, PluginError, SessionAborted, raised_at
from coop_sa.play.agents import Arbiter, OperatorPolicy
from coop_sa.play.contract import ARBITER


@dataclass
class Step:
    agent: str
    action: Any
    state_before: str
    state_after: str
    rewards: dict[str, float]
    seconds: float = 0.0          # wall-clock time the agent took to decide


@dataclass
class EpisodeResult:
    seed: int
    total_reward: float
    steps: list[Step] = field(default_factory=list)
    choices: list[int] = field(default_factory=list)
    info: dict = field(default_factory=dict)
    terminated: bool = False     # some agent's episode ended by the game's rules
    truncated: bool = False      # ... or was cut short (a step limit)
    probes: list = field(default_factory=list)   # ``probe()`` after every step, if given

    @property
    def n_rounds(self) -> int:
        return len(self.choices)


def policy_rngs(seed: int, agents: list[str]) -> dict[str, np.random.Generator]:
    """One independent generator per agent, derived from the episode seed (same seed, same
    draws, whatever the other agents do)."""
    children = np.random.SeedSequence(seed).spawn(len(agents))
    return {a: np.random.default_rng(c) for a, c in zip(agents, children, strict=True)}


def _plugin(agent: str, plugin: Any) -> str:
    """``human_0 (mypkg.pilot:Pilot)``: the agent and the class of the plugin playing it."""
    cls = type(getattr(plugin, "inner", plugin))   # a tournament's timing wrapper: the inner
    return f"{agent} ({cls.__module__}:{cls.__qualname__})"


def _call(agent: str, plugin: Any, method: str, *args: Any) -> Any:
    """``plugin.method(*args)``; a plugin's failure (any exception, even SystemExit) becomes
    one PluginError line naming the agent, the plugin, the method and where it failed."""
    try:
        return getattr(plugin, method)(*args)
    except (CoopSAError, SessionAborted):   # a person quitting is no plugin failure
        raise
    except (Exception, SystemExit) as exc:
        raise PluginError(f"{_plugin(agent, plugin)}: {method} raised "
                          f"{raised_at(exc, omit_empty=True)}") from None


def _choice(value: Any, arbiter: Any) -> int:
    """The arbiter's action as an operator index; anything but an integer is refused."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer):
        raise PluginError(f"{_plugin(ARBITER, arbiter)}: act returned {value!r}, not an "
                          "operator index (an integer)")
    return int(value)


def _operator_action(value: Any, agent: str, policy: Any) -> Any:
    if value is None or isinstance(value, str | bytes):
        raise PluginError(f"{_plugin(agent, policy)}: act returned {value!r}, not an action")
    return value


def run_episode(env, arbiter: Arbiter, operators: dict[str, OperatorPolicy], seed: int,
                on_step: Callable[[Step, Any], None] | None = None,
                options: dict | None = None,
                on_reset: Callable[[Any], None] | None = None,
                result: EpisodeResult | None = None,
                probe: Callable[[], Any] | None = None) -> EpisodeResult:
    """Play one episode; ``operators`` maps agent names (``human_0``...) to policies.

    ``on_reset(env)`` is called right after the reset and ``on_step(step, env)`` after every
    agent's step (the recorder hooks in here). The team reward is the arbiter's cumulative
    reward (every agent gets the same one). ``result``: an empty result to fill in, for a
    caller that needs the steps so far even if the episode raises (the recorder).
    ``probe()`` is called after every step and its values kept in ``result.probes``: the
    recorder reads the true profiles so, at one call a step instead of a hook's two.
    """
    env.reset(seed=seed, options=options)
    if on_reset is not None:
        on_reset(env)
    base = env.unwrapped
    agents = list(env.possible_agents)
    if agents[0] != ARBITER:
        raise ValueError(f"a coop-sa game's first agent must be {ARBITER!r}, got {agents[0]!r}")
    missing = [a for a in agents[1:] if a not in operators]
    if missing:
        raise ValueError(f"no policy for agents {missing}")
    rngs = policy_rngs(seed, agents)
    attach = getattr(arbiter, "attach", None)
    if attach is not None:  # a privileged arbiter (an oracle) may read the true profiles
        attach(env)
    watch = getattr(base, "watch", None)
    if watch is not None:  # a game with a window shows the arbiter's choices and belief
        watch(arbiter)
    _call(ARBITER, arbiter, "reset", rngs[ARBITER], len(agents) - 1)
    for name in agents[1:]:
        _call(name, operators[name], "reset", rngs[name])
        if hasattr(operators[name], "attach"):   # e.g. a person-operator finds the window
            _call(name, operators[name], "attach", env)
    if result is None:
        result = EpisodeResult(seed=seed, total_reward=0.0)
    probed = result.probes.append if probe is not None else None
    choice = None
    for agent in env.agent_iter():
        obs, _, term, trunc, _ = env.last()
        if term or trunc:
            result.terminated |= bool(term)
            result.truncated |= bool(trunc)
            env.step(None)
            continue
        before = base.abstract_state()
        started = time.perf_counter()
        if agent == ARBITER:
            mask = obs.get("action_mask") if isinstance(obs, dict) else None
            choice = _choice(_call(ARBITER, arbiter, "act", before, mask), arbiter)
            result.choices.append(choice)
            action: Any = choice
        else:
            policy = operators[agent]
            action = _operator_action(_call(agent, policy, "act", obs), agent, policy)
        seconds = time.perf_counter() - started
        env.step(action)
        after = base.abstract_state()
        rewards = {a: float(r) for a, r in env.rewards.items()}
        result.total_reward += rewards.get(ARBITER, 0.0)
        step = Step(agent=agent, action=action, state_before=before, state_after=after,
                    rewards=rewards, seconds=seconds)
        result.steps.append(step)
        if probed is not None:
            probed(probe())
        if agent != ARBITER:
            _call(ARBITER, arbiter, "observe", choice, after)
        if on_step is not None:
            on_step(step, env)
    result.info = dict(getattr(base, "episode_info", lambda: {})())
    mismatches = getattr(arbiter, "model_mismatches", None)
    if mismatches is not None:
        result.info["model_mismatches"] = int(mismatches)
    return result


def mismatch_summary(infos: list[dict]) -> str | None:
    """One line on the episodes whose arbiter saw observations its model gives probability 0
    (``model_mismatches`` in their info); None if the arbiter does not count them."""
    counts = [int(i["model_mismatches"]) for i in infos if "model_mismatches" in i]
    if not counts:
        return None
    hit = sum(c > 0 for c in counts)
    return (f"model mismatches: {hit} of {len(counts)} episodes had any "
            f"({sum(counts)} observations of probability 0 under the arbiter's model)")
