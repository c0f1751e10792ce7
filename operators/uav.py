"""UAV surveillance players: the human's and the autonomy's flying policies.

Both fly the shortest route of ``games.uav.world`` (the route the UAV model assumes); their
skill (photo success, the human's fatigue) is the world's. Any ``OperatorPolicy`` that maps
the game's operator observation to an action can replace them.
"""

from __future__ import annotations

from games.uav.world import ShortestPathPolicy


class UAVHuman(ShortestPathPolicy):
    """The human's flying policy (its fatigue is the world's ``HumanSkill``)."""

    name = "uav-human"


class UAVAuto(ShortestPathPolicy):
    """The autonomy's flying policy (its skill is the world's ``AutoSkill``)."""

    name = "uav-auto"
