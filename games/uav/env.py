"""UAV surveillance (paper 5.1, after Feng et al. 2016) as a PettingZoo AEC game.

Agents: ``arbiter_0`` (action 0 = the human controls the next step, 1 = the autonomy),
``human_0`` and ``auto_0`` (actions 0-3 = move N/E/S/W, 4 = photo attempt at an
unphotographed waypoint; illegal actions are masked out and rejected). Each round the arbiter
acts, then only the chosen operator. A move costs ``move_cost`` (60) petrol, a photo attempt
``photo_cost`` (20); the team reward is minus the petrol. The episode terminates when every
waypoint has a good photo and is truncated after ``max_steps`` (500) operator steps.

The world draws every outcome from the generator that ``reset(seed=)`` seeds, indexed so that
arbiters making the same choices see the same outcomes (common random numbers): the k-th
human-controlled step's fatigue draw, the j-th autonomy step's recovery draw, and the m-th
photo attempt at waypoint i (a photo is good iff its uniform is below the operator's
good-photo probability). ``abstract_state()`` is the label of the UAV SA-MOMDP's observable
state (``games.uav.model``); ``true_fatigue()`` and ``current_profiles()`` are the
privileged truth, for logs and an oracle.
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv
from pettingzoo.utils import wrappers

from coop_sa.errors import ParameterError
from coop_sa.view.window import Windowed
from games.uav.grid import FREE, MOVES, NOFLY
from games.uav.model import AUTO, AUTO_PROFILE, HUMAN, UAVParams, state_label
from games.uav.world import ACTION_NAMES, FATIGUE_LABELS, FATIGUED, NORMAL, PHOTO

ARBITER = "arbiter_0"
OPERATORS = ("human_0", "auto_0")
CELL_PX = 32


def env(**kwargs) -> AECEnv:
    """The UAV game with PettingZoo's standard wrappers (bounds and order checks)."""
    e = raw_env(**kwargs)
    e = wrappers.AssertOutOfBoundsWrapper(e)
    return wrappers.OrderEnforcingWrapper(e)


