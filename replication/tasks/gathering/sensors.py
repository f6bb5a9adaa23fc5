"""The 11 sensor readings of every robot of every world at once, in one compiled pass.

Jang (2015) Table 2 with the simulator's reading functions (study README): 5 infrared, 3
ultrasonic, one colour and one low-resolution camera sensor, plus the home floor sensor. A cone
sensor sits on the body's perimeter at bearing beta and looks along beta (orientation 0). Its
distance-type reading uses the nearest robot, box or wall met by ``RAYS`` rays fanned evenly
over the field of view or, for the wide ultrasonic and colour cones, a body whose centre lies
in the cone (distance to its inscribed circle), whichever is nearer: an approximation of the
JBox2D cone fixture that cannot miss a body between two rays. The camera counts bodies whose
centre lies in the cone.

The geometry (ray casts, cone membership) and the readings are compiled with numba, one call
for all worlds (``_sensor_kernel``); only bodies within a sensor's reach are tested, and in
``observe`` a sensor whose field of view no body and no wall can reach is not computed (it
reads nothing, as its geometry would give). The formulas are those of the numpy reference
(``replication/references/gathering/sensors.py``) in the same floating-point order, so the
readings are the same bytes (``tests/test_gathering_fast.py``; ``observe_numpy`` computes every
sensor's geometry and the readings in numpy). A hit beyond a ray's range is reported as ``inf``
(the reference's kind there is never read). ``tests/test_gathering_sensors.py``
checks the rays against ``pymunk.Space.segment_query_first`` and the cone membership against
pymunk's ``point_query`` on a polygonal sector, on random scenes.

Input order (the study's later phenotype): IR +40, -40, +140, -140, 180, floor, US 0, +90,
-90, colour, camera.
"""

from __future__ import annotations

import math
from typing import Protocol

import numba
import numpy as np

from replication.tasks.gathering.constants import ROBOT_RADIUS

N_OBS = 11
NONE, WALL, ROBOT, RESOURCE, TRASH = 0, 1, 2, 3, 4
IR_BEARINGS = np.radians([40.0, -40.0, 140.0, -140.0, 180.0])
IR_FOV, IR_RANGE = 0.2, 0.2  # the simulator's code range (Table 2 says 1.0; README)
US_BEARINGS = np.radians([0.0, 90.0, -90.0])
US_FOV, US_MIN, US_RANGE = 1.22, 0.2, 4.0
COLOUR_BEARING, CAMERA_BEARING = math.radians(15.0), math.radians(-15.0)
COLOUR_FOV, COLOUR_RANGE = 1.5, 3.0
CAMERA_FOV, CAMERA_RANGE = 1.5, 3.0
FLOOR_OFFSET = 0.95 * ROBOT_RADIUS
RAYS = {"ir": 1, "us": 3, "colour": 3}
#: colour reading of the nearest thing in the cone (the study's ColourRangedSensor)
COLOUR_OF = np.array([0.0, 1.0, 0.5, 0.0, 1.0])  # none, wall, robot, resource, trash



class SensedArena(Protocol):
    """The arena as the sensors read it: its side and its home strip."""

    size: float
    home: tuple[float, float, float, float]


class SensedWorlds(Protocol):
    """What the sensors read of a batch of worlds: the state arrays of ``world.Worlds`` (this
    module imports no world: the world calls :func:`observe`)."""

    shape: tuple[int, int, int]
    rpos: np.ndarray
    rang: np.ndarray
    bpos: np.ndarray
    bang: np.ndarray
    half: np.ndarray
    box_kind: np.ndarray
    needs: np.ndarray
    arena: SensedArena


def _fan(bearing: float, fov: float, n: int) -> np.ndarray:
    return bearing + (np.linspace(-fov / 2, fov / 2, n) if n > 1 else np.zeros(1))


