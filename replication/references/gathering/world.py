"""The collective-gathering world on pymunk (the reference): its physics and gripping implementation.

The model (Jang 2015 after Hewland's JBox2D ``hons-simulator``: ground friction, drive, lateral
grip, the 1/2/3-pusher rule) is the one described in ``replication/tasks/gathering/world.py``,
and only its *data* are imported from there: the physical constants, ``Arena`` and ``Layout``
(objects placed from the seed by that module's ``random_layout``). Its formulas are this
module's own, written again from the model (the drive's torque ramp :func:`drive_ramp` and the
homing rule :func:`wheels_for_angle`), so that the reference does not share a mistake of
production's code. Also this module's own is the former
implementation of the step: one ``pymunk.Space`` per team episode (:class:`World`) with
velocity-only ``PivotJoint`` + ``GearJoint`` ground friction and pivot welds for the grips;
:class:`Worlds` steps many of them per call in a Python loop over worlds (one ``pymunk.batch``
read and one write of all bodies per world and step) while every per-robot quantity (drive
forces, lateral grip, the gripping heuristic) is computed for all robots of all worlds as numpy
arrays; ``tests/test_gathering.py`` checks the batched drive against pymunk's own per-body
point forces and impulses.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pymunk.batch

from replication.tasks.gathering.constants import (
    ANGULAR_GAIN,
    BOX_ELASTICITY,
    BOX_FRICTION,
    BOX_GROUND_COF,
    BOX_MASS,
    BOX_NEEDS,
    BOX_SIZE,
    BOX_TORQUE_COF,
    COOLDOWN,
    DAMPING,
    DT,
    GRIP_REACH,
    LATERAL_CAP,
    LATERAL_GAIN,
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
from replication.tasks.gathering.world import Arena, Layout


def drive_ramp(v: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Torque factor of a wheel commanded ``u`` at forward speed ``v``: 1 up to ``RAMP_FLAT``
    m/s in the commanded direction, falling linearly to 0 at ``RAMP_ZERO`` (the reference's own
    form of the model's ramp)."""
    along = np.where(u > 0, v, np.where(u < 0, -v, 0.0))  # speed in the commanded direction
    return np.minimum(np.maximum((RAMP_ZERO - along) / (RAMP_ZERO - RAMP_FLAT), 0.0), 1.0)


def wheels_for_angle(theta: np.ndarray) -> np.ndarray:
    """Wheels (L, R) that turn a robot towards a target at angle ``theta`` (robot frame): the
    wheel on the target's side slows by the deviation from the front (from the rear, driving
    backwards, for a target behind); the reference's own form of the simulator's rule."""
    behind = ~(np.abs(theta) <= np.pi / 2)
    deviation = np.where(behind, np.pi - np.abs(theta), np.abs(theta))
    inner = (np.pi / 2 - deviation) / (np.pi / 2)
    direction = np.where(behind, -1.0, 1.0)
    towards_left = theta >= 0
    return np.stack([direction * np.where(towards_left, inner, 1.0),
                     direction * np.where(towards_left, 1.0, inner)], axis=-1)


F = pymunk.batch.BodyFields
READ_FIELDS = F.POSITION | F.ANGLE | F.VELOCITY | F.ANGULAR_VELOCITY
WRITE_FIELDS = F.VELOCITY | F.ANGULAR_VELOCITY | F.FORCE | F.TORQUE
#: (field, floats) in the order pymunk < 7.4 packs a body's float record (flag-value order)
_PACKING_BEFORE_7_4 = ((F.POSITION, 2), (F.ANGLE, 1), (F.VELOCITY, 2), (F.ANGULAR_VELOCITY, 1),
                       (F.FORCE, 2), (F.TORQUE, 1))


