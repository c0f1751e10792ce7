"""Drawing the Angry Birds scene: an RGB array (Pillow) and an optional pygame window."""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw

from coop_sa.errors import PluginError
from games.angry_birds.levels import (
    BLOCK_TYPE_NAMES,
    BLOCK_TYPES,
    GROUND_Y,
    MATERIAL_NAMES,
    PIG_TYPE_NAMES,
    PIG_TYPES,
    TNT_SIZE,
    Level,
)
from games.angry_birds.physics import Scene

VIEW = (-10.0, 15.0, -4.2, 9.9)   # x0, x1, y0, y1 in world units
COLOURS = {"ice": (150, 210, 240), "wood": (180, 120, 60), "stone": (130, 130, 130)}
SKY, GROUND, PIG, TNT, PLATFORM, PATH = (200, 230, 255), (90, 160, 70), (80, 200, 60), \
    (220, 60, 40), (90, 90, 90), (230, 40, 40)


def _box(cx, cy, w, h, angle):
    c, s = math.cos(angle), math.sin(angle)
    return [(cx + c * x - s * y, cy + s * x + c * y)
            for x, y in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2))]


def _triangle(cx, cy, w, h, angle):
    c, s = math.cos(angle), math.sin(angle)
    return [(cx + c * x - s * y, cy + s * x + c * y)
            for x, y in ((-w / 2, -h / 2), (w / 2, -h / 2), (-w / 2, h / 2))]


def draw(level: Level, scene: Scene, trajectory: np.ndarray | None = None,
         size: tuple[int, int] = (640, 360), caption: str = "") -> np.ndarray:
    """The scene as an (H, W, 3) uint8 array, with the last bird's path if given."""
    width, height = size
    x0, x1, y0, y1 = VIEW
    sx = width / (x1 - x0)
    sy = height / (y1 - y0)

    def px(x, y):
        return ((x - x0) * sx, height - (y - y0) * sy)

    img = Image.new("RGB", size, SKY)
    d = ImageDraw.Draw(img)
    d.rectangle([px(x0, GROUND_Y), px(x1, y0)], fill=GROUND)
    for p in level.platforms:
        d.polygon([px(*q) for q in _box(p.x, p.y, p.width, p.height,
                                        math.radians(p.rotation))], fill=PLATFORM)
    for row in scene.blocks:
        kind, w, h = BLOCK_TYPES[BLOCK_TYPE_NAMES[int(row[0])]]
        colour = COLOURS[MATERIAL_NAMES[int(row[1])]]
        x, y, a = row[2], row[3], row[4]
        if kind == "circle":
            r = w / 2
            d.ellipse([px(x - r, y + r), px(x + r, y - r)], fill=colour, outline=(0, 0, 0))
        else:
            pts = (_triangle if kind == "triangle" else _box)(x, y, w, h, a)
            d.polygon([px(*q) for q in pts], fill=colour, outline=(0, 0, 0))
    for row in scene.tnt:
        d.polygon([px(*q) for q in _box(row[0], row[1], TNT_SIZE, TNT_SIZE, row[2])], fill=TNT)
    for row in scene.pigs:
        r = PIG_TYPES[PIG_TYPE_NAMES[int(row[0])]]
        d.ellipse([px(row[1] - r, row[2] + r), px(row[1] + r, row[2] - r)], fill=PIG,
                  outline=(0, 0, 0))
    sling = level.slingshot
    d.line([px(sling[0], GROUND_Y), px(*sling)], fill=(100, 60, 20), width=4)
    if trajectory is not None and len(trajectory) > 1:
        d.line([px(x, y) for x, y in trajectory], fill=PATH, width=2)
    if caption:
        d.text((6, 4), caption, fill=(0, 0, 0))
    return np.asarray(img)


def save_gif(frames: list[np.ndarray], path: str, fps: int = 2) -> None:
    """Write frames to an animated GIF."""
    images = [Image.fromarray(f) for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps),
                   loop=0)


def show(frame: np.ndarray, window, fps: int):
    """Blit a frame to a pygame window (opened on first use)."""
    try:
        import pygame
    except ImportError:
        raise PluginError("render_mode='human' needs pygame: pip install 'coop-sa[render]'")\
            from None
    if window is None:
        pygame.init()
        window = pygame.display.set_mode((frame.shape[1], frame.shape[0]))
        pygame.display.set_caption("coop-sa: Angry Birds")
    surface = pygame.surfarray.make_surface(frame.swapaxes(0, 1))
    window.blit(surface, (0, 0))
    pygame.event.pump()
    pygame.display.flip()
    pygame.time.Clock().tick(fps)
    return window


def close_window() -> None:
    import pygame

    pygame.display.quit()
    pygame.quit()
