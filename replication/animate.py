"""Episode animations of a finished trial's champion: what was scored, drawn from the task's state.

A champion is the stored best genome of one seed of one condition (``seed_<s>.json`` of the
trial, its ``champion``): no evolution runs here. Its episode is the one it was scored on: the
trial's episodes of generation ``g`` come from ``stream(root, STREAM_EVAL, g)``
(``replication.trial``) and are drawn for the whole population of that generation, one row of
initial states per individual (or shared by all). neat-python evaluates a surviving elite again
each generation and keeps the last value, so the champion's recorded fitness is that of the
last generation it was evaluated in, which is not recorded, nor is its row. So, for the
generations whose log's ``best`` reaches that fitness, the latest first, the champion is
evaluated on every row of the generation's draw (the trial's own evaluator, input scheme
included); the first generation and row on which it scores exactly its recorded fitness are
shown, and none doing so is an error (the stored genome does not give the recorded fitness). The episode is
then stepped again one step at a time, each frame drawn from the task's state, and its return
must equal the batched one: the score in the title is the trial's recorded fitness.

Tasks drawn (:data:`RECORDERS`): CartPole (cart and pole from the state (x, theta));
BipedalWalker (terrain, hull and legs: the polygons of gymnasium's Box2D bodies each step);
servoing (one move, so the frames follow the camera from the start pose to the moved one on a
straight line: the four markers of the first tasks in the image, moving towards the teach
image, and the camera's path; the score is F of the whole task set); robot-ball (arena,
target, balls, the robot with its heading and IR rays: the champion's first row of snapshots,
recorded from the task's own batched loop, :func:`robot_ball_episode`; the score is F, the
mean over its rows); gathering (arena, home strip, resources and trash, the robots: the first
layout of the champion's team, played by the task's own ``play_block`` in a recording world,
:func:`gathering_episode`; the score is the mean over its layouts); the A1 (a side view of every body's position, from MuJoCo's forward kinematics
of the qpos the task's own rollout traces each control step, :func:`a1_episode`: drawn from the
state rather than rendered, as MuJoCo's offscreen renderer needs an OpenGL context this
headless machine may lack). Methods:
NEAT (the genome rebuilt with neat-python's config of the condition's INI). Other tasks and
methods raise ``ValueError`` naming what is missing.

Output: an animated GIF (matplotlib's ``PillowWriter``), at most :data:`MAX_FRAMES` frames at
:data:`FPS` frames a second (every ``k``-th step, ``k`` the smallest that fits), small enough for a
report (about 0.1-0.3 MB); same inputs and versions, same bytes.
"""

from __future__ import annotations

import json
import math
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from replication.atomic import atomic_write
from replication.integrity import read_json, summary_problem
from replication.trial import STREAM_EVAL, TrialPaths, make_evaluator, make_setup, seed_sequence, stream

if TYPE_CHECKING:
    from replication.config import Condition

FPS = 10
MAX_FRAMES = 100  # 10 s at FPS
DPI = 80
#: the data file of a study's animations: which condition's which seed each one shows
ANIMATIONS_FILE = "animations.csv"
ANIMATIONS_COLUMNS = ("name", "condition", "seed", "what")


class TrialNotRun(FileNotFoundError):
    """The trial whose champion is asked for has no finished, intact output."""


@dataclass(frozen=True)
class Episode:
    """A champion's episode: the task's states per step, its return, where it was scored."""

    states: np.ndarray | list  # the task's state after reset, then after each step
    score: float
    generation: int
    row: int


def read_animations(folder: Path) -> list[dict]:
    """The rows of ``experiments/<study>/animations.csv`` (none without the file); ``ValueError``
    naming file and line for a bad row."""
    import csv

    path = Path(folder) / ANIMATIONS_FILE
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != ANIMATIONS_COLUMNS:
            raise ValueError(f"{path}: columns must be {','.join(ANIMATIONS_COLUMNS)}, got {reader.fieldnames}")
        rows = []
        for i, row in enumerate(reader, start=2):
            if not row["seed"].isdigit():
                raise ValueError(f"{path}: line {i}: seed {row['seed']!r} is not a non-negative integer")
            rows.append({**row, "seed": int(row["seed"])})
    return rows