def batch_columns(fields: pymunk.batch.BodyFields, order: tuple) -> np.ndarray:
    """Float-record columns of ``pymunk.batch`` holding ``order``'s fields, in ``order``'s order.

    pymunk 7.4 changed the packing (ANGLE before POSITION) and added ``get_body_layout`` to
    report it; earlier versions pack in flag-value order, POSITION first. Reading through these
    columns gives the same numbers on both.
    """
    get_layout = getattr(pymunk.batch, "get_body_layout", None)
    if get_layout is not None:
        layout = get_layout(fields)
        where = {f: layout[f] for f in order}
    else:
        where, at = {}, 0
        for f, size in _PACKING_BEFORE_7_4:
            if f in fields:
                where[f], at = (at, size), at + size
    cols: list[int] = []
    for f in order:
        offset, size = where[f]
        cols += range(offset, offset + size)
    return np.array(cols)


#: columns of position (2), angle, velocity (2), angular velocity in a READ_FIELDS record
READ_COLUMNS = batch_columns(READ_FIELDS, (F.POSITION, F.ANGLE, F.VELOCITY, F.ANGULAR_VELOCITY))
#: columns of velocity (2), angular velocity, force (2), torque in a WRITE_FIELDS record
WRITE_COLUMNS = batch_columns(WRITE_FIELDS, (F.VELOCITY, F.ANGULAR_VELOCITY, F.FORCE, F.TORQUE))


def _ground_friction(space: pymunk.Space, body: pymunk.Body, force: float, torque: float
                     ) -> tuple[pymunk.Constraint, pymunk.Constraint]:
    pivot = pymunk.PivotJoint(space.static_body, body, (0, 0), (0, 0))
    gear = pymunk.GearJoint(space.static_body, body, 0.0, 1.0)
    for c, f in ((pivot, force), (gear, torque)):
        c.max_bias = 0.0  # velocity only: friction, not a spring back to the origin
        c.max_force = f
    space.add(pivot, gear)
    return pivot, gear


class World:
    """One team episode: a pymunk space with walls, robots and boxes, and the grip joints."""

    def __init__(self, layout: Layout, arena: Arena) -> None:
        self.space = space = pymunk.Space()
        space.damping = DAMPING
        s = arena.size
        for a, b in (((0, 0), (s, 0)), ((s, 0), (s, s)), ((s, s), (0, s)), ((0, s), (0, 0))):
            wall = pymunk.Segment(space.static_body, a, b, 0.0)
            wall.friction, wall.elasticity = WALL_FRICTION, WALL_ELASTICITY
            space.add(wall)
        self.robots: list[pymunk.Body] = []
        self.robot_shapes: list[pymunk.Circle] = []
        for k, (x, y, a) in enumerate(layout.robots):
            body = pymunk.Body(ROBOT_MASS, pymunk.moment_for_circle(ROBOT_MASS, 0, ROBOT_RADIUS))
            body.position, body.angle = (float(x), float(y)), float(a)
            shape = pymunk.Circle(body, ROBOT_RADIUS)
            shape.friction, shape.elasticity = ROBOT_FRICTION, ROBOT_ELASTICITY
            shape.filter = pymunk.ShapeFilter(group=k + 1)  # one group per robot: self-exclusion in queries
            space.add(body, shape)
            _ground_friction(space, body, ROBOT_GROUND_COF * ROBOT_MASS * G,
                             ROBOT_TORQUE_COF * ROBOT_MASS * G * ROBOT_RADIUS)
            self.robots.append(body)
            self.robot_shapes.append(shape)
        self.boxes: list[pymunk.Body] = []
        self.box_shapes: list[pymunk.Poly] = []
        self.box_friction: list[tuple[pymunk.Constraint, pymunk.Constraint]] = []
        self.box_free_force: list[tuple[float, float]] = []
        for (x, y, a), kind in zip(layout.boxes, layout.kinds):
            m, side = float(BOX_MASS[kind]), float(BOX_SIZE[kind])
            body = pymunk.Body(m, pymunk.moment_for_box(m, (side, side)))
            body.position, body.angle = (float(x), float(y)), float(a)
            shape = pymunk.Poly.create_box(body, (side, side))
            shape.friction, shape.elasticity = BOX_FRICTION, BOX_ELASTICITY
            space.add(body, shape)
            free = (BOX_GROUND_COF * m * G, BOX_TORQUE_COF * m * G * side / 2)
            self.box_friction.append(_ground_friction(space, body, *free))
            self.box_free_force.append(free)
            self.boxes.append(body)
            self.box_shapes.append(shape)
        self.locked = np.zeros(len(self.boxes), dtype=bool)
        self.joints: dict[int, tuple[pymunk.Constraint, pymunk.Constraint]] = {}
        for b in range(len(self.boxes)):
            self.set_locked(b, True)

    def set_locked(self, b: int, locked: bool) -> None:
        """Hold box ``b`` in place (too few pushers, or collected) or free it."""
        if self.locked[b] == locked:
            return
        self.locked[b] = locked
        for c, f in zip(self.box_friction[b], self.box_free_force[b]):
            c.max_force = math.inf if locked else f
        if locked:
            self.boxes[b].velocity, self.boxes[b].angular_velocity = (0.0, 0.0), 0.0

    def attach(self, r: int, b: int) -> None:
        """Weld robot ``r`` to box ``b`` where it stands: two pivots (grip point and robot centre)."""
        robot, box = self.robots[r], self.boxes[b]
        grip = robot.local_to_world((ROBOT_RADIUS + 0.01, 0.0))
        joints = (pymunk.PivotJoint(robot, box, grip), pymunk.PivotJoint(robot, box, robot.position))
        self.space.add(*joints)
        self.joints[r] = joints

    def detach(self, r: int) -> None:
        """Remove robot ``r``'s weld, if any."""
        joints = self.joints.pop(r, None)
        if joints is not None:
            self.space.remove(*joints)


