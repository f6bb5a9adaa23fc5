"""Eye-in-hand visual servoing in one move (Siebel & Sommer 2007, Sec. 4), batched and as an env.

A controller sees 10 inputs per task (8 image errors y* - y and the 2 image diagonals, mm on
the sensor) and outputs one camera-frame move, executed once; the move is
``move_scale * output`` (mm; ``move_scale`` = 100 mm by default, a unit choice so that weights of
order 1 suffice; the NEAT conditions, whose tanh outputs are bounded, use a larger one, see the
study README). Fitness (Eq. 1, the "minus" of the text's "negative RMS")::

    F = -(1/E) sum_i [ sqrt( (1/4) sum_j d_j(y_i)^2 ) + b(y_i) ]          # Eq. (1)
    d_j = || y*_{2j-1,2j} - y_{2j-1,2j} ||                               # Eq. (2)
    b   = penalty * (markers off the sensor) ; 4 * penalty if the camera comes closer than
          50 mm to the object (touching it; the depth is then clamped at 50 mm)

Terms (``Evaluation.terms``): ``rms`` = -mean remaining RMS error, ``badness`` = -mean b,
``nonfinite`` = episodes with a NaN or infinite output, or an error that overflows (moves beyond
~1e150 mm): those individuals score ``WORST_FITNESS`` = -1e9 (mm; terms rms = that, badness 0),
below every move shorter than ~1e10 mm (a task's RMS error is at most about f / 50 mm = 0.08
times the move plus the sensor's scale); a finite move is scored as it is.

One "episode" is the whole fixed task set (1023 tasks, committed in the study folder), so the
``rng`` is unused and ``n_episodes`` repeats the same deterministic set (E = 1023 x n_episodes
is the controller's batch axis: obs ``(P, 1023, 10)`` -> moves ``(P, 1023, 3)``). The hot path
uses the closed form of a square seen fronto-parallel: the image is a centre (c_u, c_v) plus
scale a = f/Z times the marker pattern, so ``mean_j d_j^2 = dc_u^2 + dc_v^2 + da^2 s^2/2``
(checked against the plain projection in ``tests/test_servoing.py``). :func:`evaluate` scores a
population in one compiled pass over individuals and tasks (:func:`_score`: the formula of
:func:`task_errors` fused, the task sums vectorised);
:func:`score_reference` is the same scoring in numpy, checked against it in
``tests/test_eant2_fast_paths.py``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import gymnasium
import numba
import numpy as np
from gymnasium import spaces

from replication.protocols import BatchController
from replication.tasks import env_id
from replication.tasks.base import NONFINITE, Evaluation, TaskSpec
from replication.tasks.servoing.data import (
    FOCAL_MM,
    MIN_DEPTH_MM,
    SENSOR_MM,
    SIDE_MM,
    SPLITS,
    TaskSet,
    check_task_file,
    diagonals,
    load_tasks,
    on_sensor,
    project,
    task_file,
)

N_OBS = 10
N_OUT = 3
PENALTY_MM = 0.5
MOVE_SCALE_MM = 100.0
ROWS_PER_BLOCK = 32  # individuals scored together: the temporaries stay in cache
WORST_FITNESS = -1e9


def worst_fitness(**task_params: object) -> float:
    """The fitness of an individual with a non-finite output or error (module docstring)."""
    return WORST_FITNESS


@lru_cache(maxsize=4)
def task_set(split: str) -> TaskSet:
    """The committed task set (cached: it is data)."""
    return load_tasks(split)


def check_params(penalty: float, move_scale: float, sensor: tuple[float, float]) -> None:
    """``ValueError`` naming the bad task parameter."""
    if not (np.isfinite(penalty) and penalty >= 0):
        raise ValueError(f"penalty must be >= 0, got {penalty}")
    if not (np.isfinite(move_scale) and move_scale > 0):
        raise ValueError(f"move_scale must be > 0, got {move_scale}")
    for key, val in zip(("sensor_width", "sensor_height"), sensor):
        if not (np.isfinite(val) and val > 0):
            raise ValueError(f"{key} must be > 0 mm, got {val}")


def task_errors(tasks: TaskSet, moves: np.ndarray, sensor: tuple[float, float] = SENSOR_MM,
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Remaining RMS error (..., E), markers off the sensor (..., E), touched (..., E).

    ``moves`` (..., E, 3) in mm, camera frame. Translation-only closed form (module docstring);
    in-place steps, the same operations in the same order as the plain formula.
    """
    tx = tasks.start[:, 0] + moves[..., 0]
    ty = tasks.start[:, 1] + moves[..., 1]
    z = tasks.start[:, 2] - moves[..., 2]
    touched = z < MIN_DEPTH_MM
    a = np.divide(FOCAL_MM, np.maximum(z, MIN_DEPTH_MM, out=z), out=z)  # a = f / Z
    cu = np.multiply(np.negative(tx, out=tx), a, out=tx)  # -tx * a
    cv = np.multiply(np.negative(ty, out=ty), a, out=ty)
    g = tasks.goal
    ag = FOCAL_MM / g[:, 2]
    ms = cu + g[:, 0] * ag
    ms *= ms  # (cu + g_u ag)^2 + (cv + g_v ag)^2 + (ag - a)^2 s^2 / 2
    t = cv + g[:, 1] * ag
    ms += np.multiply(t, t, out=t)
    np.subtract(ag, a, out=t)
    t *= t
    t *= SIDE_MM ** 2 / 2
    ms += t
    rms = np.sqrt(ms, out=ms)
    h = np.multiply(a, SIDE_MM / 2, out=t)
    wu, wv = sensor[0] / 2, sensor[1] / 2
    u_lo, u_hi = np.abs(cu - h) > wu, np.abs(cu + h) > wu
    v_lo, v_hi = np.abs(cv - h) > wv, np.abs(cv + h) > wv
    off = ((u_lo | v_lo).astype(np.int8) + (u_hi | v_lo) + (u_hi | v_hi) + (u_lo | v_hi))
    return rms, off, touched


