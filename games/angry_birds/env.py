"""Angry Birds as a shared-autonomy PettingZoo AEC game.

Agents: ``arbiter_0``, ``known_0``, ``unknown_0``. Before each bird the arbiter picks who
shoots (action 0: known, 1: unknown); then the chosen player launches the bird with an
(angle in degrees, power in [0, 1]) action. The team reward of a shot is the number of pigs
it killed, paid to every agent. The game ends when the birds or the pigs run out.

Players observe the scene as fixed-size arrays with masks (see ``player_space``); the
arbiter observes (birds left, pigs left, pigs the last shot killed, who shot it) and the
action mask. The unwrapped env's ``abstract_state()`` is the MOMDP label ``"b5p6"``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import AECEnv
from pettingzoo.utils import wrappers

from coop_sa.errors import ParameterError
from coop_sa.limits import MAX_GENERATED_LEVELS, check_integer, check_seed
from coop_sa.view.window import Windowed
from games.angry_birds.ballistics import ANGLE_MAX, ANGLE_MIN, POWER_MAX, POWER_MIN
from games.angry_birds.levels import (
    DEFAULT_LEVEL_SET,
    check_level_set,
    load_level,
    shipped_level_paths,
)
from games.angry_birds.physics import (
    BLOCK_COLS,
    MAX_SHOT_TIME,
    PIG_COLS,
    TNT_COLS,
    Scene,
    ShotResult,
    World,
)
from games.angry_birds.pieces import Level, LevelError, Platform

ARBITER, KNOWN, UNKNOWN = "arbiter_0", "known_0", "unknown_0"
OPERATORS = (KNOWN, UNKNOWN)
MAX_BLOCKS, MAX_PIGS, MAX_TNT, MAX_PLATFORMS, MAX_BIRDS = 96, 16, 8, 16, 10
PLATFORM_COLS = ("x", "y", "width", "height", "angle")
BOUND = 1000.0


def player_space(max_blocks: int = MAX_BLOCKS, max_pigs: int = MAX_PIGS) -> spaces.Dict:
    """What a player sees: one row per piece (columns ``physics.*_COLS``), a 0/1 mask of the
    rows in use, the slingshot and (birds left, pigs left)."""
    def table(rows: int, cols: int) -> spaces.Box:
        return spaces.Box(-BOUND, BOUND, (rows, cols), np.float64)

    def mask(rows: int) -> spaces.Box:
        return spaces.Box(0, 1, (rows,), np.int8)

    return spaces.Dict({
        "blocks": table(max_blocks, len(BLOCK_COLS)), "block_mask": mask(max_blocks),
        "pigs": table(max_pigs, len(PIG_COLS)), "pig_mask": mask(max_pigs),
        "tnt": table(MAX_TNT, len(TNT_COLS)), "tnt_mask": mask(MAX_TNT),
        "platforms": table(MAX_PLATFORMS, len(PLATFORM_COLS)),
        "platform_mask": mask(MAX_PLATFORMS),
        "slingshot": spaces.Box(-BOUND, BOUND, (2,), np.float64),
        "state": spaces.Box(0, max(MAX_BIRDS, max_pigs), (2,), np.float64),
    })


def launch_space() -> spaces.Box:
    return spaces.Box(np.array([ANGLE_MIN, POWER_MIN], dtype=np.float64),
                      np.array([ANGLE_MAX, POWER_MAX], dtype=np.float64), dtype=np.float64)


def _pad(rows: np.ndarray, n: int, what: str) -> tuple[np.ndarray, np.ndarray]:
    if len(rows) > n:
        raise LevelError(f"the level has {len(rows)} {what}; the game supports at most {n}")
    table = np.zeros((n, rows.shape[1]), dtype=np.float64)
    table[: len(rows)] = np.clip(rows, -BOUND, BOUND)
    mask = np.zeros(n, dtype=np.int8)
    mask[: len(rows)] = 1
    return table, mask


def _rows(obs: dict, key: str, mask: str) -> np.ndarray:
    return np.asarray(obs[key], dtype=np.float64)[np.asarray(obs[mask]) > 0]


def scene_from_observation(obs: dict) -> tuple[Level, Scene]:
    """The (level statics, scene) a player observation describes: ``World(*...)`` rebuilds
    exactly the world the game will shoot in."""
    plat = [Platform(x, y, w, h, math.degrees(a)) for x, y, w, h, a in
            _rows(obs, "platforms", "platform_mask")]
    sling = tuple(float(v) for v in obs["slingshot"])
    level = Level(name="observed", birds=["BirdRed"], slingshot=sling, platforms=plat)
    scene = Scene(_rows(obs, "blocks", "block_mask"), _rows(obs, "pigs", "pig_mask"),
                  _rows(obs, "tnt", "tnt_mask"))
    return level, scene


def check_launch(action) -> tuple[float, float]:
    """A launch action as (angle, power), or a ParameterError saying what is wrong."""
    try:
        a = np.asarray(action, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ParameterError(f"a launch action must be (angle, power) numbers, got {action!r}")\
            from None
    if a.shape != (2,):
        raise ParameterError(f"a launch action must be (angle, power), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"launch action {a.tolist()} is not finite")
    angle, power = float(a[0]), float(a[1])
    eps = 1e-9
    if not ANGLE_MIN - eps <= angle <= ANGLE_MAX + eps:
        raise ParameterError(f"launch angle {angle} is outside [{ANGLE_MIN}, {ANGLE_MAX}] "
                             f"degrees")
    if not POWER_MIN - eps <= power <= POWER_MAX + eps:
        raise ParameterError(f"launch power {power} is outside [{POWER_MIN}, {POWER_MAX}]")
    return min(max(angle, ANGLE_MIN), ANGLE_MAX), min(max(power, POWER_MIN), POWER_MAX)


class raw_env(Windowed, AECEnv):  # noqa: N801 - PettingZoo's naming
    """The Angry Birds shared-autonomy game (see the module docstring).

    ``level``: a level file path or ``Level``; by default every reset draws one of
    ``levels`` (default: the shipped set) with the env's seeded generator;
    ``generated_levels=N`` makes the pool N procedural levels of seeds ``generator_seed``...;
    ``level_set`` names the shipped set (``easy`` or ``competition``), and the generator's
    style for generated levels.

    ``film_shots``: whether a shot keeps its flight for ``step_frames()`` (the scene every
    1/fps simulated seconds, which costs); on whenever a render mode is set. ``coop-sa play``
    turns it off for the episodes nothing shows.
    """

    metadata = {"name": "angry_birds_v0", "render_modes": ["rgb_array", "human"],
                "reward_name": "pigs", "reward_bounds": (0, MAX_PIGS),
                "is_parallelizable": False, "render_fps": 30}
    title = "Angry Birds"

    def __init__(self, level: str | Path | Level | None = None,
                 levels: list[str | Path | Level] | None = None,
                 render_mode: str | None = None, max_shot_time: float = MAX_SHOT_TIME,
                 render_size: tuple[int, int] = (640, 360), generated_levels: int = 0,
                 generator_seed: int = 0, unknown_identity: str | None = None,
                 fps: int | None = None, level_set: str = DEFAULT_LEVEL_SET):
        super().__init__()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ParameterError(f"render_mode must be one of "
                                 f"{self.metadata['render_modes']} or None, got {render_mode!r}")
        self.fps = int(fps or self.metadata["render_fps"])
        if not 1 <= self.fps <= 60:
            raise ParameterError(f"fps must be in 1..60 (the physics runs at 60 Hz), got {fps}")
        if max_shot_time <= 0:
            raise ParameterError(f"max_shot_time must be > 0, got {max_shot_time}")
        check_integer(generated_levels, "generated_levels", 0, MAX_GENERATED_LEVELS)
        check_seed(generator_seed, "generator_seed")
        check_level_set(level_set, ParameterError)
        if generated_levels and (level is not None or levels):
            raise ParameterError("give level, levels or generated_levels, not several")
        if generated_levels:   # made lazily, when a reset draws one
            from games.angry_birds.generator import GeneratedLevels

            self.levels: Sequence[Level] = GeneratedLevels(generated_levels, generator_seed,
                                                          style=level_set)
        else:
            pool = [level] if level is not None else (levels or shipped_level_paths(level_set))
            if not pool:
                raise LevelError("no levels to play")
            self.levels = [lv if isinstance(lv, Level) else load_level(lv) for lv in pool]
            for lv in self.levels:
                for rows, n, what in ((lv.blocks, MAX_BLOCKS, "blocks"),
                                      (lv.pigs, MAX_PIGS, "pigs"), (lv.tnt, MAX_TNT, "TNT boxes"),
                                      (lv.platforms, MAX_PLATFORMS, "platforms"),
                                      (lv.birds, MAX_BIRDS, "birds")):
                    if len(rows) > n:
                        raise LevelError(f"{lv.source}: {len(rows)} {what}; the game supports "
                                         f"at most {n}")
        self.render_mode = render_mode
        self.film_shots = render_mode is not None
        self.render_size = render_size
        self.max_shot_time = max_shot_time
        self.possible_agents = [ARBITER, KNOWN, UNKNOWN]
        arbiter_obs = spaces.Dict({
            "observation": spaces.Box(np.array([0, 0, 0, -1], dtype=np.float32),
                                      np.array([MAX_BIRDS, MAX_PIGS, MAX_PIGS, 1],
                                               dtype=np.float32), dtype=np.float32),
            "action_mask": spaces.Box(0, 1, (2,), np.int8),
        })
        self.observation_spaces = {ARBITER: arbiter_obs, KNOWN: player_space(),
                                   UNKNOWN: player_space()}
        self.action_spaces = {ARBITER: spaces.Discrete(2), KNOWN: launch_space(),
                              UNKNOWN: launch_space()}
        self.np_random, self._seed = seeding.np_random(None)
        self._players: dict[str, str] = {}
        # The unknown player's true identity, if the caller tells it (here or in reset's
        # options): recorded, and read by privileged arbiters through current_profiles().
        self._unknown_identity: str | None = unknown_identity
        self.level = self.levels[0]
        self._start(self.level)

    def observation_space(self, agent: str) -> gymnasium.Space:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> gymnasium.Space:
        return self.action_spaces[agent]

    # -- episode ------------------------------------------------------------------------------
    def _start(self, level: Level) -> None:
        self.level = level
        self.scene = Scene.from_level(level)
        self.birds_left = len(level.birds)
        self.pigs_left = len(self.scene.pigs)
        self.last_kills = 0
        self.last_shooter = -1
        self.last_shot: ShotResult | None = None
        self.shots: list[dict] = []
        # the last step's shot filmed (scene, bird) every 1/fps s; empty after any other step
        self._film: list[tuple[Scene, tuple[float, float] | None]] = []
        self.agents = self.possible_agents[:]
        self.rewards = {a: 0.0 for a in self.agents}
        self._cumulative_rewards = {a: 0.0 for a in self.agents}
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self.infos = {a: {} for a in self.agents}
        self.agent_selection = ARBITER

    def reset(self, seed: int | None = None, options: dict | None = None) -> None:
        if seed is not None:
            self.np_random, self._seed = seeding.np_random(seed)
        options = options or {}
        if "players" in options:
            self._players = dict(options["players"])
        if "unknown_identity" in options:
            self._unknown_identity = options["unknown_identity"]
        index = options.get("level_index")
        if index is None:
            index = int(self.np_random.integers(len(self.levels))) if len(self.levels) > 1 else 0
        if not 0 <= int(index) < len(self.levels):
            raise ParameterError(f"level_index {index} is outside 0..{len(self.levels) - 1}")
        self._level_index = int(index)
        self._start(self.levels[self._level_index])
        self.show_step()

    def observe(self, agent: str):
        if agent == ARBITER:
            obs = np.array([self.birds_left, self.pigs_left, self.last_kills,
                            self.last_shooter], dtype=np.float32)
            return {"observation": obs, "action_mask": np.ones(2, dtype=np.int8)}
        blocks, bmask = _pad(self.scene.blocks, MAX_BLOCKS, "blocks")
        pigs, pmask = _pad(self.scene.pigs, MAX_PIGS, "pigs")
        tnt, tmask = _pad(self.scene.tnt, MAX_TNT, "TNT boxes")
        plat_rows = np.array([[p.x, p.y, p.width, p.height, math.radians(p.rotation)]
                              for p in self.level.platforms], dtype=np.float64).reshape(-1, 5)
        plats, lmask = _pad(plat_rows, MAX_PLATFORMS, "platforms")
        return {"blocks": blocks, "block_mask": bmask, "pigs": pigs, "pig_mask": pmask,
                "tnt": tnt, "tnt_mask": tmask, "platforms": plats, "platform_mask": lmask,
                "slingshot": np.array(self.level.slingshot, dtype=np.float64),
                "state": np.array([self.birds_left, self.pigs_left], dtype=np.float64)}

    def abstract_state(self) -> str:
        """The MOMDP's observable state label: birds and pigs left, e.g. ``"b5p6"``."""
        return f"b{self.birds_left}p{self.pigs_left}"

    def current_profiles(self) -> dict[str, str]:
        """The players' true profiles as far as the game was told them (an oracle reads
        this): ``{"unknown": identity}`` once ``unknown_identity`` is given."""
        out = {}
        if self._players.get(KNOWN):
            out["known"] = self._players[KNOWN]
        if self._unknown_identity is not None:
            out["unknown"] = self._unknown_identity
        return out

    def episode_info(self) -> dict:
        return {"game": "angry-birds", "level": self.level.name, "level_source":
                str(self.level.source), "level_index": getattr(self, "_level_index", 0),
                "seed": self._seed, "players": dict(self._players),
                "unknown_identity": self._unknown_identity, "shots": list(self.shots)}

    def step(self, action) -> None:
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        self._cumulative_rewards[agent] = 0.0
        self._clear_rewards()
        self._film = []
        if agent == ARBITER:
            try:
                choice = int(action)
            except (TypeError, ValueError):
                raise ParameterError(f"the arbiter's action must be 0 (known) or 1 (unknown), "
                                     f"got {action!r}") from None
            if choice not in (0, 1) or choice != action:
                raise ParameterError(f"the arbiter's action must be 0 (known) or 1 (unknown), "
                                     f"got {action!r}")
            self._chosen = choice
            self.agent_selection = OPERATORS[choice]
        else:
            angle, power = check_launch(action)
            world = World(self.level, self.scene)
            shot = world.shoot(angle, power, max_time=self.max_shot_time,
                               watch=self._filmer(world) if self.film_shots else None)
            self.scene = world.scene()
            self.last_shot = shot
            self.birds_left -= 1
            self.pigs_left = shot.pigs_left
            self.last_kills = shot.kills
            self.last_shooter = OPERATORS.index(agent)
            self.shots.append({"agent": agent, "angle": angle, "power": power,
                               "kills": shot.kills, "steps": shot.steps})
            for a in self.agents:
                self.rewards[a] = float(shot.kills)
            if self.birds_left == 0 or self.pigs_left == 0:
                self.terminations = {a: True for a in self.agents}
            self.agent_selection = ARBITER
        self._accumulate_rewards()
        self.show_step(turn=agent)

    # -- rendering and the live window --------------------------------------------------------
    def _filmer(self, world: World):
        """A physics watcher keeping the scene every 1/fps simulated seconds."""
        every = max(1, round(60 / self.fps))

        def watch(step: int, bird: tuple[float, float] | None) -> None:
            if step % every == 0:
                self._film.append((world.scene(), bird))
        return watch

    def scene_frame(self, pull: tuple[float, float] | None = None,
                    caption: str = "") -> np.ndarray:
        """The scene now (with the last shot's path), or a bird pulled back to ``pull``; a
        ``caption`` is written at the top left."""
        from games.angry_birds.render import draw

        path = None if self.last_shot is None or pull is not None else self.last_shot.trajectory
        return draw(self.level, self.scene, path, size=self.render_size, caption=caption,
                    pull=pull)

    def step_frames(self) -> list[np.ndarray]:
        """The last step as frames at ``fps``: the bird's flight and the structure settling
        for a shot (``film_shots`` must be on), the scene for an arbiter's choice."""
        from games.angry_birds.render import draw

        if not self._film:
            return [self.scene_frame()]
        frames, trail = [], []
        for scene, bird in self._film:
            if bird is not None:
                trail.append(bird)
            frames.append(draw(self.level, scene, np.array(trail) if len(trail) > 1 else None,
                               size=self.render_size, bird=bird))
        frames.append(self.scene_frame())
        return frames

    belief_origin = (16.0, 0.0)   # where the Foxglove scene draws the belief bars

    def scene_primitives(self) -> list:
        """The scene for Foxglove (``coop_sa.recording.foxglove``): ``render.primitives``."""
        from games.angry_birds.render import primitives

        return primitives(self.level, self.scene)

    def score(self) -> dict[str, str]:
        """What the side panel shows as the score."""
        total = len(self.level.pigs)
        return {"level": self.level.name, "birds left": str(self.birds_left),
                "pigs left": f"{self.pigs_left} of {total}",
                "pigs killed": str(total - self.pigs_left)}


    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode")
            return None
        if self.render_mode == "rgb_array":
            return self.scene_frame(caption=f"{self.level.name}  birds {self.birds_left}  pigs "
                                            f"{self.pigs_left}")
        self.live_view().play(self, [self.scene_frame()])
        return None


def env(**kwargs) -> AECEnv:
    """The wrapped game, as PettingZoo's own games are made."""
    return wrappers.OrderEnforcingWrapper(raw_env(**kwargs))
