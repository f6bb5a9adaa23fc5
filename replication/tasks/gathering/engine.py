"""A compiled top-down rigid-body step for many gathering worlds: Chipmunk's solver, in numba.

The gathering world's pymunk space (``replication/references/gathering/world.py``) holds
circles (robots), squares (boxes), four wall segments, per-body ground friction (a pivot and a
gear joint to the static body, velocity only) and the two-pivot grip welds. This module steps
the same model with the same algorithm as Chipmunk 7 / Munk2D's ``cpSpaceStep``: integrate
positions, find contacts, pre-step contacts and joints, integrate velocities (damping, forces),
apply the cached (warm-start) impulses, then ``ITERATIONS`` sequential-impulse passes over the
contacts and then the joints. The joint and contact formulas are Chipmunk's, in its
floating-point order, so a world without contacts follows pymunk to the bit.

Contacts are where it departs: Chipmunk finds them with GJK/EPA and a bounding-box tree, this
module with closed forms (circle-circle and circle-segment as Chipmunk; circle-square by the
closest point; square-square and square-wall by the axis of least penetration, then Chipmunk's
own edge clipping), and solves them in a fixed pair order where Chipmunk's depends on its tree.
Contact-rich trajectories therefore agree only to a tolerance, and, as any contact-rich rigid
body run, diverge over long horizons (``tests/test_gathering_fast.py``).

Bodies of world w: robots 0..R-1, then boxes R..R+B-1; the static body is -1.
"""

from __future__ import annotations

import math

import numba
import numpy as np

ITERATIONS = 10  # pymunk's default Space.iterations
COLLISION_SLOP = 0.1  # pymunk's default Space.collision_slop
COLLISION_BIAS = (1.0 - 0.1) ** 60  # pymunk's default Space.collision_bias
ERROR_BIAS = (1.0 - 0.1) ** 60  # pymunk's default Constraint.error_bias
MAX_CONTACTS = 2

# body fields
PX, PY, ANG, VX, VY, OM, VBX, VBY, WB, FX, FY, TQ, MINV, IINV, COS, SIN = range(16)
N_BODY_FIELDS = 16
# constraint float fields
(AAX, AAY, ABX, ABY, MAXF, MAXB, JX, JY, R1X, R1Y, R2X, R2Y, K11, K12, K21, K22, BIX, BIY,
 ISUM, GBIAS) = range(20)
N_CON_FIELDS = 20
PIVOT, GEAR = 0, 1
# constraint int fields: type, body a, body b, tag (robot index + 1 for a weld joint, else 0)
CTYPE, CA, CB, CTAG = range(4)
# arbiter fields: shape a, shape b, count, first (ints); n, e, u and per contact (floats)
NX, NY, ELAST, FRIC = range(4)
C_R1X, C_R1Y, C_R2X, C_R2Y, C_NMASS, C_TMASS, C_BIAS, C_JBIAS, C_BOUNCE, C_JN, C_JT = range(11)
N_CF = 11
N_ARB_FIELDS = 4 + MAX_CONTACTS * N_CF


@numba.njit(cache=True, inline="always", error_model="numpy")
def _get(bod, w, i, f):
    return bod[w, i, f] if i >= 0 else 0.0


@numba.njit(cache=True, inline="always", error_model="numpy")
def _impulse_pair(bod, w, a, b, r1x, r1y, r2x, r2y, jx, jy, fx, fy, fw):
    """-j on body a at r1, +j on body b at r2, into the velocity fields ``fx, fy, fw``."""
    if a >= 0:
        m, i = bod[w, a, MINV], bod[w, a, IINV]
        bod[w, a, fx] += -jx * m
        bod[w, a, fy] += -jy * m
        bod[w, a, fw] += i * (r1x * -jy - r1y * -jx)
    if b >= 0:
        m, i = bod[w, b, MINV], bod[w, b, IINV]
        bod[w, b, fx] += jx * m
        bod[w, b, fy] += jy * m
        bod[w, b, fw] += i * (r2x * jy - r2y * jx)


@numba.njit(cache=True, error_model="numpy")
def _apply_impulses(bod, w, a, b, r1x, r1y, r2x, r2y, jx, jy):
    """Chipmunk's ``apply_impulses``: -j on body a at r1, +j on body b at r2."""
    _impulse_pair(bod, w, a, b, r1x, r1y, r2x, r2y, jx, jy, VX, VY, OM)