def finished_summary(cond: Condition, seed: int, results: Path) -> dict:
    """The trial's summary if it finished with this condition's code and config and its files
    match their digests; :class:`TrialNotRun` naming the file and the command otherwise."""
    paths = TrialPaths(Path(results) / cond.name, seed)
    hint = (f"run it first: snakemake {cond.study} --config scale={cond.scale} (or python -m "
            f"replication trial {cond.study} {cond.name} --seed {seed} --scale {cond.scale})")
    if not paths.champion.is_file():
        raise TrialNotRun(f"{cond.study}/{cond.name} seed {seed} at scale {cond.scale} has not run "
                          f"({paths.champion} is missing): {hint}")
    summary = read_json(paths.champion)
    problem = summary_problem(summary, paths.out_dir)
    if problem is None and summary.get("fingerprint") != cond.fingerprint:
        problem = "it ran with other code or config than this condition's"
    if problem is not None:
        raise TrialNotRun(f"{paths.champion}: {problem}: {hint}")
    return summary


def _neat_population(cond: Condition, genome: dict, n: int):
    """``n`` copies of the stored NEAT champion, compiled as the method compiles them."""
    from replication.algorithms.neat.algorithm import genome_from_dict
    from replication.nets.neat_compile import compile_population

    if cond.method != "neat":
        raise ValueError(f"{cond.study}/{cond.name}: animations rebuild NEAT champions only, "
                         f"not method {cond.method!r}")
    algo = cond.method_class.create(make_setup(cond), np.random.default_rng(0))  # its config only
    g = genome_from_dict(genome)
    return compile_population([g] * n, algo.config.genome_config)


def _candidate_generations(log: list[dict], fitness: float) -> list[tuple[int, int]]:
    """(generation, individuals evaluated) of every generation whose best reaches the champion's
    fitness, the latest first: neat-python evaluates a surviving elite again each generation and
    keeps the last value, so the champion's fitness is that of the last generation it was in."""
    out, before = [], 0
    for row in log:
        if float(row["best"]) >= fitness:
            out.append((int(row["generation"]), int(row["evaluations"]) - before))
        before = int(row["evaluations"])
    if not out:
        raise ValueError(f"no generation of the log has best >= the champion's fitness {fitness!r}")
    return out[::-1]


def _read_log(path: Path) -> list[dict]:
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cartpole_episode(cond: Condition, controller, initial: np.ndarray) -> tuple[np.ndarray, float]:
    """One CartPole episode of a one-row controller from ``initial`` (4,), stepped as the batched
    task steps it: the states after each step and the return."""
    from replication.tasks.classic_control import cartpole as cp

    alpha = float(cond.task_params.get("alpha", 0.0))
    max_steps = cond.max_steps or cp.MAX_STEPS
    controller.reset(1, None)
    s = np.asarray(initial, dtype=np.float64).reshape(4, 1, 1).copy()
    states, balance, position = [s[:, 0, 0].copy()], 0.0, 0.0  # summed apart, as the task does
    for _ in range(max_steps):
        obs = s.astype(np.float32).astype(np.float64).transpose(1, 2, 0)
        out = controller(obs)[..., 0]
        if not np.isfinite(out).all():
            return np.array(states), cp.worst_fitness(alpha, max_steps)
        cp.advance(s, np.where(out > 0.0, cp.FORCE_MAG, -cp.FORCE_MAG))
        balance += 1.0
        if alpha:
            position -= alpha * abs(float(np.float64(np.float32(s[0, 0, 0]))))
        states.append(s[:, 0, 0].copy())
        if abs(s[0, 0, 0]) > cp.X_THRESHOLD or abs(s[2, 0, 0]) > cp.THETA_THRESHOLD:
            break
    return np.array(states), balance + position


def cartpole_initial(cond: Condition, rng: np.random.Generator, n: int) -> np.ndarray:
    """The initial states (n, episodes, 4) the task draws for ``n`` individuals from ``rng``."""
    from replication.tasks.classic_control.cartpole import reset_states

    return reset_states(rng, (n, cond.episodes))


