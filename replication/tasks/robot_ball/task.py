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

from collections.abc import Sequence

import numpy as np

from replication.protocols import BatchController, EpisodeResettable, RowSelectable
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


ROBOT_KEYS = ("x", "y", "phi", "v", "omega", "wl", "wr")
BALL_KEYS = ("x", "y", "vx", "vy")
COMPACT_EVERY = 25  # steps between checks for individuals to drop (controllers with ``take``) ...
COMPACT_BELOW = 0.75  # ... dropped once at most this fraction of them has a row left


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


def _evaluation(ends: dict[str, np.ndarray], steps: int, n_pop: int, n_rows: int) -> Evaluation:
    """One population's Evaluation from its rows' end terms (arrays (P n,), individual-major)."""
    nan = ends["nonfinite"]
    returns = np.where(nan, WORST_FITNESS, ends["touches"] + ends["distance"]).reshape(n_pop, n_rows)  # f_i
    per = lambda a: a.reshape(n_pop, n_rows).mean(axis=1)  # noqa: E731
    return Evaluation(
        fitness=returns.mean(axis=1),  # Eq. (7.4)
        returns=returns,
        steps=steps,
        terms={"touches": per(np.where(nan, 0.0, ends["touches"])),
               "distance": per(np.where(nan, 0.0, ends["distance"])),
               "collisions": per(ends["collisions"].astype(float)),
               "timeouts": per(ends["timeouts"].astype(float)),
               NONFINITE: nan.reshape(n_pop, n_rows).sum(axis=1).astype(float)},
    )


def rollout_many(controller: BatchController, snaps: Sequence[dict[str, np.ndarray]],
                 rngs: Sequence[np.random.Generator], sizes: Sequence[int], w: ph.World,
                 max_steps: int = MAX_STEPS) -> list[Evaluation]:
    """Algorithm 4 for several populations stacked in ``controller`` (``sizes[i]`` individuals
    each, in order), population i on its snapshot matrix ``snaps[i]`` (arrays (n, m, ...), the
    same n and m for all) with IR noise from its own ``rngs[i]``, all in one loop.

    Each population gets exactly what it would alone: a world's step reads only its own
    state, a network's outputs only its own individual's (``CTRNN``: one matmul per
    individual), and population i draws n x ``sizes[i]`` noise values from ``rngs[i]`` at
    every step that starts with one of its rows running, as a loop of its own would. A
    controller with ``take(rows)`` is compacted: every ``COMPACT_EVERY`` steps, once at most
    ``COMPACT_BELOW`` of the individuals still simulated have a row running, only those go on
    (their worlds and network states taken along; the others' end terms are final).
    ``references/robot_ball_rollout.py`` is the loop this replaces (every world stepped until
    the last row ends), kept to test against.
    """
    n_rows, m = snaps[0]["x"].shape
    sizes = np.asarray(sizes, dtype=np.int64)
    n_groups, n_ind = len(sizes), int(sizes.sum())
    n_w = n_ind * n_rows
    first_world = np.concatenate(([0], np.cumsum(sizes) * n_rows))  # population g: worlds [g, g+1)
    c = {k: np.concatenate([s[k] for s in snaps]) for k in snaps[0]}  # rows of all matrices
    row = np.repeat(np.arange(n_groups) * n_rows, sizes * n_rows) + np.tile(np.arange(n_rows), n_ind)
    col = np.zeros(n_w, dtype=np.int64)
    r = {k: np.zeros(n_w) for k in ROBOT_KEYS}
    b = {k: np.zeros((n_w, w.n_balls)) for k in BALL_KEYS}
    active = np.ones(n_w, dtype=bool)
    _load(r, b, c, active, row, col)
    controller.reset(n_rows, rngs[0] if n_groups == 1 else None)
    reset_where = controller.reset_where if isinstance(controller, EpisodeResettable) else None
    compact = isinstance(controller, RowSelectable)
    t = np.zeros(n_w, dtype=np.int64)
    ends = {"touches": np.zeros(n_w), "distance": np.zeros(n_w), "collisions": np.zeros(n_w, bool),
            "timeouts": np.zeros(n_w, bool), "nonfinite": np.zeros(n_w, bool)}
    final = {k: v.copy() for k, v in ends.items()}  # end terms of every world, filled as rows drop
    touches, distance = ends["touches"], ends["distance"]
    steps = np.zeros(n_groups, dtype=np.int64)
    noise_all = np.zeros(n_w)  # this step's IR noise of every world
    worlds = np.arange(n_w)  # the worlds still simulated (ascending), positions in the whole batch
    groups, starts = np.arange(n_groups), first_world[:-1]  # populations with worlds left, where
    with np.errstate(all="ignore"):
        for step in range(m * max_steps):
            running = np.add.reduceat(active, starts, dtype=np.int64)  # rows running per population
            for g in groups[running > 0]:
                rngs[g].standard_normal(out=noise_all[first_world[g]:first_world[g + 1]])
            noise = noise_all if worlds.size == n_w else noise_all[worlds]
            obs, trig = ph.sense(r, b["x"], b["y"], w, noise)
            out = np.asarray(controller(obs.reshape(-1, n_rows, N_OBS))).reshape(-1, N_OUT)
            bad = ~np.isfinite(out).all(axis=-1)
            s = np.minimum(np.maximum(np.where(np.isfinite(out), out, 0.0), -1.0), 1.0)
            ph.robot_step(r, s[:, 0], s[:, 1], w, trig)  # output 1 -> left motor (assumption 8)
            ph.balls_step(b, w)
            steps[groups] += running
            t += 1
            bad |= ~(np.isfinite(r["x"]) & np.isfinite(r["y"]) & np.isfinite(r["phi"]))
            new_nan = bad & active
            ends["nonfinite"] |= new_nan
            active &= ~new_nan
            touched, collided = ph.contacts(r, b, w)
            hit = touched & active  # Algorithm 4 tests the target first
            touches += hit
            col += hit
            done = hit & (col >= m)
            active &= ~done
            nxt = hit & ~done
            if nxt.any():
                _load(r, b, c, nxt, row, col)
                t[nxt] = 0
                if reset_where is not None:
                    reset_where(nxt.reshape(-1, n_rows))
            fail = active & ~hit & (collided | (t >= max_steps))
            if fail.any():
                d = np.sqrt(r["x"][fail] ** 2 + r["y"][fail] ** 2)
                distance[fail] = np.exp(-w.k * d)  # Eq. (7.1)
                ends["collisions"] |= fail & collided
                ends["timeouts"] |= fail & ~collided
                active &= ~fail
            if not active.any():
                break
            if compact and step % COMPACT_EVERY == COMPACT_EVERY - 1:
                alive = active.reshape(-1, n_rows).any(axis=1)
                if alive.sum() <= COMPACT_BELOW * alive.size:  # the dropped rows' terms are final
                    keep = np.flatnonzero(alive)
                    kept = (keep[:, None] * n_rows + np.arange(n_rows)).ravel()
                    for k, v in ends.items():
                        final[k][worlds] = v
                    worlds, row, col, t, active = worlds[kept], row[kept], col[kept], t[kept], active[kept]
                    r = {k: v[kept] for k, v in r.items()}
                    b = {k: v[kept] for k, v in b.items()}
                    ends = {k: v[kept] for k, v in ends.items()}
                    touches, distance = ends["touches"], ends["distance"]
                    controller = controller.take(keep)
                    reset_where = controller.reset_where if isinstance(controller, EpisodeResettable) else None
                    first = np.searchsorted(worlds, first_world)  # local world ranges per population
                    groups = np.flatnonzero(first[1:] > first[:-1])
                    starts = first[groups]
    for k, v in ends.items():
        final[k][worlds] = v
    return [_evaluation({k: v[a:z] for k, v in final.items()}, int(steps[g]), int(sizes[g]), n_rows)
            for g, (a, z) in enumerate(zip(first_world[:-1], first_world[1:]))]


