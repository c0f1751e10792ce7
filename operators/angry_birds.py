"""Angry Birds players: known, random and greedy (the learned one is in angry_birds_learned).

Every player sees the player observation of ``games.angry_birds.env`` and returns a launch
(angle in degrees, power in [0, 1]); any of them can be the known or the unknown operator.
Each adds launch noise (Gaussian, ``angle_noise`` degrees and ``power_noise``, clipped to
the action bounds): humans and real robots do not shoot exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

from coop_sa.errors import ParameterError
from coop_sa.play.agents import OperatorPolicy
from games.angry_birds.ballistics import (
    ANGLE_MAX,
    ANGLE_MIN,
    FLIGHT_STEPS,
    POWER_MAX,
    POWER_MIN,
    aim,
    flight,
)
from games.angry_birds.env import scene_from_observation
from games.angry_birds.physics import BIRD_RADIUS, PIG, TNT, World
from games.angry_birds.pieces import BLOCK_TYPE_NAMES, BLOCK_TYPES


@dataclass(frozen=True)
class Shot:
    angle: float
    power: float
    target: tuple[float, float]
    arc: str            # "low" or "high"
    kind: str = "pig"   # what was aimed at: pig, support, round, tnt


def pig_positions(obs: dict) -> np.ndarray:
    return np.asarray(obs["pigs"])[np.asarray(obs["pig_mask"]) > 0][:, 1:3]


def shots_at(sling, target, powers, kind: str = "pig") -> list[Shot]:
    """Both arcs at each power that pass through ``target``."""
    out = []
    for power in powers:
        angles = aim(sling, target, power)
        for angle, arc in zip(angles, ("low", "high") if len(angles) == 2 else ("low",),
                              strict=False):
            if ANGLE_MIN <= angle <= ANGLE_MAX:
                out.append(Shot(angle, power, (float(target[0]), float(target[1])), arc, kind))
    return out


def first_hit(world: World, shot: Shot, sling, stride: int = 2
              ) -> tuple[pymunk.Shape | None, int]:
    """The first shape the bird's flight would touch (and after how many steps), in the
    world as it is: segment queries along the flight (chords of ``stride`` steps) up to
    just past the target."""
    path = flight(sling, shot.angle, shot.power, FLIGHT_STEPS)
    end = np.flatnonzero((path[:, 0] > shot.target[0] + 1.0) | (path[:, 1] < -10))
    last = int(end[0]) + 1 if len(end) else len(path)
    flt = pymunk.ShapeFilter()
    query = world.space.segment_query_first
    prev = (float(sling[0]), float(sling[1]))
    for i in range(stride - 1, last, stride):
        point = (float(path[i, 0]), float(path[i, 1]))
        info = query(prev, point, BIRD_RADIUS * 0.9, flt)
        if info is not None:
            return info.shape, i
        prev = point
    return None, last


class LaunchPlayer(OperatorPolicy):
    """Shared plumbing: noise, clipping, the world rebuilt from the observation."""

    name = "player"

    def __init__(self, angle_noise: float = 0.5, power_noise: float = 0.02):
        if not (angle_noise >= 0 and power_noise >= 0):
            raise ParameterError(f"launch noise must be >= 0, got angle_noise={angle_noise}, "
                                 f"power_noise={power_noise}")
        self.angle_noise = float(angle_noise)
        self.power_noise = float(power_noise)
        self.profile = self.name
        self.rng = np.random.default_rng(0)

    def act(self, observation) -> np.ndarray:
        angle, power = self.plan(observation)
        if self.angle_noise:
            angle += self.rng.normal(0.0, self.angle_noise)
        if self.power_noise:
            power += self.rng.normal(0.0, self.power_noise)
        return np.array([min(max(angle, ANGLE_MIN), ANGLE_MAX),
                         min(max(power, POWER_MIN), POWER_MAX)], dtype=np.float64)

    def plan(self, observation) -> tuple[float, float]:  # pragma: no cover - abstract
        raise NotImplementedError

    def random_pig_shot(self, observation, powers=(1.0,)) -> tuple[float, float]:
        """Aim at a random pig, low or high arc at random, obstacles ignored."""
        pigs = pig_positions(observation)
        sling = tuple(observation["slingshot"])
        if len(pigs) == 0:
            return 45.0, 1.0
        target = pigs[int(self.rng.integers(len(pigs)))]
        shots = shots_at(sling, target, powers)
        if not shots:
            return 45.0, 1.0
        shot = shots[int(self.rng.integers(len(shots)))]
        return shot.angle, shot.power


class RandomPlayer(LaunchPlayer):
    """Aims at a random pig and ignores obstacles, like the AIBIRDS naive agent."""

    name = "random"

    def plan(self, observation) -> tuple[float, float]:
        return self.random_pig_shot(observation)


class KnownPlayer(LaunchPlayer):
    """Takes a shot whose flight reaches a pig unblocked (low and high arcs at a few powers
    for every pig, checked with segment queries); a random pig when none is clear."""

    name = "known"
    powers = (1.0, 0.85, 0.7)

    def plan(self, observation) -> tuple[float, float]:
        level, scene = scene_from_observation(observation)
        world = World(level, scene)
        sling = level.slingshot
        clear = []
        for target in pig_positions(observation):
            for shot in shots_at(sling, target, self.powers):
                shape, _ = first_hit(world, shot, sling)
                piece = world.pieces.get(shape) if shape is not None else None
                if piece is not None and piece.kind == PIG:
                    clear.append(shot)
        if clear:
            shot = clear[int(self.rng.integers(len(clear)))]
            return shot.angle, shot.power
        return self.random_pig_shot(observation)


class GreedyPlayer(LaunchPlayer):
    """A competition-strength heuristic after the Datalab agent (Borovicka et al. 2014, the
    2013-2014 AIBIRDS winner): several strategies propose shots -- pigs directly (both arcs,
    four powers), structural weak points (the blocks pigs rest on, the columns of a storey,
    the top of each structure, so it topples onto what is behind), TNT, round blocks and
    what holds them -- every candidate is ranked by what its flight hits first, and the best
    of each strategy in turn, ``simulate`` shots in all, are played on copies of the scene
    (the game's own physics, each for at most ``sim_time`` simulated seconds). The shot with
    the most predicted kills is taken, ties broken by blocks destroyed and damage dealt; the
    ``robust`` best are first simulated again aimed ``angle_noise`` degrees off either way
    and scored by the mean (a shot must survive the player's own launch noise).

    Budget per shot: ``simulate + 2 * robust`` simulated shots of at most ``sim_time``
    simulated seconds each (default 16 + 6 = 22 shots of 4 s); ``simulate=0`` is the
    ranking alone.
    """

    name = "greedy"
    powers = (1.0, 0.9, 0.8, 0.7)

    def __init__(self, angle_noise: float = 0.5, power_noise: float = 0.02,
                 simulate: int = 16, sim_time: float = 4.0, robust: int = 3):
        super().__init__(angle_noise, power_noise)
        if robust < 0:
            raise ParameterError(f"robust must be >= 0, got {robust}")
        self.robust = int(robust)
        if simulate < 0:
            raise ParameterError(f"simulate must be >= 0, got {simulate}")
        if not sim_time > 0:
            raise ParameterError(f"sim_time must be > 0, got {sim_time}")
        self.simulate = int(simulate)
        self.sim_time = float(sim_time)

    @staticmethod
    def weak_points(blocks: np.ndarray, pig_rows: np.ndarray) -> list[tuple[float, float]]:
        """Aim points that bring structures down: blocks under a pig, standing columns
        (aimed at their upper third) and the highest block of each structure."""
        points = []
        tops: dict[int, tuple[float, float, float]] = {}
        for row in blocks:
            kind, w, h = BLOCK_TYPES[BLOCK_TYPE_NAMES[int(row[0])]]
            x, y, angle = float(row[2]), float(row[3]), float(row[4])
            reach = max(w, h) / 2
            if len(pig_rows) and any(abs(px - x) < reach + 0.1 and 0 < py - y < reach + 0.6
                                     for px, py in pig_rows[:, 1:3]):
                points.append((x, y))
            if kind == "rect" and abs(abs(math.sin(angle)) - 1) < 0.1 and w > 2 * h:
                points.append((x, y + w / 6))
            key = int(round(x / 2.0))   # structures are at least 0.5 apart: a coarse bin
            if key not in tops or y > tops[key][1]:
                tops[key] = (x, y, reach)
        points += [(x, y) for x, y, _ in tops.values()]
        return points

    def candidates(self, observation, world: World) -> list[tuple[float, Shot]]:
        """Every strategy's shots, ranked by a quick look at what the flight hits first."""
        sling = world.slingshot
        pigs = pig_positions(observation)
        blocks = np.asarray(observation["blocks"])[np.asarray(observation["block_mask"]) > 0]
        tnt = np.asarray(observation["tnt"])[np.asarray(observation["tnt_mask"]) > 0]
        pig_rows = np.asarray(observation["pigs"])[np.asarray(observation["pig_mask"]) > 0]
        shots: list[Shot] = []
        for target in pigs:
            shots += shots_at(sling, target, self.powers)
        for point in self.weak_points(blocks, pig_rows):
            shots += shots_at(sling, point, (1.0,), "support")
        for row in blocks:
            if BLOCK_TYPES[BLOCK_TYPE_NAMES[int(row[0])]][0] == "circle":
                shots += shots_at(sling, (row[2], row[3]), (1.0,), "round")
                shots += shots_at(sling, (row[2], row[3] - 0.5), (1.0,), "round")
        for row in tnt:
            if len(pigs) and np.min(np.hypot(*(pigs - row[:2]).T)) < 3.0:
                shots += shots_at(sling, row[:2], (1.0, 0.85), "tnt")
        scored = []
        for shot in shots:
            shape, steps = first_hit(world, shot, sling)
            piece = world.pieces.get(shape) if shape is not None else None
            score = {"pig": 0.0, "support": 0.6, "round": 0.4, "tnt": 0.8}[shot.kind]
            if piece is not None and piece.kind == PIG:
                score += 1.0
            elif piece is not None and piece.kind == TNT:
                score += 0.8
            elif piece is not None and shot.kind != "pig":
                score += 0.3 * (np.hypot(piece.body.position.x - shot.target[0],
                                         piece.body.position.y - shot.target[1]) < 0.5)
            if piece is not None:
                score += 0.2 * shot.power   # faster impact, more damage
                score -= 0.001 * steps       # earlier is surer
            scored.append((score, shot))
        scored.sort(key=lambda t: -t[0])
        return scored

    def shortlist(self, scored: list[tuple[float, Shot]]) -> list[Shot]:
        """The ``simulate`` shots to play out: the best-ranked of each strategy in turn
        (strategies ordered by their best rank), so no strategy crowds out the others."""
        queues: dict[str, list[Shot]] = {}
        for _, shot in scored:
            queues.setdefault(shot.kind, []).append(shot)
        out: list[Shot] = []
        while len(out) < self.simulate and any(queues.values()):
            for q in queues.values():
                if q and len(out) < self.simulate:
                    out.append(q.pop(0))
        return out

    def plan(self, observation) -> tuple[float, float]:
        level, scene = scene_from_observation(observation)
        world = World(level, scene)
        scored = self.candidates(observation, world)
        if not scored:
            return self.random_pig_shot(observation)
        outcomes = [(self._outcome(level, scene, shot.angle, shot.power), shot)
                    for shot in self.shortlist(scored)]
        if not outcomes:
            return scored[0][1].angle, scored[0][1].power
        outcomes.sort(key=lambda t: t[0], reverse=True)
        # the best few again, aimed off by the player's own noise either way: a shot that
        # kills only when aimed exactly is worth less than one that kills anyway
        robust = []
        for value, shot in outcomes[: self.robust]:
            off = [self._outcome(level, scene, shot.angle + d, shot.power)
                   for d in (-self.angle_noise, self.angle_noise)] if self.angle_noise else []
            robust.append((tuple(np.mean([value, *off], axis=0)), shot))
        best = max(robust, key=lambda t: t[0])[1] if robust else outcomes[0][1]
        return best.angle, best.power

    def _outcome(self, level, scene, angle: float, power: float) -> tuple[float, float, float]:
        """(pigs killed, blocks and TNT destroyed, damage) of one simulated shot."""
        r = World(level, scene).shoot(angle, power, max_time=self.sim_time, record=False)
        return (float(r.kills), float(r.blocks_destroyed + r.tnt_exploded),
                min(r.damage, 50.0))