def cartpole_draw(ax, states: np.ndarray) -> Callable[[int], None]:
    """Artists of cart and pole on ``ax``; returns ``update(i)`` drawing state ``i``."""
    from matplotlib.patches import Rectangle

    from replication.tasks.classic_control import cartpole as cp

    ax.set_xlim(-cp.X_THRESHOLD - 0.3, cp.X_THRESHOLD + 0.3)
    ax.set_ylim(-0.3, 1.3)
    ax.set_aspect("equal")
    ax.axhline(0, color="0.5", lw=1)
    for x in (-cp.X_THRESHOLD, cp.X_THRESHOLD):
        ax.axvline(x, color="tab:red", lw=0.8, ls=":")
    ax.set_yticks([])
    ax.set_xlabel("cart position x (m)")
    cart = Rectangle((0, 0), 0.4, 0.2, color="tab:blue")
    ax.add_patch(cart)
    (pole,) = ax.plot([], [], color="tab:brown", lw=4, solid_capstyle="round")
    text = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top", fontsize=8)

    def update(i: int) -> None:
        x, theta = states[i, 0], states[i, 2]
        cart.set_xy((x - 0.2, 0.0))
        top = (x + 2 * cp.LENGTH * math.sin(theta), 0.2 + 2 * cp.LENGTH * math.cos(theta))
        pole.set_data([x, top[0]], [0.2, top[1]])
        text.set_text(f"step {i}")

    return update


def bipedal_initial(cond: Condition, rng: np.random.Generator, n: int) -> np.ndarray:
    """The env reset seeds (n, episodes) the task draws for ``n`` individuals from ``rng``."""
    return rng.integers(0, 2**31 - 1, size=n * cond.episodes).reshape(n, cond.episodes)


def _bipedal_shapes(env) -> dict:
    """The walker's hull and legs as world-coordinate polygons, from the Box2D bodies."""
    def polys(body) -> list[np.ndarray]:
        return [np.array([body.transform * v for v in f.shape.vertices]) for f in body.fixtures]
    return {"hull": polys(env.hull), "legs": [p for leg in env.legs for p in polys(leg)]}


def bipedal_episode(cond: Condition, controller, seed: np.integer) -> tuple[list, float]:
    """One BipedalWalker episode of a one-row controller from reset seed ``seed``, stepped as
    the batched task steps it: the walker's shapes after reset and each step (plus the terrain
    once, in the first frame), and the return."""
    import gymnasium as gym

    from replication.tasks.locomotion import bipedal as bp

    max_steps = cond.max_steps or bp.MAX_STEPS
    env = gym.make(bp.ENV_ID).unwrapped
    try:
        obs = np.empty((1, bp.N_OBS))
        obs[0], _ = env.reset(seed=int(seed))
        controller.reset(1, None)
        terrain = [np.array(poly) for poly, _ in env.terrain_poly]
        frames, ret = [{**_bipedal_shapes(env), "terrain": terrain}], 0.0
        for _ in range(max_steps):
            out = np.asarray(controller(obs.reshape(1, 1, bp.N_OBS).copy()), dtype=float)
            if not (np.isfinite(out).all() and np.isfinite(obs).all()):
                return frames, bp.worst_fitness(max_steps)
            o, r, terminated, _, _ = env.step(np.clip(out.reshape(bp.N_ACT), -1.0, 1.0))
            obs[0] = o
            ret += float(r)
            frames.append(_bipedal_shapes(env))
            if terminated:
                break
        if not np.isfinite(obs).all():
            return frames, bp.worst_fitness(max_steps)
        return frames, ret
    finally:
        env.close()


