"""The side panel a person sees beside a game: whose turn, who chose it, the score, the belief.

Why one module: the live window (``coop_sa.view.window``), ``play --render`` and ``replay --render``
all draw the same panel, so a recorded episode looks exactly like the session that made it.
The panel is drawn with Pillow into a numpy array; it knows no game: a game gives its score
as ``score() -> {name: text}`` and the belief is whatever ``label -> probability`` dict the
arbiter keeps (``Arbiter.belief``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from PIL import Image, ImageDraw, ImageFont

WIDTH = 260
MIN_HEIGHT = 360
BACKGROUND, INK, FAINT = (245, 245, 240), (20, 20, 20), (110, 110, 110)
BAR, BAR_BACK = (60, 110, 200), (215, 220, 230)


@dataclass
class PanelState:
    """What the panel shows at one moment."""

    game: str = ""
    turn: str = ""                      # the agent acting (or about to act)
    chooser: str = ""                   # the arbiter that put it in control
    score: dict[str, str] = field(default_factory=dict)
    belief: dict[str, float] | None = None
    hint: str = ""                      # a line for the person, e.g. how to act or quit


def _font(size: int) -> ImageFont.ImageFont:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1 has one bitmap size
        return ImageFont.load_default()


def draw_panel(state: PanelState, height: int = MIN_HEIGHT) -> np.ndarray:
    """The panel as an (height, WIDTH, 3) uint8 array."""
    img = Image.new("RGB", (WIDTH, max(height, MIN_HEIGHT)), BACKGROUND)
    d = ImageDraw.Draw(img)
    big, small = _font(16), _font(13)
    y = 8
    d.text((10, y), state.game, fill=INK, font=big)
    y += 28
    d.text((10, y), f"turn: {state.turn}", fill=INK, font=small)
    y += 18
    if state.chooser:
        d.text((10, y), f"chosen by: {state.chooser}", fill=INK, font=small)
        y += 18
    y += 6
    for name, value in state.score.items():
        d.text((10, y), f"{name}: {value}", fill=INK, font=small)
        y += 18
    y += 8
    d.text((10, y), "arbiter's belief", fill=INK, font=big)
    y += 24
    if not state.belief:
        d.text((10, y), "(this arbiter keeps none)", fill=FAINT, font=small)
        y += 18
    else:
        for label, p in state.belief.items():
            p = min(max(float(p), 0.0), 1.0)
            d.text((10, y), f"{label}  {p:.2f}", fill=INK, font=small)
            y += 16
            d.rectangle([10, y, WIDTH - 10, y + 10], fill=BAR_BACK)
            d.rectangle([10, y, 10 + int(round(p * (WIDTH - 20))), y + 10], fill=BAR)
            y += 18
    if state.hint:
        lines = state.hint.split("\n")
        y = img.height - 8 - 16 * len(lines)
        for line in lines:
            d.text((10, y), line, fill=FAINT, font=small)
            y += 16
    return np.asarray(img)


def compose(scene: np.ndarray, panel: np.ndarray) -> np.ndarray:
    """The scene with ``panel`` (``draw_panel(state, scene height)``, drawn once for all the
    frames it goes with) on its right, the shorter of the two padded below."""
    height = max(scene.shape[0], panel.shape[0])
    out = np.full((height, scene.shape[1] + WIDTH, 3), BACKGROUND, dtype=np.uint8)
    out[:scene.shape[0], :scene.shape[1]] = scene
    out[:panel.shape[0], scene.shape[1]:] = panel
    return out
