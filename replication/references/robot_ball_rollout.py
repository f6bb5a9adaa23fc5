"""The robot-ball rollout as it was before the lockstep one: every world stepped every step.

Algorithm 4 for one population, written as the plain loop it was until 2026-12-18 (kept
verbatim apart from this header): all P x n worlds step until the last row ends, finished rows
included. ``replication.tasks.robot_ball.task.rollout_many`` (several populations in one loop,
finished individuals dropped) must give each population these bits exactly;
``tests/test_robot_ball_lockstep.py`` checks it and ``bench ga_pso_robot_ball`` times both.
"""

from __future__ import annotations

import numpy as np

from replication.protocols import BatchController, EpisodeResettable
from replication.tasks.base import NONFINITE, Evaluation
from replication.tasks.robot_ball import physics as ph
from replication.tasks.robot_ball.task import MAX_STEPS, N_OBS, N_OUT, WORST_FITNESS


def _load(r: dict, b: dict, c: dict, mask: np.ndarray, row: np.ndarray, col: np.ndarray) -> None:
    """Set the worlds in ``mask`` to snapshots C[row, col] (robot at rest)."""
    idx = np.flatnonzero(mask)
    i, j = row[idx], col[idx]
    for key in ("x", "y", "phi"):
        r[key][idx] = c[key][i, j]
    for key in ("v", "omega", "wl", "wr"):
        r[key][idx] = 0.0
    for key, src in (("x", "bx"), ("y", "by"), ("vx", "bvx"), ("vy", "bvy")):
        b[key][idx] = c[src][i, j]


def rollout(controller: BatchController, snaps: dict[str, np.ndarray], rng: np.random.Generator,
            w: ph.World, max_steps: int = MAX_STEPS) -> Evaluation:
    """Algorithm 4 for every individual on the snapshot matrix ``snaps`` (arrays (n, m, ...))."""
    n_pop = controller.n_individuals
    n_rows, m = snaps["x"].shape
    n_w = n_pop * n_rows
    row = np.tile(np.arange(n_rows), n_pop)
    col = np.zeros(n_w, dtype=np.int64)
    r = {k: np.zeros(n_w) for k in ("x", "y", "phi", "v", "omega", "wl", "wr")}
    b = {k: np.zeros((n_w, w.n_balls)) for k in ("x", "y", "vx", "vy")}
    active = np.ones(n_w, dtype=bool)
    _load(r, b, snaps, active, row, col)
    controller.reset(n_rows, rng)
    reset_where = controller.reset_where if isinstance(controller, EpisodeResettable) else None
    t = np.zeros(n_w, dtype=np.int64)
    touches, distance = np.zeros(n_w), np.zeros(n_w)
    collisions, timeouts, nan = (np.zeros(n_w, dtype=bool) for _ in range(3))
    steps = 0
    with np.errstate(all="ignore"):
        for _ in range(m * max_steps):
            obs, trig = ph.sense(r, b["x"], b["y"], w, rng.standard_normal(n_w))
            out = np.asarray(controller(obs.reshape(n_pop, n_rows, N_OBS))).reshape(n_w, N_OUT)
            bad = ~np.isfinite(out).all(axis=-1)
            s = np.minimum(np.maximum(np.where(np.isfinite(out), out, 0.0), -1.0), 1.0)
            ph.robot_step(r, s[:, 0], s[:, 1], w, trig)  # output 1 -> left motor (assumption 8)
            ph.balls_step(b, w)
            steps += int(active.sum())
            t += 1
            bad |= ~(np.isfinite(r["x"]) & np.isfinite(r["y"]) & np.isfinite(r["phi"]))
            new_nan = bad & active
            nan |= new_nan
            active &= ~new_nan
            touched, collided = ph.contacts(r, b, w)
            hit = touched & active  # Algorithm 4 tests the target first
            touches += hit
            col += hit
            done = hit & (col >= m)
            active &= ~done
            nxt = hit & ~done
            if nxt.any():
                _load(r, b, snaps, nxt, row, col)
                t[nxt] = 0
                if reset_where is not None:
                    reset_where(nxt.reshape(n_pop, n_rows))
            fail = active & ~hit & (collided | (t >= max_steps))
            if fail.any():
                d = np.sqrt(r["x"][fail] ** 2 + r["y"][fail] ** 2)
                distance[fail] = np.exp(-w.k * d)  # Eq. (7.1)
                collisions |= fail & collided
                timeouts |= fail & ~collided
                active &= ~fail
            if not active.any():
                break
    returns = np.where(nan, WORST_FITNESS, touches + distance).reshape(n_pop, n_rows)  # f_i
    per = lambda a: a.reshape(n_pop, n_rows).mean(axis=1)  # noqa: E731
    return Evaluation(
        fitness=returns.mean(axis=1),  # Eq. (7.4)
        returns=returns,
        steps=steps,
        terms={"touches": per(np.where(nan, 0.0, touches)), "distance": per(np.where(nan, 0.0, distance)),
               "collisions": per(collisions.astype(float)), "timeouts": per(timeouts.astype(float)),
               NONFINITE: nan.reshape(n_pop, n_rows).sum(axis=1).astype(float)},
    )