def task_fitness(tasks: TaskSet, moves: np.ndarray, penalty: float = PENALTY_MM,
                 sensor: tuple[float, float] = SENSOR_MM) -> tuple[np.ndarray, np.ndarray]:
    """Per-task remaining RMS error and badness (..., E) of ``moves`` (mm)."""
    rms, off, touched = task_errors(tasks, moves, sensor)
    badness = penalty * np.where(touched, 4, off)
    return rms, badness


def score_reference(out: np.ndarray, tasks: TaskSet, penalty: float, move_scale: float,
                    sensor: tuple[float, float]) -> tuple[np.ndarray, ...]:
    """Fitness, mean -RMS, mean -badness and failed flags (P,) of outputs ``out`` (P, E, 3), in
    numpy blocks of ``ROWS_PER_BLOCK`` individuals (the reference of :func:`_score`)."""
    fitness, rms_mean, bad_mean = (np.empty(len(out)) for _ in range(3))
    failed = np.zeros(len(out), dtype=bool)
    with np.errstate(over="ignore", invalid="ignore"):  # overflows are caught below
        for i in range(0, len(out), ROWS_PER_BLOCK):  # rows are independent: blocks change no bits
            block = out[i:i + ROWS_PER_BLOCK]
            bad = ~np.isfinite(block).all(axis=(1, 2))
            if bad.any():  # scored WORST_FITNESS below; zero moves keep the arithmetic quiet
                block = np.where(bad[:, None, None], 0.0, block)
            rms, badness = task_fitness(tasks, move_scale * block, penalty, sensor)
            k = slice(i, i + len(block))
            f = (-(rms + badness)).mean(axis=1)
            bad |= ~np.isfinite(f)
            failed[k] = bad
            fitness[k] = np.where(bad, WORST_FITNESS, f)
            rms_mean[k] = np.where(bad, WORST_FITNESS, -rms.mean(axis=1))
            bad_mean[k] = np.where(bad, 0.0, -badness.mean(axis=1))
    return fitness, rms_mean, bad_mean, failed


