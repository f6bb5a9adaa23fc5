"""``replication/RobotBall-v0``: one robot-ball world as a gymnasium env (one row of Algorithm 4).

An episode is one row of ``snapshots`` snapshots: reward 1 for each target touch (the robot is
then set to the next snapshot), and exp(-k d) when the row ends by a collision or the step
limit (terminated). Observation: [IR reading, PU output k(a - b)]; action: the two motor
signals in [-1, 1] (left, right). Uses the batched physics with one world.
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces

from replication.tasks import env_id
from replication.tasks.robot_ball import physics as ph

ENV_ID = env_id(f"{__name__}:RobotBallEnv")


class RobotBallEnv(gymnasium.Env):
    """One Jarsim arena; randomness only from the seed given to ``reset``."""

    metadata = {"render_modes": []}

    def __init__(self, snapshots: int = 10, max_steps: int = 2000, world: ph.World | None = None) -> None:
        self.world = world or ph.World()
        self.snapshots, self.max_steps = snapshots, max_steps
        g = abs(self.world.pu_gain)
        self.observation_space = spaces.Box(np.array([0.0, -g], np.float32), np.array([1.0, g], np.float32))
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def _start(self) -> None:
        snap = ph.draw_snapshots(self.np_random, 1, self.world)
        self.r, self.b = ph.robot_from(snap), ph.balls_from(snap)
        self.t = 0

    def _obs(self) -> np.ndarray:
        ir = ph.ir_reading(self.r, self.b["x"], self.b["y"], self.world,
                           self.np_random.standard_normal(1))
        pu = ph.pu_reading(self.r, self.world)
        return np.clip(np.array([ir[0], pu[0]], dtype=np.float32),
                       self.observation_space.low, self.observation_space.high)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.j = 0
        self._start()
        return self._obs(), {}

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(2), -1.0, 1.0)
        ph.robot_step(self.r, a[:1], a[1:], self.world)
        ph.balls_step(self.b, self.world)
        self.t += 1
        touched, collided = ph.contacts(self.r, self.b, self.world)
        reward, terminated = 0.0, False
        if touched[0]:
            reward, self.j = 1.0, self.j + 1
            terminated = self.j >= self.snapshots
            if not terminated:
                self._start()
        elif collided[0] or self.t >= self.max_steps:
            reward = float(np.exp(-self.world.k * np.hypot(self.r["x"][0], self.r["y"][0])))
            terminated = True
        return self._obs(), reward, terminated, False, {"snapshot": self.j, "collided": bool(collided[0])}

