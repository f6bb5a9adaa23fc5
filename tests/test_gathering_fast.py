"""The production gathering world (compiled engine and sensors) against the pymunk reference it
replaced (``replication/references/gathering``).

- Where the model is deterministic without contacts (drive, lateral grip, ground friction,
  damping, the gripping heuristic's arithmetic), the trajectories are the reference's bit for bit.
- The sensors are the reference's bytes on any state.
- With contacts (found by closed forms, solved in another pair order than Chipmunk's tree
  gives), trajectories agree within 1e-6 m for a stated share of worlds over a stated horizon
  under a closed-loop controller, and a task-level quantity (the score of fixed random
  controllers) agrees episode by episode for most episodes and in the mean.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import GATHERING_WORLD

from replication.references.gathering import ReferenceWorlds
from replication.references.gathering import sensors as ref_sensors
from replication.references.gathering import world as ref_world
from replication.tasks.gathering import sensors as gs
from replication.tasks.gathering import world as gw
from replication.tasks.gathering.constants import ENVIRONMENTS
from replication.tasks.gathering.env import advance, observe, rollout
from replication.tasks.gathering.world import Arena, Layout, Worlds, random_layout

QUICK = Arena(8.0, 4.0, 1.6)  # the config's task_params: arena 8 m (4 robots)
SOURCE = Arena(40.0, 20.0, 8.0)  # the source's world: 40 m, 20 robots


def _layouts(arena, n_robots, env, n, seed):
    rng = np.random.default_rng(seed)
    return [random_layout(rng, arena, n_robots, ENVIRONMENTS[env]) for _ in range(n)]


def _policy(seed: int):
    """A fixed random linear controller with sigmoid outputs (drives, turns, grips)."""
    w = np.random.default_rng(seed).normal(size=(gs.N_OBS, 2)) * 3
    return lambda obs: 1 / (1 + np.exp(-(obs @ w - 0.5)))


def _pos_error(a, b) -> np.ndarray:
    """Largest position difference of any robot or box, per world (m)."""
    return np.maximum(np.abs(a.rpos - b.rpos).max(axis=(1, 2)), np.abs(a.bpos - b.bpos).max(axis=(1, 2)))


def test_free_motion_is_the_reference_s_bit_for_bit():
    """Robots far apart (no contact) under random wheel commands: drive, lateral grip, ground
    friction joints and damping give the reference's positions, angles and velocities exactly."""
    robots = np.array([[2.0, 5.0, 0.3], [5.0, 5.0, 2.0], [8.0, 6.0, -1.0], [5.0, 8.5, 3.0]])
    lay = Layout(robots, np.array([[9.2, 9.2, 0.2]]), np.array([0]), np.array([False]))
    arena = Arena(10.0, 5.0, 2.0)
    fast, ref = Worlds([lay], arena, 30), ReferenceWorlds([lay], arena, 30)
    rng = np.random.default_rng(0)
    for _ in range(60):
        out = rng.uniform(0.6, 1.0, (1, 4, 2))  # forward, turning
        advance(fast, out)
        advance(ref, out)
        for a, b in ((fast.rpos, ref.rpos), (fast.rang, ref.rang), (fast.rvel, ref.rvel), (fast.rom, ref.rom)):
            assert np.array_equal(a, b)
    assert np.abs(fast.rpos - robots[None, :, :2]).max() > 0.3  # they did move


def test_source_size_world_follows_the_reference_exactly_while_nothing_touches():
    """The source's world (40 m, 20 robots, 15 boxes) under a closed-loop controller: until the
    first contact of a world its trajectory, sensors and grips are the reference's bytes."""
    layouts = _layouts(SOURCE, 20, 2, 2, 3)
    fast, ref = Worlds(layouts, SOURCE, 30), ReferenceWorlds(layouts, SOURCE, 30)
    policy = _policy(1)
    for _ in range(40):
        o_fast, o_ref = observe(fast), observe(ref)
        assert np.array_equal(o_fast, o_ref)
        advance(fast, policy(o_fast))
        advance(ref, policy(o_ref))
        if fast.n_arb.any():
            break
        assert np.array_equal(fast.rpos, ref.rpos) and np.array_equal(fast.bpos, ref.bpos)
        assert np.array_equal(fast.attached, ref.attached)


