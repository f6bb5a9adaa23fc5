"""The controller protocol between methods and tasks, owned by neither side.

A method's ``ask`` returns a :class:`BatchController`: a population of controllers evaluated
together. It maps a batch of observations ``(P, E, n_obs)`` (P individuals, E episodes) to raw
network outputs ``(P, E, n_out)``; the task turns outputs into actions, so the same compiled
population serves every task. ``reset`` is called at the start of each batch of episodes, so
stateful input pipelines (an echo state network, random extra inputs) start from their seed.

A task may use the optional capabilities declared below, and only through these declarations
(``isinstance`` against the runtime-checkable protocol, never ``hasattr``):

- :class:`RowSelectable`: ``take(rows)`` gives the controller of the individuals ``rows``
  only, so a task can stop computing individuals whose episodes have all ended (CartPole);
- :class:`EpisodeResettable`: ``reset_where(mask)`` zeroes the state of the episodes where
  ``mask`` is true, so a recurrent controller starts a new snapshot fresh (robot-ball).

:class:`GatheringWorlds` is the interface between the gathering rollout and its worlds (the
production world and the pymunk reference).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class BatchController(Protocol):
    """A population of controllers evaluated together."""

    n_individuals: int

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        """Start ``n_episodes`` fresh episodes per individual."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Map observations ``(P, E, n_obs)`` to raw outputs ``(P, E, n_out)``."""


@runtime_checkable
class RowSelectable(BatchController, Protocol):
    """A controller that can drop individuals: row ``i`` of ``take(rows)`` is individual
    ``rows[i]``, with the same outputs (and state) it would have had in the whole population."""

    def take(self, rows: np.ndarray) -> RowSelectable:
        """The controller of the individuals ``rows`` only."""


@runtime_checkable
class EpisodeResettable(BatchController, Protocol):
    """A stateful controller whose episodes can be restarted one by one."""

    def reset_where(self, mask: np.ndarray) -> None:
        """Zero the state of the episodes where ``mask`` ``(P, E)`` is true."""


class GatheringWorlds(Protocol):
    """A batch of gathering worlds as the gathering rollout drives it (``tasks/gathering/env``):
    the production world and the pymunk reference both provide it, so one rollout plays either."""

    active: np.ndarray
    collected: np.ndarray
    trash: np.ndarray
    values: np.ndarray

    def advance(self, wheels: np.ndarray) -> None:
        """One control step of every active world from wheel commands (W, R, 2) in [-1, 1]."""

    def observe(self) -> np.ndarray:
        """Sensor readings (W, R, 11)."""

    def faults(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: a non-finite state; a body outside the walls."""