def ray_table() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per ray: sensor bearing, ray angle (robot frame), range, sensor index (0-4 IR, 5-7 US, 8 colour)."""
    bearing, angle, rng, idx = [], [], [], []
    sensors = ([(b, IR_FOV, IR_RANGE, RAYS["ir"]) for b in IR_BEARINGS]
               + [(b, US_FOV, US_RANGE, RAYS["us"]) for b in US_BEARINGS]
               + [(COLOUR_BEARING, COLOUR_FOV, COLOUR_RANGE, RAYS["colour"])])
    for k, (b, fov, r, n) in enumerate(sensors):
        for a in _fan(b, fov, n):
            bearing.append(b), angle.append(a), rng.append(r), idx.append(k)
    return np.array(bearing), np.array(angle), np.array(rng), np.array(idx)


RAY_BEARING, RAY_ANGLE, RAY_RANGE, RAY_SENSOR = ray_table()


def rays(rpos: np.ndarray, rang: np.ndarray, bearing: np.ndarray, angle: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray]:
    """World origins and unit directions (W, R, K, 2) of rays given in the robot frame."""
    th_o = rang[..., None] + bearing
    th_d = rang[..., None] + angle
    o = rpos[:, :, None, :] + ROBOT_RADIUS * np.stack([np.cos(th_o), np.sin(th_o)], axis=-1)
    return o, np.stack([np.cos(th_d), np.sin(th_d)], axis=-1)


BOX_EXTENT = math.sqrt(2.0)  # a square's corner lies at sqrt(2) x its half side from the centre
CULL_PAD = 1e-6  # m: a body this much beyond a sensor's reach is skipped (it cannot be seen)


@numba.njit(cache=True, error_model="numpy")
def in_cone(px: float, py: float, ox: float, oy: float, ch: float, sh: float, cos_half: float,
            reach: float) -> bool:
    """Point (px, py) lies in the cone at (ox, oy) looking along (ch, sh) = (cos, sin) of its
    heading, half-angle with cosine ``cos_half``, reach ``reach``; the reference's ``in_cone``."""
    rx, ry = px - ox, py - oy
    dist = math.sqrt(rx * rx + ry * ry)
    along = rx * ch + ry * sh
    return dist <= reach and along >= dist * cos_half  # angle to the axis <= fov / 2


def ir_curve(x_mm: np.ndarray) -> np.ndarray:
    """Khepera IR response: min(6.64 * GammaPDF(x; k=2.5, theta=2), 1), x in mm (simulator)."""
    x = np.minimum(np.maximum(x_mm, 0.0), 1e6)
    pdf = x ** 1.5 * np.exp(-x / 2.0) / (math.gamma(2.5) * 2.0 ** 2.5)
    return np.minimum(6.64 * pdf, 1.0)


def ir_reading(d: np.ndarray) -> np.ndarray:
    """IR value from the nearest distance (m); 0 beyond range."""
    return np.where(d <= IR_RANGE, ir_curve(d * (0.2 / IR_RANGE) * 1000.0), 0.0)


def us_reading(d: np.ndarray) -> np.ndarray:
    """Ultrasonic: 1 inside 0.2 m, linear to 0 at 4 m, 0 if nothing in range."""
    return np.where(d <= US_MIN, 1.0, np.where(d <= US_RANGE, 1.0 - (d - US_MIN) / (US_RANGE - US_MIN), 0.0))


def floor_reading(point: np.ndarray, home: tuple[float, float, float, float]) -> np.ndarray:
    """Home floor sensor: IR curve at (distance to the home AABB + 2.5 mm)."""
    x0, y0, x1, y1 = home
    dx = np.maximum(np.maximum(x0 - point[..., 0], point[..., 0] - x1), 0.0)
    dy = np.maximum(np.maximum(y0 - point[..., 1], point[..., 1] - y1), 0.0)
    return ir_curve(1000.0 * np.hypot(dx, dy) + 2.5)


def camera_reading(n_robots: np.ndarray, n_needed: np.ndarray) -> np.ndarray:
    """Density ratio: R = 1 + robots in the cone, N = robots the boxes in it need; R/N if N > 0 and R <= N."""
    r = 1.0 + n_robots
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((n_needed > 0) & (r <= n_needed), r / np.maximum(n_needed, 1), 0.0)


