"""Play one episode of any coop-sa AEC game with an arbiter and operator policies; the
episode's events go to its subscribers.

``run_episode(env, arbiter, operators, seed, options, subscribers)`` knows no particular
game: it reads games through ``coop_sa.play.contract`` and players through
``coop_sa.play.agents``. ``play``, replays, tournaments, training and the recorder all go
through it, or (the Gymnasium arbiter env) through its ``play_turn``.

**The players.** Before each episode the arbiter's ``setup(GameFacts)`` is called (if it has
one), and an arbiter with ``attach_privileged(env)`` (an oracle) is handed the game: the
only route by which an arbiter reads the world. Then every player is reset, each with its
own generator from the episode seed, and a person-operator's ``attach_window(env)`` is
handed the game. Each round the arbiter's ``act`` gets the abstract state and the action
mask (and, if it sets ``reads_observation``, its PettingZoo observation); after the chosen
operator's step ``observe`` gets the choice and the new abstract state. A plugin still
written for ``attach(env)`` gets one line saying what it is now called.

**The events.** A subscriber is any object with some of ``on_reset(start)``,
``on_step(step)`` and ``on_end(result, error)`` (``Subscriber``):

- ``on_reset(EpisodeStart)``: the game is reset and every player with it: the env, seed,
  options, players, the abstract state, the arbiter's belief and the true profiles;
- ``on_step(Step)``: after every agent's step; the step carries the arbiter's belief after
  it and the true profiles after it;
- ``on_end(EpisodeResult, error)``: the episode is over (``error`` None), or the exception
  that ends it (a person quitting, a failure), re-raised after every subscriber has heard;
  the result holds the steps so far.

The belief is read (and copied once) after the reset and after every ``observe``, the only
calls that may change it, if the episode has subscribers; the true profiles (the contract's
``Profiles``) once after the reset and once a step, if a subscriber sets
``wants_profiles = True`` (the recorder). A game showing a window (``render_mode="human"``,
contract ``LiveView``) has it subscribed, so that its panel shows the arbiter's belief.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from coop_sa.errors import CoopSAError, PluginError, SessionAborted, raised_at
from coop_sa.play.agents import Arbiter, GameFacts, OperatorPolicy
from coop_sa.play.contract import (
    ARBITER,
    EpisodeInfo,
    LiveView,
    ModelSystem,
    Profiles,
    offers,
)


@dataclass(slots=True)
class Step:
    agent: str
    action: Any
    state_before: str
    state_after: str
    rewards: dict[str, float]
    seconds: float = 0.0          # wall-clock time the agent took to decide
    belief: dict[str, float] | None = None   # the arbiter's belief after the step
    profiles: dict[str, str] | None = None   # the true profiles after it (if wanted)


@dataclass
class EpisodeStart:
    """The reset event: the game has been reset, and every player with it."""

    env: Any
    seed: int
    options: dict | None
    arbiter: Any
    operators: dict[str, Any]
    state: str                                # the abstract state after the reset
    belief: dict[str, float] | None = None    # the arbiter's belief after its reset
    profiles: dict[str, str] | None = None    # the true profiles now (if wanted)


@dataclass
class EpisodeResult:
    seed: int
    total_reward: float
    steps: list[Step] = field(default_factory=list)
    choices: list[int] = field(default_factory=list)
    info: dict = field(default_factory=dict)
    terminated: bool = False     # some agent's episode ended by the game's rules
    truncated: bool = False      # ... or was cut short (a step limit)

    @property
    def n_rounds(self) -> int:
        return len(self.choices)


class Subscriber(Protocol):
    """What listens to an episode; every method is optional, and so is ``wants_profiles``
    (True: the loop reads the true profiles for it)."""

    def on_reset(self, start: EpisodeStart) -> None: ...

    def on_step(self, step: Step) -> None: ...

    def on_end(self, result: EpisodeResult, error: BaseException | None) -> None: ...


class EndEpisode(Exception):
    """Raised by a player to end the episode where it is, on purpose (a replay whose record
    stops there): no plugin failure. ``run_episode`` tells its subscribers and re-raises it."""


def policy_rngs(seed: int, agents: list[str]) -> dict[str, np.random.Generator]:
    """One independent generator per agent, derived from the episode seed (same seed, same
    draws, whatever the other agents do)."""
    children = np.random.SeedSequence(seed).spawn(len(agents))
    return {a: np.random.default_rng(c) for a, c in zip(agents, children, strict=True)}


def _plugin(agent: str, plugin: Any) -> str:
    """``human_0 (mypkg.pilot:Pilot)``: the agent and the class of the plugin playing it."""
    cls = type(getattr(plugin, "inner", plugin))   # a tournament's timing wrapper: the inner
    return f"{agent} ({cls.__module__}:{cls.__qualname__})"


def _call(agent: str, plugin: Any, method: str, *args: Any, **kwargs: Any) -> Any:
    """``plugin.method(*args)``; a plugin's failure (any exception, even SystemExit) becomes
    one PluginError line naming the agent, the plugin, the method and where it failed."""
    try:
        return getattr(plugin, method)(*args, **kwargs)
    except (CoopSAError, SessionAborted, EndEpisode):   # a person quitting is no failure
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


def keeps_belief(arbiter: Any) -> bool:
    """Whether ``arbiter.belief`` can be anything but None (the base class's property always
    is None): asked once per episode instead of after every step."""
    if "belief" in getattr(arbiter, "__dict__", {}):
        return True
    found = getattr(type(arbiter), "belief", None)
    return found is not None and found is not Arbiter.belief


def _belief(arbiter: Any) -> dict[str, float] | None:
    belief = arbiter.belief
    return dict(belief) if belief is not None else None   # one copy, shared by subscribers


def game_facts(env: Any) -> GameFacts:
    """What the game tells every arbiter (``Arbiter.setup``)."""
    base = env.unwrapped
    return GameFacts(operators=tuple(env.possible_agents[1:]),
                     observation_space=env.observation_space(ARBITER),
                     system=base.system if offers(base, ModelSystem) else None)


def _refuse_attach(arbiter: Any, operators: dict[str, Any]) -> None:
    """One line for a plugin written for ``attach(env)``, which is no longer called (it would
    otherwise lose what it read without a word)."""
    inner = getattr(arbiter, "inner", arbiter)
    if hasattr(inner, "attach") and not hasattr(inner, "attach_privileged"):
        raise PluginError(f"{_plugin(ARBITER, arbiter)} has attach(env), which coop-sa no "
                          "longer calls: an arbiter that reads the world (the true profiles) "
                          "names it attach_privileged(env); one that reads the game's "
                          "observation sets reads_observation = True (docs/arbiters.md)")
    for agent, policy in operators.items():
        if hasattr(policy, "attach") and not hasattr(policy, "attach_window"):
            raise PluginError(f"{_plugin(agent, policy)} has attach(env), which coop-sa no "
                              "longer calls: a person-operator that plays in the game's "
                              "window names it attach_window(env) (docs/people.md)")


def reset_operators(env: Any, operators: dict[str, Any], agents: list[str],
                    rngs: dict[str, np.random.Generator]) -> None:
    """Reset every operator with its generator; hand the game to a person-operator."""
    for name in agents:
        _call(name, operators[name], "reset", rngs[name])
        if hasattr(operators[name], "attach_window"):   # a person-operator finds the window
            _call(name, operators[name], "attach_window", env)


def arbiter_decides(arbiter: Any) -> Callable[[str, Any], int]:
    """``decide(state, observation)``: the arbiter's choice, checked to be an index."""
    reads = getattr(arbiter, "reads_observation", False)

    def decide(state: str, obs: Any) -> int:
        mask = obs.get("action_mask") if isinstance(obs, dict) else None
        extra = {"observation": obs} if reads else {}
        return _choice(_call(ARBITER, arbiter, "act", state, mask, **extra), arbiter)
    return decide


