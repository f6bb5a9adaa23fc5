"""The 11 sensor readings of every robot of every world at once: the reference's numpy geometry.

The sensors (Jang 2015 Table 2, the simulator's reading functions, the cone approximation, the
input order) are the ones described in ``replication/tasks/gathering/sensors.py``, and only
its *constants* are imported from there: the sensor table (bearings, fields of view, ranges,
the rays' fan ``RAY_*``, the colour code ``COLOUR_OF``). The rays' origins and directions
(:func:`rays`) and the reading functions (:func:`ir_reading`, :func:`us_reading`,
:func:`floor_reading`, :func:`camera_reading`) are written here again from the simulator's
reading functions, so that the reference does not share a mistake of production's code. Also
this module's own is the former implementation of the
geometry, in numpy over all rays and bodies at once: the ray casts (:func:`cast`), the cone
membership (:func:`in_cone`) and the nearest body in a cone (:func:`cone_nearest`), composed
into the readings by :func:`observe`. ``tests/test_gathering_sensors.py`` checks the
production rays against ``pymunk.Space.segment_query_first`` and its cones against pymunk's
``point_query``; ``tests/test_gathering_fast.py`` the production readings against these bytes.
"""

from __future__ import annotations

import math

import numpy as np

from replication.references.gathering.world import ROBOT_RADIUS, Worlds
from replication.tasks.gathering.sensors import (
    CAMERA_BEARING,
    CAMERA_FOV,
    CAMERA_RANGE,
    COLOUR_BEARING,
    COLOUR_FOV,
    COLOUR_OF,
    COLOUR_RANGE,
    FLOOR_OFFSET,
    IR_RANGE,
    N_OBS,
    RAY_ANGLE,
    RAY_BEARING,
    RAY_RANGE,
    RAY_SENSOR,
    RESOURCE,
    ROBOT,
    TRASH,
    US_BEARINGS,
    US_FOV,
    US_MIN,
    US_RANGE,
    WALL,
)


def rays(rpos: np.ndarray, rang: np.ndarray, bearing: np.ndarray, angle: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray]:
    """Origins on the robot's rim (at ``bearing``) and unit directions (at ``angle``), both in
    the robot frame, of every ray of every robot: (W, R, K, 2) each, world frame."""
    at = rang[..., None] + bearing
    towards = rang[..., None] + angle
    rim = np.stack([np.cos(at), np.sin(at)], axis=-1)
    return rpos[:, :, None, :] + ROBOT_RADIUS * rim, np.stack([np.cos(towards), np.sin(towards)], axis=-1)


def _khepera(x_mm: np.ndarray) -> np.ndarray:
    """The simulator's Khepera IR response at ``x_mm``: 6.64 x the Gamma(k 2.5, theta 2) density,
    capped at 1 (``x_mm`` clamped to [0, 1e6])."""
    x = np.minimum(np.maximum(x_mm, 0.0), 1e6)
    density = x ** 1.5 * np.exp(-x / 2.0) / (math.gamma(2.5) * 2.0 ** 2.5)
    return np.minimum(6.64 * density, 1.0)


def ir_reading(d: np.ndarray) -> np.ndarray:
    """IR from the nearest distance ``d`` (m), scaled onto the curve's 0.2 m; 0 beyond range."""
    return np.where(d <= IR_RANGE, _khepera(d * (0.2 / IR_RANGE) * 1000.0), 0.0)


def us_reading(d: np.ndarray) -> np.ndarray:
    """Ultrasonic from the nearest distance ``d`` (m): 1 up to ``US_MIN``, falling linearly to
    0 at ``US_RANGE``, 0 beyond."""
    falling = 1.0 - (d - US_MIN) / (US_RANGE - US_MIN)
    return np.where(d <= US_MIN, 1.0, np.where(d <= US_RANGE, falling, 0.0))


def floor_reading(point: np.ndarray, home: tuple[float, float, float, float]) -> np.ndarray:
    """The floor sensor at ``point``: the IR response at its distance (mm) from the home
    rectangle ``home`` (x0, y0, x1, y1) plus 2.5 mm (0 inside, so 2.5 mm there)."""
    x0, y0, x1, y1 = home
    px, py = point[..., 0], point[..., 1]
    out_x = np.maximum(np.maximum(x0 - px, px - x1), 0.0)
    out_y = np.maximum(np.maximum(y0 - py, py - y1), 0.0)
    return _khepera(1000.0 * np.hypot(out_x, out_y) + 2.5)


def camera_reading(n_robots: np.ndarray, n_needed: np.ndarray) -> np.ndarray:
    """The camera's density ratio: R = 1 + the robots seen, N = the robots the boxes seen need;
    R / N where N > 0 and R <= N, else 0."""
    r = 1.0 + n_robots
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((n_needed > 0) & (r <= n_needed), r / np.maximum(n_needed, 1), 0.0)


