"""Drawing the Angry Birds scene as an RGB array (Pillow), or as Foxglove primitives; the
window is ``coop_sa.view.window``."""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw

from coop_sa.recording.foxglove import Primitive
from games.angry_birds.physics import BIRD_RADIUS, Scene
from games.angry_birds.pieces import (
    BLOCK_TYPE_NAMES,
    BLOCK_TYPES,
    GROUND_Y,
    MATERIAL_NAMES,
    PIG_TYPE_NAMES,
    PIG_TYPES,
    TNT_SIZE,
    Level,
)

VIEW = (-10.0, 15.0, -4.2, 9.9)   # x0, x1, y0, y1 in world units
COLOURS = {"ice": (150, 210, 240), "wood": (180, 120, 60), "stone": (130, 130, 130)}
SKY, GROUND, PIG, TNT, PLATFORM, PATH = (200, 230, 255), (90, 160, 70), (80, 200, 60), \
    (220, 60, 40), (90, 90, 90), (230, 40, 40)
SLING, BAND, BIRD = (100, 60, 20), (60, 30, 10), (200, 20, 30)


def _box(cx, cy, w, h, angle):
    c, s = math.cos(angle), math.sin(angle)
    return [(cx + c * x - s * y, cy + s * x + c * y)
            for x, y in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2))]


def _triangle(cx, cy, w, h, angle):
    c, s = math.cos(angle), math.sin(angle)
    return [(cx + c * x - s * y, cy + s * x + c * y)
            for x, y in ((-w / 2, -h / 2), (w / 2, -h / 2), (-w / 2, h / 2))]


class View:
    """The world <-> pixel transform of a frame of ``size`` (pixels, y down)."""

    def __init__(self, size: tuple[int, int] = (640, 360)):
        self.size = size
        x0, x1, y0, y1 = VIEW
        self.sx = size[0] / (x1 - x0)
        self.sy = size[1] / (y1 - y0)

    def px(self, x: float, y: float) -> tuple[float, float]:
        return ((x - VIEW[0]) * self.sx, self.size[1] - (y - VIEW[2]) * self.sy)

    def world(self, u: float, v: float) -> tuple[float, float]:
        return (VIEW[0] + u / self.sx, VIEW[2] + (self.size[1] - v) / self.sy)


def _pieces(level: Level, scene: Scene):
    """Every platform, block, TNT box and pig, in drawing order, as (kind, x, y, width,
    height, angle in radians, colour, outlined); kind is a block's (``rect``, ``triangle`` or
    ``circle``, whose width and height are its diameter)."""
    for p in level.platforms:
        yield "rect", p.x, p.y, p.width, p.height, math.radians(p.rotation), PLATFORM, False
    for row in scene.blocks:
        kind, w, h = BLOCK_TYPES[BLOCK_TYPE_NAMES[int(row[0])]]
        yield kind, row[2], row[3], w, h, row[4], COLOURS[MATERIAL_NAMES[int(row[1])]], True
    for row in scene.tnt:
        yield "rect", row[0], row[1], TNT_SIZE, TNT_SIZE, row[2], TNT, False
    for row in scene.pigs:
        d = 2 * PIG_TYPES[PIG_TYPE_NAMES[int(row[0])]]
        yield "circle", row[1], row[2], d, d, 0.0, PIG, True


def draw(level: Level, scene: Scene, trajectory: np.ndarray | None = None,
         size: tuple[int, int] = (640, 360), caption: str = "",
         bird: tuple[float, float] | None = None,
         pull: tuple[float, float] | None = None) -> np.ndarray:
    """The scene as an (H, W, 3) uint8 array: with the last bird's path if given, the bird
    in flight at ``bird``, or a bird pulled back to ``pull`` in the slingshot's band."""
    view = View(size)
    px = view.px
    x0, x1, y0, _ = VIEW
    img = Image.new("RGB", size, SKY)
    d = ImageDraw.Draw(img)
    d.rectangle([px(x0, GROUND_Y), px(x1, y0)], fill=GROUND)
    for kind, x, y, w, h, a, colour, outlined in _pieces(level, scene):
        outline = (0, 0, 0) if outlined else None
        if kind == "circle":
            r = w / 2
            d.ellipse([px(x - r, y + r), px(x + r, y - r)], fill=colour, outline=outline)
        else:
            pts = (_triangle if kind == "triangle" else _box)(x, y, w, h, a)
            d.polygon([px(*q) for q in pts], fill=colour, outline=outline)
    sling = level.slingshot
    d.line([px(sling[0], GROUND_Y), px(*sling)], fill=SLING, width=5)
    if trajectory is not None and len(trajectory) > 1:
        d.line([px(x, y) for x, y in trajectory], fill=PATH, width=2)
    if pull is not None:
        d.line([px(*sling), px(*pull)], fill=BAND, width=3)
    at = pull if pull is not None else bird
    if at is not None:
        r = BIRD_RADIUS
        d.ellipse([px(at[0] - r, at[1] + r), px(at[0] + r, at[1] - r)], fill=BIRD,
                  outline=(0, 0, 0))
    if caption:
        d.text((6, 4), caption, fill=(0, 0, 0))
    return np.asarray(img)


def _rgba(c: tuple[int, int, int]) -> tuple[float, float, float, float]:
    return (c[0] / 255, c[1] / 255, c[2] / 255, 1.0)


def primitives(level: Level, scene: Scene) -> list[Primitive]:
    """The scene for Foxglove (``coop_sa.recording.foxglove``): the 2-D world on the x-z
    plane, bodies 1 deep; the ground (as wide as ``VIEW``), slingshot, platforms, blocks and
    TNT as boxes, pigs and round blocks as spheres."""
    x0, x1 = VIEW[0], VIEW[1]
    out = [Primitive("cube", ((x0 + x1) / 2, 0.0, GROUND_Y - 0.25), (x1 - x0, 2.0, 0.5),
                     _rgba(GROUND))]
    sx, sy = level.slingshot
    out.append(Primitive("cube", (sx, 0.0, (sy + GROUND_Y) / 2), (0.15, 0.15, sy - GROUND_Y),
                         _rgba(SLING)))
    for kind, x, y, w, h, a, colour, _ in _pieces(level, scene):
        if kind == "circle":
            out.append(Primitive("sphere", (x, 0.0, y), (w, w, w), _rgba(colour)))
        else:
            out.append(Primitive("cube", (x, 0.0, y), (w, 1.0, h), _rgba(colour), -float(a),
                                 "y"))
    return out