@numba.njit(cache=True, error_model="numpy")
def _apply_bias_impulses(bod, w, a, b, r1x, r1y, r2x, r2y, jx, jy):
    """Chipmunk's ``apply_bias_impulses``: the same on the bias velocities."""
    _impulse_pair(bod, w, a, b, r1x, r1y, r2x, r2y, jx, jy, VBX, VBY, WB)


@numba.njit(cache=True, error_model="numpy")
def _rel_vel(bod, w, a, b, r1x, r1y, r2x, r2y):
    """Chipmunk's ``relative_velocity``: (v_b + w_b perp(r2)) - (v_a + w_a perp(r1))."""
    wa, wb = _get(bod, w, a, OM), _get(bod, w, b, OM)
    v1x, v1y = _get(bod, w, a, VX) + -r1y * wa, _get(bod, w, a, VY) + r1x * wa
    v2x, v2y = _get(bod, w, b, VX) + -r2y * wb, _get(bod, w, b, VY) + r2x * wb
    return v2x - v1x, v2y - v1y


@numba.njit(cache=True, error_model="numpy")
def _clamp_vec(x, y, length):
    """Chipmunk's ``cpvclamp``."""
    if x * x + y * y > length * length:
        s = 1.0 / (math.sqrt(x * x + y * y) + 2.2250738585072014e-308)
        return x * s * length, y * s * length
    return x, y


@numba.njit(cache=True, error_model="numpy")
def _k_scalar(bod, w, a, b, r1x, r1y, r2x, r2y, nx, ny):
    rcn1 = r1x * ny - r1y * nx
    rcn2 = r2x * ny - r2y * nx
    return (_get(bod, w, a, MINV) + _get(bod, w, a, IINV) * rcn1 * rcn1) + \
        (_get(bod, w, b, MINV) + _get(bod, w, b, IINV) * rcn2 * rcn2)


@numba.njit(cache=True, error_model="numpy")
def _push(arb, ai, k, p1x, p1y, p2x, p2y, hsh, hashes):
    base = 4 + k * N_CF
    arb[ai, base + C_R1X], arb[ai, base + C_R1Y] = p1x, p1y
    arb[ai, base + C_R2X], arb[ai, base + C_R2Y] = p2x, p2y
    hashes[ai, k] = hsh


@numba.njit(cache=True, error_model="numpy")
def _box_verts(bod, w, i, h, vx, vy, nx, ny):
    """World vertices and plane normals of square body i, in ``Poly.create_box``'s order."""
    c, s, px, py = bod[w, i, COS], bod[w, i, SIN], bod[w, i, PX], bod[w, i, PY]
    lx = (h, h, -h, -h)
    ly = (-h, h, h, -h)
    lnx = (0.0, 1.0, 0.0, -1.0)
    lny = (-1.0, 0.0, 1.0, 0.0)
    for k in range(4):
        vx[k] = c * lx[k] + -s * ly[k] + px
        vy[k] = s * lx[k] + c * ly[k] + py
        nx[k] = c * lnx[k] + -s * lny[k]
        ny[k] = s * lnx[k] + c * lny[k]


@numba.njit(cache=True, error_model="numpy")
def _support_edge_poly(vx, vy, pnx, pny, nx, ny, hash0):
    """Chipmunk's ``SupportEdgeForPoly``: (ax, ay, bx, by, hash a, hash b)."""
    i1, best = 0, -np.inf
    for k in range(4):
        d = vx[k] * nx + vy[k] * ny
        if d > best:
            i1, best = k, d
    i0, i2 = (i1 + 3) % 4, (i1 + 1) % 4
    if nx * pnx[i1] + ny * pny[i1] > nx * pnx[i2] + ny * pny[i2]:
        return vx[i0], vy[i0], vx[i1], vy[i1], hash0 + i0, hash0 + i1
    return vx[i1], vy[i1], vx[i2], vy[i2], hash0 + i1, hash0 + i2


