"""Sensors: the compiled rays against pymunk's segment queries, cones against pymunk's point
queries, and every sensor on a hand-built scene."""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pytest
from conftest import GATHERING_WORLD

from replication.references.gathering import ReferenceWorlds
from replication.tasks.gathering import sensors as gs
from replication.tasks.gathering.world import Arena, Layout, Worlds, random_layout

ARENA = Arena(10.0, 5.0, 2.0)
KIND_OF_SHAPE = {pymunk.Segment: gs.WALL, pymunk.Circle: gs.ROBOT}


def _scene(seed: int) -> Worlds:
    rng = np.random.default_rng(seed)
    return Worlds([random_layout(rng, ARENA, 6, ((8, 2), (4, 1), (4, 1)))], ARENA, 30)


def _pymunk_of(ws: Worlds):
    """The pymunk world of ``ws``'s layout (the reference's, in the same initial state)."""
    lay = Layout(np.column_stack([ws.rpos[0], ws.rang[0]]), np.column_stack([ws.bpos[0], ws.bang[0]]),
                 ws.kinds[0], ws.trash[0])
    return ReferenceWorlds([lay], ARENA, 30).worlds[0]


@pytest.mark.parametrize("seed", range(4))
def test_rays_match_pymunk_segment_queries(seed):
    ws = _scene(seed)
    world = _pymunk_of(ws)
    o, d = gs.rays(ws.rpos, ws.rang, gs.RAY_BEARING, gs.RAY_ANGLE)
    n_r, k = o.shape[1], o.shape[2]
    g = gs.sense(ws, ray_range=np.full(k, 12.0))  # whole rays: every one meets a wall at the latest
    t, kind = g["t"][0], g["kind"][0]
    checked = 0
    for r in range(n_r):
        filt = pymunk.ShapeFilter(group=r + 1)
        for j in range(k):
            reach = 12.0  # beyond any wall: every ray hits something
            start, end = o[0, r, j], o[0, r, j] + reach * d[0, r, j]
            hit = world.space.segment_query_first(tuple(start), tuple(end), 0.0, filt)
            assert hit is not None
            assert t[r, j] == pytest.approx(hit.alpha * reach, abs=1e-6)
            if isinstance(hit.shape, pymunk.Poly):
                b = world.box_shapes.index(hit.shape)
                expected = gs.TRASH if ws.trash[0, b] else gs.RESOURCE
            else:
                expected = KIND_OF_SHAPE[type(hit.shape)]
            assert kind[r, j] == expected
            checked += 1
    assert checked == n_r * k


def _sector(o: np.ndarray, heading: float, fov: float, reach: float, n: int = 128) -> pymunk.Poly:
    arc = [tuple(o + reach * np.array([math.cos(a), math.sin(a)]))
           for a in heading + np.linspace(-fov / 2, fov / 2, n)]
    space = pymunk.Space()
    poly = pymunk.Poly(space.static_body, [tuple(o)] + arc)
    space.add(poly)
    return poly


@pytest.mark.parametrize("seed", range(3))
def test_cone_membership_matches_pymunk_point_queries(seed):
    rng = np.random.default_rng(seed)
    o = rng.uniform(3, 7, (1, 4, 2))
    heading = rng.uniform(-math.pi, math.pi, (1, 4))
    points = rng.uniform(0, 10, (1, 200, 2))
    cos_half = math.cos(gs.CAMERA_FOV / 2)
    agree = 0
    for r in range(4):
        poly = _sector(o[0, r], heading[0, r], gs.CAMERA_FOV, gs.CAMERA_RANGE)
        for m in range(200):
            rel = points[0, m] - o[0, r]
            dist = math.hypot(*rel)
            ang = (math.atan2(rel[1], rel[0]) - heading[0, r] + math.pi) % (2 * math.pi) - math.pi
            if abs(dist - gs.CAMERA_RANGE) < 1e-3 or abs(abs(ang) - gs.CAMERA_FOV / 2) < 1e-3:
                continue  # on the boundary (the polygon's arc is a chord approximation)
            ref = poly.point_query(tuple(points[0, m])).distance < 0
            inside = gs.in_cone(*points[0, m], *o[0, r], math.cos(heading[0, r]), math.sin(heading[0, r]),
                                cos_half, gs.CAMERA_RANGE)
            assert inside == ref
            agree += 1
    assert agree > 700


