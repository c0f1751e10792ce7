"""Channels that Foxglove's viewer understands, written beside a recording (``--foxglove``).

Why: a user opens a log in Foxglove and scrubs through an episode in its 3D panel, with the
arbiter's belief in a Plot panel, instead of reading JSON. Two channels, JSON-encoded:

- ``/foxglove/scene``: one ``foxglove.SceneUpdate`` at the start and after every operator
  step with the game's scene, frame ``world``, z up. A game gives its scene as
  ``scene_primitives()`` (the contract's ``FoxgloveScene``): a list of ``Primitive`` boxes
  and spheres (Angry Birds: bodies on the ground plane; UAV: the grid's cells and the UAV).
  The belief is drawn in the scene too, as bars.
- ``/foxglove/belief``: ``coop_sa.BeliefPlot`` messages, ``{"timestamp", "step", "p": {label:
  probability}}`` with labels made path-safe (``human=normal`` -> ``human_normal``), so a
  Plot panel plots ``/foxglove/belief.p.human_normal``.

``FoxgloveChannels`` writes them, a subscriber of the episode loop beside the recorder's.
The ``foxglove.SceneUpdate`` JSON schema stored with the channel is Foxglove's own, copied
from their ``@foxglove/schemas`` package (MIT) into ``coop_sa/recording/foxglove_schemas/``.
"""

from __future__ import annotations

import json
import math
import re
import time
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

from coop_sa.play.contract import ARBITER, FoxgloveScene, offers
from coop_sa.recording.format import dumps

SCENE_TOPIC, BELIEF_TOPIC = "/foxglove/scene", "/foxglove/belief"
FRAME = "world"
_SCHEMA_DIR = Path(__file__).parent / "foxglove_schemas"

BELIEF_SCHEMA = {
    "title": "coop_sa.BeliefPlot", "type": "object",
    "description": "The arbiter's belief over hidden profiles after a step, for plotting",
    "properties": {
        "timestamp": {"type": "object", "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}},
            "required": ["sec", "nsec"]},
        "step": {"type": "integer"},
        "p": {"type": "object", "additionalProperties": {"type": "number"}},
        "labels": {"type": "object", "additionalProperties": {"type": "string"}}},
    "required": ["timestamp", "step", "p", "labels"]}


@dataclass(frozen=True)
class Primitive:
    """A box (``cube``) or ``sphere`` centred at ``centre`` with edge lengths ``size``,
    turned by ``angle`` radians about ``axis`` (``"z"``, or ``"y"`` for a 2-D game drawn on
    the x-z plane), colour ``rgba`` in [0, 1]."""

    kind: str
    centre: tuple[float, float, float]
    size: tuple[float, float, float]
    rgba: tuple[float, float, float, float]
    angle: float = 0.0
    axis: str = "z"


@cache
def scene_schema() -> dict:
    """Foxglove's official JSON schema of ``foxglove.SceneUpdate``."""
    return json.loads((_SCHEMA_DIR / "SceneUpdate.json").read_text(encoding="utf-8"))


@cache
def _channels() -> dict[str, tuple[str, bytes]]:
    """topic -> (schema name, JSON schema serialised) of the Foxglove channels, once per
    process (the scene schema is 37 KB)."""
    return {SCENE_TOPIC: ("foxglove.SceneUpdate", dumps(scene_schema())),
            BELIEF_TOPIC: ("coop_sa.BeliefPlot", dumps(BELIEF_SCHEMA))}


