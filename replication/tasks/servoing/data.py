"""Geometry and task data of the visual-servoing task (Siebel & Sommer 2007, Sec. 4).

Siebel, N. T. & Sommer, G. (2007), "Evolutionary reinforcement learning of artificial neural
networks", Int. J. Hybrid Intelligent Systems 4(3). The text gives the sensor (8/3 mm x 2 mm),
1023 start poses paired with 29 teach poses, 10 inputs and the fitness; it does not give the
camera, the marker geometry or how poses were drawn. The choices here (documented in
``experiments/eant2_servoing/README.md``) make the two learning-free baselines land on the
text's values: a fronto-parallel pinhole camera (f = 4 mm), 4 coplanar markers on a square of
side 15.3 mm, teach poses at 200 mm +-58 mm depth and +-30 mm lateral, start = teach + lateral
+-0.40 Z_teach and depth ratio U[0.80, 1.55], pure translations (the only motions that leave
the text's intrinsic dimension of 4 in the inputs).

A camera pose is ``(tx, ty, Z)`` in mm: the camera frame's axes are parallel to the target's,
the camera sits at lateral offset (tx, ty) from the target centre and at depth Z. Marker j is
then at camera coordinates ``(mx_j - tx, my_j - ty, Z)``; a move ``d`` (camera frame) gives
``(tx + dx, ty + dy, Z - dz)``.
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from replication.paths import TASK_DATA

FOCAL_MM = 4.0
SIDE_MM = 15.3
SENSOR_MM = (8.0 / 3.0, 2.0)  # width, height (Sec. 4.1)
N_TASKS = 1023
N_TEACH = 29
TEACH_DEPTH_MM = 200.0
TEACH_DEPTH_SPREAD_MM = 58.0
TEACH_LATERAL_MM = 30.0
START_LATERAL_RATIO = 0.40
START_DEPTH_RATIO = (0.80, 1.55)
MIN_DEPTH_MM = 50.0  # closer than this the hand touches the object (badness, Sec. 4.1)
TRAIN_SEED = 20070001
TEST_SEED = 20070002
#: the task's folder of committed task sets, no study's (``REPLICATION_EXPERIMENTS`` moves it)
DATA_DIR = TASK_DATA / "servoing"


def markers(side: float = SIDE_MM) -> np.ndarray:
    """The 4 marker positions (4, 2) on the target plane, in order around the square."""
    h = side / 2.0
    return np.array([[-h, -h], [h, -h], [h, h], [-h, h]])


def project(pose: np.ndarray, focal: float = FOCAL_MM, side: float = SIDE_MM) -> np.ndarray:
    """Image features (..., 8) in sensor mm of the markers seen from camera poses (..., 3).

    Pinhole: u = f X / Z, v = f Y / Z with (X, Y, Z) the marker in the camera frame.
    """
    m = markers(side)
    pose = np.asarray(pose, dtype=float)
    z = pose[..., 2:3]
    u = focal * (m[:, 0] - pose[..., 0:1]) / z
    v = focal * (m[:, 1] - pose[..., 1:2]) / z
    return np.stack([u, v], axis=-1).reshape(*pose.shape[:-1], 8)


def on_sensor(features: np.ndarray, sensor: tuple[float, float] = SENSOR_MM) -> np.ndarray:
    """(..., 4) bool: marker inside the sensor (centred on the optical axis)."""
    uv = features.reshape(*features.shape[:-1], 4, 2)
    return (np.abs(uv[..., 0]) <= sensor[0] / 2) & (np.abs(uv[..., 1]) <= sensor[1] / 2)


def diagonals(features: np.ndarray) -> np.ndarray:
    """(..., 2): image distances of the two pairs of diagonally opposite markers (raw)."""
    uv = features.reshape(*features.shape[:-1], 4, 2)
    return np.stack([np.linalg.norm(uv[..., 0, :] - uv[..., 2, :], axis=-1),
                     np.linalg.norm(uv[..., 1, :] - uv[..., 3, :], axis=-1)], axis=-1)


def observation(start: np.ndarray, teach: np.ndarray) -> np.ndarray:
    """The 10 network inputs (..., 10): image error y* - y (8) and the current diagonals (2)."""
    y, ystar = project(start), project(teach)
    return np.concatenate([ystar - y, diagonals(y)], axis=-1)


def interaction_matrix(features: np.ndarray, depth: np.ndarray,
                       focal: float = FOCAL_MM) -> np.ndarray:
    """Image Jacobian (..., 8, 3) of point features under camera translation (d y / d move).

    For a point at depth Z with sensor coordinates (u, v): [[-f/Z, 0, u/Z], [0, -f/Z, v/Z]]
    (Chaumette & Hutchinson 2006, Eq. 11, translation part, times f for sensor units).
    """
    uv = features.reshape(*features.shape[:-1], 4, 2)
    z = np.asarray(depth, dtype=float)[..., None]
    L = np.zeros((*uv.shape[:-2], 4, 2, 3))
    L[..., 0, 0] = -focal / z
    L[..., 1, 1] = -focal / z
    L[..., 0, 2] = uv[..., 0] / z
    L[..., 1, 2] = uv[..., 1] / z
    return L.reshape(*uv.shape[:-2], 8, 3)


@dataclass(frozen=True)
class Geometry:
    """How task poses are drawn (mm, ratios of the teach depth), and the marker square's side.

    The defaults are the committed task sets' (module docstring); other values are the
    candidates of the calibration against the source's diagnostics
    (``replication.studies.eant2_servoing.calibration``). ``start_offset`` is a systematic
    lateral offset of every start pose from its teach pose, as a ratio of the teach depth."""

    side: float = SIDE_MM
    teach_depth: float = TEACH_DEPTH_MM
    teach_depth_spread: float = TEACH_DEPTH_SPREAD_MM
    teach_lateral: tuple[float, float] = (TEACH_LATERAL_MM, TEACH_LATERAL_MM)
    start_lateral_ratio: float = START_LATERAL_RATIO
    start_depth_ratio: tuple[float, float] = START_DEPTH_RATIO
    start_offset: tuple[float, float] = (0.0, 0.0)


def sample_tasks(seed: int, n_tasks: int = N_TASKS, n_teach: int = N_TEACH,
                 geometry: Geometry = Geometry()) -> dict[str, np.ndarray]:
    """Seeded task set: ``teach`` (n_teach, 3), ``start`` (n_tasks, 3), ``teach_index``.

    Teach poses uniform in the lateral and depth ranges, start poses around their teach pose;
    both redrawn until all 4 markers are on the sensor (a teach pose must show the object, and
    the controller needs the 4 features at the start). Task i uses teach pose i mod n_teach.
    ``ValueError`` if a geometry leaves almost no pose with every marker on the sensor.
    """
    rng = np.random.default_rng(seed)
    g = geometry

    def draw(n: int, f) -> np.ndarray:
        out = np.empty((0, 3))
        for _ in range(1000):
            cand = f(n)
            out = np.concatenate([out, cand[on_sensor(project(cand, side=g.side)).all(axis=-1)]])
            if len(out) >= n:
                return out[:n]
        raise ValueError(f"geometry {g}: almost no pose shows all 4 markers")

    def teach_f(n: int) -> np.ndarray:
        lat = rng.uniform(-np.asarray(g.teach_lateral), g.teach_lateral, (n, 2))
        z = g.teach_depth + rng.uniform(-g.teach_depth_spread, g.teach_depth_spread, (n, 1))
        return np.concatenate([lat, z], axis=1)

    teach = draw(n_teach, teach_f)
    index = np.arange(n_tasks) % n_teach
    start = np.empty((n_tasks, 3))
    r = g.start_lateral_ratio
    for k in range(n_teach):
        rows = np.flatnonzero(index == k)
        zt = teach[k, 2]

        def start_f(n: int, k: int = k, zt: float = zt) -> np.ndarray:
            lat = teach[k, :2] + (np.asarray(g.start_offset) + rng.uniform(-r, r, (n, 2))) * zt
            z = zt * rng.uniform(*g.start_depth_ratio, (n, 1))
            return np.concatenate([lat, z], axis=1)

        start[rows] = draw(len(rows), start_f)
    return {"teach": teach, "start": start, "teach_index": index}


@dataclass(frozen=True)
class TaskSet:
    """A fixed task set: poses (mm) and the network inputs they give."""

    start: np.ndarray  # (E, 3)
    goal: np.ndarray  # (E, 3): the teach pose of each task
    obs: np.ndarray  # (E, 10)

    @classmethod
    def from_arrays(cls, start: np.ndarray, teach: np.ndarray, teach_index: np.ndarray) -> TaskSet:
        goal = np.asarray(teach, float)[np.asarray(teach_index)]
        start = np.asarray(start, float)
        if start.ndim != 2 or start.shape[1] != 3 or goal.shape != start.shape:
            raise ValueError(f"task arrays: start {start.shape} and goal {goal.shape} must be (E, 3)")
        if np.any(start[:, 2] <= 0) or np.any(goal[:, 2] <= 0):
            raise ValueError("task arrays: depth Z must be > 0 for every pose")
        return cls(start=start, goal=goal, obs=observation(start, goal))


SPLITS = ("train", "test")


def task_file(split: str) -> Path:
    """The committed file of task set ``split`` ('train' or 'test') in the task's data folder."""
    if split not in SPLITS:
        raise ValueError(f"split must be 'train' or 'test', got {split!r}")
    return DATA_DIR / f"tasks_{split}.npz"


def load_tasks(split: str) -> TaskSet:
    """The committed task set ``split`` ('train' or 'test') from the task's data folder."""
    with np.load(task_file(split)) as d:
        return TaskSet.from_arrays(d["start"], d["teach"], d["teach_index"])


def check_task_file(path: Path) -> None:
    """Read a task set file as :func:`load_tasks` does (checked when the config is validated);
    ``ValueError`` naming the file if it is not a readable task set of finite poses."""
    try:
        with np.load(path) as d:
            tasks = TaskSet.from_arrays(d["start"], d["teach"], d["teach_index"])
    except (OSError, ValueError, KeyError, IndexError, EOFError, zipfile.BadZipFile) as exc:
        raise ValueError(f"{path}: not a readable task set: {exc}") from None
    if not all(np.isfinite(a).all() for a in (tasks.start, tasks.goal, tasks.obs)):
        raise ValueError(f"{path}: the task set has non-finite poses")