def rollout(controller: BatchController, snaps: dict[str, np.ndarray], rng: np.random.Generator,
            w: ph.World, max_steps: int = MAX_STEPS) -> Evaluation:
    """Algorithm 4 for every individual on the snapshot matrix ``snaps`` (arrays (n, m, ...))."""
    return rollout_many(controller, [snaps], [rng], [controller.n_individuals], w, max_steps)[0]


def draw_matrix(rng: np.random.Generator, n_rows: int, m: int, w: ph.World) -> dict[str, np.ndarray]:
    """The snapshot matrix C (Eq. 7.3) as arrays (n, m, ...)."""
    flat = ph.draw_snapshots(rng, n_rows * m, w)
    return {k: v.reshape(n_rows, m, *v.shape[1:]) for k, v in flat.items()}


def _check_counts(n_episodes: int, snapshots: int, max_steps: int) -> None:
    """``ValueError`` naming the first count that is not a positive integer."""
    if isinstance(snapshots, bool) or not isinstance(snapshots, (int, np.integer)) or snapshots < 1:
        raise ValueError(f"robot_ball: snapshots must be a positive integer, got {snapshots!r}")
    if n_episodes < 1 or max_steps < 1:
        raise ValueError("robot_ball: n_episodes and max_steps must be >= 1")


def evaluate(controller: BatchController, rng: np.random.Generator, n_episodes: int = 4,
             snapshots: int = 10, max_steps: int = MAX_STEPS, **params) -> Evaluation:
    """Score a population on n = ``n_episodes`` rows of ``snapshots`` snapshots drawn from ``rng``."""
    _check_counts(n_episodes, snapshots, max_steps)
    w = world_from(params)
    snaps = draw_matrix(rng, n_episodes, snapshots, w)
    return rollout(controller, snaps, rng, w, max_steps=max_steps)


def evaluate_many(controller: BatchController, sizes: Sequence[int], rngs: Sequence[np.random.Generator],
                  n_episodes: int = 4, snapshots: int = 10, max_steps: int = MAX_STEPS,
                  **params) -> list[Evaluation]:
    """Several populations stacked in ``controller`` (``sizes[i]`` individuals each, in order),
    each on a snapshot matrix and IR noise from its own ``rngs[i]``, in one loop: population i
    gets exactly what ``evaluate`` gives it alone (``rollout_many``). ``controller``'s ``reset``
    must draw nothing (a CTRNN's does not)."""
    _check_counts(n_episodes, snapshots, max_steps)
    w = world_from(params)
    snaps = [draw_matrix(rng, n_episodes, snapshots, w) for rng in rngs]
    return rollout_many(controller, snaps, rngs, sizes, w, max_steps)


TASK = TaskSpec(
    name="robot_ball",
    n_obs=N_OBS,
    n_out=N_OUT,
    evaluate=evaluate,
    params_schema=PARAMS_SCHEMA,
    env_id=ENV_ID,
    description="Jarsim robot-ball: reach the centre transmitter among 4 bouncing balls (Algorithm 4)",
    worst_fitness=worst_fitness,
    evaluate_many=evaluate_many,
    counters=(NONFINITE,),  # rows ended by a NaN/inf output or state (scored 0), logged by the runner
)
