"""Unitree A1 quadruped in MuJoCo: a gymnasium env and a batched population evaluator.

Source: Ono 2023, BSc project "Evolutionary strategy for a virtual robotic control", Sec. 4.3
(custom gym env, A1 with 12 position servos, 37 observations = 19 qpos + 18 qvel, tanh outputs
"interpolated to the corresponding joint range value") and Eq. (3)-(5) (reward). The study used
the MuJoCo Menagerie A1; offline we compile the A1 URDF that ships with ``pybullet_data`` with
``mujoco.MjSpec`` (collision primitives only), add a free joint on the trunk, a floor plane and
one position actuator per hinge. ``build_model("menagerie")`` loads
``$MENAGERIE_ROOT/unitree_a1/scene.xml`` instead (opt-in only, never chosen implicitly).

Choices the source leaves open (all constants below):
    timestep 0.002 s (URDF default), FRAME_SKIP = 5 -> dt = 0.01 s per control step (100 Hz
        servo update; 1000 steps = 10 s of walking).
    KP = 40, KV = 1 (N m/rad, N m s/rad), forcerange = the URDF effort limits (20 / 55 N m):
        the robot holds the standing pose at a trunk height of ~0.24 m.
    ALPHA = 1.0: forward reward = trunk x velocity in m/s.
    OMEGA = 0.5: Gymnasium Ant's control-cost weight; on the *change* of the [-1, 1] actions
        it barely touches smooth gaits (~0.01 per step) but costs a bang-bang jitter ~1 per step.
        The action before the first step is 0 (mid-range targets).
    Termination: trunk height < MIN_HEIGHT = 0.10 m (lying on the belly is ~0.06 m; the all-zero
        network, mid-range targets, crouches at ~0.13 m after dipping to ~0.11 m, and is not
        "fallen") or trunk flipped (its z-axis points below the horizon); truncation after
        ``max_episode_steps`` (default 1000). A diverging simulation is reset by MuJoCo to
        qpos0 (trunk at z = 0) and so ends as fallen, in the env and the evaluator alike.
    Start: the standing configuration (hip 0, thigh 0.9, calf -1.8 rad) with the feet 1 cm
        above the floor, plus uniform noise in [-0.01, 0.01] on every qpos/qvel entry (as
        gymnasium's MuJoCo envs); the trunk quaternion is renormalised.
    Non-finite values: a robot whose network output or observed state is NaN or infinite (or
        whose return is) stops there and returns ``worst_fitness`` = -max_steps * (alpha *
        WORST_SPEED + omega * 4 * N_ACT) (terms: forward_reward that, control_cost 0; counted
        in the term ``nonfinite``): a trunk running backwards at WORST_SPEED = 10 m/s (three
        times the A1's top speed) at the largest action change every step, below any episode
        the robot can walk; a finite output is clipped to [-1, 1] as always.

The batched evaluator steps P*E robots with ``mujoco.batch.Batch``: one state row per robot
(warm start included), bit-identical to a loop over one ``MjData`` per robot at any thread
count, hence to ``A1Env`` (``tests/test_a1.py`` checks step for step). ``mujoco.rollout`` is
as fast per step but drops the solver warm start between calls (the state it returns has no
``qacc_warmstart``), so it is not exact; a Python loop over ``MjData`` is as fast on 1 thread
and does not use 2.
"""

from __future__ import annotations

import os
import time
import xml.etree.ElementTree as ET
from typing import Any

import gymnasium
import mujoco
import numpy as np
import pybullet_data
from gymnasium import spaces
from mujoco import batch as mjbatch

from replication.protocols import BatchController
from replication.tasks import env_id
from replication.tasks.base import NONFINITE, Evaluation, LinearController, TaskSpec

