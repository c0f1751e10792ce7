"""Bird flight without obstacles, integrated exactly as pymunk does it, and aiming.

Chipmunk moves a body with its current velocity and then updates the velocity,
``v <- v * damping**dt + g * dt``; reproducing that recurrence (rather than the continuous
parabola) lets a player aim at a pig with the physics' own drag and step size.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from games.angry_birds.physics import DAMPING, DT, GRAVITY, V_MAX

ANGLE_MIN, ANGLE_MAX = -20.0, 89.0   # degrees; the launch action's bounds
POWER_MIN, POWER_MAX = 0.0, 1.0
FLIGHT_STEPS = 240
_GRID = np.arange(ANGLE_MIN, ANGLE_MAX + 1e-9, 0.25)


@lru_cache(maxsize=64)
def _flights(power: float) -> tuple[np.ndarray, np.ndarray]:
    """Offsets from the slingshot (x, y) of shape (angles, steps) for the angle grid."""
    d = DAMPING ** DT
    a = np.radians(_GRID)
    vx = power * V_MAX * np.cos(a)[:, None]
    vy = power * V_MAX * np.sin(a)[:, None]
    n = np.arange(FLIGHT_STEPS)[None, :]
    decay = d ** n
    geo = (1 - decay) / (1 - d)                    # sum_{k<n} d^k
    vx_n = vx * decay
    vy_n = vy * decay + GRAVITY * DT * geo
    x = np.cumsum(vx_n, axis=1) * DT               # position after n+1 steps
    y = np.cumsum(vy_n, axis=1) * DT
    x.setflags(write=False)
    y.setflags(write=False)
    return x, y


def flight(sling: tuple[float, float], angle_deg: float, power: float,
           steps: int = FLIGHT_STEPS) -> np.ndarray:
    """Bird positions (steps, 2) after each physics step, ignoring obstacles."""
    d = DAMPING ** DT
    a = math.radians(angle_deg)
    n = np.arange(steps)
    decay = d ** n
    vx = power * V_MAX * math.cos(a) * decay
    vy = power * V_MAX * math.sin(a) * decay + GRAVITY * DT * (1 - decay) / (1 - d)
    out = np.empty((steps, 2))
    out[:, 0] = sling[0] + np.cumsum(vx) * DT
    out[:, 1] = sling[1] + np.cumsum(vy) * DT
    return out


def aim(sling: tuple[float, float], target: tuple[float, float], power: float) -> list[float]:
    """Launch angles (degrees, low arc first) whose flight passes through ``target`` at the
    given power; empty when the target is out of reach."""
    x, y = _flights(round(float(power), 4))
    tx, ty = target[0] - sling[0], target[1] - sling[1]
    if tx <= 0:
        return []
    # y where each flight crosses x = tx (flights go right while vx > 0)
    reach = x[:, -1] >= tx
    idx = np.argmax(x >= tx, axis=1)
    idx = np.maximum(idx, 1)
    rows = np.arange(len(_GRID))
    x0, x1 = x[rows, idx - 1], x[rows, idx]
    y0, y1 = y[rows, idx - 1], y[rows, idx]
    frac = np.clip((tx - x0) / np.maximum(x1 - x0, 1e-12), 0, 1)
    miss = np.where(reach, y0 + frac * (y1 - y0) - ty, np.nan)
    m0, m1 = miss[:-1], miss[1:]
    cross = np.flatnonzero(~np.isnan(m0) & ~np.isnan(m1) & ((m0 > 0) != (m1 > 0)))
    t = m0[cross] / (m0[cross] - m1[cross])
    roots = [float(r) for r in _GRID[cross] + t * (_GRID[cross + 1] - _GRID[cross])]
    if len(roots) > 2:  # keep the lowest and the highest arc
        roots = [roots[0], roots[-1]]
    return roots
