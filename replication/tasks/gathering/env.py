"""Gathering episodes: the shared step, the team score, and the gymnasium env ``replication/Gathering-v0``.

The score of one team episode (the study's ``ScoreCalculator``; Jang 2015 sec. 4 reports
"% of maximum efficiency")::

    S = 100 * V_home / V_res + 20 * (1 - t_end / T) * [every resource is home]      # Eq. (S)

with V_home the summed signed values of the boxes inside home at the end (trash counts with
its negative value), V_res the summed values of the resources (trash excluded), T the step
limit and t_end the step at which the last resource arrived (the episode stops there).
Efficiency, the paper's "% of maximum", is the first term (``efficiency``). An episode in
which a body left the walled arena, or a network output or the world's state became NaN or
infinite, stops and scores the worst value a layout allows, ``-100 * |V_trash| / V_res``
(terms ``escaped`` / ``nonfinite``). A finite output is clipped to [0, 1] as always.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium
import numpy as np
from gymnasium import spaces

from replication.protocols import GatheringWorlds
from replication.tasks import env_id
from replication.tasks.base import NONFINITE
from replication.tasks.gathering.constants import ENVIRONMENTS
from replication.tasks.gathering.sensors import N_OBS
from replication.tasks.gathering.world import Arena, Layout, Worlds, random_layout

ENV_ID = env_id(f"{__name__}:GatheringEnv")
TIME_BONUS = 20.0


def advance(ws: GatheringWorlds, outputs: np.ndarray) -> None:
    """One control step of every active world from sigmoid outputs (W, R, 2) in [0, 1]."""
    out = np.clip(outputs, 0.0, 1.0)  # (+-inf to 1 / 0; NaN stays NaN, then 0.5: nan_to_num's values)
    out[np.isnan(out)] = 0.5
    ws.advance(2.0 * out - 1.0)  # u = 2 o - 1 (the study's phenotypes)


def observe(ws: GatheringWorlds) -> np.ndarray:
    """Sensor readings (W, R, 11) of every robot of every world."""
    return ws.observe()


def value_home(ws: Worlds) -> np.ndarray:
    """Signed value of the collected boxes per world."""
    return np.where(ws.collected, ws.values, 0.0).sum(axis=1)


def resource_total(values: np.ndarray) -> np.ndarray:
    """V_res per world (trash excluded)."""
    return np.where(values > 0, values, 0.0).sum(axis=-1)


def worst_score(values: np.ndarray) -> np.ndarray:
    """The lowest score a layout allows: every trash box home, no resource."""
    return -100.0 * np.where(values < 0, -values, 0.0).sum(axis=-1) / resource_total(values)


def all_resources_home(ws: Worlds) -> np.ndarray:
    return np.all(ws.collected | ws.trash, axis=1)


def score(ws: Worlds, t_end: np.ndarray, max_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (S) per world: (efficiency term, time bonus)."""
    eff = 100.0 * value_home(ws) / resource_total(ws.values)
    bonus = np.where(all_resources_home(ws), TIME_BONUS * (1.0 - t_end / max_steps), 0.0)
    return eff, bonus


def rollout(policy: Callable[[np.ndarray], np.ndarray], layouts: list[Layout], arena: Arena,
            wait_steps: int, max_steps: int,
            worlds: Callable[[list[Layout], Arena, int], GatheringWorlds] = Worlds
            ) -> dict[str, np.ndarray | int]:
    """Run every layout's episode under ``policy`` (obs (W, R, 11) -> outputs (W, R, 2)).

    ``worlds`` builds the batched world (the production ``Worlds``; the tests and the bench pass
    the pymunk reference). Returns per world: score, efficiency, time_bonus, resources/trash
    home, escaped, nonfinite, and the total of world-steps simulated.
    """
    ws = worlds(layouts, arena, wait_steps)
    n_w = len(layouts)
    t_end = np.full(n_w, max_steps)
    nan = np.zeros(n_w, dtype=bool)
    escaped = np.zeros(n_w, dtype=bool)
    steps = 0
    for t in range(max_steps):
        if not ws.active.any():
            break
        out = policy(observe(ws))
        advance(ws, out)
        steps += int(ws.active.sum())
        bad_nan, bad_out = ws.faults()
        if not np.isfinite(out).all():  # a world with a non-finite output fails as a NaN state
            bad_nan = bad_nan | ~np.isfinite(out).all(axis=(1, 2))
        nan |= bad_nan & ws.active
        escaped |= bad_out & ws.active
        done = all_resources_home(ws) & ws.active
        t_end[done] = t + 1
        ws.active &= ~(done | nan | escaped)
    eff, bonus = score(ws, t_end, max_steps)
    failed = nan | escaped
    total = np.where(failed, worst_score(ws.values), eff + bonus)
    return {"score": total, "efficiency": np.where(failed, worst_score(ws.values), eff),
            "time_bonus": np.where(failed, 0.0, bonus),
            "resources_home": (ws.collected & ~ws.trash).sum(axis=1),
            "trash_home": (ws.collected & ws.trash).sum(axis=1),
            "escaped": escaped.astype(float), NONFINITE: nan.astype(float), "steps": steps}


class GatheringEnv(gymnasium.Env):
    """The whole team as one env: observation (R, 11) in [0, 1], action (R, 2) = sigmoid outputs.

    Reward per step = change of Eq. (S) (the efficiency term, plus the time bonus on the step
    the last resource arrives), so an episode's return is its score.
    """

    metadata = {"render_modes": []}

    def __init__(self, environment: int = 1, n_robots: int = 4, arena_size: float = 10.0,
                 wait_steps: int = 30, max_steps: int = 300,
                 objects: tuple[tuple[int, int], ...] | None = None) -> None:
        self.arena = Arena(arena_size, 0.5 * arena_size, 0.2 * arena_size)
        self.counts = objects if objects is not None else ENVIRONMENTS[environment]
        self.n_robots, self.wait_steps, self.max_steps = n_robots, wait_steps, max_steps
        self.observation_space = spaces.Box(0.0, 1.0, (n_robots, N_OBS), dtype=np.float64)
        self.action_space = spaces.Box(0.0, 1.0, (n_robots, 2), dtype=np.float64)
        self.ws: Worlds | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        layout = random_layout(self.np_random, self.arena, self.n_robots, self.counts)
        self.ws = Worlds([layout], self.arena, self.wait_steps)
        self.t, self.last = 0, 0.0
        return observe(self.ws)[0], {}

    def step(self, action):
        ws = self.ws
        action = np.asarray(action, dtype=np.float64)[None]
        advance(ws, action)
        self.t += 1
        nan, out = ws.faults()
        nan = nan | ~np.isfinite(action).all(axis=(1, 2))
        done = bool(all_resources_home(ws)[0])
        eff, bonus = score(ws, np.array([self.t]), self.max_steps)
        now = float(eff[0] + bonus[0])
        if nan[0] or out[0]:
            now = float(worst_score(ws.values)[0])
        reward, self.last = now - self.last, now
        terminated = done or bool(nan[0] or out[0])
        obs = np.clip(np.nan_to_num(observe(ws)[0]), 0.0, 1.0)
        info = {"score": now, "escaped": bool(out[0]), NONFINITE: bool(nan[0])}
        return obs, reward, terminated, self.t >= self.max_steps and not terminated, info