def bipedal_draw(ax, frames: list) -> Callable[[int], None]:
    """The terrain, then the hull and legs of frame ``i`` (world units of Box2D)."""
    from matplotlib.collections import PolyCollection

    xs = np.concatenate([np.concatenate(f["hull"])[:, 0] for f in frames])
    lo, hi = float(xs.min()) - 3.0, float(xs.max()) + 3.0
    ground = PolyCollection([p for p in frames[0]["terrain"] if p[:, 0].max() >= lo and p[:, 0].min() <= hi],
                            facecolor="0.6", edgecolor="0.4")
    ax.add_collection(ground)
    hull = PolyCollection([], facecolor="tab:purple", edgecolor="k")
    legs = PolyCollection([], facecolor="tab:orange", edgecolor="k")
    ax.add_collection(hull)
    ax.add_collection(legs)
    ys = np.concatenate([np.concatenate(f["hull"])[:, 1] for f in frames])
    ax.set_xlim(lo, hi)
    ax.set_ylim(min(float(ys.min()) - 3.0, 2.0), float(ys.max()) + 1.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (Box2D units)")
    text = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top", fontsize=8)

    def update(i: int) -> None:
        hull.set_verts(frames[i]["hull"])
        legs.set_verts(frames[i]["legs"])
        text.set_text(f"step {i}")

    return update


SERVOING_TASKS = 3  # tasks of the set shown (the score is the whole set's F)
SERVOING_FRAMES = 40  # frames of the one move, start to end, then held


def servoing_initial(cond: Condition, rng: np.random.Generator, n: int) -> np.ndarray:
    """The servoing task set is fixed (its ``rng`` unused): one placeholder per individual."""
    return np.zeros((n, cond.episodes))


def servoing_episode(cond: Condition, controller, _initial) -> tuple[list, float]:
    """The champion's one move on the first :data:`SERVOING_TASKS` tasks of its set, the
    camera going from the start pose to the moved one (``SERVOING_FRAMES`` poses on that
    line), each frame the four markers' image positions from the task's projection; the score
    is F of the whole set, by the task's own evaluate."""
    from replication.tasks.servoing import data as sd
    from replication.tasks.servoing import task as st
    from replication.trial import task_kwargs

    kwargs = task_kwargs(cond)
    tasks = st.task_set(kwargs.get("split", "train"))
    score = float(cond.task_spec.evaluate(controller, None, 1, **kwargs).fitness[0])
    k = SERVOING_TASKS
    controller.reset(k, None)
    move = np.asarray(controller(np.ascontiguousarray(tasks.obs[None, :k])), dtype=float)[0]
    move = move * float(kwargs.get("move_scale", st.MOVE_SCALE_MM))
    step = np.stack([move[:, 0], move[:, 1], -move[:, 2]], axis=1)  # camera pose change
    goal = sd.project(tasks.goal[:k])
    frames = []
    for lam in np.linspace(0.0, 1.0, SERVOING_FRAMES):
        pose = tasks.start[:k] + lam * step
        frames.append({"pose": pose, "image": sd.project(pose), "goal": goal})
    return frames, score


def servoing_draw(ax, frames: list) -> Callable[[int], None]:
    """The sensor with the teach image (crosses) and the markers now (dots), per task a
    colour; inset: the camera's path (x, z) so far."""
    from matplotlib.patches import Rectangle

    from replication.tasks.servoing import data as sd

    colours = ("tab:blue", "tab:orange", "tab:green", "tab:red")
    w, h = sd.SENSOR_MM[0] / 2, sd.SENSOR_MM[1] / 2
    ax.add_patch(Rectangle((-w, -h), 2 * w, 2 * h, fill=False, ls="--", color="0.5"))
    every = np.concatenate([np.concatenate([f["image"], f["goal"]]) for f in frames]).reshape(-1, 2)
    lim = float(np.abs(every).max()) * 1.1
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("u (mm on the sensor)")
    ax.set_ylabel("v (mm)")
    first = frames[0]
    dots = []
    for t in range(len(first["goal"])):
        g = first["goal"][t].reshape(4, 2)
        ax.plot(g[:, 0], g[:, 1], "x", color=colours[t % 4], ms=6)
        (d,) = ax.plot([], [], "o", color=colours[t % 4], ms=4)
        dots.append(d)
    inset = ax.inset_axes([1.05, 0.0, 0.8, 1.0])
    poses = np.stack([f["pose"] for f in frames])  # (T, tasks, 3)
    inset.set_xlim(poses[..., 0].min() - 20, poses[..., 0].max() + 20)
    inset.set_ylim(poses[..., 2].min() - 20, poses[..., 2].max() + 20)
    inset.set_xlabel("camera x (mm)")
    inset.set_ylabel("camera z (mm)")
    paths = [inset.plot([], [], "-", color=colours[t % 4])[0] for t in range(poses.shape[1])]
    text = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top", fontsize=8)

    def update(i: int) -> None:
        for t, d in enumerate(dots):
            m = frames[i]["image"][t].reshape(4, 2)
            d.set_data(m[:, 0], m[:, 1])
            paths[t].set_data(poses[: i + 1, t, 0], poses[: i + 1, t, 2])
        text.set_text(f"move {100 * i / max(len(frames) - 1, 1):.0f}%")

    return update


class _Plain:
    """A controller seen without its row selection, so the task's loop never compacts the
    batch (the worlds keep their places; compaction changes no result, the task says)."""

    def __init__(self, inner) -> None:
        self.inner, self.n_individuals = inner, inner.n_individuals

    def reset(self, n_episodes: int, rng) -> None:
        self.inner.reset(n_episodes, rng)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.inner(obs)


def robot_ball_episode(cond: Condition, batch, rng: np.random.Generator, row: int
                       ) -> tuple[list, float]:
    """The champion's first row of snapshots, recorded from the task's own loop: the batch of
    champions is evaluated again on the generation's stream, and after every step the robot
    and balls of world (``row``, row 0) are copied (the physics' step functions wrapped for
    the call). The row ends as the loop ends it (last target touched, a collision, the step
    limit); its return is recomputed from the recorded states and must equal the batched one."""
    from replication.tasks.robot_ball import physics as ph
    from replication.tasks.robot_ball import task as rb
    from replication.trial import task_kwargs

    kwargs = task_kwargs(cond)
    n_rows = cond.episodes
    world = rb.world_from({k: v for k, v in kwargs.items() if k not in ("snapshots", "max_steps")})
    idx = row * n_rows
    frames: list[dict] = []
    robot: dict = {}
    step_robot, step_balls = ph.robot_step, ph.balls_step

    def robot_step(r, *a, **k):
        step_robot(r, *a, **k)
        robot["r"] = r

    def balls_step(b, w):
        step_balls(b, w)
        r = robot["r"]
        frames.append({"x": float(r["x"][idx]), "y": float(r["y"][idx]), "phi": float(r["phi"][idx]),
                       "bx": b["x"][idx].copy(), "by": b["y"][idx].copy()})

    ph.robot_step, ph.balls_step = robot_step, balls_step
    try:
        ev = cond.task_spec.evaluate(_Plain(batch), rng, n_rows, **kwargs)
    finally:
        ph.robot_step, ph.balls_step = step_robot, step_balls
    m, max_steps = int(kwargs.get("snapshots", 10)), int(kwargs.get("max_steps", rb.MAX_STEPS))
    touches, t, end, score = 0, 0, len(frames), None
    for i, f in enumerate(frames):  # the loop's end rule, on the recorded states
        r = {"x": np.array([f["x"]]), "y": np.array([f["y"]])}
        touched, collided = ph.contacts(r, {"x": f["bx"][None], "y": f["by"][None]}, world)
        t += 1
        if touched[0]:
            touches, t = touches + 1, 0
            if touches >= m:
                end, score = i + 1, float(touches)
                break
        elif collided[0] or t >= max_steps:
            end, score = i + 1, touches + float(np.exp(-world.k * math.hypot(f["x"], f["y"])))
            break
    if score is None or score != float(ev.returns[row, 0]):
        raise ValueError(f"{cond.study}/{cond.name}: the recorded row scores {score!r}, the "
                         f"task's loop {float(ev.returns[row, 0])!r}")
    return frames[:end], float(ev.fitness[row])


def robot_ball_draw(ax, frames: list, world=None) -> Callable[[int], None]:
    """The arena, the target (centre), the balls and the robot with its heading and IR rays."""
    from matplotlib.patches import Circle

    from replication.tasks.robot_ball import physics as ph

    w = world or ph.World(n_balls=len(frames[0]["bx"]))
    ax.add_patch(Circle((0, 0), w.wall_radius, fill=False, color="0.3"))
    ax.add_patch(Circle((0, 0), 0.05, color="tab:green"))
    ax.set_xlim(-w.wall_radius - 0.1, w.wall_radius + 0.1)
    ax.set_ylim(-w.wall_radius - 0.1, w.wall_radius + 0.1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    balls = [ax.add_patch(Circle((0, 0), w.ball_radius, color="tab:red", alpha=0.7)) for _ in frames[0]["bx"]]
    body = ax.add_patch(Circle((0, 0), w.robot_radius, color="tab:blue"))
    (heading,) = ax.plot([], [], color="k", lw=1.5)
    rays = [ax.plot([], [], color="tab:orange", lw=0.8)[0] for _ in w.ray_angles()]
    (trail,) = ax.plot([], [], color="tab:blue", lw=0.6, alpha=0.5)
    text = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top", fontsize=8)

    def update(i: int) -> None:
        f = frames[i]
        for c, x, y in zip(balls, f["bx"], f["by"]):
            c.center = (x, y)
        body.center = (f["x"], f["y"])
        heading.set_data([f["x"], f["x"] + w.robot_radius * math.cos(f["phi"])],
                         [f["y"], f["y"] + w.robot_radius * math.sin(f["phi"])])
        for ray, k in zip(rays, w.ray_angles()):
            a = f["phi"] + k
            x0, y0 = f["x"] + w.robot_radius * math.cos(a), f["y"] + w.robot_radius * math.sin(a)
            ray.set_data([x0, x0 + w.ir_range * math.cos(a)], [y0, y0 + w.ir_range * math.sin(a)])
        trail.set_data([g["x"] for g in frames[: i + 1]], [g["y"] for g in frames[: i + 1]])
        text.set_text(f"step {i}")

    return update


def gathering_episode(cond: Condition, batch, rng: np.random.Generator, row: int
                      ) -> tuple[list, float]:
    """The champion's team on the generation's layouts (drawn from the stream as the task draws
    them: every individual of a generation plays the same ones), played by the task's own
    ``play_block`` in a world that copies the robots and boxes of the first layout after every
    control step; its score is the task's, and the fitness their mean over the layouts."""
    from replication.tasks.gathering import task as gt
    from replication.tasks.gathering.world import Worlds, random_layout
    from replication.trial import task_kwargs
    from replication.workers import take_individuals

    kwargs = task_kwargs(cond)
    max_steps = int(kwargs.pop("max_steps", gt.MAX_STEPS))
    p = gt.check_params(kwargs)
    arena, counts, n_r = gt.arena_of(p), gt.counts_of(p), int(p["n_robots"])
    layouts = [random_layout(rng, arena, n_r, counts) for _ in range(cond.episodes)]
    one = take_individuals(batch, row, row + 1)
    one.reset(cond.episodes * n_r, rng)
    frames: list[dict] = []

    class Recorded(Worlds):
        """The task's world, its first layout's bodies copied after each control step."""

        def __init__(self, *a, **k) -> None:
            super().__init__(*a, **k)
            self.record()

        def record(self) -> None:
            if self.active[0]:
                frames.append({"rpos": self.rpos[0].copy(), "rang": self.rang[0].copy(),
                               "bpos": self.bpos[0].copy(), "bang": self.bang[0].copy(),
                               "collected": self.collected[0].copy(), "trash": self.trash[0].copy(),
                               "side": self.half[0] * 2, "arena": arena})

        def advance(self, wheels: np.ndarray) -> None:
            super().advance(wheels)
            self.record()

    out = gt.play_block(one, layouts, arena, int(p["wait_steps"]), max_steps, worlds=Recorded)
    return frames, float(np.asarray(out["score"], dtype=float).mean())


def gathering_draw(ax, frames: list) -> Callable[[int], None]:
    """The arena, the home strip, the boxes (resources green, trash grey, outlined once home)
    and the robots with their headings."""
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Circle, Rectangle

    from replication.tasks.gathering.constants import ROBOT_RADIUS

    arena = frames[0]["arena"]
    x0, y0, x1, y1 = arena.home
    ax.add_patch(Rectangle((0, 0), arena.size, arena.size, fill=False, color="0.3"))
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="tab:olive", alpha=0.25))
    ax.set_xlim(-0.2, arena.size + 0.2)
    ax.set_ylim(-0.2, arena.size + 0.2)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    colours = np.where(frames[0]["trash"], "0.45", "tab:green")
    boxes = PolyCollection([], facecolors=colours, edgecolors="k")
    ax.add_collection(boxes)
    robots = [ax.add_patch(Circle((0, 0), ROBOT_RADIUS, color="tab:blue")) for _ in frames[0]["rpos"]]
    heads = [ax.plot([], [], color="w", lw=1.2)[0] for _ in frames[0]["rpos"]]
    text = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top", fontsize=8)
    unit = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])

    def update(i: int) -> None:
        f = frames[i]
        polys = []
        for (x, y), a, side in zip(f["bpos"], f["bang"], f["side"]):
            rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
            polys.append(unit * side @ rot.T + (x, y))
        boxes.set_verts(polys)
        boxes.set_linewidths(np.where(f["collected"], 2.0, 0.5))
        for c, h, (x, y), a in zip(robots, heads, f["rpos"], f["rang"]):
            c.center = (x, y)
            h.set_data([x, x + ROBOT_RADIUS * math.cos(a)], [y, y + ROBOT_RADIUS * math.sin(a)])
        text.set_text(f"step {i}, home {int(f['collected'].sum())}")

    return update