ENV_ID = env_id(f"{__name__}:A1Env")
FRAME_SKIP = 5
KP, KV = 40.0, 1.0
ALPHA, OMEGA = 1.0, 0.5
MIN_HEIGHT = 0.10
RESET_NOISE = 0.01
FOOT_CLEARANCE = 0.01
STAND_LEG = (0.0, 0.9, -1.8)  # hip (abduction), thigh, calf [rad]
MAX_STEPS = 1000
N_OBS, N_ACT = 37, 12
WORST_SPEED = 10.0  # m/s backwards, for the worst fitness (module docstring)


def worst_fitness(alpha: float = ALPHA, omega: float = OMEGA, max_steps: int = MAX_STEPS,
                  **_: Any) -> float:
    """The return of an episode ended by a non-finite output or state (module docstring)."""
    return -max_steps * (alpha * WORST_SPEED + omega * 4.0 * N_ACT)


def urdf_path() -> str:
    """The A1 URDF shipped with pybullet_data."""
    return os.path.join(pybullet_data.getDataPath(), "a1", "a1.urdf")


def build_model(source: str = "urdf", kp: float = KP, kv: float = KV) -> mujoco.MjModel:
    """Compile the A1: ``"urdf"`` (default, pybullet_data) or ``"menagerie"`` ($MENAGERIE_ROOT)."""
    if source == "menagerie":
        scene = os.path.join(os.environ.get("MENAGERIE_ROOT", ""), "unitree_a1", "scene.xml")
        if not os.path.isfile(scene):
            raise FileNotFoundError(f"no Menagerie A1 at {scene!r} (set MENAGERIE_ROOT)")
        return mujoco.MjSpec.from_file(scene).compile()  # its own actuators and floor
    if source != "urdf":
        raise ValueError(f"unknown A1 model source {source!r}")
    path = urdf_path()
    effort = {
        j.get("name"): float(j.find("limit").get("effort"))
        for j in ET.parse(path).getroot().iter("joint")
        if j.get("type") == "revolute"
    }
    spec = mujoco.MjSpec.from_file(path)
    spec.body("trunk").add_freejoint(name="root")
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05],
        friction=[1.0, 0.005, 0.0001],
    )
    for joint in spec.joints:
        if joint.type != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        act = spec.add_actuator(
            name=joint.name.removesuffix("_joint"), target=joint.name,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
        )
        act.set_to_position(kp=kp, kv=kv)
        act.ctrlrange = joint.range  # the URDF joint limits
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-effort[joint.name], effort[joint.name]]
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    return spec.compile()


