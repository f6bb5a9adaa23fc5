"""The collective-gathering world: arena, Khepera-like robots, boxes, gripping, many worlds at once.

Source: Jang (2015), "An empirical evaluation of evolutionary controller design methods for
collective gathering task" (NEAT vs SANE), which extends Hewland's JBox2D/MASON
``hons-simulator``. Constants below are the simulator's (traced in the study README); the
places where this world departs from it are listed there. The model is a pymunk (Chipmunk 7)
space per team, as in the former world, now ``replication/references/gathering/world.py`` (the
reference); :class:`Worlds` steps every team of an evaluation in one compiled call of
``gathering.engine`` (Chipmunk's step in numba) and keeps the state arrays as views of the
engine's bodies. The gripping heuristic's bookkeeping is numpy for all robots of all worlds,
its grip search, wait count, the drive, the home test and the fault check compiled, all in the
reference's floating-point order:
``tests/test_gathering_fast.py`` shows free motion bit for bit and contacts within a tolerance.

Physics (top-down, no gravity, dt = 0.1 s):
    ground friction: a velocity-only ``PivotJoint`` + ``GearJoint`` to the static body per
        body (pymunk's top-down idiom), max force = kinetic COF * m * g, max torque =
        torque COF * m * g * (body radius), the JBox2D ``TopDownFrictionJoint`` in kinetic mode.
    drive: two wheel forces at local (0, +-0.75 r) along the heading, F = u * 2.5 N * ramp(v),
        ramp 1 below 0.2 m/s, linear to 0 at 0.5 m/s, 1 when v opposes the drive; v is the
        forward speed (the simulator used world-x velocity, a bug).
    lateral grip: impulse -m v_lat (|.| <= 1) x 0.8 and angular impulse -0.08 I w per step.
The 1/2/3-pusher rule: a box whose attached robots number fewer than it needs is *held*
(its ground-friction joints get infinite max force), so no count of unattached robots and no
lone robot can move a medium or large box; with enough robots attached it is a free body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
import pymunk

from replication.tasks.gathering import engine as eng
from replication.tasks.gathering.constants import (
    ANGULAR_GAIN,
    BOX_ELASTICITY,
    BOX_FRICTION,
    BOX_GROUND_COF,
    BOX_MASS,
    BOX_NEEDS,
    BOX_SIZE,
    BOX_TORQUE_COF,
    BOX_VALUE,
    COOLDOWN,
    DAMPING,
    DT,
    GRIP_REACH,
    LATERAL_CAP,
    LATERAL_GAIN,
    PLACE_PAD,
    RAMP_FLAT,
    RAMP_ZERO,
    ROBOT_ELASTICITY,
    ROBOT_FRICTION,
    ROBOT_GROUND_COF,
    ROBOT_MASS,
    ROBOT_RADIUS,
    ROBOT_TORQUE_COF,
    STALL_SPEED,
    WALL_ELASTICITY,
    WALL_FRICTION,
    WHEEL_FMAX,
    WHEEL_OFFSET,
    G,
)
from replication.tasks.gathering.sensors import observe


@dataclass(frozen=True)
class Arena:
    """A square arena of side ``size`` (m) with the home strip along the south wall."""

    size: float = 10.0
    home_width: float = 5.0  # span 0.5 of the side (simulator)
    home_depth: float = 2.0  # 0.2 of the side (simulator default 20 m arena: 4 m)

    @property
    def home(self) -> tuple[float, float, float, float]:
        """Home AABB (x0, y0, x1, y1)."""
        c = self.size / 2
        return (c - self.home_width / 2, 0.0, c + self.home_width / 2, self.home_depth)


@dataclass(frozen=True)
class Layout:
    """Initial positions: robots (R, 3) and boxes (B, 3) as (x, y, angle); box kinds and trash."""

    robots: np.ndarray
    boxes: np.ndarray
    kinds: np.ndarray  # (B,) 0 small, 1 medium, 2 large
    trash: np.ndarray  # (B,) bool

    @property
    def values(self) -> np.ndarray:
        """Signed value per box: resources +1/2/3, trash -(same-size value)."""
        return box_values(self.kinds, self.trash)


def box_values(kinds: np.ndarray, trash: np.ndarray) -> np.ndarray:
    """Signed value per box of ``kinds`` and ``trash`` flags (see ``Layout.values``)."""
    return np.where(trash, -1.0, 1.0) * BOX_VALUE[kinds]


def object_list(counts: tuple[tuple[int, int], ...]) -> tuple[np.ndarray, np.ndarray]:
    """Kinds and trash flags from ((res, trash) small, medium, large) counts."""
    kinds, trash = [], []
    for kind, (n_res, n_trash) in enumerate(counts):
        kinds += [kind] * (n_res + n_trash)
        trash += [False] * n_res + [True] * n_trash
    return np.array(kinds, dtype=int), np.array(trash, dtype=bool)


def random_layout(rng: np.random.Generator, arena: Arena, n_robots: int,
                  counts: tuple[tuple[int, int], ...]) -> Layout:
    """Uniform, non-overlapping placement outside home (rejection sampling), random headings.

    Boxes first (largest first), then robots; overlap test on bounding circles plus a pad.
    """
    kinds, trash = object_list(counts)
    radii = np.concatenate([BOX_SIZE[kinds] * math.sqrt(0.5), np.full(n_robots, ROBOT_RADIUS)])
    order = np.concatenate([np.argsort(-kinds, kind="stable"), len(kinds) + np.arange(n_robots)])
    pos = np.zeros((len(radii), 2))
    placed: list[int] = []
    lo_y = arena.home_depth
    for i in order:
        r = radii[i] + PLACE_PAD
        for _ in range(10000):
            p = np.array([rng.uniform(r, arena.size - r), rng.uniform(lo_y + r, arena.size - r)])
            if all(np.hypot(*(p - pos[j])) >= r + radii[j] + PLACE_PAD for j in placed):
                break
        else:
            raise ValueError("objects: too many objects/robots to place in the arena")
        pos[i] = p
        placed.append(i)
    angles = rng.uniform(-math.pi, math.pi, len(radii))
    full = np.column_stack([pos, angles])
    return Layout(robots=full[len(kinds):], boxes=full[:len(kinds)], kinds=kinds, trash=trash)


class Worlds:
    """Many worlds stepped together by the compiled engine (``gathering.engine``); state arrays
    (W, R, ...) and (W, B, ...) are views of the engine's body array."""

    def __init__(self, layouts: list[Layout], arena: Arena, wait_steps: int) -> None:
        self.arena, self.wait_steps = arena, wait_steps
        n_w, n_r, n_b = len(layouts), len(layouts[0].robots), len(layouts[0].boxes)
        n = n_r + n_b
        self.shape = (n_w, n_r, n_b)
        self.kinds = np.stack([lay.kinds for lay in layouts])
        self.trash = np.stack([lay.trash for lay in layouts])
        self.values = np.stack([lay.values for lay in layouts])
        self.half = BOX_SIZE[self.kinds] / 2
        self.needs = BOX_NEEDS[self.kinds]
        self.box_kind = np.where(self.trash, 4, 3)  # the sensors' TRASH / RESOURCE codes
        # bodies: position, angle, velocity, angular velocity first (the state views), then the rest
        self.bod = bod = np.zeros((n_w, n, eng.N_BODY_FIELDS))
        self.rpos, self.rang, self.rvel, self.rom = bod[:, :n_r, 0:2], bod[:, :n_r, 2], bod[:, :n_r, 3:5], bod[:, :n_r, 5]
        self.bpos, self.bang, self.bvel, self.bom = bod[:, n_r:, 0:2], bod[:, n_r:, 2], bod[:, n_r:, 3:5], bod[:, n_r:, 5]
        for w, lay in enumerate(layouts):
            bod[w, :n_r, eng.PX:eng.ANG + 1] = lay.robots
            bod[w, n_r:, eng.PX:eng.ANG + 1] = lay.boxes
        bod[..., eng.COS], bod[..., eng.SIN] = np.cos(bod[..., eng.ANG]), np.sin(bod[..., eng.ANG])
        box_mass = BOX_MASS[self.kinds]
        side = BOX_SIZE[self.kinds]
        bod[:, :n_r, eng.MINV] = 1.0 / ROBOT_MASS
        bod[:, :n_r, eng.IINV] = 1.0 / pymunk.moment_for_circle(ROBOT_MASS, 0, ROBOT_RADIUS)
        bod[:, n_r:, eng.MINV] = 1.0 / box_mass
        bod[:, n_r:, eng.IINV] = 1.0 / (box_mass * (side * side + side * side) / 12.0)  # cpMomentForBox
        # joints: per body a ground-friction pivot and gear to the static body, then the welds
        cap = 2 * n + 2 * n_r
        self.cf = np.zeros((n_w, cap, eng.N_CON_FIELDS))
        self.ci = np.zeros((n_w, cap, 4), dtype=np.int64)
        self.ncon = np.full(n_w, 2 * n, dtype=np.int64)
        force = np.concatenate([np.full((n_w, n_r), ROBOT_GROUND_COF * ROBOT_MASS * G), BOX_GROUND_COF * box_mass * G], 1)
        torque = np.concatenate([np.full((n_w, n_r), ROBOT_TORQUE_COF * ROBOT_MASS * G * ROBOT_RADIUS),
                                 BOX_TORQUE_COF * box_mass * G * side / 2], 1)
        self.free_force = np.stack([force[:, n_r:], torque[:, n_r:]], axis=-1)  # (W, B, 2)
        for k, (kind, limit) in enumerate(((eng.PIVOT, force), (eng.GEAR, torque))):
            self.ci[:, k:2 * n:2, eng.CTYPE] = kind
            self.ci[:, k:2 * n:2, eng.CA] = -1
            self.ci[:, k:2 * n:2, eng.CB] = np.arange(n)
            self.cf[:, k:2 * n:2, eng.MAXF] = limit
        self.cf[:, :2 * n, eng.MAXB] = 0.0  # velocity only: friction, not a spring back to the origin
        # contacts of the last step (warm starting)
        cap_arb = 6 * n + 16
        self.arb = np.zeros((n_w, cap_arb, eng.N_ARB_FIELDS))
        self.arb_shapes = np.zeros((n_w, cap_arb, 2), dtype=np.int64)
        self.arb_counts = np.zeros((n_w, cap_arb), dtype=np.int64)
        self.arb_hashes = np.zeros((n_w, cap_arb, eng.MAX_CONTACTS), dtype=np.int64)
        self.arb_first = np.zeros((n_w, cap_arb), dtype=bool)
        self.n_arb = np.zeros(n_w, dtype=np.int64)
        self.prev_dt = np.zeros(n_w)
        self.attached = np.full((n_w, n_r), -1)  # box index or -1
        self.cooldown = np.zeros((n_w, n_r), dtype=int)
        self.n_attached = np.zeros((n_w, n_b), dtype=int)
        self.waited = np.zeros((n_w, n_b), dtype=int)  # steps its grippers have not moved it
        self.collected = np.zeros((n_w, n_b), dtype=bool)
        self.active = np.ones(n_w, dtype=bool)
        # every box starts held (``_lock``): its friction joints get an infinite max force
        self.locked = np.ones((n_w, n_b), dtype=bool)
        self.cf[:, 2 * n_r:2 * n, eng.MAXF] = math.inf
        self.bvel[...], self.bom[...] = 0.0, 0.0
        self.prev_bpos = self.bpos.copy()

    def read(self) -> None:
        """Nothing to copy: the state arrays are views of the engine's bodies."""

    def advance(self, wheels: np.ndarray) -> None:
        """One control step from wheel commands (W, R, 2) in [-1, 1]: grip, drive, step, collect."""
        self.drive(self.heuristic(wheels))
        self.step()
        self.collect()

    def observe(self) -> np.ndarray:
        """Sensor readings (W, R, 11) (``gathering.sensors.observe``)."""
        return observe(self)

    def faults(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: a non-finite state (position or angle); a body outside the walls (pushed
        through), for a finite state (``_faults_kernel``)."""
        nan, out = np.empty(self.shape[0], dtype=bool), np.empty(self.shape[0], dtype=bool)
        _faults_kernel(self.bod, float(self.arena.size), nan, out)
        return nan, out

    def in_home(self) -> np.ndarray:
        """(W, B): the box's AABB lies inside the home AABB (``_in_home_kernel``)."""
        out = np.empty(self.collected.shape, dtype=bool)
        _in_home_kernel(self.bod, self.shape[1], self.half, np.array(self.arena.home, dtype=np.float64), out)
        return out

    def collect(self) -> None:
        """Mark boxes newly inside home as collected: detach their robots, hold them there."""
        new = self.in_home()
        new &= ~self.collected
        new &= self.active[:, None]
        for w, b in zip(*np.nonzero(new)):
            self._release(w, b, cooldown=0)
            self._lock(w, b, True)
        self.collected |= new

    def _lock(self, w: int, b: int, locked: bool) -> None:
        """Hold box ``b`` in place (its friction joints get an infinite max force) or free it."""
        if self.locked[w, b] == locked:
            return
        self.locked[w, b] = locked
        q = 2 * (self.shape[1] + b)
        self.cf[w, q:q + 2, eng.MAXF] = math.inf if locked else self.free_force[w, b]
        if locked:
            self.bvel[w, b], self.bom[w, b] = 0.0, 0.0

    def _attach(self, w: int, r: int, b: int) -> None:
        """Weld robot ``r`` to box ``b`` where it stands: two pivots (grip point and robot centre)."""
        n_r = self.shape[1]
        rb, bb = self.bod[w, r], self.bod[w, n_r + b]
        grip = (rb[eng.COS] * (ROBOT_RADIUS + 0.01) + -rb[eng.SIN] * 0.0 + rb[eng.PX],
                rb[eng.SIN] * (ROBOT_RADIUS + 0.01) + rb[eng.COS] * 0.0 + rb[eng.PY])
        for pivot in (grip, (rb[eng.PX], rb[eng.PY])):
            q = self.ncon[w]
            self.ci[w, q] = (eng.PIVOT, r, n_r + b, r + 1)
            self.cf[w, q] = 0.0
            self.cf[w, q, eng.AAX:eng.AAY + 1] = _world_to_local(rb, pivot)
            self.cf[w, q, eng.ABX:eng.ABY + 1] = _world_to_local(bb, pivot)
            self.cf[w, q, eng.MAXF] = self.cf[w, q, eng.MAXB] = math.inf
            self.ncon[w] = q + 1

    def _detach(self, w: int, r: int) -> None:
        """Remove robot ``r``'s weld: each joint's slot takes the last joint (Chipmunk's array)."""
        for _ in range(2):
            q = int(np.flatnonzero(self.ci[w, :self.ncon[w], eng.CTAG] == r + 1)[0])
            last = self.ncon[w] - 1
            self.ci[w, q], self.cf[w, q] = self.ci[w, last], self.cf[w, last]
            self.ncon[w] = last

    def _release(self, w: int, b: int, cooldown: int) -> None:
        for r in np.flatnonzero(self.attached[w] == b):
            self._detach(w, r)
            self.attached[w, r] = -1
            self.cooldown[w, r] = cooldown
        self.n_attached[w, b] = 0
        self.waited[w, b] = 0

    def grip_candidates(self) -> np.ndarray:
        """(W, R): the box each free robot may grip now (nearest in reach), or -1."""
        free = (self.attached < 0) & (self.cooldown == 0) & self.active[:, None]
        open_box = ~self.collected & (self.n_attached < self.needs)
        out = np.empty(self.attached.shape, dtype=np.int64)
        _grip_kernel(self.bod, self.shape[1], self.half, open_box, free, ROBOT_RADIUS + 0.05, out)
        return out

    def heuristic(self, wheels: np.ndarray) -> np.ndarray:
        """Gripping heuristic (Jang 2015 sec. 3.5.3) on wheel commands (W, R, 2) in [-1, 1].

        Grip a box in reach (up to as many robots as it needs); an attached robot drives to the
        home centre; a gripped box that does not move (too few robots, or blocked) for more
        than ``wait_steps`` steps in a row, with no new robot joining, is let go, and its robots
        cannot grip for ``COOLDOWN`` steps.
        """
        self.cooldown = np.maximum(self.cooldown - 1, 0)
        cand = self.grip_candidates()
        for w, r in zip(*np.nonzero(cand >= 0)):
            b = cand[w, r]
            if self.n_attached[w, b] < self.needs[w, b]:  # re-check: earlier robots this step
                self._attach(w, r, b)
                self.attached[w, r] = b
                self.n_attached[w, b] += 1
                self.waited[w, b] = 0
        _stall_kernel(self.bod, self.shape[1], self.prev_bpos, self.n_attached, STALL_SPEED * DT, self.waited)
        for w, b in zip(*np.nonzero(self.waited > self.wait_steps)):
            self._release(w, b, cooldown=COOLDOWN)
        want = self.collected | (self.n_attached < self.needs)
        for w, b in zip(*np.nonzero((want != self.locked) & self.active[:, None])):
            self._lock(w, b, bool(want[w, b]))
        return wheels  # an attached robot's wheels are set in ``drive`` (``_drive_kernel``)

    def drive(self, wheels: np.ndarray) -> None:
        """Wheel forces and lateral grip of every robot of the active worlds (``_drive_kernel``);
        an attached robot drives to the home centre (``wheels_for_angle``) whatever ``wheels`` says."""
        x0, y0, x1, y1 = self.arena.home
        _drive_kernel(self.bod, self.shape[1], np.ascontiguousarray(wheels, dtype=np.float64),
                      self.attached, self.active, (x0 + x1) / 2, (y0 + y1) / 2)

    def step(self) -> None:
        """Advance every active world by DT (the compiled Chipmunk step, ``gathering.engine``)."""
        ok = eng.step_worlds(self.bod, self.cf, self.ci, self.ncon, self.arb, self.arb_shapes,
                             self.arb_counts, self.arb_hashes, self.n_arb, self.arb_first,
                             self.prev_dt, self.active, self.shape[1], self.half, float(self.arena.size),
                             ROBOT_RADIUS, FRICTIONS, ELASTICITIES, DT, DAMPING ** DT)
        if ok < 0:
            raise RuntimeError("gathering engine: more contacts in a world than its arbiter capacity")


def _world_to_local(body: np.ndarray, point: tuple[float, float]) -> tuple[float, float]:
    """Chipmunk's ``cpTransformPointInverse`` of a body's transform (rotation, position)."""
    a, b, c, d = body[eng.COS], body[eng.SIN], -body[eng.SIN], body[eng.COS]
    tx, ty = body[eng.PX], body[eng.PY]
    inv_det = 1.0 / (a * d - c * b)
    px, py = point[0] - tx, point[1] - ty
    return (d * inv_det * px - c * inv_det * py, -b * inv_det * px + a * inv_det * py)


#: friction and elasticity of robot, box and wall shapes (the engine multiplies a pair's)
FRICTIONS = np.array([ROBOT_FRICTION, BOX_FRICTION, WALL_FRICTION])
ELASTICITIES = np.array([ROBOT_ELASTICITY, BOX_ELASTICITY, WALL_ELASTICITY])


@numba.njit(cache=True, error_model="numpy")
def _grip_kernel(bod: np.ndarray, n_r: int, half: np.ndarray, open_box: np.ndarray, free: np.ndarray,
                 ahead: float, out: np.ndarray) -> None:
    """Nearest open box whose surface lies within ``GRIP_REACH`` of each free robot's grip point
    (``ahead`` in front of its centre), first of equals; -1 if none. The reference's numpy
    ``grip_candidates`` in the same operations (the engine's cosines and sines of the angles)."""
    n_w, n_b = bod.shape[0], bod.shape[1] - n_r
    for w in range(n_w):
        for r in range(n_r):
            out[w, r] = -1
            if not free[w, r]:
                continue
            gx = bod[w, r, eng.PX] + ahead * bod[w, r, eng.COS]
            gy = bod[w, r, eng.PY] + ahead * bod[w, r, eng.SIN]
            best = np.inf
            for b in range(n_b):
                if not open_box[w, b]:
                    continue
                i = n_r + b
                dx, dy = gx - bod[w, i, eng.PX], gy - bod[w, i, eng.PY]
                h = half[w, b]
                if abs(dx) > 2.0 * h + GRIP_REACH + 1.0 or abs(dy) > 2.0 * h + GRIP_REACH + 1.0:
                    continue  # far: the gap exceeds the reach
                c, s = bod[w, i, eng.COS], bod[w, i, eng.SIN]
                lx, ly = c * dx + s * dy, -s * dx + c * dy
                gap = math.hypot(max(abs(lx) - h, 0.0), max(abs(ly) - h, 0.0))
                if gap <= GRIP_REACH and gap < best:
                    best, out[w, r] = gap, b


@numba.njit(cache=True, error_model="numpy")
def _faults_kernel(bod: np.ndarray, size: float, nan: np.ndarray, out: np.ndarray) -> None:
    """Per world: a body's position or angle is not finite (``nan``); else a body's centre lies
    outside [0, size]^2 (``out``)."""
    for w in range(bod.shape[0]):
        bad, outside = False, False
        for i in range(bod.shape[1]):
            x, y = bod[w, i, eng.PX], bod[w, i, eng.PY]
            bad |= not (math.isfinite(x) and math.isfinite(y) and math.isfinite(bod[w, i, eng.ANG]))
            outside |= x < 0 or x > size or y < 0 or y > size
        nan[w], out[w] = bad, outside and not bad


@numba.njit(cache=True, error_model="numpy")
def _in_home_kernel(bod: np.ndarray, n_r: int, half: np.ndarray, home: np.ndarray, out: np.ndarray) -> None:
    """(W, B): the box's AABB (half extent h (|cos| + |sin|), the engine's cosines and sines)
    lies inside the home AABB ``home`` (x0, y0, x1, y1)."""
    x0, y0, x1, y1 = home[0], home[1], home[2], home[3]
    for w in range(out.shape[0]):
        for b in range(out.shape[1]):
            i = n_r + b
            ext = half[w, b] * (abs(bod[w, i, eng.COS]) + abs(bod[w, i, eng.SIN]))
            x, y = bod[w, i, eng.PX], bod[w, i, eng.PY]
            out[w, b] = x - ext >= x0 and x + ext <= x1 and y - ext >= y0 and y + ext <= y1


@numba.njit(cache=True, error_model="numpy")
def _stall_kernel(bod: np.ndarray, n_r: int, prev_bpos: np.ndarray, n_attached: np.ndarray, min_move: float,
                  waited: np.ndarray) -> None:
    """The heuristic's wait count: a gripped box that moved less than ``min_move`` since the last
    step (too few pushers, or blocked) waits one step more, any other box 0; ``prev_bpos`` then
    takes the positions."""
    for w in range(waited.shape[0]):
        for b in range(waited.shape[1]):
            x, y = bod[w, n_r + b, eng.PX], bod[w, n_r + b, eng.PY]
            moved = math.hypot(x - prev_bpos[w, b, 0], y - prev_bpos[w, b, 1]) >= min_move
            waited[w, b] = waited[w, b] + 1 if n_attached[w, b] > 0 and not moved else 0
            prev_bpos[w, b, 0], prev_bpos[w, b, 1] = x, y


@numba.njit(cache=True, error_model="numpy")
def _sign(x: float) -> float:
    return 1.0 if x > 0 else (-1.0 if x < 0 else x)


@numba.njit(cache=True, error_model="numpy")
def _clip(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


@numba.njit(cache=True, error_model="numpy")
def _drive_kernel(bod: np.ndarray, n_r: int, wheels: np.ndarray, attached: np.ndarray,
                  active: np.ndarray, tx: float, ty: float) -> None:
    """``drive`` for every robot of the active worlds: an attached robot's wheels from
    ``wheels_for_angle`` towards (tx, ty), then ``drive_ramp``'s wheel forces, the torque, the
    lateral grip impulse and the angular damping, written into the bodies. The operations of
    the reference's numpy ``heuristic`` (its last lines) and ``drive``, one robot at a time."""
    half_pi = np.pi / 2
    for w in range(bod.shape[0]):
        if not active[w]:
            continue
        for r in range(n_r):
            c, s = bod[w, r, eng.COS], bod[w, r, eng.SIN]
            u0, u1 = wheels[w, r, 0], wheels[w, r, 1]
            if attached[w, r] >= 0:  # wheels_for_angle
                theta = math.atan2(ty - bod[w, r, eng.PY], tx - bod[w, r, eng.PX]) - bod[w, r, eng.ANG]
                theta = (theta + np.pi) % (2 * np.pi) - np.pi
                a = abs(theta)
                dev = a if a <= half_pi else np.pi - a
                slow = (half_pi - dev) / half_pi
                if a <= half_pi:
                    u0, u1 = (slow, 1.0) if theta >= 0 else (1.0, slow)
                else:
                    u0, u1 = (-slow, -1.0) if theta >= 0 else (-1.0, -slow)
            vx, vy = bod[w, r, eng.VX], bod[w, r, eng.VY]
            v = vx * c + vy * s
            f0 = u0 * WHEEL_FMAX * _clip((RAMP_ZERO - v * _sign(u0)) / (RAMP_ZERO - RAMP_FLAT), 0.0, 1.0)
            f1 = u1 * WHEEL_FMAX * _clip((RAMP_ZERO - v * _sign(u1)) / (RAMP_ZERO - RAMP_FLAT), 0.0, 1.0)
            lx, ly = -s, c
            v_lat = vx * lx + vy * ly
            impulse = LATERAL_GAIN * _clip(-ROBOT_MASS * v_lat, -LATERAL_CAP, LATERAL_CAP)
            bod[w, r, eng.VX] = vx + (impulse / ROBOT_MASS) * lx
            bod[w, r, eng.VY] = vy + (impulse / ROBOT_MASS) * ly
            bod[w, r, eng.OM] = bod[w, r, eng.OM] * (1.0 - ANGULAR_GAIN)
            bod[w, r, eng.FX] = (f0 + f1) * c
            bod[w, r, eng.FY] = (f0 + f1) * s
            bod[w, r, eng.TQ] = WHEEL_OFFSET * (f1 - f0)  # right wheel at -y turns left


def drive_ramp(v: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Torque factor of a wheel driving with command ``u`` at forward speed ``v``."""
    along = v * np.sign(u)
    return np.clip((RAMP_ZERO - along) / (RAMP_ZERO - RAMP_FLAT), 0.0, 1.0)


def wheels_for_angle(theta: np.ndarray) -> np.ndarray:
    """Wheels (L, R) that move a robot towards a target at angle ``theta`` (robot frame).

    Target ahead: the simulator's ``wheelDriveForTargetAngle`` quadrant rule, e.g. front-left
    L = (pi/2 - theta)/(pi/2), R = 1. Target behind: the same rule in reverse, about the rear
    (our choice: a robot gripping a box at its front cannot turn round on the spot; README).
    """
    a = np.abs(theta)
    ahead = a <= np.pi / 2
    dev = np.where(ahead, a, np.pi - a)  # deviation from the front or from the rear
    slow = (np.pi / 2 - dev) / (np.pi / 2)
    left_side = theta >= 0
    fwd_l, fwd_r = np.where(left_side, slow, 1.0), np.where(left_side, 1.0, slow)
    rev_l, rev_r = np.where(left_side, -slow, -1.0), np.where(left_side, -1.0, -slow)
    return np.stack([np.where(ahead, fwd_l, rev_l), np.where(ahead, fwd_r, rev_r)], axis=-1)
