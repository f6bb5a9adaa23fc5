"""The production gathering world against the pymunk reference it replaced
(``replication/references/gathering``): the same bytes, step by step and episode by episode.

The production world keeps pymunk for the physics and compiles the sensors and the grip search
(numba), in the reference's floating-point order; so every quantity is compared exactly:
observations, body states, grips and collections after every step, and the rollout's results.
"""

from __future__ import annotations

import numpy as np
import pytest

from replication.references.gathering import ReferenceWorlds
from replication.references.gathering import sensors as ref_sensors
from replication.references.gathering import world as ref_world
from replication.tasks.gathering import sensors as gs
from replication.tasks.gathering import world as gw
from replication.tasks.gathering.env import advance, observe, rollout
from replication.tasks.gathering.world import ENVIRONMENTS, Arena, Worlds, random_layout

QUICK = (Arena(8.0, 4.0, 1.6), 4, 1)  # the config's task_params: arena 8 m, 4 robots
SOURCE = (Arena(40.0, 20.0, 8.0), 20, 2)  # the source's world: 40 m, 20 robots


def _layouts(scale, n, seed):
    arena, n_r, env = scale
    rng = np.random.default_rng(seed)
    return [random_layout(rng, arena, n_r, ENVIRONMENTS[env]) for _ in range(n)]


def _policy(seed: int):
    """A fixed random linear controller with sigmoid outputs (drives, turns, grips)."""
    w = np.random.default_rng(seed).normal(size=(gs.N_OBS, 2)) * 3
    return lambda obs: 1 / (1 + np.exp(-(obs @ w - 0.5)))


def _state(ws) -> list[np.ndarray]:
    return [ws.rpos, ws.rang, ws.rvel, ws.rom, ws.bpos, ws.bang, ws.bvel, ws.bom, ws.attached,
            ws.n_attached, ws.collected, ws.locked, ws.waited, ws.cooldown, ws.active]


@pytest.mark.parametrize("scale, n_worlds, steps", [(QUICK, 6, 150), (SOURCE, 2, 200)])
def test_same_bytes_as_the_reference_every_step(scale, n_worlds, steps):
    layouts = _layouts(scale, n_worlds, 3)
    fast, ref = Worlds(layouts, scale[0], 10), ReferenceWorlds(layouts, scale[0], 10)
    policy = _policy(1)
    grips = 0
    for _ in range(steps):
        o_fast, o_ref = observe(fast), ref_sensors.observe(ref)
        assert o_fast.tobytes() == o_ref.tobytes()
        advance(fast, policy(o_fast))
        advance(ref, policy(o_ref))
        for a, b in zip(_state(fast), _state(ref)):
            assert np.asarray(a).tobytes() == np.asarray(b).tobytes()
        grips += int((fast.attached >= 0).sum())
    assert grips > 0  # the comparison covered gripping, welds and releases


def test_rollout_results_are_the_reference_s():
    arena = QUICK[0]
    layouts = _layouts(QUICK, 8, 11)
    fast = rollout(_policy(2), layouts, arena, 30, 200)
    ref = rollout(_policy(2), layouts, arena, 30, 200, worlds=ReferenceWorlds)
    assert fast.keys() == ref.keys()
    for key in fast:
        assert np.asarray(fast[key]).tobytes() == np.asarray(ref[key]).tobytes(), key


@pytest.mark.parametrize("seed", range(3))
def test_readings_of_random_scenes_are_the_reference_s(seed):
    """Dense random scenes (robots and boxes close together, every sensor sees something)."""
    arena = Arena(6.0, 3.0, 1.2)
    rng = np.random.default_rng(seed)
    layouts = [random_layout(rng, arena, 8, ((4, 2), (3, 1), (2, 1))) for _ in range(4)]
    fast, ref = Worlds(layouts, arena, 30), ReferenceWorlds(layouts, arena, 30)
    assert gs.observe(fast).tobytes() == ref_sensors.observe(ref).tobytes()
    assert (gs.observe(fast)[..., 6:] > 0).mean() > 0.3


def test_constants_are_the_reference_s():
    """The production world and sensors read the reference's constants (no silent drift)."""
    for mod_fast, mod_ref in ((gw, ref_world), (gs, ref_sensors)):
        for name in dir(mod_ref):
            if name.isupper() and hasattr(mod_fast, name) and not name.startswith("_"):
                a, b = getattr(mod_fast, name), getattr(mod_ref, name)
                if isinstance(b, (int, float, np.ndarray, tuple, dict)):
                    assert np.array_equal(np.asarray(a, dtype=object), np.asarray(b, dtype=object)) \
                        if isinstance(b, dict) else np.array_equal(a, b), name
