"""Aims the low arc at the pig nearest the ground (the bottom of the structure)."""

from __future__ import annotations

import numpy as np

from coop_sa.play.agents import OperatorPolicy
from games.angry_birds.ballistics import aim


class LowestPigPlayer(OperatorPolicy):
    """Shoots the lowest live pig with the flattest arc at full power."""

    name = "lowest-pig"

    def __init__(self, power: float = 1.0):
        self.power = float(power)
        self.profile = self.name

    def act(self, observation) -> np.ndarray:
        pigs = observation["pigs"][observation["pig_mask"] > 0]
        sling = tuple(observation["slingshot"])
        if len(pigs) == 0:
            return np.array([45.0, self.power])
        x, y = pigs[np.argmin(pigs[:, 2]), 1:3]   # columns: type, x, y, ...
        angles = aim(sling, (x, y), self.power)
        return np.array([angles[0] if angles else 45.0, self.power])