def stamp(time_ns: int) -> dict[str, int]:
    return {"sec": int(time_ns // 1_000_000_000), "nsec": int(time_ns % 1_000_000_000)}


def _rgb(rgba) -> dict[str, float]:
    return {"r": float(rgba[0]), "g": float(rgba[1]), "b": float(rgba[2]), "a": float(rgba[3])}


def _pose(centre, angle: float = 0.0, axis: str = "z") -> dict:
    half = angle / 2
    q = {"x": 0.0, "y": 0.0, "z": 0.0, "w": math.cos(half)}
    q[axis] = math.sin(half)
    return {"position": {"x": float(centre[0]), "y": float(centre[1]), "z": float(centre[2])},
            "orientation": q}


def _entity(entity_id: str, time_ns: int, prims: list[Primitive],
            texts: list[dict] | None = None) -> dict:
    shapes: dict[str, list[dict]] = {"cube": [], "sphere": []}
    for p in prims:
        shapes[p.kind].append({"pose": _pose(p.centre, p.angle, p.axis),
                               "size": {"x": float(p.size[0]), "y": float(p.size[1]),
                                        "z": float(p.size[2])},
                               "color": _rgb(p.rgba)})
    return {"timestamp": stamp(time_ns), "frame_id": FRAME, "id": entity_id,
            "lifetime": {"sec": 0, "nsec": 0}, "frame_locked": False, "metadata": [],
            "arrows": [], "cubes": shapes["cube"], "spheres": shapes["sphere"],
            "cylinders": [], "lines": [], "triangles": [], "texts": texts or [],
            "models": []}


def _text(text: str, at: tuple[float, float, float], size: float = 14.0) -> dict:
    return {"pose": _pose(at), "billboard": True, "font_size": size,
            "scale_invariant": True, "color": _rgb((0.1, 0.1, 0.1, 1.0)), "text": text}


def belief_bars(belief: dict[str, float] | None, origin: tuple[float, float]) -> tuple[
        list[Primitive], list[dict]]:
    """The belief as upright bars (height = probability x 2) from ``origin``, labelled."""
    prims, texts = [], []
    for k, (label, p) in enumerate((belief or {}).items()):
        x = origin[0] + 0.8 * k
        h = max(float(p), 1e-3) * 2.0
        prims.append(Primitive("cube", (x, origin[1], h / 2), (0.5, 0.5, h),
                               (0.25, 0.45, 0.8, 1.0)))
        texts.append(_text(f"{label} {float(p):.2f}", (x, origin[1], h + 0.3)))
    return prims, texts


def scene_update(base: Any, belief: dict[str, float] | None, step: int, time_ns: int) -> dict:
    """A ``foxglove.SceneUpdate`` of the game's scene and the belief, replacing the last."""
    prims = list(base.scene_primitives())
    origin = getattr(base, "belief_origin", (0.0, -2.0))
    bars, texts = belief_bars(belief, origin)
    texts.append(_text(f"step {step}", (origin[0], origin[1] - 0.8, 0.0)))
    return {"deletions": [], "entities": [_entity("scene", time_ns, prims),
                                          _entity("belief", time_ns, bars, texts)]}


def belief_plot(belief: dict[str, float] | None, step: int, time_ns: int) -> dict:
    """A ``coop_sa.BeliefPlot`` message: the belief with path-safe keys."""
    safe = {re.sub(r"[^A-Za-z0-9_]", "_", str(k)): str(k) for k in (belief or {})}
    by_label = {v: k for k, v in safe.items()}
    return {"timestamp": stamp(time_ns), "step": int(step),
            "p": {by_label[str(k)]: float(v) for k, v in (belief or {}).items()},
            "labels": safe}


class FoxgloveChannels:
    """The Foxglove channels of one recorded episode, as a subscriber of the episode loop:
    registered in the recording file ``out`` when made (before the episode's header), then
    the scene (if the game offers ``FoxgloveScene``) and the belief after the reset and
    after every operator step."""

    def __init__(self, out: Any, base: Any):
        self.out, self.base = out, base
        self.has_scene = offers(base, FoxgloveScene)
        out.add_channels({topic: spec for topic, spec in _channels().items()
                          if self.has_scene or topic != SCENE_TOPIC})
        self.index = 0

    def on_reset(self, start: Any) -> None:
        self.index = 0
        self._write(-1, start.belief)

    def on_step(self, step: Any) -> None:
        if step.agent != ARBITER:
            self._write(self.index, step.belief)
        self.index += 1

    def _write(self, step: int, belief: dict | None) -> None:
        now = time.time_ns()
        if self.has_scene:
            self.out.write(SCENE_TOPIC, scene_update(self.base, belief, step, now))
        if belief is not None:
            self.out.write(BELIEF_TOPIC, belief_plot(belief, step, now))