@lru_cache(maxsize=4)
def _kernel_tasks(split: str) -> tuple[np.ndarray, ...]:
    """The task set's start coordinates and goal image terms g_u a*, g_v a*, a* = f / Z*, one
    contiguous array each (the products :func:`task_errors` forms, once)."""
    tasks = task_set(split)
    ag = FOCAL_MM / tasks.goal[:, 2]
    return (*(np.ascontiguousarray(tasks.start[:, j]) for j in range(3)),
            tasks.goal[:, 0] * ag, tasks.goal[:, 1] * ag, ag)


# reassoc: the task sums vectorise (their order is the compiler's, fixed for one build)
@numba.njit(cache=True, error_model="numpy", fastmath={"reassoc", "nsz"})
def _score(out: np.ndarray, sx: np.ndarray, sy: np.ndarray, sz: np.ndarray, gu: np.ndarray,
           gv: np.ndarray, ag: np.ndarray, penalty: float, move_scale: float, half_width: float,
           half_height: float, fitness: np.ndarray, rms_mean: np.ndarray, bad_mean: np.ndarray,
           failed: np.ndarray) -> None:
    """:func:`score_reference` fused over outputs ``out`` (P, 3, E): per individual and task,
    Eq. (1)-(2) in the closed form of :func:`task_errors`."""
    n_tasks = out.shape[2]
    for i in range(out.shape[0]):
        finite = True
        for k in range(3):
            for e in range(n_tasks):
                finite &= math.isfinite(out[i, k, e])
        rms_sum, bad_sum = 0.0, 0.0
        for e in range(n_tasks if finite else 0):
            tx = sx[e] + move_scale * out[i, 0, e]
            ty = sy[e] + move_scale * out[i, 1, e]
            z = sz[e] - move_scale * out[i, 2, e]
            a = FOCAL_MM / max(z, MIN_DEPTH_MM)  # image scale f / Z
            cu, cv = -tx * a, -ty * a  # image centre
            du, dv, da = cu + gu[e], cv + gv[e], ag[e] - a
            rms_sum += math.sqrt(du * du + dv * dv + da * da * (SIDE_MM ** 2 / 2))  # Eq. (2)
            h = a * (SIDE_MM / 2)
            u_lo, u_hi = abs(cu - h) > half_width, abs(cu + h) > half_width
            v_lo, v_hi = abs(cv - h) > half_height, abs(cv + h) > half_height
            off = (u_lo | v_lo) + (u_hi | v_lo) + (u_hi | v_hi) + (u_lo | v_hi)
            bad_sum += penalty * (4 if z < MIN_DEPTH_MM else off)  # b(y)
        f = -(rms_sum + bad_sum) / n_tasks  # Eq. (1)
        bad = not (finite and math.isfinite(f))
        failed[i] = bad
        fitness[i] = WORST_FITNESS if bad else f
        rms_mean[i] = WORST_FITNESS if bad else -rms_sum / n_tasks
        bad_mean[i] = 0.0 if bad else -bad_sum / n_tasks


