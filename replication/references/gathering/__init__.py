"""The pymunk gathering world as it was before the compiled world (kept as the reference).

``world.py`` and ``sensors.py`` are the former ``replication/tasks/gathering/world.py`` and
``sensors.py``'s implementation of the step and of the sensors (pymunk spaces, numpy geometry);
what is a definition rather than an implementation (constants, ``Arena``, ``Layout``, the seeded
placement, the sensor table, the reading functions) they import from those production modules,
so the two worlds cannot drift apart. ``ReferenceWorlds``
adds the two methods the rollout calls (``advance``, ``observe``), composed of the old steps in
the old order, so ``replication.tasks.gathering.env.rollout`` can play either world. Used only
by the tests and the bench (``tests/test_gathering_fast.py``, ``neat_sane_gathering`` bench).
"""

from __future__ import annotations

import numpy as np

from replication.references.gathering.sensors import observe
from replication.references.gathering.world import Worlds


class ReferenceWorlds(Worlds):
    """The pymunk ``Worlds`` with the rollout's interface (see the module docstring)."""

    def advance(self, wheels: np.ndarray) -> None:
        """One control step from wheel commands (W, R, 2) in [-1, 1]: grip, drive, step, collect."""
        self.drive(self.heuristic(wheels))
        self.step()
        self.read()
        self.collect()

    def observe(self) -> np.ndarray:
        """Sensor readings (W, R, 11)."""
        return observe(self)