def cast(o: np.ndarray, d: np.ndarray, rpos: np.ndarray, bpos: np.ndarray, bang: np.ndarray,
         half: np.ndarray, box_kind: np.ndarray, size: float) -> tuple[np.ndarray, np.ndarray]:
    """Nearest hit distance and kind for rays (W, N, 2) against robots, boxes and walls.

    Robots are circles (a ray starting on its own robot's perimeter and pointing outward cannot
    hit it; rays that start inside a body are ignored by that body), boxes are rotated squares
    (slab test in the box frame), walls the arena square. ``box_kind`` (W, B) is RESOURCE or TRASH.
    """
    # walls: exit distance from the square [0, size]^2
    with np.errstate(divide="ignore", invalid="ignore"):
        tx = np.where(d[..., 0] > 0, (size - o[..., 0]) / d[..., 0],
                      np.where(d[..., 0] < 0, -o[..., 0] / d[..., 0], np.inf))
        ty = np.where(d[..., 1] > 0, (size - o[..., 1]) / d[..., 1],
                      np.where(d[..., 1] < 0, -o[..., 1] / d[..., 1], np.inf))
    best = np.minimum(tx, ty)
    kind = np.full(best.shape, WALL)
    # robots: |o + t d - c| = r, smallest t >= 0 with the origin outside the circle
    oc = rpos[:, None, :, :] - o[:, :, None, :]  # (W, N, R, 2)
    b = np.einsum("wnrk,wnk->wnr", oc, d)
    cc = np.einsum("wnrk,wnrk->wnr", oc, oc) - ROBOT_RADIUS ** 2
    disc = b * b - cc
    with np.errstate(invalid="ignore"):
        t = b - np.sqrt(disc)
    t = np.where((disc >= 0) & (cc > 1e-12) & (t >= 0), t, np.inf)
    tr = t.min(axis=2)
    kind = np.where(tr < best, ROBOT, kind)
    best = np.minimum(best, tr)
    # boxes: bounding-circle pre-test on every (ray, box) pair, exact slab test on the few left
    # (float32 with a 1 mm margin: the test only has to be conservative; hits are exact below)
    b32, o32, d32 = bpos.astype(np.float32), o.astype(np.float32), d.astype(np.float32)
    rx, ry = b32[:, None, :, 0] - o32[..., 0, None], b32[:, None, :, 1] - o32[..., 1, None]  # (W, N, B)
    dxw, dyw = d32[..., 0, None], d32[..., 1, None]
    proj = rx * dxw + ry * dyw
    rb = (half[:, None, :] * math.sqrt(2.0) + 1e-3).astype(np.float32)
    cand = (np.abs(rx * dyw - ry * dxw) <= rb) & (proj >= -rb) & (proj <= best.astype(np.float32)[..., None] + rb)
    w, n, k = np.nonzero(cand)
    rx, ry = bpos[w, k, 0] - o[w, n, 0], bpos[w, k, 1] - o[w, n, 1]
    ang = bang[w, k]
    c, s = np.cos(ang), np.sin(ang)
    qx, qy = -rx, -ry  # ray origin relative to the box centre
    ox, oy = c * qx + s * qy, -s * qx + c * qy
    ddx, ddy = d[w, n, 0], d[w, n, 1]
    lx, ly = c * ddx + s * ddy, -s * ddx + c * ddy
    lx = np.where(np.abs(lx) < 1e-12, 1e-12, lx)
    ly = np.where(np.abs(ly) < 1e-12, 1e-12, ly)
    h = half[w, k]
    x1, x2 = (-h - ox) / lx, (h - ox) / lx
    y1, y2 = (-h - oy) / ly, (h - oy) / ly
    tmin = np.maximum(np.minimum(x1, x2), np.minimum(y1, y2))
    tmax = np.minimum(np.maximum(x1, x2), np.maximum(y1, y2))
    t_hit = np.where((tmax >= tmin) & (tmin >= 0), tmin, np.inf)
    flat = w * best.shape[1] + n
    tb = np.full(best.size, np.inf)
    np.minimum.at(tb, flat, t_hit)  # nearest box per ray
    nearest = np.isfinite(t_hit) & (t_hit == tb[flat])
    kb = np.zeros(best.size, dtype=kind.dtype)
    kb[flat[nearest]] = box_kind[w[nearest], k[nearest]]
    tb, kb = tb.reshape(best.shape), kb.reshape(best.shape)
    kind = np.where(tb < best, kb, kind)
    best = np.minimum(best, tb)
    return best, kind


