"""neat_sane_gathering: work units of each scale, counted from config.yaml (``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "neat_sane_gathering"
UNITS = {
    "world_steps": Unit(
        "world_steps", "steps", "world_steps_per_s",
        "world-steps (one team, one step), runs x generations x teams x episodes x max_steps "
        "in the configured world (8 m, 4 robots): an upper bound (an episode ends once every "
        "resource is home); the rate is that of the first generation of a paper-scale `neat_env1` trial (its 5 "
        "episodes of up to 10 000 steps)."),
}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: every condition steps the same world."""
    return "world_steps"

