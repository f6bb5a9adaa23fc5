"""Several batched controllers as one, stacked along the population axis (lockstep trials).

``replication.lockstep`` evaluates the populations of several trials in one batched call; this
module stacks their controllers. Only types whose forward pass is exactly row-separable are
registered (each individual's outputs are the same bits alone and stacked), so a type that is
not here makes the caller evaluate the populations one at a time.

:class:`~replication.nets.neat_compile.CompiledPopulation`: the slot axis is padded to the
widest population (zero weights, response 1, depth -1: slots ``forward`` never visits), which
leaves each genome's slots and links, and the order of the sums ``bincount`` forms per node,
as they were alone. Dropping rows (``StackedPopulation.take``, the CartPole simulator's
compaction) derives the kept rows' flat plan from the stack's (``FlatPlan.take``), each row's
terms in the same order.

:class:`~replication.nets.ctrnn.CTRNN` (GA and PSO on the robot-ball task): one matmul per
individual, so the stacked arrays give each the bits it has alone; ``CTRNN.take`` keeps the
kept individuals' states (the robot-ball rollout's compaction).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields, replace

import numpy as np

from replication.nets.ctrnn import CTRNN
from replication.nets.neat_compile import CompiledPopulation
from replication.nets.neat_forward import FlatPlan
from replication.protocols import BatchController


def concat_compiled(pops: Sequence[CompiledPopulation]) -> CompiledPopulation:
    """The genomes of ``pops`` in order as one CompiledPopulation (same inputs and outputs)."""
    if len({(p.n_inputs, p.n_outputs) for p in pops}) != 1:
        raise ValueError("populations to concatenate need the same numbers of inputs and outputs")
    n_slots = max(p.bias.shape[1] for p in pops)
    n_pop = sum(p.n_individuals for p in pops)

    def cat(name: str, slot_axes: int = 0, fill: float | int = 0) -> np.ndarray:
        """Field ``name`` of every population, its first ``slot_axes`` axes after the genome
        axis padded with ``fill`` to ``n_slots``."""
        first = getattr(pops[0], name)
        out = np.full((n_pop, *[n_slots] * slot_axes, *first.shape[1 + slot_axes:]), fill,
                      dtype=first.dtype)
        start = 0
        for pop in pops:
            arr = getattr(pop, name)
            out[(slice(start, start + len(arr)), *map(slice, arr.shape[1:1 + slot_axes]))] = arr
            start += len(arr)
        return out

    return CompiledPopulation(
        n_inputs=pops[0].n_inputs, n_outputs=pops[0].n_outputs, w_in=cat("w_in", 1),
        w_node=cat("w_node", 2), bias=cat("bias", 1), response=cat("response", 1, 1.0),
        act=cat("act", 1), depth=cat("depth", 1, -1), out_slot=cat("out_slot"),
        n_hidden=cat("n_hidden"), n_connections=cat("n_connections"),
        input_used=cat("input_used"))


def take_compiled(pop: CompiledPopulation, rows: np.ndarray) -> CompiledPopulation:
    """The genomes ``rows`` of ``pop`` (every array field is indexed by genome first)."""
    return replace(pop, **{f.name: getattr(pop, f.name)[rows] for f in fields(pop)
                           if isinstance(getattr(pop, f.name), np.ndarray)})


@dataclass(frozen=True)
class StackedPopulation:
    """Stacked populations as one controller that can drop rows (``take``), so a task may
    stop simulating individuals whose episodes are over (``tasks/classic_control/cartpole.py``)."""

    net: CompiledPopulation

    @property
    def n_individuals(self) -> int:
        """Genomes of all populations."""
        return self.net.n_individuals

    def reset(self, n_episodes: int, rng: np.random.Generator | None) -> None:
        """Stateless (``BatchController`` protocol)."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Raw outputs (``BatchController`` protocol); row i's do not depend on the others."""
        return self.net.forward(obs)

    def take(self, rows: np.ndarray) -> StackedRows:
        """The rows ``rows`` only (ascending), their outputs unchanged."""
        rows = np.asarray(rows)
        return StackedRows(self.net, rows, {e: plan.take(rows) for e, plan
                                            in self.net.__dict__.get("_plans", {}).items()})


@dataclass(frozen=True)
class StackedRows:
    """Rows ``rows`` of a stacked population, evaluated through flat plans derived from the
    stack's (``FlatPlan.take``: no dense arrays indexed, no plan rebuilt), so that a task can
    drop finished rows often. ``plans``: episodes -> plan of these rows."""

    net: CompiledPopulation
    rows: np.ndarray
    plans: dict[int, FlatPlan]

    @property
    def n_individuals(self) -> int:
        """Genomes kept."""
        return len(self.rows)

    def reset(self, n_episodes: int, rng: np.random.Generator | None) -> None:
        """Stateless (``BatchController`` protocol)."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Raw outputs of the kept rows, the bits the whole stack gives them."""
        n_ep = np.shape(obs)[1]
        if n_ep not in self.plans:
            self.plans[n_ep] = take_compiled(self.net, self.rows)._plan(n_ep)
        return self.plans[n_ep].forward(obs)

    def take(self, rows: np.ndarray) -> StackedRows:
        """The rows ``rows`` (ascending) of these."""
        rows = np.asarray(rows)
        return StackedRows(self.net, self.rows[rows],
                           {e: plan.take(rows) for e, plan in self.plans.items()})


#: controller type -> how to stack several of it (exactly row-separable types only)
CONCAT: dict[type, Callable[[Sequence], BatchController]] = {
    CompiledPopulation: lambda pops: StackedPopulation(concat_compiled(pops)),
    CTRNN: CTRNN.stacked}


def concat_controllers(controllers: Sequence[BatchController]) -> BatchController | None:
    """The controllers stacked along the population axis, or ``None`` if they cannot be."""
    kinds = {type(c) for c in controllers}
    if len(kinds) != 1 or next(iter(kinds)) not in CONCAT:
        return None
    return CONCAT[next(iter(kinds))](controllers)