def in_cone(o: np.ndarray, heading: np.ndarray, fov: float, reach: float, points: np.ndarray
            ) -> np.ndarray:
    """(W, R, M): point m (W, M, 2) lies in the cone of robot r (origin o, direction angle heading)."""
    rx = points[:, None, :, 0] - o[:, :, None, 0]
    ry = points[:, None, :, 1] - o[:, :, None, 1]
    dist = np.sqrt(rx * rx + ry * ry)
    along = rx * np.cos(heading)[..., None] + ry * np.sin(heading)[..., None]
    return (dist <= reach) & (along >= dist * math.cos(fov / 2))  # angle to the axis <= fov / 2


def cone_nearest(ws: Worlds, bearing: float, fov: float, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """Nearest robot or box whose centre lies in a cone sensor's view: (distance, kind) (W, R).

    The distance is to the body's inscribed circle (centre distance minus radius or half side);
    it complements the rays, which can pass between bodies in a wide cone.
    """
    n_r = ws.shape[1]
    head = ws.rang + bearing
    o = ws.rpos + ROBOT_RADIUS * np.stack([np.cos(head), np.sin(head)], axis=-1)
    centres = np.concatenate([ws.rpos, ws.bpos], axis=1)
    radius = np.concatenate([np.full(ws.rpos.shape[:2], ROBOT_RADIUS), ws.half], axis=1)
    kinds = np.concatenate([np.full(ws.rpos.shape[:2], ROBOT), np.where(ws.trash, TRASH, RESOURCE)], axis=1)
    seen = in_cone(o, head, fov, reach, centres)
    seen[:, np.arange(n_r), np.arange(n_r)] = False  # not itself
    rel = centres[:, None, :, :] - o[:, :, None, :]
    dist = np.where(seen, np.maximum(np.hypot(rel[..., 0], rel[..., 1]) - radius[:, None, :], 0.0), np.inf)
    arg = np.argmin(dist, axis=2) if dist.shape[2] else np.zeros(dist.shape[:2], dtype=int)
    near = np.take_along_axis(dist, arg[..., None], axis=2)[..., 0]
    return near, np.take_along_axis(kinds, arg, axis=1)



def observe(ws: Worlds) -> np.ndarray:
    """Sensor readings (W, R, 11) of every robot, all in [0, 1]."""
    n_w, n_r, _ = ws.shape
    o, d = rays(ws.rpos, ws.rang, RAY_BEARING, RAY_ANGLE)
    k = len(RAY_ANGLE)
    box_kind = np.where(ws.trash, TRASH, RESOURCE)
    t, kind = cast(o.reshape(n_w, n_r * k, 2), d.reshape(n_w, n_r * k, 2), ws.rpos, ws.bpos,
                   ws.bang, ws.half, box_kind, ws.arena.size)
    t, kind = t.reshape(n_w, n_r, k), kind.reshape(n_w, n_r, k)
    t = np.where(t <= RAY_RANGE, t, np.inf)
    obs = np.zeros((n_w, n_r, N_OBS))
    for s in range(5):
        obs[..., s] = ir_reading(t[..., RAY_SENSOR == s].min(axis=-1))
    head = np.stack([np.cos(ws.rang), np.sin(ws.rang)], axis=-1)
    obs[..., 5] = floor_reading(ws.rpos + FLOOR_OFFSET * head, ws.arena.home)
    for j, s in enumerate(range(5, 8)):
        body, _ = cone_nearest(ws, US_BEARINGS[j], US_FOV, US_RANGE)
        obs[..., 6 + j] = us_reading(np.minimum(t[..., RAY_SENSOR == s].min(axis=-1), body))
    sel = RAY_SENSOR == 8
    tc, kc = t[..., sel], kind[..., sel]
    near = np.argmin(tc, axis=-1)
    t_ray = np.take_along_axis(tc, near[..., None], axis=-1)[..., 0]
    k_ray = np.take_along_axis(kc, near[..., None], axis=-1)[..., 0]
    body, k_body = cone_nearest(ws, COLOUR_BEARING, COLOUR_FOV, COLOUR_RANGE)
    k_near = np.where(body < t_ray, k_body, k_ray)
    obs[..., 9] = np.where(np.isfinite(np.minimum(t_ray, body)), COLOUR_OF[k_near], 0.0)
    cam_o = ws.rpos + ROBOT_RADIUS * np.stack([np.cos(ws.rang + CAMERA_BEARING), np.sin(ws.rang + CAMERA_BEARING)], -1)
    heading = ws.rang + CAMERA_BEARING
    robots_in = in_cone(cam_o, heading, CAMERA_FOV, CAMERA_RANGE, ws.rpos)
    robots_in &= ~np.eye(n_r, dtype=bool)[None]
    boxes_in = in_cone(cam_o, heading, CAMERA_FOV, CAMERA_RANGE, ws.bpos)
    needed = np.einsum("wrb,wb->wr", boxes_in.astype(float), ws.needs.astype(float))
    obs[..., 10] = camera_reading(robots_in.sum(axis=-1), needed)
    return obs