#: the cone sensors: ultrasonic 0, +90, -90, colour, then the camera
CONE_BEARING = np.array([*US_BEARINGS, COLOUR_BEARING, CAMERA_BEARING])
CONE_COS_HALF = np.array([math.cos(US_FOV / 2)] * 3 + [math.cos(COLOUR_FOV / 2), math.cos(CAMERA_FOV / 2)])
CONE_REACH = np.array([US_RANGE] * 3 + [COLOUR_RANGE, CAMERA_RANGE])


def _angle_table() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Distinct sensor angle offsets, and the offset index of each ray's origin and direction and
    of each cone (a one-ray sensor's direction, and a fan's middle ray, equal its bearing)."""
    offsets: list[float] = []

    def at(x: float) -> int:
        if x not in offsets:
            offsets.append(float(x))
        return offsets.index(x)

    origin = np.array([at(b) for b in RAY_BEARING])
    direction = np.array([at(a) for a in RAY_ANGLE])
    cones = np.array([at(b) for b in CONE_BEARING])
    return np.array(offsets), origin, direction, cones


OFFSETS, RAY_ORIGIN_AT, RAY_DIR_AT, CONE_AT = _angle_table()

#: the views: sensors 0-8 of ``RAY_SENSOR`` (IR 0-4, US 5-7, colour 8), then the camera (9); each
#: one's bearing, half field of view, reach, cone (``CONE_*`` index, -1: rays only) and rays (a
#: slice of ``RAY_*``). In ``observe`` a view that no body and no wall can reach reads "nothing"
#: without its geometry being computed.
VIEW_BEARING = np.array([*IR_BEARINGS, *US_BEARINGS, COLOUR_BEARING, CAMERA_BEARING])
VIEW_HALF = np.array([IR_FOV / 2] * 5 + [US_FOV / 2] * 3 + [COLOUR_FOV / 2, CAMERA_FOV / 2])
VIEW_REACH = np.array([IR_RANGE] * 5 + [US_RANGE] * 3 + [COLOUR_RANGE, CAMERA_RANGE])
VIEW_CONE = np.array([-1] * 5 + [0, 1, 2, 3, 4])
VIEW_RAYS = np.array([[np.flatnonzero(RAY_SENSOR == v)[0], np.flatnonzero(RAY_SENSOR == v)[-1] + 1]
                      if v < 9 else [0, 0] for v in range(10)])
#: each view's bearing in ``OFFSETS``: the origin of its rays, the axis of its cone
VIEW_AT = np.array([RAY_ORIGIN_AT[VIEW_RAYS[v, 0]] for v in range(9)] + [CONE_AT[4]])
VIEW_PAD = 1e-3  # m: the view test's margin, far above its rounding (it only decides what is computed)
assert np.all(np.diff(RAY_SENSOR) >= 0) and np.all(VIEW_HALF < math.pi / 2)
assert all(np.all(RAY_RANGE[RAY_SENSOR == v] <= VIEW_REACH[v]) for v in range(9))
assert np.all(np.abs(RAY_ANGLE - RAY_BEARING) <= VIEW_HALF[RAY_SENSOR]) and np.all(CONE_REACH <= VIEW_REACH[5:])
assert all(np.all(RAY_ORIGIN_AT[a:b] == VIEW_AT[v]) for v, (a, b) in enumerate(VIEW_RAYS[:9]))
assert np.all(CONE_AT == VIEW_AT[5:]) and np.all(VIEW_CONE[5:] == np.arange(5))


def _view_table() -> np.ndarray:
    """Per view, in the robot frame: its origin on the perimeter, its axis and the two edges of
    its field of view (unit vectors), the cosine of its half field of view, its reach."""
    def unit(a: float) -> list[float]:
        return [math.cos(a), math.sin(a)]

    return np.array([[ROBOT_RADIUS * math.cos(b), ROBOT_RADIUS * math.sin(b), *unit(b), *unit(b - h), *unit(b + h),
                      math.cos(h), r] for b, h, r in zip(VIEW_BEARING, VIEW_HALF, VIEW_REACH)])


VIEWS = _view_table()
RAY_LOCAL = np.column_stack([np.cos(RAY_ANGLE), np.sin(RAY_ANGLE)])  # each ray's direction, robot frame
#: m: a floor sensor farther from home reads 0 (ir_curve beyond 1500 mm: exp(-750) underflows to 0)
FLOOR_ZERO_M = 1.5
assert ir_curve(np.array([1000.0 * FLOOR_ZERO_M, 1e6])).tolist() == [0.0, 0.0]
IR_SCALE = 0.2 / IR_RANGE  # ir_reading's factor (m -> the curve's 0.2 m scale)
IR_NORM = math.gamma(2.5) * 2.0 ** 2.5  # ir_curve's Gamma(k = 2.5, theta = 2) normaliser


@numba.njit(cache=True, error_model="numpy")
def _ir_curve(x_mm: float) -> float:
    """``ir_curve`` for one value (same operations; once exp underflows to 0 the value is 0
    whatever the power, so the power is not taken)."""
    x = min(max(x_mm, 0.0), 1e6)
    e = math.exp(-x / 2.0)
    if e == 0.0:
        return 0.0  # = min(6.64 * (x ** 1.5 * 0.0 / IR_NORM), 1.0) for the finite x ** 1.5
    return min(6.64 * (x ** 1.5 * e / IR_NORM), 1.0)


@numba.njit(cache=True, error_model="numpy")
def _sensor_kernel(rpos: np.ndarray, rang: np.ndarray, bpos: np.ndarray, bang: np.ndarray, half: np.ndarray,
                   box_kind: np.ndarray, needs: np.ndarray, size: float, home: np.ndarray, ray_range: np.ndarray,
                   every: bool, obs: np.ndarray, t_out: np.ndarray, k_out: np.ndarray, cone_near_out: np.ndarray,
                   cone_kind_out: np.ndarray, cam_robots: np.ndarray, cam_needed: np.ndarray) -> None:
    """All sensors of every robot of every world in one pass: the geometry (ray casts, cones, the
    camera) and the readings (``ir_reading``, ``floor_reading``, ``us_reading``, the colour rule,
    ``camera_reading``) into ``obs`` (W, R, 11), the reference's formulas in its floating-point order.

    Per robot, the bodies that any of its sensors can reach are listed first (centre within the
    largest reach + its own radius + the body's extent); each view (``VIEW_*``: the sensor's rays,
    then its cone) tests only those. ``every``: every view is computed and its geometry written to
    ``t_out``/``k_out`` (ray hits, exact within ``ray_range``), ``cone_near_out``/``cone_kind_out``
    (the nearest body in each cone) and ``cam_*`` (``sense``). Otherwise (``observe``) a view whose
    sector (origin, field of view, reach + ``VIEW_PAD``) meets no wall and no candidate's bounding
    circle is skipped: its distances stay infinite and its counts zero, which is what its geometry
    gives within range, so the readings are the same bytes (``tests/test_gathering_fast.py``). The
    cosine and sine of a sensor angle (robot angle + ``OFFSETS[k]``, the reference's sums) are
    taken where a view needs them.
    """
    n_w, n_r, n_b = rpos.shape[0], rpos.shape[1], bpos.shape[1]
    rr = ROBOT_RADIUS * ROBOT_RADIUS
    max_reach = max(ray_range.max(), CONE_REACH.max()) + ROBOT_RADIUS + CULL_PAD
    cand = np.empty(n_r + n_b, dtype=np.int64)
    bc, bs = np.empty(n_b), np.empty(n_b)
    best, cone_near, cone_kind = np.empty(9), np.empty(4), np.empty(4, dtype=np.int64)
    x0, y0, x1, y1 = home[0], home[1], home[2], home[3]
    for w in range(n_w):
        for k in range(n_b):
            bc[k], bs[k] = math.cos(bang[w, k]), math.sin(bang[w, k])
        for r in range(n_r):
            px, py, ang = rpos[w, r, 0], rpos[w, r, 1], rang[w, r]
            c, s = math.cos(ang), math.sin(ang)
            n_cand = 0
            clear = np.inf  # the nearest candidate's bounding circle from the centre
            for m in range(n_r + n_b):
                if m < n_r:
                    cx, cy, ext = rpos[w, m, 0], rpos[w, m, 1], ROBOT_RADIUS
                else:
                    cx, cy, ext = bpos[w, m - n_r, 0], bpos[w, m - n_r, 1], BOX_EXTENT * half[w, m - n_r]
                lim = max_reach + ext
                if m != r and (cx - px) * (cx - px) + (cy - py) * (cy - py) <= lim * lim:
                    cand[n_cand] = m
                    n_cand += 1
                    clear = min(clear, math.sqrt((cx - px) * (cx - px) + (cy - py) * (cy - py)) - ext)
            wall_clear = min(px, py, size - px, size - py)  # the nearest wall from the centre
            clear_walls = min(clear, wall_clear)
            for k in range(9):
                best[k] = np.inf
            for k in range(4):
                cone_near[k], cone_kind[k] = np.inf, ROBOT
            t_ray, k_ray = np.inf, -1
            count, needed = 0, 0.0
            for v in range(VIEWS.shape[0]):
                far = VIEWS[v, 9] + VIEW_PAD
                if not every and (clear_walls if v < 9 else clear) <= ROBOT_RADIUS + far + VIEW_PAD:
                    # the view's sector in the world (the rotated table), then what it may meet
                    ox = px + (c * VIEWS[v, 0] - s * VIEWS[v, 1])
                    oy = py + (s * VIEWS[v, 0] + c * VIEWS[v, 1])
                    ux, uy = c * VIEWS[v, 2] - s * VIEWS[v, 3], s * VIEWS[v, 2] + c * VIEWS[v, 3]
                    ax, ay = c * VIEWS[v, 4] - s * VIEWS[v, 5], s * VIEWS[v, 4] + c * VIEWS[v, 5]
                    bx, by = c * VIEWS[v, 6] - s * VIEWS[v, 7], s * VIEWS[v, 6] + c * VIEWS[v, 7]
                    cos_half = VIEWS[v, 8]
                    seen = False
                    if v < 9 and wall_clear <= ROBOT_RADIUS + far + VIEW_PAD:  # walls: the sector's farthest
                        # reach along each outward normal
                        for nx, ny, wall in ((1.0, 0.0, size), (-1.0, 0.0, 0.0), (0.0, 1.0, size), (0.0, -1.0, 0.0)):
                            along = 1.0 if nx * ux + ny * uy >= cos_half else max(nx * ax + ny * ay, nx * bx + ny * by, 0.0)
                            seen |= nx * ox + ny * oy + far * along >= wall - VIEW_PAD
                    for i in range(n_cand if clear <= ROBOT_RADIUS + far + VIEW_PAD else 0):
                        m = cand[i]
                        if m < n_r:
                            vx, vy, e = rpos[w, m, 0] - ox, rpos[w, m, 1] - oy, ROBOT_RADIUS + VIEW_PAD
                        else:
                            vx, vy = bpos[w, m - n_r, 0] - ox, bpos[w, m - n_r, 1] - oy
                            e = BOX_EXTENT * half[w, m - n_r] + VIEW_PAD
                        d2 = vx * vx + vy * vy
                        if seen or d2 > (far + e) * (far + e):
                            continue
                        seen = (d2 <= e * e or vx * ux + vy * uy >= math.sqrt(d2) * cos_half  # centre in the cone
                                or (vx * ax + vy * ay > 0 and abs(vx * ay - vy * ax) <= e)  # the circle meets an edge
                                or (vx * bx + vy * by > 0 and abs(vx * by - vy * bx) <= e))
                    if not seen:
                        continue
                elif not every:
                    continue  # the sector lies in a disc about the centre that nothing reaches
                ko = VIEW_AT[v]
                cb, sb = math.cos(ang + OFFSETS[ko]), math.sin(ang + OFFSETS[ko])
                ox, oy = px + ROBOT_RADIUS * cb, py + ROBOT_RADIUS * sb
                for j in range(VIEW_RAYS[v, 0], VIEW_RAYS[v, 1]):  # the rays (the reference's ``cast``)
                    kd = RAY_DIR_AT[j]
                    if not every and kd != ko:  # an edge ray of a fan: cast only if it may hit within range
                        tox = px + (c * VIEWS[v, 0] - s * VIEWS[v, 1])
                        toy = py + (s * VIEWS[v, 0] + c * VIEWS[v, 1])
                        tdx = c * RAY_LOCAL[j, 0] - s * RAY_LOCAL[j, 1]
                        tdy = s * RAY_LOCAL[j, 0] + c * RAY_LOCAL[j, 1]
                        far = ray_range[j] + VIEW_PAD
                        ex, ey = tox + far * tdx, toy + far * tdy  # the ray's end: outside the walls?
                        hit = min(ex, ey, tox, toy) < VIEW_PAD or max(ex, ey, tox, toy) > size - VIEW_PAD
                        for i in range(n_cand):
                            m = cand[i]
                            if m < n_r:
                                vx, vy, e = rpos[w, m, 0] - tox, rpos[w, m, 1] - toy, ROBOT_RADIUS + VIEW_PAD
                            else:
                                vx, vy = bpos[w, m - n_r, 0] - tox, bpos[w, m - n_r, 1] - toy
                                e = BOX_EXTENT * half[w, m - n_r] + VIEW_PAD
                            along = vx * tdx + vy * tdy
                            hit |= -e <= along <= far + e and abs(vx * tdy - vy * tdx) <= e
                        if not hit:
                            continue  # its distance stays infinite, as a hit beyond range reads
                    dx, dy = (cb, sb) if kd == ko else (math.cos(ang + OFFSETS[kd]), math.sin(ang + OFFSETS[kd]))
                    lim = ray_range[j] + CULL_PAD
                    tx = (size - ox) / dx if dx > 0 else (-ox / dx if dx < 0 else np.inf)
                    ty = (size - oy) / dy if dy > 0 else (-oy / dy if dy < 0 else np.inf)
                    t_hit = min(tx, ty)
                    kind = WALL
                    tr, tb, kb = np.inf, np.inf, 0
                    for i in range(n_cand):
                        m = cand[i]
                        if m < n_r:
                            ocx, ocy = rpos[w, m, 0] - ox, rpos[w, m, 1] - oy
                            cc0 = ocx * ocx + ocy * ocy
                            near = lim + ROBOT_RADIUS
                            if cc0 > near * near:
                                continue
                            b = ocx * dx + ocy * dy
                            cc = cc0 - rr
                            disc = b * b - cc
                            if disc >= 0 and cc > 1e-12:
                                t = b - math.sqrt(disc)
                                if t >= 0 and t < tr:
                                    tr = t
                        else:
                            k = m - n_r
                            rx, ry = bpos[w, k, 0] - ox, bpos[w, k, 1] - oy
                            h = half[w, k]
                            ext = BOX_EXTENT * h + CULL_PAD
                            along = rx * dx + ry * dy
                            if along < -ext or along > lim + ext or abs(rx * dy - ry * dx) > ext:
                                continue  # the ray passes the box's bounding circle by
                            qx, qy = -rx, -ry
                            bx, by = bc[k] * qx + bs[k] * qy, -bs[k] * qx + bc[k] * qy
                            lx, ly = bc[k] * dx + bs[k] * dy, -bs[k] * dx + bc[k] * dy
                            if abs(lx) < 1e-12:
                                lx = 1e-12
                            if abs(ly) < 1e-12:
                                ly = 1e-12
                            xa, xb = (-h - bx) / lx, (h - bx) / lx
                            ya, yb = (-h - by) / ly, (h - by) / ly
                            tmin = max(min(xa, xb), min(ya, yb))
                            tmax = min(max(xa, xb), max(ya, yb))
                            if tmax >= tmin and tmin >= 0:
                                if tmin < tb:
                                    tb, kb = tmin, box_kind[w, k]
                                elif tmin == tb:
                                    kb = box_kind[w, k]
                    if tr < t_hit:
                        kind = ROBOT
                    t_hit = min(t_hit, tr)
                    if tb < t_hit:
                        kind = kb
                    t_hit = min(t_hit, tb)
                    if every:
                        t_out[w, r, j], k_out[w, r, j] = t_hit, kind
                    tj = t_hit if t_hit <= ray_range[j] else np.inf
                    best[v] = min(best[v], tj)
                    if v == 8 and (k_ray < 0 or tj < t_ray):  # the colour rays' argmin (first of equals)
                        t_ray, k_ray = tj, kind
                q = VIEW_CONE[v]
                if q < 0:
                    continue
                reach, cos_half = CONE_REACH[q], CONE_COS_HALF[q]  # the cone (``cone_nearest``, the camera)
                lim_sq = (reach * (1.0 + 1e-9) + CULL_PAD) ** 2
                near, kind = np.inf, ROBOT
                n_in, need = 0, 0.0
                for i in range(n_cand):
                    m = cand[i]
                    if m < n_r:
                        cx, cy, rad, km = rpos[w, m, 0], rpos[w, m, 1], ROBOT_RADIUS, ROBOT
                    else:
                        k = m - n_r
                        cx, cy, rad, km = bpos[w, k, 0], bpos[w, k, 1], half[w, k], box_kind[w, k]
                    rx, ry = cx - ox, cy - oy
                    if rx * rx + ry * ry > lim_sq or not in_cone(cx, cy, ox, oy, cb, sb, cos_half, reach):
                        continue  # (beyond the reach for certain, or outside the cone)
                    if q == 4:  # the camera
                        if m < n_r:
                            n_in += 1
                        else:
                            need += needs[w, m - n_r]
                        continue
                    dist = max(math.hypot(cx - ox, cy - oy) - rad, 0.0)
                    if dist < near:
                        near, kind = dist, km
                if q == 4:
                    count, needed = n_in, need
                    if every:
                        cam_robots[w, r], cam_needed[w, r] = n_in, need
                else:
                    cone_near[q], cone_kind[q] = near, kind
                    if every:
                        cone_near_out[w, r, q], cone_kind_out[w, r, q] = near, kind
            # the readings
            for v in range(5):
                d = best[v]
                obs[w, r, v] = _ir_curve(d * IR_SCALE * 1000.0) if d <= IR_RANGE else 0.0
            fx, fy = px + FLOOR_OFFSET * c, py + FLOOR_OFFSET * s
            dx = max(max(x0 - fx, fx - x1), 0.0)
            dy = max(max(y0 - fy, fy - y1), 0.0)
            far_home = dx > FLOOR_ZERO_M or dy > FLOOR_ZERO_M  # the curve's value there is 0
            obs[w, r, 5] = 0.0 if far_home else _ir_curve(1000.0 * math.hypot(dx, dy) + 2.5)
            for j in range(3):
                d = min(best[5 + j], cone_near[j])
                if d <= US_MIN:
                    obs[w, r, 6 + j] = 1.0
                elif d <= US_RANGE:
                    obs[w, r, 6 + j] = 1.0 - (d - US_MIN) / (US_RANGE - US_MIN)
                else:
                    obs[w, r, 6 + j] = 0.0
            body, k_body = cone_near[3], cone_kind[3]
            k_near = k_body if body < t_ray else k_ray
            obs[w, r, 9] = COLOUR_OF[k_near] if np.isfinite(min(t_ray, body)) else 0.0
            n_rob, n_need = 1.0 + count, needed
            obs[w, r, 10] = n_rob / max(n_need, 1.0) if n_need > 0 and n_rob <= n_need else 0.0


def _run(ws: SensedWorlds, ray_range: np.ndarray, every: bool, obs: np.ndarray, geometry: dict[str, np.ndarray]) -> None:
    """``_sensor_kernel`` on the state of ``ws``."""
    _sensor_kernel(ws.rpos, ws.rang, ws.bpos, ws.bang, ws.half, ws.box_kind, ws.needs.astype(np.float64),
                   float(ws.arena.size), np.array(ws.arena.home, dtype=np.float64),
                   np.asarray(ray_range, dtype=np.float64), every, obs, geometry["t"], geometry["kind"],
                   geometry["cone_near"], geometry["cone_kind"], geometry["cam_robots"], geometry["cam_needed"])


def _geometry(n_w: int, n_r: int) -> dict[str, np.ndarray]:
    k, n_c = len(RAY_ANGLE), len(CONE_BEARING)
    return {"t": np.empty((n_w, n_r, k)), "kind": np.empty((n_w, n_r, k), dtype=np.int64),
            "cone_near": np.empty((n_w, n_r, n_c - 1)), "cone_kind": np.empty((n_w, n_r, n_c - 1), dtype=np.int64),
            "cam_robots": np.empty((n_w, n_r), dtype=np.int64), "cam_needed": np.empty((n_w, n_r))}


_NO_GEOMETRY = _geometry(0, 0)  # what ``observe`` passes: it writes no geometry


def sense(ws: SensedWorlds, ray_range: np.ndarray = RAY_RANGE) -> dict[str, np.ndarray]:
    """The geometry behind the readings (``_sensor_kernel`` with every view): ray hits (W, R, K),
    the nearest body in each cone (W, R, 4), the camera's robot count and box needs (W, R).

    A ray's hit is exact within its ``ray_range`` (the tests pass a longer one to cast whole
    rays); beyond it, the distance may be a farther body's or the wall's.
    """
    n_w, n_r, _ = ws.shape
    out = _geometry(n_w, n_r)
    _run(ws, ray_range, True, np.empty((n_w, n_r, N_OBS)), out)
    return out


def observe(ws: SensedWorlds) -> np.ndarray:
    """Sensor readings (W, R, 11) of every robot, all in [0, 1] (the reference's reading functions)."""
    n_w, n_r, _ = ws.shape
    obs = np.empty((n_w, n_r, N_OBS))
    _run(ws, RAY_RANGE, False, obs, _NO_GEOMETRY)
    return obs


def observe_numpy(ws: SensedWorlds) -> np.ndarray:
    """``observe`` with the readings in numpy, as the reference writes them (a test's cross-check)."""
    n_w, n_r, _ = ws.shape
    g = sense(ws)
    t, kind = g["t"], g["kind"]
    t = np.where(t <= RAY_RANGE, t, np.inf)
    obs = np.zeros((n_w, n_r, N_OBS))
    for s in range(5):
        obs[..., s] = ir_reading(t[..., RAY_SENSOR == s].min(axis=-1))
    head = np.stack([np.cos(ws.rang), np.sin(ws.rang)], axis=-1)
    obs[..., 5] = floor_reading(ws.rpos + FLOOR_OFFSET * head, ws.arena.home)
    for j, s in enumerate(range(5, 8)):
        obs[..., 6 + j] = us_reading(np.minimum(t[..., RAY_SENSOR == s].min(axis=-1), g["cone_near"][..., j]))
    sel = RAY_SENSOR == 8
    tc, kc = t[..., sel], kind[..., sel]
    near = np.argmin(tc, axis=-1)
    t_ray = np.take_along_axis(tc, near[..., None], axis=-1)[..., 0]
    k_ray = np.take_along_axis(kc, near[..., None], axis=-1)[..., 0]
    body, k_body = g["cone_near"][..., 3], g["cone_kind"][..., 3]
    k_near = np.where(body < t_ray, k_body, k_ray)
    obs[..., 9] = np.where(np.isfinite(np.minimum(t_ray, body)), COLOUR_OF[k_near], 0.0)
    obs[..., 10] = camera_reading(g["cam_robots"], g["cam_needed"])
    return obs
