"""The robot-ball task (thesis Sec. 7.1, Algorithm 4, Eqs. 7.1-7.4), a population at once.

Each individual is scored on ``n_episodes`` = n rows of a snapshot matrix C (Eq. 7.3) with
``snapshots`` = m columns, drawn from the evaluation ``rng`` (so a fresh C per generation, shared
by the whole population). A row runs its snapshots in order: the CTRNN state is zeroed and the
world set to xi_ij; touching the target scores 1 and moves on to xi_i,j+1 ("beamed"); a
collision (wall or ball) or the step limit ends the row with exp(-k d), d the distance to the
target, k = 2/l (Eq. 7.1). F = mean of the rows (Eq. 7.4). All P x n worlds step together.

Reward terms (``Evaluation.terms``, per individual, means over rows unless said):
    touches     targets touched (the N of Eq. 7.1)
    distance    the exp(-k d) term of the ending snapshot
    collisions  rows ended by a collision; timeouts: rows ended by the step limit
    nonfinite   rows ended by a NaN or infinite network output or robot state (count, not
                mean): they score ``WORST_FITNESS`` = 0, the lowest a row can score (a row
                that ends without a touch scores exp(-k d) > 0); a finite output is clipped to
                [-1, 1] as always
"""

from __future__ import annotations

import numpy as np

from replication.protocols import BatchController, EpisodeResettable
from replication.tasks.base import NONFINITE, Evaluation, TaskSpec
from replication.tasks.robot_ball import physics as ph
from replication.tasks.robot_ball.env import ENV_ID

N_OBS, N_OUT = 2, 2
MAX_STEPS = 2000  # per snapshot (Fig. 7.2)
WORST_FITNESS = 0.0


def worst_fitness(**task_params: object) -> float:
    """The return of a row ended by a non-finite output or state (module docstring)."""
    return WORST_FITNESS

PARAMS_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "snapshots": {"type": "integer", "minimum": 1},
        "n_balls": {"type": "integer", "minimum": 0},
        "arena_diameter": {"type": "number", "exclusiveMinimum": 1.0},
        "ball_radius": {"type": "number", "exclusiveMinimum": 0},
        "ball_speed_min": {"type": "number", "minimum": 0},
        "ball_speed_max": {"type": "number", "minimum": 0},
        "ir_noise": {"type": "number", "minimum": 0},
        "pu_gain": {"type": "number"},
    },
}


def world_from(params: dict) -> ph.World:
    """A ``World`` from task params, each value range-checked (``ValueError`` naming the key)."""
    unknown = set(params) - set(PARAMS_SCHEMA["properties"])
    if unknown:
        raise ValueError(f"robot_ball: unknown task parameter {sorted(unknown)[0]!r}")
    rules = {"n_balls": lambda v: isinstance(v, (int, np.integer)) and 0 <= v <= 12,
             "arena_diameter": lambda v: v > 1.0, "ball_radius": lambda v: 0 < v < 1.0,
             "ball_speed_min": lambda v: v >= 0, "ball_speed_max": lambda v: v >= 0,
             "ir_noise": lambda v: v >= 0, "pu_gain": lambda v: np.isfinite(v)}
    kw = {}
    for key, ok in rules.items():
        if key in params:
            if not ok(params[key]):
                raise ValueError(f"robot_ball: {key} out of range: {params[key]!r}")
            kw[key] = params[key]
    w = ph.World(**kw)
    if w.ball_speed_min > w.ball_speed_max:
        raise ValueError("robot_ball: ball_speed_min exceeds ball_speed_max")
    return w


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


def draw_matrix(rng: np.random.Generator, n_rows: int, m: int, w: ph.World) -> dict[str, np.ndarray]:
    """The snapshot matrix C (Eq. 7.3) as arrays (n, m, ...)."""
    flat = ph.draw_snapshots(rng, n_rows * m, w)
    return {k: v.reshape(n_rows, m, *v.shape[1:]) for k, v in flat.items()}


def evaluate(controller: BatchController, rng: np.random.Generator, n_episodes: int = 4,
             snapshots: int = 10, max_steps: int = MAX_STEPS, **params) -> Evaluation:
    """Score a population on n = ``n_episodes`` rows of ``snapshots`` snapshots drawn from ``rng``."""
    if isinstance(snapshots, bool) or not isinstance(snapshots, (int, np.integer)) or snapshots < 1:
        raise ValueError(f"robot_ball: snapshots must be a positive integer, got {snapshots!r}")
    if n_episodes < 1 or max_steps < 1:
        raise ValueError("robot_ball: n_episodes and max_steps must be >= 1")
    w = world_from(params)
    snaps = draw_matrix(rng, n_episodes, snapshots, w)
    return rollout(controller, snaps, rng, w, max_steps=max_steps)


TASK = TaskSpec(
    name="robot_ball",
    n_obs=N_OBS,
    n_out=N_OUT,
    evaluate=evaluate,
    params_schema=PARAMS_SCHEMA,
    env_id=ENV_ID,
    description="Jarsim robot-ball: reach the centre transmitter among 4 bouncing balls (Algorithm 4)",
    worst_fitness=worst_fitness,
    counters=(NONFINITE,),  # rows ended by a NaN/inf output or state (scored 0), logged by the runner
)