class Worlds:
    """Many worlds stepped together; numpy state arrays (W, R, ...) and (W, B, ...)."""

    def __init__(self, layouts: list[Layout], arena: Arena, wait_steps: int) -> None:
        self.arena, self.wait_steps = arena, wait_steps
        self.worlds = [World(lay, arena) for lay in layouts]
        n_w, n_r, n_b = len(layouts), len(layouts[0].robots), len(layouts[0].boxes)
        self.shape = (n_w, n_r, n_b)
        self.kinds = np.stack([lay.kinds for lay in layouts])
        self.trash = np.stack([lay.trash for lay in layouts])
        self.values = np.stack([lay.values for lay in layouts])
        self.half = BOX_SIZE[self.kinds] / 2
        self.needs = BOX_NEEDS[self.kinds]
        self.rpos, self.rang = np.zeros((n_w, n_r, 2)), np.zeros((n_w, n_r))
        self.rvel, self.rom = np.zeros((n_w, n_r, 2)), np.zeros((n_w, n_r))
        self.bpos, self.bang = np.zeros((n_w, n_b, 2)), np.zeros((n_w, n_b))
        self.attached = np.full((n_w, n_r), -1)  # box index or -1
        self.cooldown = np.zeros((n_w, n_r), dtype=int)
        self.n_attached = np.zeros((n_w, n_b), dtype=int)
        self.waited = np.zeros((n_w, n_b), dtype=int)  # steps its grippers have not moved it
        self.collected = np.zeros((n_w, n_b), dtype=bool)
        self.active = np.ones(n_w, dtype=bool)
        self.locked = np.ones((n_w, n_b), dtype=bool)  # mirrors World.locked
        self.bvel, self.bom = np.zeros((n_w, n_b, 2)), np.zeros((n_w, n_b))
        self._buf = pymunk.batch.Buffer()
        self._rows = [self._body_rows(world) for world in self.worlds]
        self.read()
        self.prev_bpos = self.bpos.copy()

    def _body_rows(self, world: World) -> np.ndarray:
        """Rows of the robots, then the boxes, in ``pymunk.batch``'s body order (it adds the static body)."""
        self._buf.clear()
        pymunk.batch.get_space_bodies(world.space, F.BODY_ID, self._buf)
        ids = list(memoryview(self._buf.int_buf()).cast("P"))
        return np.array([ids.index(b.id) for b in world.robots + world.boxes] + [len(ids)])

    def read(self) -> None:
        """Copy body states of the active worlds into the arrays (``pymunk.batch``, one call a world)."""
        n_r = self.shape[1]
        for w in np.flatnonzero(self.active):
            self._buf.clear()
            pymunk.batch.get_space_bodies(self.worlds[w].space, READ_FIELDS, self._buf)
            a = np.frombuffer(self._buf.float_buf(), dtype=np.float64).reshape(-1, 6)
            a = a[self._rows[w][:-1][:, None], READ_COLUMNS]
            self.rpos[w], self.rang[w], self.rvel[w], self.rom[w] = a[:n_r, 0:2], a[:n_r, 2], a[:n_r, 3:5], a[:n_r, 5]
            self.bpos[w], self.bang[w], self.bvel[w], self.bom[w] = a[n_r:, 0:2], a[n_r:, 2], a[n_r:, 3:5], a[n_r:, 5]

    def faults(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: a non-finite state; a body outside the walls (pushed through)."""
        nan = ~(np.isfinite(self.rpos).all(axis=(1, 2)) & np.isfinite(self.bpos).all(axis=(1, 2))
                & np.isfinite(self.rang).all(axis=1) & np.isfinite(self.bang).all(axis=1))
        s = self.arena.size
        with np.errstate(invalid="ignore"):
            out = (((self.rpos < 0) | (self.rpos > s)).any(axis=(1, 2))
                   | ((self.bpos < 0) | (self.bpos > s)).any(axis=(1, 2)))
        return nan, out & ~nan

    def in_home(self) -> np.ndarray:
        """(W, B): the box's AABB lies inside the home AABB."""
        ext = self.half * (np.abs(np.cos(self.bang)) + np.abs(np.sin(self.bang)))
        x0, y0, x1, y1 = self.arena.home
        x, y = self.bpos[..., 0], self.bpos[..., 1]
        return (x - ext >= x0) & (x + ext <= x1) & (y - ext >= y0) & (y + ext <= y1)

    def collect(self) -> None:
        """Mark boxes newly inside home as collected: detach their robots, hold them there."""
        new = self.in_home() & ~self.collected & self.active[:, None]
        for w, b in zip(*np.nonzero(new)):
            self._release(w, b, cooldown=0)
            self._lock(w, b, True)
        self.collected |= new

    def _lock(self, w: int, b: int, locked: bool) -> None:
        self.worlds[w].set_locked(b, locked)
        self.locked[w, b] = locked
        if locked:  # World.set_locked stopped the body: keep the mirrored velocity in step
            self.bvel[w, b], self.bom[w, b] = 0.0, 0.0

    def _release(self, w: int, b: int, cooldown: int) -> None:
        for r in np.flatnonzero(self.attached[w] == b):
            self.worlds[w].detach(r)
            self.attached[w, r] = -1
            self.cooldown[w, r] = cooldown
        self.n_attached[w, b] = 0
        self.waited[w, b] = 0

    def grip_candidates(self) -> np.ndarray:
        """(W, R): the box each free robot may grip now (nearest in reach), or -1."""
        head = np.stack([np.cos(self.rang), np.sin(self.rang)], axis=-1)
        grip = self.rpos + (ROBOT_RADIUS + 0.05) * head  # centre of the 0.1 m x 0.2 m grip zone
        d = grip[:, :, None, :] - self.bpos[:, None, :, :]  # (W, R, B, 2)
        c, s = np.cos(self.bang)[:, None, :], np.sin(self.bang)[:, None, :]
        lx, ly = c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]
        h = self.half[:, None, :]
        gap = np.hypot(np.maximum(np.abs(lx) - h, 0), np.maximum(np.abs(ly) - h, 0))
        ok = (gap <= GRIP_REACH) & ~self.collected[:, None, :] & (self.n_attached < self.needs)[:, None, :]
        gap = np.where(ok, gap, np.inf)
        best = np.argmin(gap, axis=2)
        free = (self.attached < 0) & (self.cooldown == 0) & self.active[:, None]
        return np.where(free & np.isfinite(gap.min(axis=2)), best, -1)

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
                self.worlds[w].attach(r, b)
                self.attached[w, r] = b
                self.n_attached[w, b] += 1
                self.waited[w, b] = 0
        moved = np.hypot(*(self.bpos - self.prev_bpos).transpose(2, 0, 1)) >= STALL_SPEED * DT
        self.prev_bpos = self.bpos.copy()
        stalled = (self.n_attached > 0) & ~moved  # too few pushers, or blocked
        self.waited = np.where(stalled, self.waited + 1, 0)
        for w, b in zip(*np.nonzero(self.waited > self.wait_steps)):
            self._release(w, b, cooldown=COOLDOWN)
        want = self.collected | (self.n_attached < self.needs)
        for w, b in zip(*np.nonzero((want != self.locked) & self.active[:, None])):
            self._lock(w, b, bool(want[w, b]))
        home = np.array(self.arena.home)
        target = np.array([(home[0] + home[2]) / 2, (home[1] + home[3]) / 2])
        rel = target - self.rpos
        theta = np.arctan2(rel[..., 1], rel[..., 0]) - self.rang
        theta = (theta + np.pi) % (2 * np.pi) - np.pi
        pull = wheels_for_angle(theta)
        return np.where((self.attached >= 0)[..., None], pull, wheels)

    def drive(self, wheels: np.ndarray) -> None:
        """Wheel forces and lateral grip (numpy for all robots), written into the bodies."""
        head = np.stack([np.cos(self.rang), np.sin(self.rang)], axis=-1)
        left = np.stack([-head[..., 1], head[..., 0]], axis=-1)
        v = np.sum(self.rvel * head, axis=-1)
        force = wheels * WHEEL_FMAX * drive_ramp(v[..., None], wheels)
        f_total = (force[..., 0] + force[..., 1])[..., None] * head
        torque = WHEEL_OFFSET * (force[..., 1] - force[..., 0])  # right wheel at -y turns left
        v_lat = np.sum(self.rvel * left, axis=-1)
        impulse = LATERAL_GAIN * np.clip(-ROBOT_MASS * v_lat, -LATERAL_CAP, LATERAL_CAP)
        vel = self.rvel + (impulse / ROBOT_MASS)[..., None] * left
        om = self.rom * (1.0 - ANGULAR_GAIN)
        n_w, n_r, n_b = self.shape
        rows = np.zeros((n_w, n_r + n_b, 6))  # velocity, angular velocity, force, torque
        rows[:, :n_r, 0:2], rows[:, :n_r, 2], rows[:, :n_r, 3:5], rows[:, :n_r, 5] = vel, om, f_total, torque
        rows[:, n_r:, 0:2], rows[:, n_r:, 2] = self.bvel, self.bom  # boxes: unchanged, no force
        for w in np.flatnonzero(self.active):
            order = self._rows[w]
            full = np.zeros((order[-1], 6))  # the static body's row stays zero
            full[order[:-1][:, None], WRITE_COLUMNS] = rows[w]
            buf = pymunk.batch.Buffer()
            buf.set_float_buf(full.ravel())
            pymunk.batch.set_space_bodies(self.worlds[w].space, WRITE_FIELDS, buf)

    def step(self) -> None:
        """Advance every active world by DT (boxes free during the step are read after it)."""
        for w in np.flatnonzero(self.active):
            self.worlds[w].space.step(DT)
