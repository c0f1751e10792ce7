"""The game contract: what a coop-sa game is, beyond PettingZoo's AEC API.

A coop-sa game is a PettingZoo ``AECEnv`` (``api_test`` and ``seed_test`` pass) laid out so:

- **Agents.** ``possible_agents[0]`` is ``"arbiter_0"``; the others are the operators, named
  ``<operator>_<i>`` (``human_0``, ``auto_0``, ``known_0``, ``unknown_0``): the operator's
  name is the agent name without its ``_<i>`` suffix (``coop_sa.play.agents.operator_of``),
  and that name is what recordings, estimates and model specs call the operator.
- **Turns.** Each round the arbiter acts first; its action is ``Discrete(n)`` over the
  operators, an index into ``possible_agents[1:]`` (action 0 = the first operator), and its
  observation is a ``Dict`` with an ``"action_mask"`` (1 = that operator may be chosen). Then
  only the chosen operator acts (one step, or several if the game says so), and the turn goes
  back to the arbiter. The operators that were not chosen do not act that round.
- **Observations.** Every agent's observation space is fixed per instance (the same object
  every call). An operator is observed only when it is its turn; what it sees is the game's
  business (the UAV: its cell and photo flags; Angry Birds: the pieces of the level).
- **Rewards.** The team's: every agent gets the same reward each step; the arbiter's
  cumulative reward is the episode's return.
- **The end.** When the episode ends every agent is terminated (or truncated) and each gets
  one dead step (``env.step(None)``), as PettingZoo's rules say.
- **Randomness.** ``reset(seed=)`` seeds ``self.np_random``; every draw of the game comes
  from it, so the same seed and the same actions give the same episode (replays rely on it).

Beyond the AEC API a game offers what the rest of coop-sa needs, each as one of the
``Protocol`` classes below; the episode loop, recorder, window, film and Foxglove channels
read games only through them (``offers(game, Protocol)``). Only ``AbstractState`` is
required. Methods live on the *unwrapped* env (``env.unwrapped``). ``docs/games.md`` walks
through a small complete game.
"""

from __future__ import annotations

import functools
from typing import Any, Protocol, runtime_checkable

ARBITER = "arbiter_0"


@runtime_checkable
class AbstractState(Protocol):
    """Required: the observable state the arbiter plans on."""

    def abstract_state(self) -> str:
        """The label of the current observable state: the label of the MOMDP's observable
        state x (``"b5p6"`` in Angry Birds, ``"r0c3|1000"`` in the UAV). Model-based arbiters
        receive it each step and look it up in their model; recordings store it before and
        after every step; estimation counts transitions between these labels."""
        ...


@runtime_checkable
class EpisodeInfo(Protocol):
    """Results of the episode (score, petrol, pigs), recorded at reset and at the end."""

    def episode_info(self) -> dict[str, Any]:
        """JSON-able results so far; a tournament's ``metric`` is one of its keys, and the
        game's own ``metadata["metric"]`` (the UAV's ``"petrol"``) names the one ``coop-sa
        play`` reports (``coop_sa.play.metric``). Called after the reset and after the last
        step."""
        ...


@runtime_checkable
class Profiles(Protocol):
    """The operators' true profiles (simulation only: a real person's log has none)."""

    def current_profiles(self) -> dict[str, str]:
        """Operator name -> its true profile now (``{"human": "fatigued"}``), a *new* dict on
        every call. Recorded under ``privileged`` after every step (so that profile chains
        can be estimated from labels) and read by oracle arbiters."""
        ...


@runtime_checkable
class ModelSystem(Protocol):
    """The SA system (``coop_sa.formalism.sa_system.SASystem``) the game simulates, for
    model-based arbiters that are not given a model of their own (the model game's)."""

    system: Any


@runtime_checkable
class Score(Protocol):
    """What the side panel of the window and of films shows as the score."""

    def score(self) -> dict[str, str]:
        """Display name -> text, in display order (``{"petrol": "420", "photos": "2/4"}``)."""
        ...


@runtime_checkable
class Scene(Protocol):
    """Pictures of the game, for the window (``render_mode="human"``) and for films
    (``coop-sa replay LOG --render OUT.gif``). A game without them cannot be filmed. A game
    that offers them takes ``render_mode="rgb_array"`` (films) or ``"human"`` (its window)
    as a keyword argument of its factory, and, if its ``metadata`` declares a frame rate
    (``"render_fps"``), ``fps=N``: the display ticks per second ``step_frames()`` draws."""

    def scene_frame(self) -> Any:
        """The scene now, as an RGB ``numpy`` array (height x width x 3, uint8), no panel;
        the same size every call."""
        ...

    def step_frames(self) -> list[Any]:
        """The animation of the last step, one frame per display tick (at least one frame:
        the scene after the step; after a reset, the scene itself)."""
        ...


@runtime_checkable
class LiveView(Protocol):
    """A window the game shows itself in (``render_mode="human"``)."""

    def live_view(self) -> Any:
        """The game's window (``coop_sa.view.window.GameView``). While the game's
        ``render_mode`` is ``"human"`` the episode loop subscribes it to the episode's events
        (so that its side panel shows the arbiter's name and belief: the game never holds the
        arbiter); person-operators draw into it and read their input from it."""
        ...


@runtime_checkable
class FoxgloveScene(Protocol):
    """The scene as 3-D primitives for Foxglove's viewer (``--foxglove``)."""

    def scene_primitives(self) -> list[Any]:
        """The scene now as ``coop_sa.recording.foxglove.Primitive`` values (boxes and
        spheres in world coordinates, z up). A game may also set ``belief_origin: (x, y)``,
        where the belief bars are drawn (default ``(0, -2)``)."""
        ...


CONTRACT = (AbstractState, EpisodeInfo, Profiles, ModelSystem, Score, Scene, LiveView,
            FoxgloveScene)


@functools.cache
def _members(part: type) -> tuple[str, ...]:
    members = [m for m in vars(part) if not m.startswith("_")]
    members += list(getattr(part, "__annotations__", {}))
    return tuple(sorted(set(members) - {"belief_origin"}))


def offers(game: Any, part: type) -> bool:
    """Whether ``game`` (an env, wrapped or not) offers the contract ``part``: it has every
    member, none of them None. (What ``isinstance(game, part)`` says, at a hundredth of its
    cost: the episode loop asks once an episode.)"""
    base = getattr(game, "unwrapped", game)
    return all(getattr(base, m, None) is not None for m in _members(part))


def missing(game: Any, part: type) -> list[str]:
    """The members of ``part`` that ``game`` lacks (for error messages)."""
    base = getattr(game, "unwrapped", game)
    return [m for m in _members(part) if getattr(base, m, None) is None]