@pytest.mark.parametrize("seed", range(3))
def test_readings_of_random_scenes_are_the_reference_s(seed):
    """Dense random scenes (robots and boxes close together, every sensor sees something)."""
    arena = Arena(6.0, 3.0, 1.2)
    rng = np.random.default_rng(seed)
    layouts = [random_layout(rng, arena, 8, ((4, 2), (3, 1), (2, 1))) for _ in range(4)]
    fast, ref = Worlds(layouts, arena, 30), ReferenceWorlds(layouts, arena, 30)
    assert gs.observe(fast).tobytes() == ref_sensors.observe(ref).tobytes()
    assert gs.observe(fast).tobytes() == gs.observe_numpy(fast).tobytes()  # compiled = numpy readings
    assert (gs.observe(fast)[..., 6:] > 0).mean() > 0.3


def _scattered(arena: Arena, n_w: int, n_robots: int, env: int, seed: int) -> Worlds:
    """Worlds whose robots and boxes lie anywhere in the arena at any angle (overlaps and bodies
    on the walls allowed): every distance from a sensor to a body or a wall occurs."""
    rng = np.random.default_rng(seed)
    ws = Worlds(_layouts(SOURCE, n_robots, env, n_w, seed), arena, 30)  # (placed in a larger arena first)
    for pos, ang in ((ws.rpos, ws.rang), (ws.bpos, ws.bang)):
        pos[...] = rng.uniform(0.0, arena.size, pos.shape)
        ang[...] = rng.uniform(-np.pi, np.pi, ang.shape)
    return ws


@pytest.mark.parametrize("size", [4.0, 12.0, 40.0])
def test_observe_skipping_views_gives_every_view_s_bytes(size):
    """``observe`` skips the views that no body or wall can reach. On scattered scenes from dense
    (4 m) to sparse (40 m) its readings are the bytes of every view computed with the numpy
    readings (``observe_numpy``) and of the reference's sensors; the sparse scenes read nothing
    on most ultrasonic sensors (skipped views), the dense ones on few."""
    ws = _scattered(Arena(size, size / 2, size / 5), 60, 12, 2, int(size))
    fast = gs.observe(ws)
    assert fast.tobytes() == gs.observe_numpy(ws).tobytes()
    assert fast.tobytes() == ref_sensors.observe(ws).tobytes()
    silent = (fast[..., 6:9] == 0).mean()
    assert silent > 0.5 if size == 40.0 else silent < 0.1, silent


@pytest.mark.parametrize("gap", [-1e-7, 1e-7])
def test_observe_at_the_edge_of_a_view(gap):
    """A robot whose surface lies ``gap`` beyond the ultrasonic range on the edge ray of the
    front sensor's fan, and a wall ``gap`` beyond the range of the left sensor's middle ray: each
    is read (just inside) or not (just outside), as with every view computed."""
    arena = Arena(40.0, 20.0, 8.0)
    ws = _scattered(arena, 1, 2, 1, 0)
    edge = gs.US_FOV / 2
    origin = np.array([10.0 + gs.ROBOT_RADIUS, 30.0])
    reach = gs.US_RANGE + gw.ROBOT_RADIUS + gap  # centre distance of a surface at range + gap
    ws.rpos[0] = [[10.0, 30.0], origin + reach * np.array([np.cos(edge), np.sin(edge)])]
    ws.rang[0] = [0.0, 0.0]
    ws.bpos[0] = 20.0  # the boxes out of reach
    ws.rpos[0, 0, 1] = arena.size - gs.ROBOT_RADIUS - gs.US_RANGE - gap  # the wall above the left sensor
    ws.rpos[0, 1, 1] += ws.rpos[0, 0, 1] - 30.0
    fast = gs.observe(ws)
    assert fast.tobytes() == gs.observe_numpy(ws).tobytes() == ref_sensors.observe(ws).tobytes()
    assert (fast[0, 0, 6] > 0) == (gap < 0) and (fast[0, 0, 7] > 0) == (gap < 0), fast[0, 0, 6:9]