@numba.njit(cache=True, error_model="numpy")
def _contact_points(e1, e2, nx, ny, arb, ai, hashes):
    """Chipmunk's ``ContactPoints`` for two edges of radius 0 and the normal n: up to 2 contacts."""
    a1x, a1y, b1x, b1y, h1a, h1b = e1
    a2x, a2y, b2x, b2y, h2a, h2b = e2
    d_e1_a = a1x * ny - a1y * nx
    d_e1_b = b1x * ny - b1y * nx
    d_e2_a = a2x * ny - a2y * nx
    d_e2_b = b2x * ny - b2y * nx
    e1_denom = 1.0 / (d_e1_b - d_e1_a + 2.2250738585072014e-308)
    e2_denom = 1.0 / (d_e2_b - d_e2_a + 2.2250738585072014e-308)
    count = 0
    for first in (True, False):
        if first:
            t1 = min(max((d_e2_b - d_e1_a) * e1_denom, 0.0), 1.0)
            t2 = min(max((d_e1_a - d_e2_a) * e2_denom, 0.0), 1.0)
            hsh = h1a * 4096 + h2b
        else:
            t1 = min(max((d_e2_a - d_e1_a) * e1_denom, 0.0), 1.0)
            t2 = min(max((d_e1_b - d_e2_a) * e2_denom, 0.0), 1.0)
            hsh = h1b * 4096 + h2a
        p1x, p1y = a1x * (1.0 - t1) + b1x * t1, a1y * (1.0 - t1) + b1y * t1
        p2x, p2y = a2x * (1.0 - t2) + b2x * t2, a2y * (1.0 - t2) + b2y * t2
        if (p2x - p1x) * nx + (p2y - p1y) * ny <= 0.0:
            _push(arb, ai, count, p1x, p1y, p2x, p2y, hsh, hashes)
            count += 1
    return count


@numba.njit(cache=True, error_model="numpy")
def _wall_gap(x: float, y: float, k: int, size: float) -> float:
    """Signed distance of (x, y) inside wall k of ``_collide``'s walls (bottom, right, top, left)."""
    return y if k == 0 else (size - x if k == 1 else (size - y if k == 2 else x))