def a1_episode(cond: Condition, batch, rng: np.random.Generator, row: int) -> tuple[list, float]:
    """The champion's A1 episode from the task's own batched rollout, its ``trace`` on: the
    robot's qpos at each control step while it stands (the trace's observation), turned into
    the world positions of every body by MuJoCo's forward kinematics; the score is the task's."""
    import mujoco

    from replication.tasks.locomotion import a1
    from replication.trial import task_kwargs

    trace: list[dict] = []
    ev = cond.task_spec.evaluate(batch, rng, cond.episodes, trace=trace, **task_kwargs(cond))
    model = a1.build_model()
    data = mujoco.MjData(model)
    frames = []
    for t in trace:
        if not t["alive"][row, 0]:
            break
        data.qpos[:] = t["obs"][row, 0, :model.nq]
        mujoco.mj_kinematics(model, data)
        frames.append({"xpos": data.xpos.copy(), "parent": model.body_parentid.copy()})
    return frames, float(ev.fitness[row])


def a1_draw(ax, frames: list) -> Callable[[int], None]:
    """Side view (x, z) of the A1: a line from each body to its parent, from the kinematics."""
    from matplotlib.collections import LineCollection

    xs = np.concatenate([f["xpos"][1:, 0] for f in frames])
    zs = np.concatenate([f["xpos"][1:, 2] for f in frames])
    ax.set_xlim(float(xs.min()) - 0.3, float(xs.max()) + 0.3)
    ax.set_ylim(min(0.0, float(zs.min())) - 0.05, float(zs.max()) + 0.2)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.5", lw=1)
    ax.set_xlabel("x (m), forward")
    ax.set_ylabel("z (m)")
    legs = LineCollection([], colors="tab:blue", linewidths=2)
    ax.add_collection(legs)
    (trunk,) = ax.plot([], [], "s", color="tab:purple", ms=6)
    text = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top", fontsize=8)

    def update(i: int) -> None:
        f = frames[i]
        pos, parent = f["xpos"], f["parent"]
        legs.set_segments([pos[[parent[b], b]][:, [0, 2]] for b in range(2, len(pos)) if parent[b] > 0])
        trunk.set_data([pos[1, 0]], [pos[1, 2]])
        text.set_text(f"step {i}")

    return update