def test_contact_trajectories_agree_within_tolerance():
    """100 quick-scale worlds (8 m, 4 robots, environment 1) under one closed-loop controller:
    at least 95% of the worlds within 1e-6 m of the reference after 10 steps, 70% after 50 steps
    and 50% after 150 (contacts are chaotic: a world that once differs drifts apart; measured
    0.99, 0.79 and 0.63 when this was written)."""
    layouts = _layouts(QUICK, 4, 1, 100, 5)
    fast, ref = Worlds(layouts, QUICK, 30), ReferenceWorlds(layouts, QUICK, 30)
    policy = _policy(7)
    share = {}
    contacts = 0
    for t in range(1, 151):
        advance(fast, policy(observe(fast)))
        advance(ref, policy(observe(ref)))
        contacts += int(fast.n_arb.sum())
        if t in (10, 50, 150):
            share[t] = float((_pos_error(fast, ref) < 1e-6).mean())
    assert contacts > 1000  # the comparison is about contacts
    assert share[10] >= 0.95 and share[50] >= 0.7 and share[150] >= 0.5, share


@pytest.mark.parametrize("env", [1, 2, 3])
def test_scores_of_random_controllers_agree(env):
    """The task-level quantity: the scores of 60 fixed random controllers (one per layout, 150
    steps) are the reference's in at least 90% of the episodes, and their means within 2 points."""
    rng = np.random.default_rng(10 + env)
    layouts = [random_layout(rng, QUICK, 4, ENVIRONMENTS[env]) for _ in range(60)]
    w = rng.normal(size=(60, gs.N_OBS, 2)) * 3

    def policy(obs):
        return 1 / (1 + np.exp(-(np.einsum("wrj,wjk->wrk", obs, w) - 0.5)))

    fast = rollout(policy, layouts, QUICK, 30, 150)
    ref = rollout(policy, layouts, QUICK, 30, 150, worlds=ReferenceWorlds)
    assert (fast["score"] == ref["score"]).mean() >= 0.9
    assert abs(fast["score"].mean() - ref["score"].mean()) <= 2.0


def test_same_seed_same_bytes():
    layouts = _layouts(QUICK, 4, 1, 10, 2)
    a = rollout(_policy(3), layouts, QUICK, 30, 120)
    b = rollout(_policy(3), layouts, QUICK, 30, 120)
    assert all(np.asarray(a[k]).tobytes() == np.asarray(b[k]).tobytes() for k in a)


def test_constants_are_the_reference_s():
    """The reference imports the production world's and sensors' constants, arena and layout
    (the same objects, no silent drift), but writes its formulas itself (drive, rays, readings:
    ``tests/test_gathering.py`` holds them bit for bit against production's)."""
    checked = 0
    for mod_fast, mod_ref in ((gw, ref_world), (gs, ref_sensors)):
        for name in dir(mod_ref):
            b = getattr(mod_ref, name)
            if name.isupper() and name in vars(mod_fast) and isinstance(b, (int, float, np.ndarray)):
                assert getattr(mod_fast, name) is b, name
                checked += 1
    assert checked > 40
    assert ref_world.Arena is gw.Arena and ref_world.Layout is gw.Layout
    own = {gw: (ref_world, ("drive_ramp", "wheels_for_angle")),
           gs: (ref_sensors, ("rays", "ir_reading", "us_reading", "floor_reading", "camera_reading"))}
    for mod_fast, (mod_ref, names) in own.items():
        assert not any(getattr(mod_ref, name) is getattr(mod_fast, name) for name in names)

# the compiled world: see conftest.GATHERING_WORLD
pytestmark = [GATHERING_WORLD]
