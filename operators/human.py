"""A person as an operator: ``human-mouse`` (Angry Birds) and ``human-keys`` (UAV).

Why operators: a person then plugs in wherever a policy does (``--unknown human-mouse``,
``--op human_0=human-keys``), is recorded like any other operator, and the arbiter learns
about them from what they do. Each reads its input from the game's own window
(``render_mode="human"``, ``coop_sa.view.window``), which ``coop-sa play`` opens when a person
plays; while it waits the window keeps drawing at its steady frame rate, with the side panel
(the arbiter's belief, as the episode's events left it) and a one-line hint. The window
title says "your turn" while a person is to act.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from coop_sa.errors import ParameterError
from coop_sa.play.agents import OperatorPolicy
from coop_sa.view.panel import compose, draw_panel

MAX_PULL = 3.0        # world units of pull back that give full power
GRAB_RADIUS = 28      # pixels around the slingshot where a press grabs the bird
MIN_POWER = 0.05      # a release with less pull than this cancels the drag


def launch_from_pull(sling: tuple[float, float], pull: tuple[float, float]
                     ) -> tuple[float, float]:
    """(angle in degrees, power) of a bird pulled back from ``sling`` to ``pull``: it flies
    the opposite way, with power proportional to the pull (``MAX_PULL`` is full power), as in
    the real game. The angle is clipped to the launch bounds."""
    from games.angry_birds.ballistics import ANGLE_MAX, ANGLE_MIN

    dx, dy = sling[0] - pull[0], sling[1] - pull[1]
    angle = math.degrees(math.atan2(dy, dx))
    power = min(math.hypot(dx, dy) / MAX_PULL, 1.0)
    return min(max(angle, ANGLE_MIN), ANGLE_MAX), power


def _clip_pull(sling: tuple[float, float], at: tuple[float, float]) -> tuple[float, float]:
    dx, dy = at[0] - sling[0], at[1] - sling[1]
    r = math.hypot(dx, dy)
    if r <= MAX_PULL:
        return at
    return sling[0] + dx * MAX_PULL / r, sling[1] + dy * MAX_PULL / r


class _Person(OperatorPolicy):
    """What both person-operators share: the game whose window they play in, handed over by
    ``attach_window`` (``coop_sa.play.episode.run_episode`` calls it after each reset)."""

    needs_window = True

    def attach_window(self, env: Any) -> None:
        base = env.unwrapped
        if getattr(base, "render_mode", None) != "human":
            raise ParameterError(f"{self.name} needs the game's window: build the game with "
                                 "render_mode='human' (coop-sa play does)")
        self.env = base

    def _done(self, action: Any) -> Any:
        """The person has acted: the title stops saying "your turn" at once (the game may
        compute a while before the next frame)."""
        window = self.env.live_view().open()
        window.set_caption(f"coop-sa: {self.env.live_view().game}")
        window.pygame.event.pump()
        return action

    def _panel(self, hint: str, height: int) -> np.ndarray:
        """The side panel as it is now, with ``hint`` (nothing else in it changes while the
        person acts)."""
        return draw_panel(self.env.live_view().panel(self.env, hint=hint), height)

    def _tick(self, image: np.ndarray) -> list[Any]:
        view = self.env.live_view()
        return view.show(image, f"coop-sa: {view.game} - your turn")


class HumanMouse(_Person):
    """Angry Birds: press on the bird in the slingshot, drag it back and release. The pull's
    direction and length give the angle and power; no launch noise is added."""

    name = "human-mouse"
    HINT = "drag the bird back from the\nslingshot and release to shoot\nEsc quits"

    def act(self, observation: Any) -> tuple[float, float]:
        from games.angry_birds.render import View

        pg = self.env.live_view().open().pygame
        view = View(self.env.render_size)
        sling = tuple(float(v) for v in self.env.level.slingshot)
        panel = self._panel(self.HINT, self.env.render_size[1])
        pull = shown = None
        while True:
            at = pull if pull is not None else sling
            if at != shown:     # the scene is drawn again only when the bird moves
                image, shown = compose(self.env.scene_frame(pull=at), panel), at
            for event in self._tick(image):
                if event.type == pg.MOUSEBUTTONDOWN and event.button == 1:
                    su, sv = view.px(*sling)
                    if math.hypot(event.pos[0] - su, event.pos[1] - sv) <= GRAB_RADIUS:
                        pull = _clip_pull(sling, view.world(*event.pos))
                elif event.type == pg.MOUSEMOTION and pull is not None:
                    pull = _clip_pull(sling, view.world(*event.pos))
                elif event.type == pg.MOUSEBUTTONUP and event.button == 1 and pull is not None:
                    angle, power = launch_from_pull(sling, _clip_pull(
                        sling, view.world(*event.pos)))
                    pull = None
                    if power >= MIN_POWER:
                        return self._done((angle, power))


class HumanKeys(_Person):
    """UAV: the arrow keys fly one cell north/east/south/west, space takes a photo (at an
    unphotographed waypoint). Keys the map does not allow here are ignored, with a note."""

    name = "human-keys"
    HINT = "arrows move, space takes a photo\nEsc quits"

    def act(self, observation: Any) -> int:
        from games.uav.world import ACTION_NAMES, PHOTO

        pg = self.env.live_view().open().pygame
        keys = {pg.K_UP: 0, pg.K_RIGHT: 1, pg.K_DOWN: 2, pg.K_LEFT: 3, pg.K_SPACE: PHOTO}
        mask = observation["action_mask"]
        hint = self.HINT
        frame = self.env.scene_frame()
        shown = None
        while True:
            if hint != shown:   # the panel is drawn again only when the hint changes
                image, shown = compose(frame, self._panel(hint, frame.shape[0])), hint
            for event in self._tick(image):
                if event.type != pg.KEYDOWN or event.key not in keys:
                    continue
                action = keys[event.key]
                if mask[action]:
                    return self._done(action)
                what = "take a photo" if action == PHOTO else f"fly {ACTION_NAMES[action]}"
                hint = f"cannot {what} here\n" + self.HINT
