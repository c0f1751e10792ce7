"""A seeded procedural level generator: structures of blocks with pigs, checked for stability.

A level is a row of structures between x = 0 and x = 13 (the slingshot is at x = -8). Each
structure offers pig slots; exactly ``pigs`` of them get a pig. A candidate level is kept
only if it passes validation and stands still for ``STABLE_SECONDS[style]`` simulated
seconds, started awake, without losing a piece; otherwise the generator draws again from the
same stream, so a seed always gives the same level.

Two styles (``STYLES``): ``easy``, a few small shelters, stacks and perches (7-16 blocks);
``competition``, Science-Birds-style multi-storey buildings, pyramids and TNT bunkers of
20-60 blocks in all, with pigs inside and on top (the structures of the AIBIRDS levels,
where a straight shot at a pig is usually blocked).
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Sequence

import numpy as np

from coop_sa.errors import ParameterError
from games.angry_birds.levels import LEVEL_SETS, check_level_set, dumps_level, parse_level
from games.angry_birds.physics import World
from games.angry_birds.pieces import (
    BLOCK_TYPES,
    GROUND_Y,
    PIG_TYPES,
    PLATFORM_UNIT,
    TNT_SIZE,
    Block,
    Level,
    LevelError,
    Pig,
    Platform,
    Tnt,
)

X_START, X_END = 0.0, 13.0
GAP = 0.002   # vertical clearance between stacked pieces

Slot = tuple[float, float]   # (x, y of the surface a pig would stand on)


def _material(rng: np.random.Generator) -> str:
    return str(rng.choice(["wood", "ice", "stone"], p=[0.5, 0.3, 0.2]))


def _shelter(rng, x, base, blocks, tnt, platforms) -> tuple[float, list[Slot]]:
    """Two columns with a plank on top, one or two storeys; pigs inside and on the roof."""
    storeys = int(rng.integers(1, 3))
    plank = str(rng.choice(["RectMedium", "RectBig"]))
    span = BLOCK_TYPES[plank][1]
    column = "RectSmall" if rng.random() < 0.5 else "RectMedium"
    height = BLOCK_TYPES[column][1]
    t = BLOCK_TYPES[column][2]
    slots: list[Slot] = []
    y = base
    mat = _material(rng)
    for _ in range(storeys):
        for cx in (x + t / 2, x + span - t / 2):
            blocks.append(Block(column, mat, cx, y + height / 2 + GAP, 90.0))
        slots.append((x + span / 2, y))
        y += height + GAP
        blocks.append(Block(plank, _material(rng), x + span / 2, y + 0.11 + GAP, 0.0))
        y += 0.22 + GAP
    slots.append((x + span / 2, y))
    return span, slots


def _stack(rng, x, base, blocks, tnt, platforms) -> tuple[float, list[Slot]]:
    """A column of squares (sometimes with a round block or TNT on top) and a pig on it."""
    kind = str(rng.choice(["SquareSmall", "SquareHole", "RectFat"]))
    w, h = BLOCK_TYPES[kind][1:]
    n = int(rng.integers(1, 4))
    mat = _material(rng)
    y = base
    for _ in range(n):
        blocks.append(Block(kind, mat, x + w / 2, y + h / 2 + GAP, 0.0))
        y += h + GAP
    slots = [(x + w / 2, y)]
    if rng.random() < 0.3:
        blocks.append(Block("CircleSmall", _material(rng), x + w / 2, y + 0.225 + GAP))
        slots = []
    return max(w, 0.6), slots + [(x + w + 0.35, base)]


def _bunker(rng, x, base, blocks, tnt, platforms) -> tuple[float, list[Slot]]:
    """A pig on the ground between two squares under a plank, TNT beside it sometimes."""
    mat = _material(rng)
    blocks.append(Block("SquareSmall", mat, x + 0.215, base + 0.215 + GAP))
    blocks.append(Block("SquareSmall", mat, x + 1.3 - 0.215, base + 0.215 + GAP))
    blocks.append(Block("RectSmall", _material(rng), x + 0.65, base + 0.43 + 0.11 + 2 * GAP))
    slots = [(x + 0.65, base), (x + 0.65, base + 0.43 + 0.22 + 2 * GAP)]
    width = 1.3
    if rng.random() < 0.35:
        tnt.append(Tnt(x + width + TNT_SIZE / 2 + 0.05, base + TNT_SIZE / 2 + GAP))
        width += TNT_SIZE + 0.1
    return width, slots


def _perch(rng, x, base, blocks, tnt, platforms) -> tuple[float, list[Slot]]:
    """A static platform in the air with a pig on it behind a small block."""
    scale = float(rng.choice([2.0, 3.0]))
    w = scale * PLATFORM_UNIT
    top = base + float(rng.uniform(1.5, 4.0))
    platforms.append(Platform(x + w / 2, top - PLATFORM_UNIT / 2, w, PLATFORM_UNIT))
    blocks.append(Block("SquareSmall", _material(rng), x + 0.215, top + 0.215 + GAP))
    return w, [(x + w * 0.65, top)]


STRUCTURES: dict[str, Callable] = {"shelter": _shelter, "stack": _stack, "bunker": _bunker,
                                   "perch": _perch}


# -- competition style ------------------------------------------------------------------------
COLUMN = "RectSmall"      # stood on end: 0.22 wide, 0.85 tall
# Three storeys and more of these never pass the stability check under this physics: the
# stack sinks into its contacts (pymunk's collision slop) by more than the 0.05 allowed, or
# stone storeys break under their own weight.
MAX_STOREYS = 2
T = BLOCK_TYPES[COLUMN][2]


def _building(rng, x, base, blocks, tnt, platforms) -> tuple[float, list[Slot]]:
    """A Science-Birds-style building: two storeys of bays (two columns under a plank),
    sometimes one bay fewer upstairs (a stepped pyramid), one material per storey; a pig
    slot inside every bay and on every roof, sometimes TNT inside a ground-floor bay, a
    round block or a triangle on a roof."""
    bays = int(rng.integers(1, 4))
    storeys = MAX_STOREYS
    plank = str(rng.choice(["RectMedium", "RectBig"]))
    span = BLOCK_TYPES[plank][1]
    tall = BLOCK_TYPES[COLUMN][1]
    slots: list[Slot] = []
    y, left, n = base, x, bays
    for storey in range(storeys):
        if n < 1:
            break
        mat = _material(rng)
        for b in range(n):
            bx = left + b * (span + GAP)
            for cx in (bx + T / 2, bx + span - T / 2):
                blocks.append(Block(COLUMN, mat, cx, y + tall / 2 + GAP, 90.0))
            if storey == 0 and not tnt_inside(rng, tnt, bx + span / 2, y):
                slots.append((bx + span / 2, y))
            elif storey > 0:
                slots.append((bx + span / 2, y))
        top = y + tall + GAP
        for b in range(n):
            bx = left + b * (span + GAP)
            blocks.append(Block(plank, _material(rng), bx + span / 2, top + 0.11 + GAP, 0.0))
        y = top + 0.22 + 2 * GAP
        if n > 1 and rng.random() < 0.5:
            left += (span + GAP) / 2
            n -= 1
    for b in range(n):
        cx = left + b * (span + GAP) + span / 2
        roll = rng.random()
        if roll < 0.2:
            blocks.append(Block("Circle", "stone", cx, y + 0.4 + GAP))
        elif roll < 0.35:
            blocks.append(Block("Triangle", _material(rng), cx, y + 0.41 + GAP))
        else:
            slots.append((cx, y))
    return bays * (span + GAP), slots


def tnt_inside(rng, tnt, cx, floor) -> bool:
    """Sometimes put a TNT box inside a ground-floor bay (then no pig there)."""
    if rng.random() < 0.2:
        tnt.append(Tnt(cx, floor + TNT_SIZE / 2 + GAP))
        return True
    return False


def _pyramid(rng, x, base, blocks, tnt, platforms) -> tuple[float, list[Slot]]:
    """Rows of squares, one fewer per row and offset by half a square; pigs on top and on
    the ground beside it."""
    kind = str(rng.choice(["SquareSmall", "SquareHole"], p=[0.6, 0.4]))
    w = BLOCK_TYPES[kind][1]
    rows = int(rng.integers(3, 6)) if kind == "SquareSmall" else int(rng.integers(2, 4))
    y = base
    for r in range(rows):
        mat = _material(rng)
        for i in range(rows - r):
            blocks.append(Block(kind, mat, x + r * (w + GAP) / 2 + i * (w + GAP) + w / 2,
                                y + w / 2 + GAP))
        y += w + GAP
    width = rows * (w + GAP)
    return width, [(x + width / 2, y), (x + width + 0.35, base)]


def _fort(rng, x, base, blocks, tnt, platforms) -> tuple[float, list[Slot]]:
    """A bunker of two square walls under a plank, a second one on its roof, TNT beside it
    at times: pigs in both rooms."""
    mat = _material(rng)
    slots: list[Slot] = []
    y = base
    for _ in range(2):
        for cx in (x + 0.215, x + 1.68 - 0.215):
            blocks.append(Block("SquareSmall", mat, cx, y + 0.215 + GAP))
            blocks.append(Block("SquareSmall", mat, cx, y + 0.43 + 0.215 + 2 * GAP))
        slots.append((x + 0.84, y))
        y += 0.86 + 2 * GAP
        blocks.append(Block("RectMedium", _material(rng), x + 0.84, y + 0.11 + GAP))
        y += 0.22 + 2 * GAP
    slots.append((x + 0.84, y))
    width = 1.68
    if rng.random() < 0.5:
        tnt.append(Tnt(x + width + TNT_SIZE / 2 + 0.05, base + TNT_SIZE / 2 + GAP))
        width += TNT_SIZE + 0.1
    return width, slots


COMPETITION: dict[str, tuple[Callable, float]] = {"building": (_building, 0.55),
                                                   "pyramid": (_pyramid, 0.2),
                                                   "fort": (_fort, 0.25)}
STYLES = LEVEL_SETS   # each shipped level set is made in its own style
COMPETITION_X = (-2.0, 12.0)
BLOCK_RANGE = {"easy": (0, 10**6), "competition": (20, 60)}
STABLE_SECONDS = {"easy": 3.0, "competition": 5.0}


def _layout(rng: np.random.Generator, style: str, blocks, tnt, platforms) -> list[Slot]:
    """Structures left to right; competition structures stand between x = -2 and 12 (the
    slingshot reaches higher nearer to it) and must end before x = 12."""
    slots: list[Slot] = []
    if style == "easy":
        x = X_START + float(rng.uniform(0, 1.5))
        kinds = list(STRUCTURES)
        while x < X_END - 1.0:
            kind = kinds[int(rng.integers(len(kinds)))]
            width, new = STRUCTURES[kind](rng, x, GROUND_Y, blocks, tnt, platforms)
            slots += new
            x += width + float(rng.uniform(0.6, 2.0))
        return slots
    names = list(COMPETITION)
    weights = np.array([COMPETITION[k][1] for k in names])
    x = COMPETITION_X[0] + float(rng.uniform(0, 1.0))
    while x < COMPETITION_X[1] - 1.5:
        build = COMPETITION[names[int(rng.choice(len(names), p=weights))]][0]
        b, t, p = list(blocks), list(tnt), list(platforms)
        width, new = build(rng, x, GROUND_Y, b, t, p)
        if x + width > COMPETITION_X[1]:
            break
        blocks[:], tnt[:], platforms[:] = b, t, p
        slots += new
        x += width + float(rng.uniform(0.5, 1.5))
    return slots


def _reachable(level: Level) -> bool:
    """Every pig lies on some full-power flight from the slingshot."""
    from games.angry_birds.ballistics import aim

    return all(aim(level.slingshot, (p.x, p.y), 1.0) for p in level.pigs)


def _candidate(rng: np.random.Generator, pigs: int, birds: int, name: str,
               style: str = "easy") -> Level:
    blocks: list[Block] = []
    tnt: list[Tnt] = []
    platforms: list[Platform] = []
    slots = _layout(rng, style, blocks, tnt, platforms)
    lo, hi = BLOCK_RANGE[style]
    if not lo <= len(blocks) <= hi:
        raise LevelError(f"{len(blocks)} blocks, outside {lo}..{hi}")
    if len(slots) < pigs:
        raise LevelError("not enough pig slots")
    chosen = sorted(rng.choice(len(slots), size=pigs, replace=False))
    pig_list = []
    for i in chosen:
        sx, sy = slots[i]
        kind = str(rng.choice(["BasicSmall", "BasicMedium"], p=[0.7, 0.3]))
        pig_list.append(Pig(kind, sx, sy + PIG_TYPES[kind] + GAP))
    return Level(name=name, birds=["BirdRed"] * birds, blocks=blocks, pigs=pig_list, tnt=tnt,
                 platforms=platforms)


MAX_DRIFT = 0.05


def drift(level: Level, seconds: float) -> float | None:
    """How far any block, pig or TNT box moves in ``seconds`` of physics started awake (the
    game starts structures asleep: this is the harder case); None when something breaks,
    dies or explodes."""
    world = World(level, asleep=False)
    world.settle(max_time=seconds, min_time=seconds)
    if world.kills or world.blocks_destroyed or world.tnt_exploded:
        return None
    scene = world.scene()
    pairs = [(scene.blocks[:, 2:4], [(b.x, b.y) for b in level.blocks]),
             (scene.pigs[:, 1:3], [(p.x, p.y) for p in level.pigs]),
             (scene.tnt[:, 0:2], [(t.x, t.y) for t in level.tnt])]
    return max((float(np.abs(now - np.array(start)).max()) for now, start in pairs if start),
               default=0.0)


def stands(level: Level, seconds: float = 3.0) -> bool:
    """Nothing breaks, no pig dies and nothing moves more than ``MAX_DRIFT`` in ``seconds``
    of physics started awake."""
    moved = drift(level, seconds)
    return moved is not None and moved < MAX_DRIFT


def generate(seed: int, pigs: int = 6, birds: int = 5, name: str | None = None,
             max_tries: int = 200, style: str = "easy") -> Level:
    """A stable level with exactly ``pigs`` pigs and ``birds`` birds, the same for a seed."""
    if pigs < 1 or birds < 1:
        raise ParameterError(f"a level needs >= 1 pig and >= 1 bird, got {pigs}, {birds}")
    check_level_set(style, ParameterError, "level style")
    rng = np.random.default_rng(seed)
    name = name or f"generated-{seed}"
    for _ in range(max_tries):
        try:
            level = _candidate(rng, pigs, birds, name, style)
            # round trip through the XML format: what is shipped is what was checked
            level = parse_level(dumps_level(level), source=f"<{name}>", name=name)
        except LevelError:
            continue
        if style != "easy" and not _reachable(level):
            continue
        if stands(level, STABLE_SECONDS[style]):
            return level
    raise ParameterError(f"no stable level with {pigs} pigs found in {max_tries} tries "
                         f"(seed {seed})")


class GeneratedLevels(Sequence):
    """``n`` procedural levels of seeds ``first_seed``, ``first_seed + 1``, ..., made only when
    a reset draws one (and the last few kept): a pool of a million costs nothing up front."""

    def __init__(self, n: int, first_seed: int = 0, cache: int = 16, style: str = "easy"):
        self.n, self.first_seed, self.style = n, first_seed, style
        self._cache: OrderedDict[int, Level] = OrderedDict()
        self._size = cache

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> Level:  # type: ignore[override]
        if not -self.n <= i < self.n:
            raise IndexError(i)
        i %= self.n
        if i not in self._cache:
            seed = self.first_seed + i
            self._cache[i] = generate(seed, name=f"generated-{seed}", style=self.style)
            while len(self._cache) > self._size:
                self._cache.popitem(last=False)
        self._cache.move_to_end(i)
        return self._cache[i]


# -- the shipped sets ---------------------------------------------------------------------------
SHIPPED_SEEDS = {"easy": 100, "competition": 200}   # level i of a set is seed + i


def shipped_level(style: str, i: int) -> Level:
    """Level ``i`` (from 1) of a shipped set, as the generator makes it."""
    return generate(SHIPPED_SEEDS[style] + i, name=f"level-{i:02d}", style=style)


def main(argv: list[str] | None = None) -> int:
    """``python -m games.angry_birds.generator STYLE COUNT FOLDER``: write a level set (how
    the shipped sets were made)."""
    import argparse
    from pathlib import Path

    parser = argparse.ArgumentParser(prog="python -m games.angry_birds.generator")
    parser.add_argument("style", choices=STYLES)
    parser.add_argument("count", type=int)
    parser.add_argument("folder", type=Path)
    args = parser.parse_args(argv)
    args.folder.mkdir(parents=True, exist_ok=True)
    for i in range(1, args.count + 1):
        level = shipped_level(args.style, i)
        (args.folder / f"level-{i:02d}.xml").write_text(dumps_level(level), encoding="utf-8")
        print(f"level-{i:02d}: {len(level.blocks)} blocks, {len(level.pigs)} pigs, "
              f"{len(level.tnt)} TNT", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
