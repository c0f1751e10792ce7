"""Angry Birds on pymunk physics as a shared-autonomy PettingZoo AEC game (paper 5.2)."""

from games.angry_birds.env import env, raw_env

__all__ = ["env", "raw_env"]