#: per task: (initial states of n individuals from the generation's stream, one episode, drawer)
RECORDERS: dict[str, tuple[Callable, Callable, Callable]] = {
    "cartpole": (cartpole_initial, cartpole_episode, cartpole_draw),
    "bipedal": (bipedal_initial, bipedal_episode, bipedal_draw),
    "servoing": (servoing_initial, servoing_episode, servoing_draw),
}
#: tasks recorded from their own batched loop: (episode of the champion's row, drawer)
RECORDED: dict[str, tuple[Callable, Callable]] = {
    "robot_ball": (robot_ball_episode, robot_ball_draw),
    "gathering": (gathering_episode, gathering_draw),
    "a1": (a1_episode, a1_draw),
}


def champion_episode(cond: Condition, summary: dict, results: Path) -> Episode:
    """The champion's scored episode (module docstring): states, return, generation, row."""
    if cond.task not in RECORDERS and cond.task not in RECORDED:
        raise ValueError(f"{cond.study}/{cond.name}: no animation for task {cond.task!r} yet "
                         f"(drawn: {', '.join([*RECORDERS, *RECORDED])})")
    seed, fitness = int(summary["seed"]), float(summary["fitness"])
    log = _read_log(TrialPaths(Path(results) / cond.name, seed).log)
    root = seed_sequence(cond.study, cond.name, seed)
    evaluate = make_evaluator(cond, root)
    best_seen = -math.inf
    for gen, evals in _candidate_generations(log, fitness):
        n = evals // cond.episodes
        batch = _neat_population(cond, summary["champion"]["genome"], n)
        scored = evaluate(batch, stream(root, STREAM_EVAL, gen), cond.episodes)
        rows = np.flatnonzero(scored.fitness == fitness)
        if rows.size:
            break
        best_seen = max(best_seen, float(scored.fitness.max()))
    else:
        raise ValueError(f"{cond.study}/{cond.name} seed {seed}: the stored champion scores "
                         f"{best_seen!r} at best on the episodes of the generations that reach "
                         f"its recorded fitness {fitness!r}, never that fitness")
    row = int(rows[0])
    if cond.inputs and cond.inputs.get("scheme") != "plain":
        raise ValueError(f"{cond.study}/{cond.name}: animations show plain-input networks; this "
                         f"condition's input scheme is {cond.inputs.get('scheme')!r}")
    if cond.task in RECORDED:
        states, ret = RECORDED[cond.task][0](cond, batch, stream(root, STREAM_EVAL, gen), row)
        if ret != fitness:
            raise ValueError(f"{cond.study}/{cond.name} seed {seed}: the recorded rows score "
                             f"{ret!r}, the trial {fitness!r}")
        return Episode(states, ret, gen, row)
    initial_of, episode_of, _ = RECORDERS[cond.task]
    if cond.episodes != 1:
        raise ValueError(f"{cond.study}/{cond.name}: animations step one episode of a plain-input "
                         "network; this condition has several episodes or another input scheme")
    initial = initial_of(cond, stream(root, STREAM_EVAL, gen), n)[row, 0]
    one = _neat_population(cond, summary["champion"]["genome"], 1)
    states, ret = episode_of(cond, one, initial)
    if ret != fitness:
        raise ValueError(f"{cond.study}/{cond.name} seed {seed}: the stepped episode returns "
                         f"{ret!r}, the batched one {fitness!r}")
    return Episode(states, ret, gen, row)


