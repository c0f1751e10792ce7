"""What an Angry Birds level is made of: the world's bounds, materials, block and pig types,
and the level as data (blocks, pigs, TNT, platforms, birds, slingshot).

Shared by the physics (``games.angry_birds.physics``), the level files
(``games.angry_birds.levels``), drawing and the players; it imports none of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from coop_sa.errors import CoopSAError

GROUND_Y = -3.5
X_MIN, X_MAX = -15.0, 25.0
Y_MAX = 25.0


class LevelError(CoopSAError):
    """A level file is malformed or physically impossible."""


@dataclass(frozen=True)
class Material:
    density: float
    strength: float  # health of a block of the reference area
    friction: float
    elasticity: float


MATERIALS: dict[str, Material] = {
    "ice": Material(density=0.9, strength=0.9, friction=0.3, elasticity=0.1),
    "wood": Material(density=1.2, strength=2.0, friction=0.7, elasticity=0.1),
    "stone": Material(density=3.0, strength=5.0, friction=0.9, elasticity=0.05),
}
MATERIAL_NAMES = tuple(MATERIALS)

# Block type -> (shape kind, width, height) in world units (Science Birds sizes).
BLOCK_TYPES: dict[str, tuple[str, float, float]] = {
    "SquareHole": ("rect", 0.84, 0.84),
    "RectFat": ("rect", 0.85, 0.43),
    "SquareSmall": ("rect", 0.43, 0.43),
    "SquareTiny": ("rect", 0.22, 0.22),
    "RectTiny": ("rect", 0.43, 0.22),
    "RectSmall": ("rect", 0.85, 0.22),
    "RectMedium": ("rect", 1.68, 0.22),
    "RectBig": ("rect", 2.06, 0.22),
    "TriangleHole": ("triangle", 0.82, 0.82),
    "Triangle": ("triangle", 0.82, 0.82),
    "Circle": ("circle", 0.8, 0.8),
    "CircleSmall": ("circle", 0.45, 0.45),
}
BLOCK_TYPE_NAMES = tuple(BLOCK_TYPES)

# Pig type -> radius.
PIG_TYPES: dict[str, float] = {"BasicSmall": 0.23, "BasicMedium": 0.3, "BasicBig": 0.4}
PIG_TYPE_NAMES = tuple(PIG_TYPES)
BIRD_TYPES = ("BirdRed", "BirdBlue", "BirdYellow", "BirdBlack", "BirdWhite")
TNT_SIZE = 0.55
PLATFORM_UNIT = 0.62  # a Platform of scale 1 is a 0.62 x 0.62 square


@dataclass(frozen=True)
class Block:
    type: str
    material: str
    x: float
    y: float
    rotation: float = 0.0  # degrees
    line: int = 0


@dataclass(frozen=True)
class Pig:
    type: str
    x: float
    y: float
    rotation: float = 0.0
    line: int = 0


@dataclass(frozen=True)
class Tnt:
    x: float
    y: float
    rotation: float = 0.0
    line: int = 0


@dataclass(frozen=True)
class Platform:
    x: float
    y: float
    width: float
    height: float
    rotation: float = 0.0
    line: int = 0


@dataclass
class Level:
    name: str
    birds: list[str]
    slingshot: tuple[float, float] = (-8.0, -2.5)
    blocks: list[Block] = field(default_factory=list)
    pigs: list[Pig] = field(default_factory=list)
    tnt: list[Tnt] = field(default_factory=list)
    platforms: list[Platform] = field(default_factory=list)
    source: str = "<string>"