def standing_qpos(model: mujoco.MjModel) -> np.ndarray:
    """Standing configuration with the lowest foot sphere FOOT_CLEARANCE above the floor."""
    qpos = np.zeros(model.nq)
    qpos[3] = 1.0  # identity quaternion
    hinge_adr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
    qpos[hinge_adr] = np.tile(STAND_LEG, model.nu // 3)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    feet = (model.geom_type == mujoco.mjtGeom.mjGEOM_SPHERE) & (model.geom_bodyid > 0)
    lowest = np.min(data.geom_xpos[feet, 2] - model.geom_size[feet, 0])
    qpos[2] = FOOT_CLEARANCE - lowest
    return qpos


def sample_initial_states(
    rng: np.random.Generator, n: int, qpos0: np.ndarray, nv: int, scale: float = RESET_NOISE
) -> tuple[np.ndarray, np.ndarray]:
    """``n`` noisy start states ``(qpos (n, nq), qvel (n, nv))``; robot i draws its qpos
    noise then its qvel noise, so ``n`` robots consume ``rng`` as ``n`` env resets do."""
    nq = qpos0.shape[0]
    noise = rng.uniform(low=-scale, high=scale, size=(n, nq + nv))
    qpos = qpos0 + noise[:, :nq]
    qpos[:, 3:7] /= np.linalg.norm(qpos[:, 3:7], axis=1, keepdims=True)
    return qpos, noise[:, nq:].copy()


def action_to_ctrl(action: np.ndarray, ctrlrange: np.ndarray) -> np.ndarray:
    """Interpolate actions in [-1, 1] linearly to the joint ranges (position targets)."""
    lo, hi = ctrlrange[:, 0], ctrlrange[:, 1]
    return lo + (action + 1.0) * 0.5 * (hi - lo)


def reward_terms(
    x_before: np.ndarray, x_after: np.ndarray, a_prev: np.ndarray, a_new: np.ndarray,
    dt: float, alpha: float = ALPHA, omega: float = OMEGA,
) -> tuple[np.ndarray, np.ndarray]:
    """Per-robot ``(forward_reward, control_cost)``; leading axes are robots."""
    forward_reward = alpha * (x_after - x_before) / dt  # Eq. (3)
    control_cost = omega * np.sum(np.square(a_prev - a_new), axis=-1)  # Eq. (4)
    return forward_reward, control_cost  # reward = forward_reward - control_cost, Eq. (5)


def is_fallen(qpos: np.ndarray) -> np.ndarray:
    """Trunk below MIN_HEIGHT or flipped (z-axis of the trunk pointing downwards)."""
    qx, qy = qpos[..., 4], qpos[..., 5]
    up_z = 1.0 - 2.0 * (qx * qx + qy * qy)  # world-z component of the trunk's z-axis
    return (qpos[..., 2] < MIN_HEIGHT) | (up_z < 0.0)


class A1Env(gymnasium.Env):
    """Unitree A1 walking forward (+x), Ono 2023 Sec. 4.3; one robot, one ``MjData``."""

    metadata = {"render_modes": []}

    def __init__(
        self, alpha: float = ALPHA, omega: float = OMEGA, max_episode_steps: int = MAX_STEPS,
        reset_noise_scale: float = RESET_NOISE, model_source: str = "urdf",
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError("A1Env does not render")
        self.model = build_model(model_source)
        self.data = mujoco.MjData(self.model)
        self.alpha, self.omega = alpha, omega
        self.max_episode_steps = max_episode_steps
        self.reset_noise_scale = reset_noise_scale
        self.frame_skip = FRAME_SKIP  # fixed: the batched evaluator uses the same
        self.dt = self.model.opt.timestep * FRAME_SKIP
        self.init_qpos = standing_qpos(self.model)
        self.ctrlrange = self.model.actuator_ctrlrange.copy()
        self.render_mode = render_mode
        n_obs = self.model.nq + self.model.nv
        self.observation_space = spaces.Box(-np.inf, np.inf, (n_obs,), np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, (self.model.nu,), np.float64)
        self._prev_action = np.zeros(self.model.nu)
        self._elapsed = 0

    def _obs(self) -> np.ndarray:
        return np.concatenate([self.data.qpos, self.data.qvel])

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        qpos, qvel = sample_initial_states(
            self.np_random, 1, self.init_qpos, self.model.nv, self.reset_noise_scale
        )
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:], self.data.qvel[:] = qpos[0], qvel[0]
        mujoco.mj_forward(self.model, self.data)
        self._prev_action = np.zeros(self.model.nu)
        self._elapsed = 0
        return self._obs(), {"x_position": float(self.data.qpos[0])}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        action = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        x_before = self.data.qpos[0].copy()
        self.data.ctrl[:] = action_to_ctrl(action[None], self.ctrlrange)[0]
        mujoco.mj_step(self.model, self.data, nstep=self.frame_skip)
        fwd, cost = reward_terms(
            x_before[None], self.data.qpos[None, 0], self._prev_action[None], action[None],
            self.dt, self.alpha, self.omega,
        )
        self._prev_action = action
        self._elapsed += 1
        forward_reward, control_cost = float(fwd[0]), float(cost[0])
        terminated = bool(is_fallen(self.data.qpos))
        truncated = self._elapsed >= self.max_episode_steps
        info = {
            "forward_reward": forward_reward, "control_cost": control_cost,
            "x_position": float(self.data.qpos[0]),
            "x_velocity": float((self.data.qpos[0] - x_before) / self.dt),
        }
        return self._obs(), forward_reward - control_cost, terminated, truncated, info



def rollout(
    controller: BatchController, qpos: np.ndarray, qvel: np.ndarray, rng: np.random.Generator,
    max_steps: int = MAX_STEPS, alpha: float = ALPHA, omega: float = OMEGA, threads: int = 1,
    model_source: str = "urdf", trace: list[dict[str, np.ndarray]] | None = None,
) -> Evaluation:
    """Run P*E robots from start states ``(P, E, nq)``/``(P, E, nv)`` closed-loop; masked when
    fallen. If ``trace`` is a list, each control step appends its ``obs`` (P, E, 37) and
    per-robot ``reward``, ``forward_reward``, ``control_cost`` and ``alive`` (P, E)."""
    n_pop, n_ep = qpos.shape[:2]
    n = n_pop * n_ep
    model = build_model(model_source)
    dt = model.opt.timestep * FRAME_SKIP
    controller.reset(n_ep, rng)
    sim = mjbatch.Batch(model, n, nthread=threads)
    sim.reset()
    qp, qv, ctrl = sim.bind("qpos"), sim.bind("qvel"), sim.bind("ctrl")
    qp[:], qv[:] = qpos.reshape(n, -1), qvel.reshape(n, -1)
    sim.forward()  # as the env's reset
    alive = np.ones(n, dtype=bool)
    failed = np.zeros(n, dtype=bool)
    fwd_sum, cost_sum = np.zeros(n), np.zeros(n)
    a_prev = np.zeros((n, model.nu))
    steps = 0
    for _ in range(max_steps):
        ids = np.flatnonzero(alive)
        if ids.size == 0:
            break
        obs = np.concatenate([qp, qv], axis=1)
        out = np.asarray(controller(obs.reshape(n_pop, n_ep, -1))).reshape(n, -1)
        action = np.clip(out, -1.0, 1.0)
        if not (np.isfinite(out).all() and np.isfinite(obs).all()):  # those robots end here
            bad = ~(np.isfinite(out[ids]).all(axis=1) & np.isfinite(obs[ids]).all(axis=1))
            failed[ids[bad]], alive[ids[bad]] = True, False
            ids = ids[~bad]
            if ids.size == 0:
                break
        ctrl[ids] = action_to_ctrl(action[ids], model.actuator_ctrlrange)
        x_before = qp[ids, 0].copy()
        sim.step(None if ids.size == n else ids, nstep=FRAME_SKIP)
        fwd, cost = reward_terms(x_before, qp[ids, 0], a_prev[ids], action[ids], dt, alpha, omega)
        fwd_sum[ids] += fwd
        cost_sum[ids] += cost
        a_prev[ids] = action[ids]
        steps += ids.size
        if trace is not None:
            rec = {k: np.zeros(n) for k in ("reward", "forward_reward", "control_cost")}
            rec["reward"][ids], rec["forward_reward"][ids], rec["control_cost"][ids] = (
                fwd - cost, fwd, cost
            )
            rec = {k: v.reshape(n_pop, n_ep) for k, v in rec.items()}
            trace.append({"obs": obs.reshape(n_pop, n_ep, -1), "alive": alive.reshape(
                n_pop, n_ep).copy(), **rec})
        alive[ids[is_fallen(qp[ids])]] = False
    failed |= ~np.isfinite(fwd_sum - cost_sum)
    worst = worst_fitness(alpha, omega, max_steps)
    fwd_sum, cost_sum = np.where(failed, worst, fwd_sum), np.where(failed, 0.0, cost_sum)
    returns = (fwd_sum - cost_sum).reshape(n_pop, n_ep)
    return Evaluation(
        fitness=returns.mean(axis=1),
        returns=returns,
        steps=int(steps),
        terms={
            "forward_reward": fwd_sum.reshape(n_pop, n_ep).mean(axis=1),
            "control_cost": cost_sum.reshape(n_pop, n_ep).mean(axis=1),
            NONFINITE: failed.reshape(n_pop, n_ep).sum(axis=1).astype(float),
        },
    )


def evaluate(
    controller: BatchController, rng: np.random.Generator, n_episodes: int = 1,
    max_steps: int = MAX_STEPS, *, threads: int = 1, reset_noise_scale: float = RESET_NOISE,
    model_source: str = "urdf", trace: list[dict[str, np.ndarray]] | None = None,
    **reward_params: float,
) -> Evaluation:
    """Evaluate a population on fresh noisy starts from ``rng``; fitness = mean return.

    ``reward_params``: ``alpha`` (forward weight, Eq. 3), ``omega`` (control cost, Eq. 4).
    Results do not depend on ``threads`` (1 or 2 on this machine); ``trace`` as in ``rollout``.
    With ``rng = np.random.default_rng(s)``, robot ``i = p * n_episodes + e`` starts as the
    ``i``-th of the resets ``env.reset(seed=s), env.reset(), env.reset(), ...`` of A1Env."""
    unknown = set(reward_params) - {"alpha", "omega"}
    if unknown:
        raise TypeError(f"unknown reward parameters {sorted(unknown)}")
    model = build_model(model_source)
    n_pop = controller.n_individuals
    qpos, qvel = sample_initial_states(
        rng, n_pop * n_episodes, standing_qpos(model), model.nv, reset_noise_scale
    )
    return rollout(
        controller, qpos.reshape(n_pop, n_episodes, -1), qvel.reshape(n_pop, n_episodes, -1),
        rng, max_steps=max_steps, threads=threads, model_source=model_source, trace=trace,
        alpha=reward_params.get("alpha", ALPHA), omega=reward_params.get("omega", OMEGA),
    )


def steps_per_second(n_robots: int = 256, n_steps: int = 200, threads: int = 1) -> dict:
    """Throughput of the batched evaluator and of one A1Env: random small linear controllers
    around the standing targets, so that most robots stay up (a full batch)."""
    rng = np.random.default_rng(0)
    model = build_model()
    lo, hi = model.actuator_ctrlrange.T
    stand = 2.0 * (standing_qpos(model)[7:] - lo) / (hi - lo) - 1.0
    ctl = LinearController(
        rng.normal(0.0, 0.01, (n_robots, N_ACT, N_OBS)), np.tile(stand, (n_robots, 1))
    )
    t0 = time.perf_counter()
    ev = evaluate(ctl, rng, 1, n_steps, threads=threads)
    wall = time.perf_counter() - t0
    env = A1Env()
    env.reset(seed=0)
    t0 = time.perf_counter()
    for _ in range(n_steps):
        env.step(rng.uniform(-1.0, 1.0, N_ACT))
    env_wall = time.perf_counter() - t0
    return {
        "n_robots": n_robots, "threads": threads, "control_steps": ev.steps,
        "alive_fraction": ev.steps / (n_robots * n_steps),
        "control_steps_per_s": ev.steps / wall,
        "physics_steps_per_s": ev.steps * FRAME_SKIP / wall,
        "single_env_steps_per_s": n_steps / env_wall,
    }


TASK = TaskSpec(
    name="a1", n_obs=N_OBS, n_out=N_ACT, evaluate=evaluate, env_id=ENV_ID,
    worst_fitness=worst_fitness, counters=(NONFINITE,),
    params_schema={"type": "object", "additionalProperties": False,
                   "properties": {"alpha": {"type": "number", "minimum": 0},
                                  "omega": {"type": "number", "minimum": 0}}},
    description="MuJoCo Unitree A1 (pybullet_data's a1.urdf), forward reward - control cost",
)
