"""The protocol every method of the trial runner implements: ask/tell with explicit state.

A trial drives a method one generation at a time (``replication/trial.py``)::

    algo = Method.create(setup, rng)          # or Method.from_state(setup, checkpoint)
    while budget left and not algo.finished:
        controller = algo.ask()               # a batched controller (tasks/base.BatchController)
        fitness = task.evaluate(controller, ...).fitness     # shape (controller.n_individuals,)
        stats = algo.tell(fitness)            # GenerationStats: one row of the trial log
        checkpoint(algo.state_dict())         # picklable; from_state continues bit for bit

Higher fitness is better everywhere (adapters flip the sign at a minimiser's boundary). Every
random number comes from the ``numpy.random.Generator`` given to ``create`` (a method that
needs another library's RNG, such as neat-python's ``random`` or pycma's sampler, owns that
state and checkpoints it). A method declares its parameters as a JSON schema
(``params_schema``, unknown keys rejected), may check more in :meth:`Algorithm.check`, and
declares how many individuals a generation evaluates (:meth:`Algorithm.individuals`).
A "generation" is one ask/tell round; its meaning is the method's (for EANT2, one round of
CMA-ES iterations), and it must say so in its docstring.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from replication.protocols import BatchController


@dataclass(frozen=True)
class Setup:
    """What a method needs besides its RNG: validated parameters, I/O sizes, its study folder."""

    params: Mapping[str, Any]
    n_inputs: int
    n_outputs: int
    base_dir: Path  # the study folder: files named in params (INIs) are relative to it
    max_generations: int | None = None  # the trial's generation budget (for schedules over a run)


@dataclass
class GenerationStats:
    """One generation as the trial log records it; method-specific fields may be ``None``."""

    best: float
    mean: float
    std: float
    best_nodes: int | None = None
    best_connections: int | None = None
    n_species: int | None = None
    solved: bool = False
    extra: dict[str, float | int | None] = field(default_factory=dict)  # Algorithm.extra_columns


class Algorithm(ABC):
    """A method of the runner (see the module docstring)."""

    #: registry name (``method:`` in a study config)
    name: ClassVar[str]
    #: JSON schema of ``method_params`` (an object schema with ``additionalProperties: false``)
    params_schema: ClassVar[dict]
    #: log columns after the common ones, filled from ``GenerationStats.extra``
    extra_columns: ClassVar[tuple[str, ...]] = ()

    generation: int

    @classmethod  # noqa: B027  (an optional hook: methods without extra checks inherit it)
    def check(cls, params: Mapping[str, Any], base_dir: Path) -> None:
        """Checks beyond the schema (files, value combinations); raise ``ValueError`` naming the key."""

    @classmethod
    def io_sizes(cls, params: Mapping[str, Any], base_dir: Path) -> tuple[int, int] | None:
        """(inputs, outputs) the parameters fix, checked against the task's sizes; else ``None``."""
        return None

    @classmethod
    def fingerprint_data(cls, params: Mapping[str, Any], base_dir: Path) -> str:
        """Text that determines a trial besides ``params`` themselves (e.g. an INI's contents)."""
        return ""

    @classmethod
    @abstractmethod
    def individuals(cls, setup: Setup) -> int | None:
        """Individuals each generation evaluates (every ``ask``'s ``n_individuals``), from the
        parameters alone, so a budget's cost is counted without building the method; ``None``
        where the number varies from generation to generation."""

    @classmethod
    @abstractmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> Algorithm:
        """A fresh run whose randomness all comes from ``rng``."""

    @classmethod
    @abstractmethod
    def from_state(cls, setup: Setup, state: dict) -> Algorithm:
        """Rebuild from :meth:`state_dict`; the run continues bit for bit."""

    @abstractmethod
    def ask(self) -> BatchController:
        """The population to evaluate now, as a batched controller."""

    @abstractmethod
    def tell(self, fitness: np.ndarray) -> GenerationStats:
        """Fitness (one finite value per individual of the last ``ask``); advance one generation."""

    @abstractmethod
    def state_dict(self) -> dict:
        """Picklable state (no library config objects that pickling would change)."""

    @abstractmethod
    def champion(self) -> dict:
        """The best individual so far as JSON-able data: at least ``fitness``, ``nodes`` and
        ``connections`` (``nodes`` counts hidden plus output neurons), plus what rebuilds it."""

    @abstractmethod
    def champion_controller(self) -> BatchController:
        """The champion as a batched controller of one individual (for test episodes)."""

    @property
    def finished(self) -> bool:
        """True when the method has stopped by its own rule (converged, its own budget)."""
        return False

    def summary(self) -> dict:
        """Method-specific counters for the trial's JSON summary (JSON-able)."""
        return {}

    def artifacts(self) -> dict[str, bytes]:
        """Extra deterministic files of a finished trial: suffix (e.g. ``.genome.pkl``) -> bytes."""
        return {}


def check_fitness(fitness: Any, n: int) -> np.ndarray:
    """``fitness`` as a float64 vector of length ``n`` with finite values, else ``ValueError``."""
    fit = np.asarray(fitness, dtype=np.float64)
    if fit.shape != (n,) or not np.all(np.isfinite(fit)):
        raise ValueError(f"need {n} finite fitness values, got shape {fit.shape}")
    return fit
