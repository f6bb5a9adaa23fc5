"""Jarsim rebuilt: a differential-drive robot among bouncing balls, batched over many worlds.

Source: the MSc thesis (Complex Adaptive Systems) "Particle swarm optimization of artificial
neural networks for autonomous robots" (author and year are not in the text available here;
Jarsim, a Java port of M. Wahde's ARSim; thesis Ch. 6-7, App. A). Constants follow the
thesis's App. A (motor, IR) and ARSim v1.1.9's sample robot (body); what neither states is a
documented choice (``experiments/ga_pso_robot_ball/README.md``, assumptions table).

Every function works on arrays of ``W`` independent worlds (robot arrays ``(W,)``, balls
``(W, B)``); ``replication/references/robot_ball_pymunk.py`` is the one-world pymunk reference they are tested against.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

# DC motor, thesis Table A.1 (= ARSim CreateMotor.m)
K_T = 0.0333  # torque constant
K_E = 0.0333  # back-EMF constant
R_A = 0.62  # armature resistance
F_C = 0.008  # Coulomb friction
F_V = 0.02  # viscous friction
T_MAX = 1.0  # axis torque limit
V_MAX = 12.0  # voltage
G_R = 2.0  # gear ratio
G_E = 1.0  # gear efficiency
EPS = 1e-6  # Table A.2

DT = 0.01  # thesis Sec. 6.2


@dataclass(frozen=True)
class World:
    """Geometry and sensor constants of one arena (all worlds of a batch share them)."""

    arena_diameter: float = 4.0  # l; circular arena (assumption 3)
    n_balls: int = 4
    ball_radius: float = 0.2
    ball_speed_min: float = 0.1
    ball_speed_max: float = 0.5
    robot_radius: float = 0.2  # ARSim
    mass: float = 3.0  # ARSim
    inertia: float = 0.2  # ARSim
    wheel_radius: float = 0.1  # ARSim
    ir_rays: int = 3  # ARSim default
    ir_angle: float = 0.5  # opening angle (rad), ARSim default
    ir_range: float = 1.0
    ir_c1: float = 0.03  # thesis App. A.1
    ir_c2: float = 0.1
    ir_noise: float = 0.02  # ARSim
    pu_gain: float = 10.0  # k of the preprocessing unit (assumption 4)
    touch_margin: float = 0.05  # touch: robot centre within R + margin of the target
    start_min_radius: float = 1.0  # robot starts at least this far from the target

    @property
    def wall_radius(self) -> float:
        return 0.5 * self.arena_diameter

    @property
    def k(self) -> float:
        """Fitness decay k = 2 / l (Eq. 7.1)."""
        return 2.0 / self.arena_diameter

    @property
    def signal_c(self) -> float:
        """Signal constant c = 1 / l (Sec. 7.1)."""
        return 1.0 / self.arena_diameter

    def ray_angles(self) -> np.ndarray:
        """kappa_i = -gamma/2 + (i-1) gamma/(n-1) (ARSim GetIRSensorReading)."""
        return _ray_angles(self.ir_rays, self.ir_angle)


@cache
def _ray_angles(n: int, gamma: float) -> np.ndarray:
    if n == 1:
        out = np.zeros(1)
    else:
        out = -0.5 * gamma + np.arange(n) * gamma / (n - 1)
    out.setflags(write=False)
    return out


@cache
def _pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.triu_indices(n, 1)


def motor_torque(signal: np.ndarray, omega_axis: np.ndarray) -> np.ndarray:
    """Axis torque of a DC motor driven at ``signal`` in [-1, 1] (thesis Eqs. A.3-A.4, Table A.2)."""
    omega_s = G_R * omega_axis
    tau = (K_T / R_A) * (signal * V_MAX - K_E * omega_s)  # Eq. (A.3)
    moving = np.abs(omega_s) > EPS
    # Coulomb friction against the motion, or against the torque while at rest (then only if
    # the torque overcomes it); viscous friction while moving
    coulomb = tau - np.sign(np.where(moving, omega_axis, tau)) * F_C
    tau = np.where(moving, coulomb - omega_s * F_V, np.where(np.abs(tau) >= F_C, coulomb, 0.0))
    return np.minimum(np.maximum(tau * G_E * G_R, -T_MAX), T_MAX)  # Eq. (A.4)


def robot_step(r: dict[str, np.ndarray], s_left: np.ndarray, s_right: np.ndarray, w: World,
               trig: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """One Euler step of the robots in ``r`` (keys x, y, phi, v, omega, wl, wr), in place.

    Wheel forces F = tau / r_w; M dV/dt = F_L + F_R; I dphi'/dt = R (F_R - F_L); no body
    damping (ARSim's MoveRobot.m is unavailable: assumption 1); velocities first, then pose
    (semi-implicit Euler); wheel axis speeds from the rigid-body kinematics (wheels at +-R).
    ``trig`` = (cos phi, sin phi) if the caller has them already (``sense`` does), else computed.
    """
    n = s_left.shape[0]
    tau = motor_torque(np.concatenate((s_left, s_right)), np.concatenate((r["wl"], r["wr"])))
    f_l, f_r = tau[:n] / w.wheel_radius, tau[n:] / w.wheel_radius
    cos_phi, sin_phi = trig if trig is not None else (np.cos(r["phi"]), np.sin(r["phi"]))
    r["v"] = r["v"] + DT * (f_l + f_r) / w.mass
    r["omega"] = r["omega"] + DT * w.robot_radius * (f_r - f_l) / w.inertia
    r["x"] = r["x"] + DT * r["v"] * cos_phi
    r["y"] = r["y"] + DT * r["v"] * sin_phi
    r["phi"] = r["phi"] + DT * r["omega"]
    r["wl"] = (r["v"] - w.robot_radius * r["omega"]) / w.wheel_radius
    r["wr"] = (r["v"] + w.robot_radius * r["omega"]) / w.wheel_radius


def ray_distance(px: np.ndarray, py: np.ndarray, ux: np.ndarray, uy: np.ndarray,
                 bx: np.ndarray, by: np.ndarray, w: World) -> np.ndarray:
    """Distance along unit rays from p (W,) in directions u (W,) or (W, K) to the arena wall or
    the nearest ball (balls (W, B)); a sensor inside a ball reads 0."""
    squeeze = ux.ndim == 1
    ux, uy = (ux[:, None], uy[:, None]) if squeeze else (ux, uy)
    d = _ray_distance_t(px, py, np.ascontiguousarray(ux.T), np.ascontiguousarray(uy.T),
                        np.ascontiguousarray(bx.T), np.ascontiguousarray(by.T), w).T
    return d[:, 0] if squeeze else d


def _ray_distance_t(px: np.ndarray, py: np.ndarray, ux: np.ndarray, uy: np.ndarray,
                    bx: np.ndarray, by: np.ndarray, w: World, reach: float = np.inf) -> np.ndarray:
    """``ray_distance`` with the worlds last: p (W,), u (K, W), balls (B, W) -> (K, W), so every
    elementwise loop runs over the W worlds (long inner loops, not the 3 rays or 4 balls).

    Only balls whose centre is within ``reach`` + r (+1e-6) of p are tested: a distance >= ``reach``
    is then only known to be >= ``reach`` (the IR reads 0 there, so its readings are exact). A
    ray from outside a ball hits it iff b = c.u >= 0 and b^2 >= |c|^2 - r^2 (then
    t = b - sqrt(b^2 - cc) >= 0 exactly, since sqrt(fl(b^2)) = |b|), so the square root is
    taken only at the hits.
    """
    pu = px * ux
    pu += py * uy
    d = pu * pu
    d -= px * px + py * py - w.wall_radius**2
    np.maximum(d, 0.0, out=d)
    np.sqrt(d, out=d)
    d -= pu  # -pu + sqrt(...): inside the circle
    n_b, n_w = bx.shape[0], px.shape[0]
    if n_b:
        cx, cy = np.subtract(bx, px, order="C"), np.subtract(by, py, order="C")  # (B, W)
        cc = cx * cx
        cc += cy * cy
        cc -= w.ball_radius**2
        inside = cc <= 0.0
        near = np.flatnonzero(cc < (reach + w.ball_radius + 1e-6) ** 2 - w.ball_radius**2)
        if near.size:
            world = near % n_w
            c_near = np.take(cc, near)
            b = np.take(cx, near) * np.take(ux, world, axis=1)  # (K, n near)
            b += np.take(cy, near) * np.take(uy, world, axis=1)
            bb = b * b
            hit = np.flatnonzero((bb >= c_near) & (b >= 0.0))  # flat (ray, near pair) indices
            if hit.size:
                ray, k = np.divmod(hit, near.size)
                t = b.ravel()[hit] - np.sqrt(bb.ravel()[hit] - c_near[k])
                np.minimum.at(d.ravel(), ray * n_w + world[k], t)  # d: a fresh contiguous (K, W)
        if inside.any():
            d[:, inside.any(axis=0)] = 0.0
    return np.maximum(d, 0.0, out=d)


def ir_from_distances(dist: np.ndarray, w: World, axis: int = -1) -> np.ndarray:
    """Noise-free reading from ray distances (rays along ``axis``): mean of cos k (c1/d^2 + c2)
    (Eqs. A.1-A.2)."""
    kappa = np.cos(w.ray_angles())
    if axis == 0 and np.ndim(dist) > 1:
        kappa = kappa.reshape(-1, *([1] * (np.ndim(dist) - 1)))
    with np.errstate(divide="ignore"):
        ri = kappa * (w.ir_c1 / np.square(dist) + w.ir_c2)
    ri = np.where(dist <= 0.0, 1.0, np.minimum(ri, 1.0))
    ri = np.where(dist < w.ir_range, ri, 0.0)
    return ri.mean(axis=axis)


@cache
def _ray_cos_sin(kappa: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of the rays' offsets, (rays, 1)."""
    k = np.array(kappa)[:, None]
    out = (np.cos(k), np.sin(k))
    for a in out:
        a.setflags(write=False)
    return out


def _trig(phi: np.ndarray, w: World) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of every angle the sensors and the body use, (3 + rays, W): the heading, the
    receivers at +-pi/2 (exactly -+sin, +-cos) and the rays phi + kappa by the angle-addition
    formulas (within a few ulp of cos(phi + kappa)): two transcendental calls instead of 12."""
    c0, s0 = np.cos(phi), np.sin(phi)
    ck, sk = _ray_cos_sin(tuple(w.ray_angles()))
    cos, sin = np.empty((3 + ck.shape[0], phi.shape[0])), np.empty((3 + ck.shape[0], phi.shape[0]))
    cos[0], sin[0] = c0, s0
    np.negative(s0, out=cos[1])
    sin[1] = c0
    cos[2] = s0
    np.negative(c0, out=sin[2])
    np.multiply(ck, c0, out=cos[3:])
    cos[3:] -= sk * s0
    np.multiply(ck, s0, out=sin[3:])
    sin[3:] += sk * c0
    return cos, sin


def _ir(r: dict[str, np.ndarray], bx: np.ndarray, by: np.ndarray, w: World, noise: np.ndarray | None,
        cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    sx = r["x"] + w.robot_radius * cos[0]
    sy = r["y"] + w.robot_radius * sin[0]
    dist = _ray_distance_t(sx, sy, cos[3:], sin[3:], bx.T, by.T, w, reach=w.ir_range)
    reading = ir_from_distances(dist, w, axis=0)
    if noise is not None and w.ir_noise > 0:
        reading = np.minimum(np.maximum(reading * (1.0 + noise * w.ir_noise), 0.0), 1.0)
    return reading


def _pu(r: dict[str, np.ndarray], w: World, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    qx = r["x"] + w.robot_radius * cos[1:3]  # left, right receiver
    qy = r["y"] + w.robot_radius * sin[1:3]
    s = 1.0 / (1.0 + w.signal_c * (qx * qx + qy * qy))
    return w.pu_gain * (s[0] - s[1])


def ir_reading(r: dict[str, np.ndarray], bx: np.ndarray, by: np.ndarray, w: World,
               noise: np.ndarray | None) -> np.ndarray:
    """Front IR sensor on the robot's rim; ``noise`` (W,) standard normals or None (ARSim)."""
    return _ir(r, bx, by, w, noise, *_trig(r["phi"], w))


def pu_reading(r: dict[str, np.ndarray], w: World) -> np.ndarray:
    """k (a - b): a, b the left and right receivers' s = 1/(1 + c r^2) (Sec. 7.1, Fig. 6.3)."""
    return _pu(r, w, *_trig(r["phi"], w))


def sense(r: dict[str, np.ndarray], bx: np.ndarray, by: np.ndarray, w: World,
          noise: np.ndarray | None) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """Observations (W, 2) = (IR, PU), the same values as ``ir_reading`` and ``pu_reading``, from
    one shared cos/sin evaluation; also (cos phi, sin phi) for ``robot_step`` of this step."""
    cos, sin = _trig(r["phi"], w)
    obs = np.empty((r["x"].shape[0], 2))
    obs[:, 0] = _ir(r, bx, by, w, noise, cos, sin)
    obs[:, 1] = _pu(r, w, cos, sin)
    return obs, (cos[0], sin[0])


def balls_step(b: dict[str, np.ndarray], w: World) -> None:
    """Move the balls (W, B) one step; elastic bounces off the wall and each other, in place.

    Equal masses: a ball-ball contact exchanges the normal velocity components (momentum and
    kinetic energy conserved); the wall reflects the normal component. A contact is resolved
    only while the bodies approach, so overlapping bodies separate instead of sticking. The
    exact tests run only on the few balls near the wall (a squared-distance pre-test with a
    margin, so the same balls bounce) and on the few worlds with a touching pair.
    """
    x, y, vx, vy = b["x"], b["y"], b["vx"], b["vy"]
    x += DT * vx
    y += DT * vy
    near_wall = np.flatnonzero(x * x + y * y >= (w.wall_radius - w.ball_radius - 1e-9) ** 2)
    near = np.divmod(near_wall, x.shape[-1])  # (worlds, balls)
    if near[0].size:
        xs, ys, vxs, vys = x[near], y[near], vx[near], vy[near]
        dist = np.sqrt(xs * xs + ys * ys)
        nx, ny = xs / np.maximum(dist, 1e-12), ys / np.maximum(dist, 1e-12)
        vn = vxs * nx + vys * ny
        hit = (dist + w.ball_radius >= w.wall_radius) & (vn > 0.0)
        vx[near] = np.where(hit, vxs - 2.0 * vn * nx, vxs)
        vy[near] = np.where(hit, vys - 2.0 * vn * ny, vys)
    n_b = x.shape[-1]
    if n_b >= 2:  # pairs resolved in a fixed order, only where a pair is in contact
        ii, jj = _pairs(n_b)
        dx, dy = _pair_differences(x), _pair_differences(y)
        contact = np.flatnonzero(dx * dx + dy * dy < (2.0 * w.ball_radius) ** 2)  # world * pairs + pair
        if contact.size:
            world, pair = np.divmod(contact, ii.size)
            several = np.zeros(world.size, dtype=bool)
            several[1:] = world[1:] == world[:-1]
            several[:-1] |= several[1:]
            one = ~several  # the usual case: one contact in the world, one vectorised update
            _bounce(x, y, vx, vy, world[one], ii[pair[one]], jj[pair[one]])
            for wi, pi in zip(world[several], pair[several]):  # rare: several contacts, in pair order
                _bounce(x, y, vx, vy, wi[None], ii[pi][None], jj[pi][None])


@cache
def _pair_matrix(n: int) -> np.ndarray:
    """(B, pairs) with +1 at j and -1 at i per pair i < j (``_pairs`` order)."""
    ii, jj = _pairs(n)
    out = np.zeros((n, ii.size))
    out[jj, np.arange(ii.size)], out[ii, np.arange(ii.size)] = 1.0, -1.0
    out.setflags(write=False)
    return out


def _pair_differences(a: np.ndarray) -> np.ndarray:
    """a[:, j] - a[:, i] for the pairs i < j in ``_pairs`` order, (W, pairs), as one matmul by
    +-1/0: exact (x_j and -x_i are exact products, the zeros add nothing, so the sum rounds once,
    to fl(x_j - x_i), whatever order or FMA the BLAS uses), and much cheaper than column gathers."""
    return a @ _pair_matrix(a.shape[-1])


def _bounce(x: np.ndarray, y: np.ndarray, vx: np.ndarray, vy: np.ndarray, rows: np.ndarray,
            i: np.ndarray, j: np.ndarray) -> None:
    """Elastic contact of balls i and j (equal masses) in worlds ``rows``: if they approach,
    exchange the velocity components along the line of centres, in place."""
    dx, dy = x[rows, j] - x[rows, i], y[rows, j] - y[rows, i]
    d = np.sqrt(dx * dx + dy * dy)
    ex, ey = dx / np.maximum(d, 1e-12), dy / np.maximum(d, 1e-12)
    rel = (vx[rows, i] - vx[rows, j]) * ex + (vy[rows, i] - vy[rows, j]) * ey  # > 0: approaching
    rel = np.maximum(rel, 0.0)
    vx[rows, i] -= rel * ex
    vy[rows, i] -= rel * ey
    vx[rows, j] += rel * ex
    vy[rows, j] += rel * ey


def contacts(r: dict[str, np.ndarray], b: dict[str, np.ndarray], w: World) -> tuple[np.ndarray, np.ndarray]:
    """(touched the target, collided with the wall or a ball) per world."""
    dist = np.sqrt(r["x"] ** 2 + r["y"] ** 2)
    touched = dist <= w.robot_radius + w.touch_margin
    collided = dist + w.robot_radius >= w.wall_radius
    if b["x"].shape[-1]:
        dbx, dby = b["x"] - r["x"][:, None], b["y"] - r["y"][:, None]
        touching = (dbx * dbx + dby * dby) <= (w.robot_radius + w.ball_radius) ** 2  # (W, B)
        for k in range(touching.shape[-1]):  # column ORs: much cheaper than .any(-1) over 4 balls
            collided |= touching[:, k]
    return touched, collided


def _in_disc(rng: np.random.Generator, n: int, radius: float) -> tuple[np.ndarray, np.ndarray]:
    rad = radius * np.sqrt(rng.uniform(size=n))
    ang = rng.uniform(0.0, 2.0 * np.pi, size=n)
    return rad * np.cos(ang), rad * np.sin(ang)


def draw_snapshots(rng: np.random.Generator, n: int, w: World) -> dict[str, np.ndarray]:
    """``n`` snapshots xi = {X, V, X_b, V_b} (Eq. 7.2) by rejection sampling, vectorised.

    Robot at rest, uniform in the disc at least ``start_min_radius`` from the target, heading
    uniform; balls uniform in the arena, not overlapping each other (gap 0.05) nor within 0.3 m
    of the robot's rim; speed U[min, max], direction uniform (assumption 5).
    """
    rx, ry = np.empty(n), np.empty(n)
    todo = np.arange(n)
    while todo.size:
        x, y = _in_disc(rng, todo.size, w.wall_radius - w.robot_radius - 0.05)
        ok = np.hypot(x, y) >= w.start_min_radius
        rx[todo[ok]], ry[todo[ok]] = x[ok], y[ok]
        todo = todo[~ok]
    phi = rng.uniform(0.0, 2.0 * np.pi, size=n)
    bx, by = np.zeros((n, w.n_balls)), np.zeros((n, w.n_balls))
    for k in range(w.n_balls):
        todo = np.arange(n)
        while todo.size:
            x, y = _in_disc(rng, todo.size, w.wall_radius - w.ball_radius - 0.01)
            ok = np.hypot(x - rx[todo], y - ry[todo]) >= w.robot_radius + w.ball_radius + 0.3
            for j in range(k):
                ok &= np.hypot(x - bx[todo, j], y - by[todo, j]) >= 2 * w.ball_radius + 0.05
            bx[todo[ok], k], by[todo[ok], k] = x[ok], y[ok]
            todo = todo[~ok]
    speed = rng.uniform(w.ball_speed_min, w.ball_speed_max, size=(n, w.n_balls))
    ang = rng.uniform(0.0, 2.0 * np.pi, size=(n, w.n_balls))
    return {"x": rx, "y": ry, "phi": phi, "bx": bx, "by": by,
            "bvx": speed * np.cos(ang), "bvy": speed * np.sin(ang)}


def robot_from(snap: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Robot state arrays (at rest) from snapshots."""
    z = np.zeros_like(snap["x"])
    return {"x": snap["x"].copy(), "y": snap["y"].copy(), "phi": snap["phi"].copy(),
            "v": z.copy(), "omega": z.copy(), "wl": z.copy(), "wr": z.copy()}


def balls_from(snap: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Ball state arrays from snapshots."""
    return {"x": snap["bx"].copy(), "y": snap["by"].copy(),
            "vx": snap["bvx"].copy(), "vy": snap["bvy"].copy()}