def operator_decides(agent: str, policy: Any) -> Callable[[str, Any], Any]:
    """``decide(state, observation)``: the operator's action for its observation."""
    def decide(state: str, obs: Any) -> Any:
        return _operator_action(_call(agent, policy, "act", obs), agent, policy)
    return decide


def play_turn(env: Any, base: Any, agent: str, obs: Any,
              decide: Callable[[str, Any], Any]) -> Step:
    """The live turn of ``agent`` (``env.agent_selection``, its episode not over; ``base`` is
    ``env.unwrapped``): its decision ``decide(state, obs)``, timed, played in ``env``, as a
    ``Step`` with the abstract states before and after and every agent's reward. The one
    place a coop-sa turn is played: ``run_episode`` and ``coop_sa.play.arbiter_env``'s
    ``ArbiterEnv`` both call it."""
    before = base.abstract_state()
    started = time.perf_counter()
    action = decide(before, obs)
    seconds = time.perf_counter() - started
    env.step(action)
    return Step(agent, action, before, base.abstract_state(),
                {a: float(r) for a, r in env.rewards.items()}, seconds)


class _Listeners:
    """The subscribers' methods, looked up once an episode."""

    def __init__(self, subscribers: Iterable[Any]):
        subs = list(subscribers)
        self.any = bool(subs)
        self.resets = [s.on_reset for s in subs if hasattr(s, "on_reset")]
        self.steps = [s.on_step for s in subs if hasattr(s, "on_step")]
        self.ends = [s.on_end for s in subs if hasattr(s, "on_end")]
        self.profiles = any(getattr(s, "wants_profiles", False) for s in subs)


