"""The one-world reference of the robot-ball task: pymunk for the balls, rays and contacts.

Independent of the batched simulator except for the constants: the robot's motor model and
kinematics are scalar ``math`` code (a plain loop), the balls are pymunk dynamic circles
(elasticity 1, no friction) inside a circular wall of ``WALL_SEGMENTS`` segments, the IR rays
are pymunk segment queries turned into a reading by this module's own scalar Eqs. A.1-A.2
(:func:`ir_reading`), and the robot's contacts pymunk shape queries (the robot is a sensor
shape moved kinematically: any contact ends the snapshot). ``tests/test_robot_ball_ref.py``
checks the batched simulator against it.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from replication.protocols import EpisodeResettable
from replication.tasks.robot_ball import physics as ph

WALL_SEGMENTS = 720
ROBOT_CAT, OTHER_CAT = 0b01, 0b10


def torque(signal: float, omega_axis: float) -> float:
    """Scalar DC motor, written out as in ARSim's GetTorque.m (thesis Eqs. A.3-A.4)."""
    omega_s = ph.G_R * omega_axis
    tau = ph.K_T / ph.R_A * (signal * ph.V_MAX - ph.K_E * omega_s)
    if abs(omega_s) > ph.EPS:
        tau -= math.copysign(ph.F_C, omega_axis) + omega_s * ph.F_V
    elif abs(tau) >= ph.F_C:
        tau -= math.copysign(ph.F_C, tau)
    else:
        tau = 0.0
    return min(max(tau * ph.G_E * ph.G_R, -ph.T_MAX), ph.T_MAX)


def ir_reading(dists: list[float], w: ph.World) -> float:
    """Noise-free IR reading of the rays' hit distances ``dists`` (one per ray of
    ``w.ray_angles()``): the mean over the rays of cos k (c1 / d^2 + c2) capped at 1, 1 at
    contact (d <= 0), 0 at or beyond ``w.ir_range`` (thesis Eqs. A.1-A.2, as scalar code)."""
    values = []
    for k, d in zip(w.ray_angles(), dists):
        if d >= w.ir_range:
            values.append(0.0)
        elif d <= 0.0:
            values.append(1.0)
        else:
            values.append(min(math.cos(k) * (w.ir_c1 / (d * d) + w.ir_c2), 1.0))
    return sum(values) / len(values)