class raw_env(Windowed, AECEnv):
    # "metric": what `coop-sa play` reports (a key of episode_info(); the paper's petrol)
    metadata = {"render_modes": ["ansi", "rgb_array", "human"], "name": "uav_v0",
                "is_parallelizable": False, "render_fps": 30, "metric": "petrol"}
    title = "UAV surveillance"

    def __init__(self, render_mode: str | None = None, fps: int | None = None, **params):
        super().__init__()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ParameterError(f"render_mode must be one of {self.metadata['render_modes']}, "
                                 f"got {render_mode!r}")
        self.render_mode = render_mode
        self.fps = int(fps or self.metadata["render_fps"])
        if not 1 <= self.fps <= 120:
            raise ParameterError(f"fps must be in 1..120, got {fps}")
        self.params = UAVParams.from_kwargs(**params)
        self.map = self.params.load_map()
        self.human = self.params.human_skill()
        self.auto = self.params.auto_skill()
        self.possible_agents = [ARBITER, *OPERATORS]
        self._labels: dict = {}
        self._masks: dict = {}
        n = self.map.n_waypoints
        high = max(self.map.rows, self.map.cols)
        # arbiter: row, col, flags, last operator (0 none, 1 human, 2 auto),
        # last action (0 none, 1 + operator action), last photo (0 none, 1 good, 2 bad)
        arb_high = np.array([high] * 2 + [1] * n + [2, len(ACTION_NAMES), 2], dtype=np.int64)
        op_high = np.array([high] * 2 + [1] * n, dtype=np.int64)
        self.observation_spaces = {
            ARBITER: spaces.Dict({
                "observation": spaces.Box(0, arb_high, dtype=np.int64),
                "action_mask": spaces.Box(0, 1, shape=(2,), dtype=np.int8)}),
            **{op: spaces.Dict({
                "observation": spaces.Box(0, op_high, dtype=np.int64),
                "action_mask": spaces.Box(0, 1, shape=(len(ACTION_NAMES),), dtype=np.int8)})
               for op in OPERATORS}}
        self.action_spaces = {ARBITER: spaces.Discrete(2),
                              **{op: spaces.Discrete(len(ACTION_NAMES)) for op in OPERATORS}}
        self.reset()

    # spaces ------------------------------------------------------------------------------
    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    # episode -----------------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None) -> None:
        if seed is not None or not hasattr(self, "np_random"):
            self.np_random, _ = gymnasium.utils.seeding.np_random(seed)
        n, cap = self.map.n_waypoints, self.params.max_steps
        rng = self.np_random
        self._u_fatigue = rng.random(cap)        # k-th human-controlled step
        self._u_recover = rng.random(cap)        # j-th autonomy-controlled step
        self._u_photo = rng.random((n, cap))     # m-th attempt at waypoint i
        self.cell = self.map.start
        self.mask = 0
        self.fatigue = NORMAL
        self.steps = self.human_steps = self.auto_steps = 0
        self.petrol = 0.0
        self.attempts = [0] * n                  # photo attempts at each waypoint
        self.fatigue_trajectory: list[int] = []  # the human's fatigue before each step
        self.fatigued_at_step: int | None = None
        self.fatigued_after_human_steps: int | None = None
        self.controller: int | None = None
        self.last_event = (0, 0, 0)
        self._last_move: tuple[str, tuple[int, int], int] = (ARBITER, self.cell, -1)
        self.agents = self.possible_agents[:]
        self.rewards = dict.fromkeys(self.agents, 0.0)
        self._cumulative_rewards = dict.fromkeys(self.agents, 0.0)
        self.terminations = dict.fromkeys(self.agents, False)
        self.truncations = dict.fromkeys(self.agents, False)
        self.infos = {a: {} for a in self.agents}
        self.agent_selection = ARBITER

    def _flags(self) -> tuple[int, ...]:
        return tuple(self.mask >> i & 1 for i in range(self.map.n_waypoints))

    def operator_mask(self) -> np.ndarray:
        key = (self.cell, self.mask)
        m = self._masks.get(key)
        if m is None:
            m = self._masks[key] = self._operator_mask()
        return m.copy()

    def _operator_mask(self) -> np.ndarray:
        m = np.zeros(len(ACTION_NAMES), dtype=np.int8)
        for move, _ in self.map.neighbours(self.cell):
            m[move] = 1
        w = self.map.waypoint_at(self.cell)
        if w is not None and not self.mask >> w & 1:
            m[PHOTO] = 1
        return m

    def observe(self, agent):
        pos = [self.cell[0], self.cell[1], *self._flags()]
        selected = agent == self.agent_selection and agent in self.agents and not (
            self.terminations[agent] or self.truncations[agent])
        if agent == ARBITER:
            obs = np.array(pos + list(self.last_event), dtype=np.int64)
            mask = np.array([1, 1] if selected else [0, 0], dtype=np.int8)
        else:
            obs = np.array(pos, dtype=np.int64)
            mask = self.operator_mask() if selected else np.zeros(len(ACTION_NAMES), np.int8)
        return {"observation": obs, "action_mask": mask}

    def step(self, action) -> None:
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            return self._was_dead_step(action)
        self._cumulative_rewards[agent] = 0.0
        self._clear_rewards()
        if agent == ARBITER:
            choice = int(action)
            if choice not in (HUMAN, AUTO):
                raise ParameterError(f"arbiter action must be 0 (human) or 1 (auto), got {action}")
            self.controller = choice
            self.agent_selection = OPERATORS[choice]
            self._last_move = (ARBITER, self.cell, -1)
            self.show_step()
            return
        act = int(action)
        if not 0 <= act < len(ACTION_NAMES) or not self.operator_mask()[act]:
            legal = [ACTION_NAMES[i] for i in np.flatnonzero(self.operator_mask())]
            raise ParameterError(f"{agent}: illegal action {action} at "
                                 f"{self.map.cell_name(self.cell)}; legal: {legal}")
        self._last_move = (agent, self.cell, act)
        cost = self._apply(self.controller, act)
        for a in self.agents:
            self.rewards[a] = -cost
        self._accumulate_rewards()
        if self.mask == 2 ** self.map.n_waypoints - 1:
            self.terminations = dict.fromkeys(self.agents, True)
        elif self.steps >= self.params.max_steps:
            self.truncations = dict.fromkeys(self.agents, True)
        self.agent_selection = ARBITER
        if self.terminations[ARBITER] or self.truncations[ARBITER]:
            self.infos = {a: {"episode": self.episode_info()} for a in self.agents}
        self.show_step(turn=agent)

    def _apply(self, who: int, act: int) -> float:
        """One operator step: the move or photo, then the human's fatigue transition."""
        self.fatigue_trajectory.append(self.fatigue)
        good = 0
        if act == PHOTO:
            w = self.map.waypoint_at(self.cell)
            m = self.attempts[w]
            self.attempts[w] += 1
            q = self.human.p_good(self.fatigue) if who == HUMAN else self.auto.p_good
            if self._u_photo[w, m] < q:
                self.mask |= 1 << w
                good = 1
            cost = self.params.photo_cost
        else:
            self.cell = (self.cell[0] + MOVES[act][1], self.cell[1] + MOVES[act][2])
            cost = self.params.move_cost
        if who == HUMAN:
            k = self.human_steps
            self.human_steps += 1
            if self.fatigue == NORMAL and self._u_fatigue[k] < self.human.fatigue_rate:
                self.fatigue = FATIGUED
                if self.fatigued_at_step is None:
                    self.fatigued_at_step = self.steps
                    self.fatigued_after_human_steps = self.human_steps
        else:
            j = self.auto_steps
            self.auto_steps += 1
            if self.fatigue == FATIGUED and self._u_recover[j] < self.human.recovery:
                self.fatigue = NORMAL
        self.steps += 1
        self.petrol += cost
        self.last_event = (who + 1, act + 1, 0 if act != PHOTO else (1 if good else 2))
        return float(cost)

    # what the arbiter plans on, and what a log records -------------------------------------
    def abstract_state(self) -> str:
        """The UAV SA-MOMDP observable-state label, e.g. ``"W2|1000"``."""
        key = (self.cell, self.mask)
        label = self._labels.get(key)
        if label is None:
            label = self._labels[key] = state_label(self.map, self.cell, self.mask)
        return label

    def true_fatigue(self) -> int:
        """Privileged: the human's current fatigue (0 normal, 1 fatigued), for an oracle."""
        return self.fatigue

    def current_profiles(self) -> dict[str, str]:
        """Privileged: every operator's true profile, ``{"human": "normal" | "fatigued",
        "auto": "nominal"}`` (recorded, and read by the oracle: the MOMDP's hidden labels
        are ``human=normal`` / ``human=fatigued``)."""
        return {"human": FATIGUE_LABELS[self.fatigue], "auto": AUTO_PROFILE}

    def episode_info(self) -> dict:
        return {
            "petrol": float(self.petrol), "steps": self.steps,
            "photos": sum(self.attempts), "good_photos": int(bin(self.mask).count("1")),
            "human_steps": self.human_steps, "auto_steps": self.auto_steps,
            "fatigue_trajectory": "".join("NF"[f] for f in self.fatigue_trajectory),
            "fatigued_at_step": self.fatigued_at_step,
            "fatigued_after_human_steps": self.fatigued_after_human_steps,
            "final_fatigue": FATIGUE_LABELS[self.fatigue],
            "completed": self.mask == 2 ** self.map.n_waypoints - 1,
            "n_f": self.params.n_f, "map": self.map.name,
        }

    # rendering ---------------------------------------------------------------------------
    def _char(self, cell) -> str:
        if cell == self.cell:
            return "U"
        w = self.map.waypoint_at(cell)
        if w is not None:
            return "*" if self.mask >> w & 1 else str(w + 1)
        return FREE if cell in self.map.free else NOFLY

    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode")
            return None
        if self.render_mode == "ansi":
            grid = "\n".join("".join(self._char((r, c)) for c in range(self.map.cols))
                             for r in range(self.map.rows))
            return (f"{grid}\nstep {self.steps}  petrol {self.petrol:g}  "
                    f"state {self.abstract_state()}  ('U' UAV, '*' photographed)")
        if self.render_mode == "human":
            self.live_view().play(self, [self.scene_frame()])
            return None
        return self._rgb()

    def _rgb(self, cell_px: int = CELL_PX, uav: tuple[float, float] | None = None,
             flash: float = 0.0) -> np.ndarray:
        """The map with the UAV at (fractional) cell ``uav`` (default: where it is) and a
        photo flash of strength ``flash`` in [0, 1] around it."""
        img = np.full((self.map.rows * cell_px, self.map.cols * cell_px, 3), 255, np.uint8)
        for r in range(self.map.rows):
            for c in range(self.map.cols):
                tile = img[r * cell_px:(r + 1) * cell_px, c * cell_px:(c + 1) * cell_px]
                w = self.map.waypoint_at((r, c))
                if (r, c) not in self.map.free:
                    tile[:] = (60, 60, 60)
                elif w is not None:
                    tile[:] = (90, 200, 90) if self.mask >> w & 1 else (90, 140, 230)
                tile[0, :] = tile[:, 0] = (180, 180, 180)
        ur, uc = self.cell if uav is None else uav
        yy, xx = np.mgrid[0:img.shape[0], 0:img.shape[1]]
        d2 = (yy - (ur + 0.5) * cell_px + 0.5) ** 2 + (xx - (uc + 0.5) * cell_px + 0.5) ** 2
        if flash > 0:
            ring = d2 <= (cell_px * 0.48) ** 2
            img[ring] = (img[ring] * (1 - flash) + 255 * flash).astype(np.uint8)
        img[d2 <= (cell_px * 0.3) ** 2] = (220, 40, 40)
        return img

    # the live window and films -----------------------------------------------------------
    FRAME_CELL_PX = 90
    STEP_SECONDS = 0.25

    def scene_frame(self) -> np.ndarray:
        """The map now, at the window's scale."""
        return self._rgb(self.FRAME_CELL_PX)

    def step_frames(self) -> list[np.ndarray]:
        """The last step at ``fps`` over ``STEP_SECONDS``: the UAV gliding to its new cell, or
        a camera flash fading out at a photo attempt."""
        who, start, act = self._last_move
        if who == ARBITER:
            return [self.scene_frame()]
        n = max(1, round(self.fps * self.STEP_SECONDS))
        frames = []
        for k in range(1, n + 1):
            t = k / n
            if act == PHOTO:
                frames.append(self._rgb(self.FRAME_CELL_PX, flash=1.0 - t * 0.9))
            else:
                pos = (start[0] + t * (self.cell[0] - start[0]),
                       start[1] + t * (self.cell[1] - start[1]))
                frames.append(self._rgb(self.FRAME_CELL_PX, uav=pos))
        return frames

    @property
    def belief_origin(self) -> tuple[float, float]:
        """Where the Foxglove scene draws the belief bars: right of the map."""
        return (self.map.cols + 1.0, -1.0)

    def scene_primitives(self) -> list:
        """The scene for Foxglove (``coop_sa.recording.foxglove``): one flat tile per cell
        (x = column, y = -row), coloured as in the window, and the UAV as a sphere above its
        cell."""
        from coop_sa.recording.foxglove import Primitive

        out = []
        for r in range(self.map.rows):
            for c in range(self.map.cols):
                w = self.map.waypoint_at((r, c))
                if (r, c) not in self.map.free:
                    colour = (0.24, 0.24, 0.24, 1.0)
                elif w is not None:
                    colour = (0.35, 0.78, 0.35, 1.0) if self.mask >> w & 1 else \
                        (0.35, 0.55, 0.9, 1.0)
                else:
                    colour = (0.95, 0.95, 0.95, 1.0)
                out.append(Primitive("cube", (c, -r, 0.0), (0.95, 0.95, 0.1), colour))
        r, c = self.cell
        out.append(Primitive("sphere", (c, -r, 0.6), (0.5, 0.5, 0.5), (0.86, 0.16, 0.16, 1.0)))
        return out

    def score(self) -> dict[str, str]:
        """What the side panel shows as the score."""
        return {"petrol": f"{self.petrol:g}", "steps": str(self.steps),
                "good photos": f"{bin(self.mask).count('1')} of {self.map.n_waypoints}",
                "photo attempts": str(sum(self.attempts)),
                "at": self.map.cell_name(self.cell)}