def evaluate(controller: BatchController, rng: np.random.Generator, n_episodes: int = 1,
             split: str = "train", penalty: float = PENALTY_MM, move_scale: float = MOVE_SCALE_MM,
             sensor_width: float = SENSOR_MM[0], sensor_height: float = SENSOR_MM[1],
             ) -> Evaluation:
    """Score every individual on the whole task set ``split``; fitness = F of Eq. (1).

    ``n_episodes`` > 1 repeats the (deterministic) set; ``rng`` is not used.
    """
    sensor = (float(sensor_width), float(sensor_height))
    check_params(penalty, move_scale, sensor)
    tasks = task_set(split)
    n_tasks = len(tasks.start)
    obs = np.broadcast_to(tasks.obs, (controller.n_individuals, n_tasks, N_OBS))
    controller.reset(n_tasks, rng)
    out = np.asarray(controller(obs), dtype=float)
    if out.shape != (controller.n_individuals, n_tasks, N_OUT):
        raise ValueError(f"controller returned shape {out.shape}, need "
                         f"{(controller.n_individuals, n_tasks, N_OUT)}")
    fitness, rms_mean, bad_mean = (np.empty(len(out)) for _ in range(3))
    failed = np.zeros(len(out), dtype=bool)
    _score(np.ascontiguousarray(np.moveaxis(out, 2, 1)), *_kernel_tasks(split), float(penalty),
           float(move_scale), sensor[0] / 2, sensor[1] / 2, fitness, rms_mean, bad_mean, failed)
    returns = np.repeat(fitness[:, None], n_episodes, axis=1)
    return Evaluation(fitness=fitness, returns=returns, steps=n_tasks * n_episodes * len(fitness),
                      terms={"rms": rms_mean, "badness": bad_mean,
                             NONFINITE: n_episodes * failed.astype(float)})


class ServoingEnv(gymnasium.Env):
    """One servoing task per episode: observe the 10 inputs, act once (move in mm), done.

    The reward is the task's term of Eq. (1), -(RMS error + badness); the task is drawn
    uniformly from the committed set ``split`` with the env's ``np_random``.
    """

    metadata = {"render_modes": []}

    def __init__(self, split: str = "train", penalty: float = PENALTY_MM,
                 move_limit_mm: float = 500.0) -> None:
        check_params(penalty, 1.0, SENSOR_MM)
        self.tasks = task_set(split)
        self.penalty = penalty
        self.observation_space = spaces.Box(-np.inf, np.inf, (N_OBS,), np.float64)
        self.action_space = spaces.Box(-move_limit_mm, move_limit_mm, (N_OUT,), np.float64)
        self._task = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._task = int(self.np_random.integers(len(self.tasks.start)))
        return self.tasks.obs[self._task].copy(), {"task": self._task}

    def step(self, action):
        i = self._task
        one = TaskSet(self.tasks.start[i:i + 1], self.tasks.goal[i:i + 1], self.tasks.obs[i:i + 1])
        move = np.asarray(action, dtype=float).reshape(1, N_OUT)
        rms, badness = task_fitness(one, move, self.penalty)
        new = project(one.start[0] + np.array([move[0, 0], move[0, 1], -move[0, 2]]))
        obs = np.concatenate([project(one.goal[0]) - new, diagonals(new)])
        info = {"rms": float(rms[0]), "badness": float(badness[0]),
                "visible": int(on_sensor(new).sum())}
        return obs, float(-(rms[0] + badness[0])), True, False, info


ENV_ID = env_id(f"{__name__}:ServoingEnv")

PARAMS_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "split": {"enum": ["train", "test"]},
        "penalty": {"type": "number", "minimum": 0},
        "move_scale": {"type": "number", "exclusiveMinimum": 0},
        "sensor_width": {"type": "number", "exclusiveMinimum": 0},
        "sensor_height": {"type": "number", "exclusiveMinimum": 0},
    },
}

TASK = TaskSpec(name="servoing", n_obs=N_OBS, n_out=N_OUT, evaluate=evaluate,
                worst_fitness=worst_fitness, counters=(NONFINITE,),
                params_schema=PARAMS_SCHEMA, env_id=ENV_ID,
                data_files=tuple(task_file(split) for split in SPLITS), check_data=check_task_file,
                description="eye-in-hand visual servoing in one move, 1023 fixed tasks "
                            "(Siebel & Sommer 2007)")
