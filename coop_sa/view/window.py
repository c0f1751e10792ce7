"""The pygame window of ``render_mode="human"``: the game's frames beside the side panel.

Why a module of its own: both games and both person-operators (``operators/human.py``) share one
window, one frame rate and one way to quit. A game that opens it offers the contract's
``Scene`` (``scene_frame()``, the scene now; ``step_frames()``, the animation of its last
step, one frame per tick), ``Score`` and ``LiveView``: its ``live_view()`` is the
``GameView``, which ``coop_sa.play.episode.run_episode`` subscribes to the episode's events,
so that the panel shows the arbiter's name and belief without the game holding the arbiter.

Scene pixels are window pixels (the scene is drawn at the window's top left, unscaled), so a
person-operator can map mouse positions with the game's own pixel <-> world transform.
Closing the window or pressing Esc raises ``coop_sa.errors.SessionAborted`` from whatever
call was waiting. pygame is imported only here, and only when a window is opened.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from coop_sa.errors import DisplayError, PluginError, SessionAborted
from coop_sa.view.panel import PanelState, compose, draw_panel

FPS = 30
QUIT_HINT = "Esc or closing the window quits"


def _pygame():
    try:
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame
    except ImportError:
        raise PluginError("a game window (render_mode='human', human-mouse, human-keys) needs "
                          "pygame: pip install 'coop-sa[render]'") from None
    return pygame


def require_display() -> None:
    """Fail with one line (``DisplayError``) unless a window can be opened here."""
    pygame = _pygame()
    driver = os.environ.get("SDL_VIDEODRIVER", "")
    if not driver and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        raise DisplayError("no display to open the game window on (DISPLAY is not set); run "
                           "on a desktop, or on a virtual screen: xvfb-run -a coop-sa play ...")
    try:
        pygame.display.init()
    except pygame.error as exc:
        raise DisplayError(f"cannot open a window ({exc}); run on a desktop, or on a virtual "
                           "screen: xvfb-run -a coop-sa play ...") from None


class Window:
    """One pygame window at a steady frame rate; ``show`` blits a frame and returns the input
    events of that tick (quitting raises ``SessionAborted``)."""

    def __init__(self, title: str, fps: int = FPS):
        require_display()
        self.pygame = _pygame()
        self.title = title
        self.fps = fps
        self.surface = None
        self.clock = self.pygame.time.Clock()

    def _ensure(self, size: tuple[int, int]) -> None:
        pg = self.pygame
        if not pg.display.get_init():
            pg.display.init()
        if self.surface is None or pg.display.get_surface() is None \
                or self.surface.get_size() != size:
            self.surface = pg.display.set_mode(size)
            pg.display.set_caption(self.title)

    def set_caption(self, text: str) -> None:
        """The window title (tests wait on it: it says when the person is to act)."""
        if text != self.title:
            self.title = text
            if self.surface is not None:
                self.pygame.display.set_caption(text)

    def show(self, frame: np.ndarray) -> list[Any]:
        """Blit ``frame``, wait for the next tick, and return this tick's input events."""
        pg = self.pygame
        self._ensure((frame.shape[1], frame.shape[0]))
        pg.surfarray.blit_array(self.surface, frame.swapaxes(0, 1))
        pg.display.flip()
        self.clock.tick(self.fps)
        events = []
        for event in pg.event.get():
            if event.type == pg.QUIT or (event.type == pg.KEYDOWN and event.key == pg.K_ESCAPE):
                raise SessionAborted("the window was closed")
            events.append(event)
        return events

    def screenshot(self) -> np.ndarray:
        """What the window shows now, as an (H, W, 3) uint8 array."""
        return self.pygame.surfarray.array3d(self.pygame.display.get_surface()).swapaxes(0, 1)

    def close(self) -> None:
        if self.surface is not None:
            self.pygame.display.quit()
            self.surface = None


class GameView:
    """A game's live view: its frames and the panel, in one ``Window`` opened on first use.

    A subscriber of the episode loop: the reset event gives the arbiter's name and belief,
    every step event the belief after it, so that what the panel shows is the arbiter's as
    the game draws (the game draws during its steps)."""

    def __init__(self, game: str, fps: int = FPS):
        self.game = game
        self.fps = fps
        self.window: Window | None = None
        self.chooser = ""                           # the arbiter's name
        self.belief: dict[str, float] | None = None   # its belief after the last event

    def on_reset(self, start: Any) -> None:
        self.chooser = getattr(start.arbiter, "name", "")
        self.belief = start.belief

    def on_step(self, step: Any) -> None:
        self.belief = step.belief

    def panel(self, env: Any, turn: str | None = None, hint: str | None = None) -> PanelState:
        return PanelState(game=self.game, turn=turn or env.agent_selection,
                          chooser=self.chooser, score=env.score(),
                          belief=self.belief or None, hint=QUIT_HINT if hint is None else hint)

    def open(self) -> Window:
        """The window, opened on first use."""
        if self.window is None:
            self.window = Window(f"coop-sa: {self.game}", self.fps)
        return self.window

    def play(self, env: Any, frames: list[np.ndarray], turn: str | None = None) -> None:
        """Show ``frames`` (all of one size) one per tick, with the panel as it is now."""
        window = self.open()
        window.set_caption(f"coop-sa: {self.game}")
        if not frames:
            return
        panel = draw_panel(self.panel(env, turn), frames[0].shape[0])
        for frame in frames:
            window.show(compose(frame, panel))

    def show(self, image: np.ndarray, caption: str) -> list[Any]:
        """One tick of a person's turn: ``image`` (a frame beside its panel, ``compose``) and
        a caption; the input events."""
        window = self.open()
        window.set_caption(caption)
        return window.show(image)

    def close(self) -> None:
        if self.window is not None:
            self.window.close()
            self.window = None


class Windowed:
    """What a game with a live window shares (mix into its AEC env before ``AECEnv``): the
    window (the contract's ``LiveView``), opened on first use and closed by ``close()``. The
    game sets ``title``, ``fps`` and ``render_mode``."""

    title = "coop-sa"
    fps = FPS
    _view: GameView | None = None

    def live_view(self) -> GameView:
        """The window's view (made on first use): the loop subscribes it in human mode."""
        if self._view is None:
            self._view = GameView(self.title, self.fps)
        return self._view

    def show_step(self, turn: str | None = None) -> None:
        """With ``render_mode="human"``, play ``step_frames()`` (the last step, or the scene
        after a reset or an arbiter's choice) in the window; the panel says ``turn``."""
        if self.render_mode == "human":
            self.live_view().play(self, self.step_frames(), turn=turn)

    def close(self) -> None:
        if self._view is not None:
            self._view.close()
            self._view = None
