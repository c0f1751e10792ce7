"""The Angry Birds world on pymunk: bodies from a level, damage from impulses, one shot.

A shot is simulated on a world rebuilt from a ``Scene`` (the dynamic state between shots),
so that the same scene and launch give the same outcome bit for bit, and a player may
simulate a candidate shot on its own copy (``World(level, scene)``) and get exactly what the
game would do. Damage: every contact whose impulse exceeds ``IMPULSE_THRESHOLD`` takes
``(impulse - threshold) * DAMAGE_SCALE`` off the health of both pieces (birds, ground and
platforms are indestructible); a piece whose health runs out is removed in a post-step
callback, and a TNT box that takes damage explodes, pushing and damaging what is near.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pymunk

from games.angry_birds.pieces import (
    BLOCK_TYPE_NAMES,
    BLOCK_TYPES,
    GROUND_Y,
    MATERIAL_NAMES,
    MATERIALS,
    PIG_TYPE_NAMES,
    PIG_TYPES,
    TNT_SIZE,
    X_MAX,
    X_MIN,
    Y_MAX,
    Level,
)

GRAVITY = -9.81
DT = 1.0 / 60.0
DAMPING = 0.95            # fraction of velocity kept per second
ITERATIONS = 10
V_MAX = 15.0              # launch speed at power 1
BIRD_RADIUS = 0.22
BIRD_DENSITY = 2.5
BIRD_LIFETIME = 3.0       # seconds after launch before the bird is taken off the scene
IMPULSE_THRESHOLD = 0.35
DAMAGE_SCALE = 1.0
PIG_HEALTH = {"BasicSmall": 2.5, "BasicMedium": 3.5, "BasicBig": 5.0}
PIG_DENSITY = 0.8
TNT_DENSITY = 0.8
TNT_HEALTH = 0.3
TNT_RADIUS = 2.5
TNT_IMPULSE = 4.0
TNT_DAMAGE = 4.0
REFERENCE_AREA = 0.85 * 0.22
MAX_SHOT_TIME = 10.0
SETTLE_SPEED2 = 0.1 ** 2   # squared speed (0.1 units/s) below which a body is still
SETTLE_SPIN = 0.1
CHECK_EVERY = 5
WAKE_MARGIN = 0.3         # pieces this close to a destroyed one are woken
CLUSTER_MARGIN = 0.05     # pieces this close start in one sleeping group
ROLLING_DECAY = 0.7       # spin kept by round bodies per check (rolling resistance)

BIRD, BLOCK, PIG, TNT, STATIC = 1, 2, 3, 4, 5

# Columns of the scene arrays.
BLOCK_COLS = ("type", "material", "x", "y", "angle", "vx", "vy", "w", "health")
PIG_COLS = ("type", "x", "y", "angle", "vx", "vy", "w", "health")
TNT_COLS = ("x", "y", "angle", "vx", "vy", "w")


def block_health(kind: str, material: str) -> float:
    shape, w, h = BLOCK_TYPES[kind]
    area = w * h * (0.5 if shape == "triangle" else math.pi / 4 if shape == "circle" else 1.0)
    scale = min(max(area / REFERENCE_AREA, 0.36), 9.0) ** 0.5
    return MATERIALS[material].strength * scale


@dataclass
class Scene:
    """The dynamic state between shots: one row per live block, pig and TNT box."""

    blocks: np.ndarray
    pigs: np.ndarray
    tnt: np.ndarray

    @classmethod
    def from_level(cls, level: Level) -> Scene:
        blocks = np.array([[BLOCK_TYPE_NAMES.index(b.type), MATERIAL_NAMES.index(b.material),
                            b.x, b.y, math.radians(b.rotation), 0, 0, 0,
                            block_health(b.type, b.material)] for b in level.blocks],
                          dtype=np.float64).reshape(-1, len(BLOCK_COLS))
        pigs = np.array([[PIG_TYPE_NAMES.index(p.type), p.x, p.y, math.radians(p.rotation),
                          0, 0, 0, PIG_HEALTH[p.type]] for p in level.pigs],
                        dtype=np.float64).reshape(-1, len(PIG_COLS))
        tnt = np.array([[t.x, t.y, math.radians(t.rotation), 0, 0, 0] for t in level.tnt],
                       dtype=np.float64).reshape(-1, len(TNT_COLS))
        return cls(blocks, pigs, tnt)

    def copy(self) -> Scene:
        return Scene(self.blocks.copy(), self.pigs.copy(), self.tnt.copy())


@dataclass(eq=False)
class Piece:
    kind: int          # BLOCK, PIG or TNT
    row: np.ndarray    # its scene row (type, material, ...)
    health: float
    body: pymunk.Body
    shape: pymunk.Shape
    alive: bool = True
    round: bool = False
    removed: bool = False


@dataclass
class ShotResult:
    kills: int
    pigs_left: int
    blocks_destroyed: int
    tnt_exploded: int
    steps: int
    trajectory: np.ndarray   # (n, 2) bird positions, every second step
    damage: float            # total damage dealt to blocks and pigs
    killed_pigs: list[int] = field(default_factory=list)  # scene rows of the pigs killed


def _block_shape(body: pymunk.Body, kind: str) -> pymunk.Shape:
    shape, w, h = BLOCK_TYPES[kind]
    if shape == "circle":
        return pymunk.Circle(body, w / 2)
    if shape == "triangle":
        return pymunk.Poly(body, [(-w / 2, -h / 2), (w / 2, -h / 2), (-w / 2, h / 2)])
    return pymunk.Poly.create_box(body, (w, h))


class World:
    """A pymunk space holding a level's static parts and a scene's pieces.

    ``asleep``: start still structures asleep (the game does; a stability check must not).
    """

    def __init__(self, level: Level, scene: Scene | None = None, asleep: bool = True):
        self.level = level
        self.slingshot = level.slingshot
        scene = scene if scene is not None else Scene.from_level(level)
        space = pymunk.Space()
        space.gravity = (0.0, GRAVITY)
        space.damping = DAMPING
        space.iterations = ITERATIONS
        space.sleep_time_threshold = 0.5
        self.space = space
        ground = pymunk.Poly(space.static_body, [(X_MIN - 30, GROUND_Y - 5),
                                                 (X_MAX + 30, GROUND_Y - 5),
                                                 (X_MAX + 30, GROUND_Y), (X_MIN - 30, GROUND_Y)])
        ground.friction, ground.elasticity, ground.collision_type = 0.9, 0.1, STATIC
        space.add(ground)
        self.statics: list[tuple[pymunk.Shape, str, int]] = [(ground, "Ground", 0)]
        for p in level.platforms:
            body = pymunk.Body(body_type=pymunk.Body.STATIC)
            body.position, body.angle = (p.x, p.y), math.radians(p.rotation)
            shape = pymunk.Poly.create_box(body, (p.width, p.height))
            shape.friction, shape.elasticity, shape.collision_type = 0.8, 0.1, STATIC
            space.add(body, shape)
            self.statics.append((shape, "Platform", p.line))
        self.pieces: dict[pymunk.Shape, Piece] = {}
        self.blocks: list[Piece] = []
        self.pigs: list[Piece] = []
        self.tnt: list[Piece] = []
        for row in scene.blocks:
            kind = BLOCK_TYPE_NAMES[int(row[0])]
            mat = MATERIALS[MATERIAL_NAMES[int(row[1])]]
            body = pymunk.Body()
            shape = _block_shape(body, kind)
            shape.density, shape.friction, shape.elasticity = mat.density, mat.friction, \
                mat.elasticity
            self.blocks.append(self._add(BLOCK, row, body, shape, row[2:8], row[8]))
        for row in scene.pigs:
            body = pymunk.Body()
            shape = pymunk.Circle(body, PIG_TYPES[PIG_TYPE_NAMES[int(row[0])]])
            shape.density, shape.friction, shape.elasticity = PIG_DENSITY, 0.8, 0.2
            self.pigs.append(self._add(PIG, row, body, shape, row[1:7], row[7]))
        for row in scene.tnt:
            body = pymunk.Body()
            shape = pymunk.Poly.create_box(body, (TNT_SIZE, TNT_SIZE))
            shape.density, shape.friction, shape.elasticity = TNT_DENSITY, 0.7, 0.1
            self.tnt.append(self._add(TNT, row, body, shape, row[0:6], TNT_HEALTH))
        space.on_collision(None, None, post_solve=self._post_solve)
        if asleep:
            self._sleep_clusters()
        self.kills = 0
        self.killed_pigs: list[int] = []
        self.blocks_destroyed = 0
        self.tnt_exploded = 0
        self.damage = 0.0
        self.bird: pymunk.Body | None = None

    def _sleep_clusters(self) -> None:
        """Start each structure at rest asleep, as one sleeping group: resting contacts then
        cost nothing until something touches the structure, and touching any piece of it
        wakes all of it (a piece woken alone could leave the one it rests on hanging)."""
        pieces = list(self.pieces.values())
        index = {p.shape: i for i, p in enumerate(pieces)}
        parent = list(range(len(pieces)))

        def root(i: int) -> int:
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        m = CLUSTER_MARGIN
        for i, piece in enumerate(pieces):
            bb = piece.shape.bb
            near = pymunk.BB(bb.left - m, bb.bottom - m, bb.right + m, bb.top + m)
            for shape in self.space.bb_query(near, pymunk.ShapeFilter()):
                j = index.get(shape)
                if j is not None:
                    parent[root(j)] = root(i)
        groups: dict[int, list[Piece]] = {}
        for i, piece in enumerate(pieces):
            groups.setdefault(root(i), []).append(piece)
        for members in groups.values():
            still = all(p.body.velocity.length_squared <= SETTLE_SPEED2
                        and abs(p.body.angular_velocity) <= SETTLE_SPIN for p in members)
            if not still:
                continue
            first = members[0].body
            first.sleep()
            for p in members[1:]:
                p.body.sleep_with_group(first)

    def _add(self, kind: int, row: np.ndarray, body: pymunk.Body, shape: pymunk.Shape,
             pose: np.ndarray, health: float) -> Piece:
        x, y, angle, vx, vy, w = (float(v) for v in pose)
        body.position, body.angle = (x, y), angle
        body.velocity, body.angular_velocity = (vx, vy), w
        shape.collision_type = kind
        self.space.add(body, shape)
        piece = Piece(kind, row, float(health), body, shape,
                      round=isinstance(shape, pymunk.Circle))
        self.pieces[shape] = piece
        return piece

    # -- damage -------------------------------------------------------------------------------
    def _post_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        j = arbiter.total_impulse.length
        if j <= IMPULSE_THRESHOLD:
            return
        damage = (j - IMPULSE_THRESHOLD) * DAMAGE_SCALE
        for shape in arbiter.shapes:
            piece = self.pieces.get(shape)
            if piece is not None and piece.alive:
                self._hurt(piece, damage)

    def _hurt(self, piece: Piece, damage: float, now: bool = False) -> None:
        """Take health off; a piece that runs out is removed after the step (``now`` when
        already in a post-step callback, where the space is unlocked)."""
        piece.health -= damage
        self.damage += damage
        if piece.health <= 0:
            piece.alive = False
            if now:
                self._destroy(self.space, piece.shape, piece)
            else:
                self.space.add_post_step_callback(self._destroy, piece.shape, piece)

    def _destroy(self, space: pymunk.Space, key, piece: Piece) -> None:
        if piece.removed:
            return
        piece.removed = True
        # Wake what rests on or against it: a body put to sleep at rest wakes only through a
        # contact, and it may never have touched this piece while awake.
        bb, m = piece.shape.bb, WAKE_MARGIN
        near = pymunk.BB(bb.left - m, bb.bottom - m, bb.right + m, bb.top + m)
        for shape in space.bb_query(near, pymunk.ShapeFilter()):
            if shape.body.body_type == pymunk.Body.DYNAMIC and shape.body.is_sleeping:
                shape.body.activate()
        space.remove(piece.shape, piece.body)
        if piece.kind == PIG:
            self.kills += 1
            self.killed_pigs.append(next(i for i, p in enumerate(self.pigs) if p is piece))
        elif piece.kind == BLOCK:
            self.blocks_destroyed += 1
        else:
            self.tnt_exploded += 1
            self._explode(piece.body.position)

    def _explode(self, centre: pymunk.Vec2d) -> None:
        for piece in list(self.pieces.values()):
            if not piece.alive:
                continue
            offset = piece.body.position - centre
            d = offset.length
            if d >= TNT_RADIUS:
                continue
            strength = 1.0 - d / TNT_RADIUS
            direction = offset / d if d > 1e-9 else pymunk.Vec2d(0, 1)
            piece.body.activate()
            piece.body.apply_impulse_at_world_point(direction * TNT_IMPULSE * strength,
                                                    piece.body.position)
            self._hurt(piece, TNT_DAMAGE * strength, now=True)

    # -- simulation ---------------------------------------------------------------------------
    def _cull(self) -> None:
        """Take off pieces that left the world (a pig that falls off counts as killed)."""
        for piece in self.pieces.values():
            if not piece.alive:
                continue
            x, y = piece.body.position
            if x < X_MIN or x > X_MAX or y < GROUND_Y - 1.0 or y > Y_MAX * 2:
                piece.alive = False
                self._destroy(self.space, piece.shape, piece)

    def _settled(self) -> bool:
        """True when nothing moves; also brakes the spin of round bodies (pymunk has no
        rolling resistance, so a ball on flat ground would roll forever)."""
        settled = True
        for piece in self.pieces.values():
            if not piece.alive:
                continue
            body = piece.body
            if body.is_sleeping:
                continue
            if piece.round:
                body.angular_velocity *= ROLLING_DECAY
            if not settled:
                continue
            vx, vy = body.velocity
            if vx * vx + vy * vy > SETTLE_SPEED2 or abs(body.angular_velocity) > SETTLE_SPIN:
                settled = False
        return settled

    def launch_velocity(self, angle_deg: float, power: float) -> tuple[float, float]:
        a = math.radians(angle_deg)
        return power * V_MAX * math.cos(a), power * V_MAX * math.sin(a)

    def shoot(self, angle_deg: float, power: float, max_time: float = MAX_SHOT_TIME,
              record: bool = True, watch=None) -> ShotResult:
        """Launch a bird from the slingshot and run until the scene settles (or ``max_time``).

        ``watch(step, bird_xy_or_None)``, if given, is called after every physics step (to
        film the shot); it must only read the world."""
        kills0, blocks0, tnt0, dmg0 = self.kills, self.blocks_destroyed, self.tnt_exploded, \
            self.damage
        first_kill = len(self.killed_pigs)
        bird = pymunk.Body()
        bird.position = self.slingshot
        bird.velocity = self.launch_velocity(angle_deg, power)
        shape = pymunk.Circle(bird, BIRD_RADIUS)
        shape.density, shape.friction, shape.elasticity = BIRD_DENSITY, 0.8, 0.3
        shape.collision_type = BIRD
        self.space.add(bird, shape)
        trajectory: list[tuple[float, float]] = []
        max_steps = int(round(max_time / DT))
        bird_steps = int(round(BIRD_LIFETIME / DT))
        step = 0
        bird_alive = True
        space_step = self.space.step
        while step < max_steps:
            space_step(DT)
            step += 1
            if bird_alive:
                x, y = bird.position
                if record and step % 2 == 0:
                    trajectory.append((x, y))
                out = x < X_MIN or x > X_MAX or y < GROUND_Y - 1.0
                if out or step >= bird_steps or (
                        step > 30 and bird.velocity.length_squared < 0.25):
                    self.space.remove(shape, bird)
                    bird_alive = False
            if watch is not None:
                watch(step, tuple(bird.position) if bird_alive else None)
            if step % CHECK_EVERY == 0:
                self._cull()
                if bird_alive:
                    bird.angular_velocity *= ROLLING_DECAY
                if self._settled() and not bird_alive:
                    break
        if bird_alive:
            self.space.remove(shape, bird)
        self._cull()
        return ShotResult(kills=self.kills - kills0, pigs_left=self.pigs_alive(),
                          blocks_destroyed=self.blocks_destroyed - blocks0,
                          tnt_exploded=self.tnt_exploded - tnt0, steps=step,
                          trajectory=np.array(trajectory, dtype=np.float64).reshape(-1, 2),
                          damage=self.damage - dmg0,
                          killed_pigs=self.killed_pigs[first_kill:])

    def settle(self, max_time: float = 5.0, min_time: float = 0.0) -> int:
        """Run without a bird until nothing moves (but at least ``min_time``); returns the
        steps taken."""
        step = 0
        min_steps = int(round(min_time / DT))
        while step < int(round(max_time / DT)):
            self.space.step(DT)
            step += 1
            if step % CHECK_EVERY == 0:
                self._cull()
                if self._settled() and step >= min_steps:
                    break
        return step

    def pigs_alive(self) -> int:
        return sum(p.alive for p in self.pigs)

    def scene(self) -> Scene:
        """The dynamic state now (live pieces only), from which a World can be rebuilt."""
        def rows(pieces: list[Piece], prefix: int, health: bool) -> np.ndarray:
            out = []
            for p in pieces:
                if not p.alive:
                    continue
                b = p.body
                angle = math.remainder(b.angle, 2 * math.pi)  # bounded, same pose
                pose = [b.position.x, b.position.y, angle, b.velocity.x, b.velocity.y,
                        b.angular_velocity]
                out.append(list(p.row[:prefix]) + pose + ([p.health] if health else []))
            return np.array(out, dtype=np.float64).reshape(-1, prefix + 6 + int(health))

        return Scene(rows(self.blocks, 2, True), rows(self.pigs, 1, True),
                     rows(self.tnt, 0, False))


def find_overlaps(level: Level, tolerance: float = 0.03):
    """The first pair of bodies that overlap by more than ``tolerance`` at rest, as
    ((tag, line), (tag, line), depth), or None."""
    world = World(level)
    tags = {}
    for p, b in zip(world.blocks, level.blocks, strict=True):
        tags[p.shape] = ("Block", b.line)
    for p, b in zip(world.pigs, level.pigs, strict=True):
        tags[p.shape] = ("Pig", b.line)
    for p, b in zip(world.tnt, level.tnt, strict=True):
        tags[p.shape] = ("TNT", b.line)
    for shape, tag, line in world.statics:
        tags[shape] = (tag, line)
    for piece in list(world.blocks) + world.pigs + world.tnt:
        for info in world.space.shape_query(piece.shape):
            points = info.contact_point_set.points
            if not points:
                continue
            depth = -min(pt.distance for pt in points)
            if depth > tolerance:
                return tags[piece.shape], tags.get(info.shape, ("?", 0)), depth
    return None