@numba.njit(cache=True, error_model="numpy")
def _collide(bod, w, n_r, half, size, r_robot, fric, elast, arb, shapes, counts, hashes, verts):
    """All contacts of world w into ``arb`` (absolute contact points); returns the arbiter count.

    Shapes: robots 0..R-1, boxes R..N-1, walls N..N+3. ``fric``/``elast``: robot, box, wall;
    ``verts``: (8, 4) scratch. A body farther inside a wall than it reaches is not tested against it.
    """
    n = bod.shape[1]
    na = 0
    cap = arb.shape[0]
    vxa, vya, nxa, nya = verts[0], verts[1], verts[2], verts[3]  # two squares' vertices and normals
    vxb, vyb, nxb, nyb = verts[4], verts[5], verts[6], verts[7]
    walls = ((0.0, 0.0, size, 0.0), (size, 0.0, size, size), (size, size, 0.0, size), (0.0, size, 0.0, 0.0))
    for i in range(n):
        ri = i < n_r
        for j in range(i + 1, n + 4):
            if na >= cap:
                return -1
            count = 0
            nx, ny = 0.0, 0.0
            if j < n and ri and j < n_r:  # circle-circle
                mind = r_robot + r_robot
                dx, dy = bod[w, j, PX] - bod[w, i, PX], bod[w, j, PY] - bod[w, i, PY]
                dsq = dx * dx + dy * dy
                if dsq < mind * mind:
                    dist = math.sqrt(dsq)
                    if dist != 0.0:
                        nx, ny = dx * (1.0 / dist), dy * (1.0 / dist)
                    else:
                        nx, ny = 1.0, 0.0
                    _push(arb, na, 0, bod[w, i, PX] + nx * r_robot, bod[w, i, PY] + ny * r_robot,
                          bod[w, j, PX] + nx * -r_robot, bod[w, j, PY] + ny * -r_robot, 0, hashes)
                    count = 1
                ka, kb = 0, 0
            elif j >= n and ri:  # circle-segment
                cx, cy = bod[w, i, PX], bod[w, i, PY]
                if _wall_gap(cx, cy, j - n, size) > 2.0 * r_robot:
                    continue  # (the closest point's distance is at least this gap: no contact)
                ax, ay, bx, by = walls[j - n]
                sdx, sdy = bx - ax, by - ay
                t = min(max((sdx * (cx - ax) + sdy * (cy - ay)) / (sdx * sdx + sdy * sdy), 0.0), 1.0)
                qx, qy = ax + sdx * t, ay + sdy * t
                dx, dy = qx - cx, qy - cy
                dsq = dx * dx + dy * dy
                if dsq < r_robot * r_robot:
                    dist = math.sqrt(dsq)
                    if dist != 0.0:
                        nx, ny = dx * (1.0 / dist), dy * (1.0 / dist)
                    else:
                        ln = math.sqrt(sdx * sdx + sdy * sdy)
                        nx, ny = sdy / ln, -sdx / ln
                    _push(arb, na, 0, cx + nx * r_robot, cy + ny * r_robot, qx, qy, 0, hashes)
                    count = 1
                ka, kb = 0, 2
            elif j < n and ri:  # circle-square
                h = half[w, j - n_r]
                c, s = bod[w, j, COS], bod[w, j, SIN]
                cx, cy = bod[w, i, PX], bod[w, i, PY]
                dx, dy = cx - bod[w, j, PX], cy - bod[w, j, PY]
                if dx * dx + dy * dy > (r_robot + 1.5 * h) ** 2:
                    continue
                lx, ly = c * dx + s * dy, -s * dx + c * dy
                if abs(lx) <= h and abs(ly) <= h:  # centre inside: the face of least penetration
                    if h - abs(lx) < h - abs(ly):
                        qlx, qly, onx, ony = math.copysign(h, lx), ly, math.copysign(1.0, lx), 0.0
                        d = -(h - abs(lx))
                    else:
                        qlx, qly, onx, ony = lx, math.copysign(h, ly), 0.0, math.copysign(1.0, ly)
                        d = -(h - abs(ly))
                    nx, ny = -(c * onx - s * ony), -(s * onx + c * ony)
                else:
                    qlx, qly = min(max(lx, -h), h), min(max(ly, -h), h)
                    ddx, ddy = qlx - lx, qly - ly
                    d = math.sqrt(ddx * ddx + ddy * ddy)
                    nx, ny = (c * ddx - s * ddy) / d, (s * ddx + c * ddy) / d
                if d <= r_robot:
                    qx = c * qlx - s * qly + bod[w, j, PX]
                    qy = s * qlx + c * qly + bod[w, j, PY]
                    _push(arb, na, 0, cx + nx * r_robot, cy + ny * r_robot, qx, qy, 0, hashes)
                    count = 1
                ka, kb = 0, 1
            elif j >= n:  # square-segment (the wall is shape a)
                h = half[w, i - n_r]
                if _wall_gap(bod[w, i, PX], bod[w, i, PY], j - n, size) > 2.0 * h:
                    continue  # (every vertex, within sqrt(2) h of the centre, is inside: no contact)
                ax, ay, bx, by = walls[j - n]
                ln = math.sqrt((bx - ax) ** 2 + (by - ay) ** 2)
                tnx, tny = (by - ay) / ln, -(bx - ax) / ln  # cpvrperp of the direction: outward
                _box_verts(bod, w, i, h, vxb, vyb, nxb, nyb)
                pen = -np.inf
                for k in range(4):
                    pen = max(pen, (vxb[k] - ax) * tnx + (vyb[k] - ay) * tny)
                if pen < 0.0:
                    continue
                nx, ny = -tnx, -tny  # from the wall towards the box
                if tnx * nx + tny * ny > 0.0:
                    e1 = (ax, ay, bx, by, 0, 1)
                else:
                    e1 = (bx, by, ax, ay, 1, 0)
                e2 = _support_edge_poly(vxb, vyb, nxb, nyb, -nx, -ny, 8 * (i + 1))
                count = _contact_points(e1, e2, nx, ny, arb, na, hashes)
                shapes[na, 0], shapes[na, 1] = j, i
                ka, kb = 2, 1
            else:  # square-square: the axis of least penetration, then Chipmunk's clipping
                if ri:
                    continue
                ha, hb = half[w, i - n_r], half[w, j - n_r]
                dx, dy = bod[w, j, PX] - bod[w, i, PX], bod[w, j, PY] - bod[w, i, PY]
                if dx * dx + dy * dy > 2.0 * (ha + hb) ** 2:
                    continue
                _box_verts(bod, w, i, ha, vxa, vya, nxa, nya)
                _box_verts(bod, w, j, hb, vxb, vyb, nxb, nyb)
                best, nx, ny = -np.inf, 0.0, 0.0
                for side in range(2):
                    for k in range(4):
                        if side == 0:
                            fnx, fny, fx, fy = nxa[k], nya[k], vxa[k], vya[k]
                        else:
                            fnx, fny, fx, fy = nxb[k], nyb[k], vxb[k], vyb[k]
                        sep = np.inf
                        for q in range(4):
                            ox, oy = (vxb[q], vyb[q]) if side == 0 else (vxa[q], vya[q])
                            sep = min(sep, (ox - fx) * fnx + (oy - fy) * fny)
                        if sep > best:
                            best = sep
                            nx, ny = (fnx, fny) if side == 0 else (-fnx, -fny)
                if best > 0.0:
                    continue
                e1 = _support_edge_poly(vxa, vya, nxa, nya, nx, ny, 8 * (i + 1))
                e2 = _support_edge_poly(vxb, vyb, nxb, nyb, -nx, -ny, 8 * (j + 1))
                count = _contact_points(e1, e2, nx, ny, arb, na, hashes)
                ka, kb = 1, 1
            if count == 0:
                continue
            if not (j >= n and not ri):
                shapes[na, 0], shapes[na, 1] = i, j
            counts[na] = count
            arb[na, NX], arb[na, NY] = nx, ny
            arb[na, ELAST], arb[na, FRIC] = elast[ka] * elast[kb], fric[ka] * fric[kb]
            na += 1
    return na


