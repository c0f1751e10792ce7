"""Episodes as films: frames (scene + side panel) written to an animated GIF or an MP4.

A ``Film`` is a subscriber of the episode loop: ``play --render`` subscribes it to the live
episode, ``replay --render`` to the replayed one (whose arbiter repeats the recorded
beliefs), so a watched episode looks like the live one frame for frame. It reads the game
through the contract's ``Scene`` and ``Score``; a game without a scene cannot be filmed,
and ``check_filmable`` says so in one line. GIF needs only Pillow; MP4 uses imageio with
the ffmpeg binary that the ``imageio-ffmpeg`` wheel ships (``pip install
'coop-sa[render]'``), so no system install is needed.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from coop_sa.errors import CoopSAError, ParameterError, PluginError
from coop_sa.play import registry
from coop_sa.play.contract import ARBITER, Scene, Score, missing
from coop_sa.view.panel import PanelState, compose, draw_panel

FORMATS = (".gif", ".mp4")


def check_output(path: str | Path, fps: float) -> Path:
    """The film's path, or a one-line error for an unknown format or frame rate."""
    out = Path(path)
    if out.suffix.lower() not in FORMATS:
        raise ParameterError(f"{out}: a film must end in {' or '.join(FORMATS)}")
    if not 0 < fps <= 100:
        raise ParameterError(f"--fps must be in (0, 100], got {fps}")
    return out


def _lacks(env: Any) -> list[str]:
    return [m for part in (Scene, Score) for m in missing(env, part)]


def _cannot(game: str, lacks: list[str]) -> ParameterError:
    return ParameterError(f"game {game!r} cannot be filmed: it draws no scene (it lacks "
                          f"{', '.join(lacks)} of coop_sa.play.contract.Scene and Score)")


def check_filmable(game: str, game_args: dict) -> bool:
    """One line (``ParameterError``) unless the game ``game`` offers the contract's ``Scene``
    and ``Score`` (it is built once, with ``game_args``, to be asked); whether it takes
    ``fps=``: a game whose metadata declares a frame rate (PettingZoo's ``render_fps``)
    draws ``step_frames()`` at the rate it is given."""
    env = registry.build("games", game, game_args)
    lacks = _lacks(env)
    takes_fps = "render_fps" in getattr(env.unwrapped, "metadata", {})
    env.close()
    if lacks:
        raise _cannot(game, lacks)
    return takes_fps


def filming_game(game: str, game_args: dict, fps: float) -> Any:
    """The game ``game`` built with ``game_args`` to be filmed (``render_mode="rgb_array"``,
    and ``fps`` if it takes one), or one line saying it cannot be (``check_filmable``)."""
    view: dict[str, Any] = {"render_mode": "rgb_array"}
    if check_filmable(game, game_args):
        view["fps"] = max(1, round(fps))
    return registry.build("games", game, {**game_args, **view})


class Film:
    """Frames of one episode, all of one size; as a subscriber of the episode loop, every
    step of the episode beside the panel (``chooser``: the arbiter's name there)."""

    def __init__(self, chooser: str = "") -> None:
        self.frames: list[np.ndarray] = []
        self.chooser = chooser
        self.env: Any = None
        self.belief: dict | None = None   # the belief after the last step

    def on_reset(self, start: Any) -> None:
        lacks = _lacks(start.env)
        if lacks:
            raise _cannot(type(start.env.unwrapped).__name__, lacks)
        self.env, self.belief = start.env, start.belief

    def on_step(self, step: Any) -> None:
        self.add_game_step(self.env, step.agent, self.chooser, self.belief, step.belief)
        self.belief = step.belief

    def add(self, frame: np.ndarray) -> None:
        self.frames.append(np.ascontiguousarray(frame, dtype=np.uint8))

    def add_step(self, scenes: list[np.ndarray], state: PanelState,
                 after: PanelState | None = None) -> None:
        """The animation of one step (frames of one size) beside the panel ``state`` (its
        last frame beside ``after``, the panel once the step is done, if given)."""
        if not scenes:
            return
        height = scenes[0].shape[0]
        panel = draw_panel(state, height)
        last = panel if after is None else draw_panel(after, height)
        for k, scene in enumerate(scenes):
            self.add(compose(scene, last if k == len(scenes) - 1 else panel))

    def add_game_step(self, env: Any, turn: str, chooser: str, before: dict | None,
                      after: dict | None) -> None:
        """A game's last step (``env.unwrapped.step_frames()``), the panel showing the belief
        ``before`` it and, on the last frame, ``after`` it. Call it after the arbiter's
        steps too (they change no scene): the first call adds the scene as it starts."""
        base = env.unwrapped
        state = PanelState(game=getattr(base, "title", ""), turn=turn, chooser=chooser,
                           score=base.score(), belief=before)
        if not self.frames:
            self.add_step([base.scene_frame()], state)
        if turn != ARBITER:
            self.add_step(base.step_frames(), state, replace(state, belief=after))

    def save(self, path: str | Path, fps: float) -> Path:
        out = check_output(path, fps)
        if not self.frames:
            raise CoopSAError(f"{out}: no frames to write")
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            if out.suffix.lower() == ".gif":
                self._gif(out, fps)
            else:
                self._mp4(out, fps)
        except OSError as exc:
            raise CoopSAError(f"cannot write {out}: {exc.strerror or exc}") from None
        return out

    def _gif(self, out: Path, fps: float) -> None:
        from PIL import Image

        images = [Image.fromarray(f) for f in self.frames]
        images[0].save(out, save_all=True, append_images=images[1:],
                       duration=max(10, int(round(1000 / fps))), loop=0)

    def _mp4(self, out: Path, fps: float) -> None:
        try:
            import imageio.v2 as imageio
            import imageio_ffmpeg  # noqa: F401 - the ffmpeg binary imageio uses
        except ImportError:
            raise PluginError("MP4 needs imageio and imageio-ffmpeg: pip install "
                              "'coop-sa[render]' (or write a .gif)") from None
        h, w = self.frames[0].shape[:2]
        with imageio.get_writer(out, fps=fps, codec="libx264", macro_block_size=1,
                                ffmpeg_log_level="error") as writer:
            for f in self.frames:
                writer.append_data(f[: h - h % 2, : w - w % 2])