def _agents(env: Any, operators: dict[str, Any]) -> list[str]:
    agents = list(env.possible_agents)
    if agents[0] != ARBITER:
        raise ValueError(f"a coop-sa game's first agent must be {ARBITER!r}, got {agents[0]!r}")
    missing = [a for a in agents[1:] if a not in operators]
    if missing:
        raise ValueError(f"no policy for agents {missing}")
    return agents


def _start(env: Any, arbiter: Any, operators: dict[str, Any], seed: int,
           options: dict | None, listen: _Listeners) -> EpisodeStart:
    """Set up and reset every player (the game is reset), then the reset event."""
    agents = _agents(env, operators)
    rngs = policy_rngs(seed, agents)
    setup = getattr(type(arbiter), "setup", None)
    if setup is not None and setup is not Arbiter.setup:
        _call(ARBITER, arbiter, "setup", game_facts(env))
    if hasattr(arbiter, "attach_privileged"):   # an oracle reads the true profiles
        _call(ARBITER, arbiter, "attach_privileged", env)
    _call(ARBITER, arbiter, "reset", rngs[ARBITER], len(agents) - 1)
    reset_operators(env, operators, agents[1:], rngs)
    base = env.unwrapped
    start = EpisodeStart(env, seed, options, arbiter, operators, base.abstract_state())
    if listen.any and keeps_belief(arbiter):
        start.belief = _belief(arbiter)
    if listen.profiles and offers(base, Profiles):
        start.profiles = base.current_profiles()
    for on_reset in listen.resets:
        on_reset(start)
    return start


def _play(env: Any, arbiter: Any, operators: dict[str, Any], result: EpisodeResult,
          listen: _Listeners, start: EpisodeStart) -> None:
    """Every turn of the episode, each step told to the subscribers."""
    base = env.unwrapped
    read_belief = listen.any and keeps_belief(arbiter)
    profiles = base.current_profiles if start.profiles is not None else None
    on_steps = listen.steps
    decide = {ARBITER: arbiter_decides(arbiter)}
    decide.update((a, operator_decides(a, p)) for a, p in operators.items())
    belief, choice = start.belief, None
    for agent in env.agent_iter():
        obs, _, term, trunc, _ = env.last()
        if term or trunc:
            result.terminated |= bool(term)
            result.truncated |= bool(trunc)
            env.step(None)
            continue
        step = play_turn(env, base, agent, obs, decide[agent])
        if agent == ARBITER:
            choice = step.action
            result.choices.append(choice)
        else:
            _call(ARBITER, arbiter, "observe", choice, step.state_after)
            if read_belief:
                belief = _belief(arbiter)
        step.belief = belief
        if profiles is not None:
            step.profiles = profiles()
        result.total_reward += step.rewards.get(ARBITER, 0.0)
        result.steps.append(step)
        for on_step in on_steps:
            on_step(step)


def run_episode(env, arbiter: Arbiter, operators: dict[str, OperatorPolicy], seed: int,
                options: dict | None = None, subscribers: Iterable[Any] = ()) -> EpisodeResult:
    """Play one episode; ``operators`` maps agent names (``human_0``...) to policies;
    ``subscribers`` hear its events (the module's docstring). The team reward is the
    arbiter's cumulative reward (every agent gets the same one)."""
    base = env.unwrapped
    window = ([base.live_view()] if getattr(base, "render_mode", None) == "human"
              and offers(base, LiveView) else [])
    listen = _Listeners([*subscribers, *window])
    result = EpisodeResult(seed=seed, total_reward=0.0)
    try:   # whatever fails, from here on the subscribers hear of it (a file is not left open)
        _refuse_attach(arbiter, operators)
        env.reset(seed=seed, options=options)
        _play(env, arbiter, operators, result, listen,
              _start(env, arbiter, operators, seed, options, listen))
        result.info = dict(base.episode_info()) if offers(base, EpisodeInfo) else {}
        mismatches = getattr(arbiter, "model_mismatches", None)
        if mismatches is not None:
            result.info["model_mismatches"] = int(mismatches)
    except BaseException as exc:
        for on_end in listen.ends:
            on_end(result, exc)
        raise
    for on_end in listen.ends:
        on_end(result, None)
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