@numba.njit(cache=True, error_model="numpy")
def _body_of(shape, n):
    return shape if shape < n else -1


@numba.njit(cache=True, error_model="numpy")
def step_worlds(bod, cf, ci, ncon, arb, shapes, counts, hashes, n_arb, first, prev_dt, active,
                n_r, half, size, r_robot, fric, elast, dt, damping) -> int:
    """Advance every active world by ``dt`` (Chipmunk's ``cpSpaceStep``); -1 on arbiter overflow.

    ``arb``/``shapes``/``counts``/``hashes``/``n_arb`` hold each world's arbiters of the last
    step (for warm starting) and are replaced by this step's.
    """
    n_w, n = bod.shape[0], bod.shape[1]
    cap = arb.shape[1]
    new_arb = np.zeros((cap, N_ARB_FIELDS))
    new_shapes = np.zeros((cap, 2), dtype=np.int64)
    new_counts = np.zeros(cap, dtype=np.int64)
    new_hashes = np.zeros((cap, MAX_CONTACTS), dtype=np.int64)
    new_first = np.zeros(cap, dtype=np.bool_)
    verts = np.empty((8, 4))  # ``_collide``'s scratch
    bias_coef = 1.0 - COLLISION_BIAS ** dt
    for w in range(n_w):
        if not active[w]:
            continue
        # integrate positions
        for i in range(n):
            bod[w, i, PX] = bod[w, i, PX] + (bod[w, i, VX] + bod[w, i, VBX]) * dt
            bod[w, i, PY] = bod[w, i, PY] + (bod[w, i, VY] + bod[w, i, VBY]) * dt
            bod[w, i, ANG] = bod[w, i, ANG] + (bod[w, i, OM] + bod[w, i, WB]) * dt
            bod[w, i, COS], bod[w, i, SIN] = math.cos(bod[w, i, ANG]), math.sin(bod[w, i, ANG])
            bod[w, i, VBX], bod[w, i, VBY], bod[w, i, WB] = 0.0, 0.0, 0.0
        # contacts; warm-start data of the same pair and contact feature from the last step
        na = _collide(bod, w, n_r, half, size, r_robot, fric, elast, new_arb, new_shapes, new_counts, new_hashes,
                      verts)
        if na < 0:
            return -1
        for a in range(na):
            new_first[a] = True
            for q in range(n_arb[w]):
                if shapes[w, q, 0] == new_shapes[a, 0] and shapes[w, q, 1] == new_shapes[a, 1]:
                    new_first[a] = False
                    for k in range(new_counts[a]):
                        base = 4 + k * N_CF
                        new_arb[a, base + C_JN], new_arb[a, base + C_JT] = 0.0, 0.0
                        for kk in range(counts[w, q]):
                            if hashes[w, q, kk] == new_hashes[a, k]:
                                old = 4 + kk * N_CF
                                new_arb[a, base + C_JN] = arb[w, q, old + C_JN]
                                new_arb[a, base + C_JT] = arb[w, q, old + C_JT]
                    break
            if new_first[a]:
                for k in range(new_counts[a]):
                    base = 4 + k * N_CF
                    new_arb[a, base + C_JN], new_arb[a, base + C_JT] = 0.0, 0.0
        n_arb[w] = na
        for a in range(na):
            arb[w, a] = new_arb[a]
            shapes[w, a] = new_shapes[a]
            counts[w, a] = new_counts[a]
            hashes[w, a] = new_hashes[a]
            first[w, a] = new_first[a]
        # pre-step the arbiters (contact points relative to the bodies)
        for a in range(na):
            ba, bb = _body_of(shapes[w, a, 0], n), _body_of(shapes[w, a, 1], n)
            nx, ny = arb[w, a, NX], arb[w, a, NY]
            for k in range(counts[w, a]):
                base = 4 + k * N_CF
                r1x = arb[w, a, base + C_R1X] - _get(bod, w, ba, PX)
                r1y = arb[w, a, base + C_R1Y] - _get(bod, w, ba, PY)
                r2x = arb[w, a, base + C_R2X] - _get(bod, w, bb, PX)
                r2y = arb[w, a, base + C_R2Y] - _get(bod, w, bb, PY)
                arb[w, a, base + C_R1X], arb[w, a, base + C_R1Y] = r1x, r1y
                arb[w, a, base + C_R2X], arb[w, a, base + C_R2Y] = r2x, r2y
                arb[w, a, base + C_NMASS] = 1.0 / _k_scalar(bod, w, ba, bb, r1x, r1y, r2x, r2y, nx, ny)
                arb[w, a, base + C_TMASS] = 1.0 / _k_scalar(bod, w, ba, bb, r1x, r1y, r2x, r2y, -ny, nx)
                bdx = _get(bod, w, bb, PX) - _get(bod, w, ba, PX)
                bdy = _get(bod, w, bb, PY) - _get(bod, w, ba, PY)
                dist = ((r2x - r1x) + bdx) * nx + ((r2y - r1y) + bdy) * ny
                arb[w, a, base + C_BIAS] = -bias_coef * min(0.0, dist + COLLISION_SLOP) / dt
                arb[w, a, base + C_JBIAS] = 0.0
                vrx, vry = _rel_vel(bod, w, ba, bb, r1x, r1y, r2x, r2y)
                arb[w, a, base + C_BOUNCE] = (vrx * nx + vry * ny) * arb[w, a, ELAST]
        # pre-step the joints
        for q in range(ncon[w]):
            a, b = ci[w, q, CA], ci[w, q, CB]
            if ci[w, q, CTYPE] == PIVOT:
                ax, ay = cf[w, q, AAX], cf[w, q, AAY]
                bx, by = cf[w, q, ABX], cf[w, q, ABY]
                ca, sa = (bod[w, a, COS], bod[w, a, SIN]) if a >= 0 else (1.0, 0.0)
                cb, sb = (bod[w, b, COS], bod[w, b, SIN]) if b >= 0 else (1.0, 0.0)
                r1x, r1y = ca * ax + -sa * ay, sa * ax + ca * ay
                r2x, r2y = cb * bx + -sb * by, sb * bx + cb * by
                cf[w, q, R1X], cf[w, q, R1Y], cf[w, q, R2X], cf[w, q, R2Y] = r1x, r1y, r2x, r2y
                m_sum = _get(bod, w, a, MINV) + _get(bod, w, b, MINV)
                k11, k12, k21, k22 = m_sum, 0.0, 0.0, m_sum
                ai, bi = _get(bod, w, a, IINV), _get(bod, w, b, IINV)
                r1xsq, r1ysq, r1nxy = r1x * r1x * ai, r1y * r1y * ai, -r1x * r1y * ai
                k11 += r1ysq
                k12 += r1nxy
                k21 += r1nxy
                k22 += r1xsq
                r2xsq, r2ysq, r2nxy = r2x * r2x * bi, r2y * r2y * bi, -r2x * r2y * bi
                k11 += r2ysq
                k12 += r2nxy
                k21 += r2nxy
                k22 += r2xsq
                det_inv = 1.0 / (k11 * k22 - k12 * k21)
                cf[w, q, K11], cf[w, q, K12] = k22 * det_inv, -k12 * det_inv
                cf[w, q, K21], cf[w, q, K22] = -k21 * det_inv, k11 * det_inv
                dx = (_get(bod, w, b, PX) + r2x) - (_get(bod, w, a, PX) + r1x)
                dy = (_get(bod, w, b, PY) + r2y) - (_get(bod, w, a, PY) + r1y)
                coef = -(1.0 - ERROR_BIAS ** dt) / dt
                cf[w, q, BIX], cf[w, q, BIY] = _clamp_vec(dx * coef, dy * coef, cf[w, q, MAXB])
            else:
                cf[w, q, ISUM] = 1.0 / (_get(bod, w, a, IINV) * 1.0 + 1.0 * _get(bod, w, b, IINV))
                maxb = cf[w, q, MAXB]
                g = -(1.0 - ERROR_BIAS ** dt) * (_get(bod, w, b, ANG) * 1.0 - _get(bod, w, a, ANG) - 0.0) / dt
                cf[w, q, GBIAS] = min(max(g, -maxb), maxb)
        # integrate velocities (forces are reset)
        for i in range(n):
            minv, iinv = bod[w, i, MINV], bod[w, i, IINV]
            bod[w, i, VX] = bod[w, i, VX] * damping + (0.0 + bod[w, i, FX] * minv) * dt
            bod[w, i, VY] = bod[w, i, VY] * damping + (0.0 + bod[w, i, FY] * minv) * dt
            bod[w, i, OM] = bod[w, i, OM] * damping + bod[w, i, TQ] * iinv * dt
            bod[w, i, FX], bod[w, i, FY], bod[w, i, TQ] = 0.0, 0.0, 0.0
        # cached impulses
        dt_coef = 0.0 if prev_dt[w] == 0.0 else dt / prev_dt[w]
        for a in range(na):
            if first[w, a]:
                continue
            ba, bb = _body_of(shapes[w, a, 0], n), _body_of(shapes[w, a, 1], n)
            nx, ny = arb[w, a, NX], arb[w, a, NY]
            for k in range(counts[w, a]):
                base = 4 + k * N_CF
                jn, jt = arb[w, a, base + C_JN], arb[w, a, base + C_JT]
                jx, jy = nx * jn - ny * jt, nx * jt + ny * jn
                _apply_impulses(bod, w, ba, bb, arb[w, a, base + C_R1X], arb[w, a, base + C_R1Y],
                                arb[w, a, base + C_R2X], arb[w, a, base + C_R2Y], jx * dt_coef, jy * dt_coef)
        for q in range(ncon[w]):
            a, b = ci[w, q, CA], ci[w, q, CB]
            if ci[w, q, CTYPE] == PIVOT:
                _apply_impulses(bod, w, a, b, cf[w, q, R1X], cf[w, q, R1Y], cf[w, q, R2X], cf[w, q, R2Y],
                                cf[w, q, JX] * dt_coef, cf[w, q, JY] * dt_coef)
            else:
                j = cf[w, q, JX] * dt_coef
                if a >= 0:
                    bod[w, a, OM] -= j * bod[w, a, IINV] * 1.0
                if b >= 0:
                    bod[w, b, OM] += j * bod[w, b, IINV]
        # the impulse solver
        for _ in range(ITERATIONS):
            for a in range(na):
                ba, bb = _body_of(shapes[w, a, 0], n), _body_of(shapes[w, a, 1], n)
                nx, ny = arb[w, a, NX], arb[w, a, NY]
                u = arb[w, a, FRIC]
                for k in range(counts[w, a]):
                    base = 4 + k * N_CF
                    r1x, r1y = arb[w, a, base + C_R1X], arb[w, a, base + C_R1Y]
                    r2x, r2y = arb[w, a, base + C_R2X], arb[w, a, base + C_R2Y]
                    wba, wbb = _get(bod, w, ba, WB), _get(bod, w, bb, WB)
                    vb1x, vb1y = _get(bod, w, ba, VBX) + -r1y * wba, _get(bod, w, ba, VBY) + r1x * wba
                    vb2x, vb2y = _get(bod, w, bb, VBX) + -r2y * wbb, _get(bod, w, bb, VBY) + r2x * wbb
                    vrx, vry = _rel_vel(bod, w, ba, bb, r1x, r1y, r2x, r2y)
                    vbn = (vb2x - vb1x) * nx + (vb2y - vb1y) * ny
                    vrn = vrx * nx + vry * ny
                    vrt = vrx * -ny + vry * nx
                    n_mass = arb[w, a, base + C_NMASS]
                    jbn = (arb[w, a, base + C_BIAS] - vbn) * n_mass
                    jbn_old = arb[w, a, base + C_JBIAS]
                    arb[w, a, base + C_JBIAS] = max(jbn_old + jbn, 0.0)
                    jn = -(arb[w, a, base + C_BOUNCE] + vrn) * n_mass
                    jn_old = arb[w, a, base + C_JN]
                    arb[w, a, base + C_JN] = max(jn_old + jn, 0.0)
                    jt_max = u * arb[w, a, base + C_JN]
                    jt = -vrt * arb[w, a, base + C_TMASS]
                    jt_old = arb[w, a, base + C_JT]
                    arb[w, a, base + C_JT] = min(max(jt_old + jt, -jt_max), jt_max)
                    dbn = arb[w, a, base + C_JBIAS] - jbn_old
                    _apply_bias_impulses(bod, w, ba, bb, r1x, r1y, r2x, r2y, nx * dbn, ny * dbn)
                    djn, djt = arb[w, a, base + C_JN] - jn_old, arb[w, a, base + C_JT] - jt_old
                    _apply_impulses(bod, w, ba, bb, r1x, r1y, r2x, r2y, nx * djn - ny * djt, nx * djt + ny * djn)
            for q in range(ncon[w]):
                a, b = ci[w, q, CA], ci[w, q, CB]
                if ci[w, q, CTYPE] == PIVOT and a < 0 and ci[w, q, CTAG] == 0:
                    # ground friction: static body a, anchors at the centre (r1 = r2 = 0), no bias;
                    # the general branch's values (only the signs of zero terms are skipped)
                    ex, ey = -bod[w, b, VX], -bod[w, b, VY]
                    jx, jy = cf[w, q, K11] * ex, cf[w, q, K22] * ey
                    ox, oy = cf[w, q, JX], cf[w, q, JY]
                    nxj, nyj = _clamp_vec(ox + jx, oy + jy, cf[w, q, MAXF] * dt)
                    cf[w, q, JX], cf[w, q, JY] = nxj, nyj
                    m = bod[w, b, MINV]
                    bod[w, b, VX] += (nxj - ox) * m
                    bod[w, b, VY] += (nyj - oy) * m
                elif ci[w, q, CTYPE] == PIVOT:
                    r1x, r1y, r2x, r2y = cf[w, q, R1X], cf[w, q, R1Y], cf[w, q, R2X], cf[w, q, R2Y]
                    vrx, vry = _rel_vel(bod, w, a, b, r1x, r1y, r2x, r2y)
                    ex, ey = cf[w, q, BIX] - vrx, cf[w, q, BIY] - vry
                    jx = cf[w, q, K11] * ex + cf[w, q, K12] * ey
                    jy = cf[w, q, K21] * ex + cf[w, q, K22] * ey
                    ox, oy = cf[w, q, JX], cf[w, q, JY]
                    nxj, nyj = _clamp_vec(ox + jx, oy + jy, cf[w, q, MAXF] * dt)
                    cf[w, q, JX], cf[w, q, JY] = nxj, nyj
                    _apply_impulses(bod, w, a, b, r1x, r1y, r2x, r2y, nxj - ox, nyj - oy)
                else:
                    wr = _get(bod, w, b, OM) * 1.0 - _get(bod, w, a, OM)
                    j_max = cf[w, q, MAXF] * dt
                    j = (cf[w, q, GBIAS] - wr) * cf[w, q, ISUM]
                    j_old = cf[w, q, JX]
                    cf[w, q, JX] = min(max(j_old + j, -j_max), j_max)
                    j = cf[w, q, JX] - j_old
                    if a >= 0:
                        bod[w, a, OM] -= j * bod[w, a, IINV] * 1.0
                    if b >= 0:
                        bod[w, b, OM] += j * bod[w, b, IINV]
        prev_dt[w] = dt
    return 0