def render(cond: Condition, seed: int, ep: Episode, out: Path) -> Path:
    """The episode as an animated GIF at ``out`` (written atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    draw = RECORDERS[cond.task][2] if cond.task in RECORDERS else RECORDED[cond.task][1]
    every = max(1, math.ceil(len(ep.states) / MAX_FRAMES))
    frames = list(range(0, len(ep.states), every))
    if frames[-1] != len(ep.states) - 1:
        frames.append(len(ep.states) - 1)
    with plt.rc_context({"svg.hashsalt": "replication", "font.size": 8}):
        fig, ax = plt.subplots(figsize=(6, 2.8), dpi=DPI)
        update = draw(ax, ep.states)
        ax.set_title(f"{cond.study} / {cond.name}, seed {seed}, generation {ep.generation}\n"
                     f"score {ep.score!r} (the trial's recorded fitness)", fontsize=8)
        fig.tight_layout()
        anim = FuncAnimation(fig, update, frames=frames, blit=False)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "a.gif"
            anim.save(path, writer=PillowWriter(fps=FPS), dpi=DPI)
            plt.close(fig)
            atomic_write(Path(out), path.read_bytes())
    return Path(out)


def animate(cond: Condition, seed: int, results: Path, out: Path) -> dict:
    """Render the champion's episode of a finished trial to ``out`` (a GIF) and its caption
    values to ``out`` with suffix ``.json``; returns them."""
    summary = finished_summary(cond, seed, results)
    ep = champion_episode(cond, summary, results)
    render(cond, seed, ep, out)
    meta = {"study": cond.study, "condition": cond.name, "seed": seed, "scale": cond.scale,
            "generation": ep.generation, "score": ep.score, "fitness": float(summary["fitness"]),
            "row": ep.row, "steps": len(ep.states) - 1}
    atomic_write(Path(out).with_suffix(".json"), json.dumps(meta, indent=1, sort_keys=True) + "\n")
    return meta


def animation_labels(wildcards, output) -> dict[str, str]:
    """``labels=`` of an animation in Snakemake's report (read when the report is built, from
    the caption values the rule wrote beside the GIF)."""
    path = Path(output.meta)
    meta = json.loads(path.read_text()) if path.is_file() else {}
    return {"animation": wildcards.name, "study": str(meta.get("study", "")),
            "condition": str(meta.get("condition", "")), "seed": str(meta.get("seed", "")),
            "generation": str(meta.get("generation", "")), "score": repr(meta.get("score", ""))
            if "score" in meta else ""}