class RefWorld:
    """One arena in pymunk, set from a snapshot."""

    def __init__(self, w: ph.World, snap: dict[str, float | np.ndarray]) -> None:
        self.w = w
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        rw = w.wall_radius
        ang = np.linspace(0.0, 2.0 * np.pi, WALL_SEGMENTS + 1)
        for a0, a1 in zip(ang[:-1], ang[1:]):
            seg = pymunk.Segment(self.space.static_body, (rw * math.cos(a0), rw * math.sin(a0)),
                                 (rw * math.cos(a1), rw * math.sin(a1)), 0.0)
            seg.elasticity, seg.friction = 1.0, 0.0
            seg.filter = pymunk.ShapeFilter(categories=OTHER_CAT)
            self.space.add(seg)
        self.balls = []
        for k in range(w.n_balls):
            body = pymunk.Body(1.0, pymunk.moment_for_circle(1.0, 0.0, w.ball_radius))
            body.position = (float(snap["bx"][k]), float(snap["by"][k]))
            body.velocity = (float(snap["bvx"][k]), float(snap["bvy"][k]))
            shape = pymunk.Circle(body, w.ball_radius)
            shape.elasticity, shape.friction = 1.0, 0.0
            shape.filter = pymunk.ShapeFilter(categories=OTHER_CAT)
            self.space.add(body, shape)
            self.balls.append(body)
        self.robot_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.robot_shape = pymunk.Circle(self.robot_body, w.robot_radius)
        self.robot_shape.sensor = True
        self.robot_shape.filter = pymunk.ShapeFilter(categories=ROBOT_CAT)
        self.space.add(self.robot_body, self.robot_shape)
        self.x, self.y, self.phi = float(snap["x"]), float(snap["y"]), float(snap["phi"])
        self.v = self.omega = self.wl = self.wr = 0.0
        self._place()

    def _place(self) -> None:
        self.robot_body.position = (self.x, self.y)
        self.space.reindex_shapes_for_body(self.robot_body)

    def ir(self) -> float:
        """Noise-free IR reading from pymunk segment queries (walls and balls)."""
        w = self.w
        sx, sy = self.x + w.robot_radius * math.cos(self.phi), self.y + w.robot_radius * math.sin(self.phi)
        flt = pymunk.ShapeFilter(mask=OTHER_CAT)
        dists = []
        for k in w.ray_angles():
            end = (sx + 10 * w.wall_radius * math.cos(self.phi + k), sy + 10 * w.wall_radius * math.sin(self.phi + k))
            inside = self.space.point_query_nearest((sx, sy), 0.0, flt)
            hit = self.space.segment_query_first((sx, sy), end, 0.0, flt)
            dists.append(0.0 if inside is not None and inside.distance < 0 else
                         (hit.alpha * 10 * w.wall_radius if hit else np.inf))
        return ir_reading(dists, w)

    def pu(self) -> float:
        w = self.w

        def signal(side: float) -> float:
            a = self.phi + side * 0.5 * math.pi
            qx, qy = self.x + w.robot_radius * math.cos(a), self.y + w.robot_radius * math.sin(a)
            return 1.0 / (1.0 + w.signal_c * (qx * qx + qy * qy))

        return w.pu_gain * (signal(1.0) - signal(-1.0))

    def step(self, s_left: float, s_right: float) -> tuple[bool, bool]:
        """Advance one dt; returns (touched the target, collided)."""
        w, dt = self.w, ph.DT
        f_l, f_r = torque(s_left, self.wl) / w.wheel_radius, torque(s_right, self.wr) / w.wheel_radius
        self.v += dt * (f_l + f_r) / w.mass
        self.omega += dt * w.robot_radius * (f_r - f_l) / w.inertia
        self.x += dt * self.v * math.cos(self.phi)
        self.y += dt * self.v * math.sin(self.phi)
        self.phi += dt * self.omega
        self.wl = (self.v - w.robot_radius * self.omega) / w.wheel_radius
        self.wr = (self.v + w.robot_radius * self.omega) / w.wheel_radius
        self.space.step(dt)
        self._place()
        touched = math.hypot(self.x, self.y) <= w.robot_radius + w.touch_margin
        collided = any(q.contact_point_set.points for q in self.space.shape_query(self.robot_shape))
        return touched, collided

    def ball_positions(self) -> np.ndarray:
        return np.array([[b.position.x, b.position.y] for b in self.balls])


def run_row(controller, snaps: list[dict], w: ph.World, max_steps: int,
            trace: bool = False) -> tuple[float, list]:
    """Algorithm 4 for one row with a one-individual batched controller; f_i and the trace
    [(snapshot, x, y, phi, ball positions)] per step if ``trace``."""
    controller.reset(1, None)
    f, out = 0.0, []
    for j, snap in enumerate(snaps):
        if j and isinstance(controller, EpisodeResettable):
            controller.reset_where(np.ones((1, 1), dtype=bool))
        world = RefWorld(w, snap)
        for t in range(1, max_steps + 1):
            obs = np.array([[[world.ir(), world.pu()]]])
            s = np.clip(np.asarray(controller(obs)).reshape(2), -1.0, 1.0)
            touched, collided = world.step(float(s[0]), float(s[1]))
            if trace:
                out.append((j, world.x, world.y, world.phi, world.ball_positions()))
            if touched:
                f += 1.0
                break
            if collided or t >= max_steps:
                return f + math.exp(-w.k * math.hypot(world.x, world.y)), out
    return f, out