def _one(robots, boxes=(), kinds=(), trash=()) -> Worlds:
    boxes = np.array(boxes, dtype=float).reshape(-1, 3)
    lay = Layout(np.array(robots, dtype=float), boxes, np.array(kinds, dtype=int), np.array(trash, dtype=bool))
    return Worlds([lay], ARENA, 30)


def test_ultrasonic_colour_and_ir_on_a_box_ahead():
    # robot at (5, 5) facing east; a resource box (0.4 m) 1.0 m ahead of the front sensor
    ws = _one([[5.0, 5.0, 0.0]], [[5.15 + 1.0 + 0.2, 5.0, 0.0]], [0], [False])
    obs = gs.observe(ws)[0, 0]
    assert obs[6] == pytest.approx(1 - (1.0 - 0.2) / 3.8, abs=1e-9)  # US 0
    assert obs[9] == 0.0  # colour: a resource reads 0
    assert obs[:5].max() == 0.0  # IR: nothing within 0.2 m
    ws = _one([[5.0, 5.0, 0.0]], [[5.15 + 1.0 + 0.2, 5.0, 0.0]], [0], [True])
    assert gs.observe(ws)[0, 0, 9] == 1.0  # colour: trash reads 1
    ws = _one([[5.0, 5.0, 0.0], [6.0, 5.2, 0.0]])
    assert gs.observe(ws)[0, 0, 9] == 0.5  # colour: a robot reads 0.5


def test_ir_peaks_at_a_few_millimetres_behind():
    # a second robot 3 mm behind the IR sensor at bearing 180 degrees
    ws = _one([[5.0, 5.0, 0.0], [5.0 - 0.3 - 0.003, 5.0, 0.0]])
    obs = gs.observe(ws)[0, 0]
    assert obs[4] == pytest.approx(gs.ir_curve(np.array(3.0)), abs=1e-6) and obs[4] > 0.99
    assert obs[0] == obs[1] == 0.0  # the front IR sensors see nothing
    assert gs.ir_curve(np.array(30.0)) < 0.01


def test_floor_sensor_sees_home_only():
    inside = _one([[5.0, 1.0, 0.0]])
    outside = _one([[5.0, 5.0, 0.0]])
    assert gs.observe(inside)[0, 0, 5] == pytest.approx(1.0, abs=0.01)
    assert gs.observe(outside)[0, 0, 5] == 0.0 or gs.observe(outside)[0, 0, 5] < 1e-6


def test_camera_density_ratio():
    # two medium boxes (need 2 each: N = 4) and one other robot (R = 2) in the cone: 0.5
    heading = gs.CAMERA_BEARING
    ahead = lambda dist, off: [5.0 + dist * math.cos(heading + off), 5.0 + dist * math.sin(heading + off)]
    ws = _one([[5.0, 5.0, 0.0], ahead(1.0, 0.0) + [0.0]],
              [ahead(2.0, 0.3) + [0.0], ahead(2.0, -0.3) + [0.0]], [1, 1], [False, False])
    assert gs.observe(ws)[0, 0, 10] == pytest.approx(0.5)
    ws = _one([[5.0, 5.0, 0.0]])
    assert gs.observe(ws)[0, 0, 10] == 0.0  # nothing in view


def test_all_readings_in_unit_interval():
    obs = gs.observe(_scene(11))
    assert obs.shape == (1, 6, gs.N_OBS) and (obs >= 0).all() and (obs <= 1).all()


@pytest.mark.parametrize("seed", range(3))
def test_rays_within_range_match_pymunk_segment_queries(seed):
    """The rays as the readings use them (cut at each sensor's range, far bodies skipped): a
    pymunk query over the range finds the same first hit, or none where the ray reads inf."""
    ws = _scene(20 + seed)
    world = _pymunk_of(ws)
    o, d = gs.rays(ws.rpos, ws.rang, gs.RAY_BEARING, gs.RAY_ANGLE)
    t = gs.sense(ws)["t"][0]
    hits = 0
    for r in range(o.shape[1]):
        filt = pymunk.ShapeFilter(group=r + 1)
        for j, reach in enumerate(gs.RAY_RANGE):
            start, end = o[0, r, j], o[0, r, j] + reach * d[0, r, j]
            hit = world.space.segment_query_first(tuple(start), tuple(end), 0.0, filt)
            if hit is None:
                assert t[r, j] > reach - 1e-6
            else:
                assert t[r, j] == pytest.approx(hit.alpha * reach, abs=1e-6)
                hits += 1
    assert hits > 10

# the compiled world: see conftest.GATHERING_WORLD
pytestmark = [GATHERING_WORLD]
