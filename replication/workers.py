"""Spreading a batched evaluation over processes: contiguous blocks of individuals per worker.

The number of workers comes from the environment variable ``REPLICATION_WORKERS`` (default 1),
not from a trial's configuration: it changes how fast a trial runs, never its bytes, so it must
not enter the trial's fingerprint. A task splits its population into contiguous blocks
(:func:`blocks`), gives each block a copy of the controller restricted to its individuals
(:func:`take_individuals`, picklable), and runs the blocks with :func:`map_blocks`: block 0 in
the calling process, each other one in a worker process of its own that exits after it. Every block keeps its own per-step
network batch. Results are byte-identical for any number of workers as long as individuals do
not interact (each one's worlds and network outputs depend on its own inputs only);
``tests/test_gathering_workers.py`` compares 1 and 2 workers.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection
from typing import Any

import numpy as np

from replication.protocols import BatchController

ENV_VAR = "REPLICATION_WORKERS"


def workers_from_env() -> int:
    """``REPLICATION_WORKERS`` as a positive integer (1 when unset); ``ValueError`` otherwise."""
    raw = os.environ.get(ENV_VAR, "1").strip() or "1"
    try:
        n = int(raw)
    except ValueError:
        n = 0
    if n < 1:
        raise ValueError(f"{ENV_VAR}: must be an integer >= 1, got {raw!r}")
    return n


def blocks(n_individuals: int, n_workers: int) -> list[tuple[int, int]]:
    """Contiguous ``(lo, hi)`` ranges of individuals, as even as possible, none empty."""
    edges = np.linspace(0, n_individuals, min(n_workers, n_individuals) + 1).round().astype(int)
    return [(int(lo), int(hi)) for lo, hi in zip(edges[:-1], edges[1:])]


class PaddedSlice:
    """Individuals ``lo:hi`` of any batched controller: the others get zero inputs, their outputs
    are dropped. Correct for every controller whose individuals are independent; used when the
    controller cannot be sliced (:func:`take_individuals`)."""

    def __init__(self, inner: BatchController, lo: int, hi: int) -> None:
        self.inner, self.lo, self.hi = inner, lo, hi
        self.n_individuals = hi - lo

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        """The caller resets the full controller before slicing it; nothing to do here."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        full = np.zeros((self.inner.n_individuals,) + obs.shape[1:])
        full[self.lo:self.hi] = obs
        return np.asarray(self.inner(full))[self.lo:self.hi]


def take_individuals(controller: BatchController, lo: int, hi: int) -> BatchController:
    """The controller of individuals ``lo:hi`` (the controller itself when that is all of them).

    A dataclass whose array fields all lead with the individual axis (SANE's
    ``LayeredPopulation``, NEAT's ``CompiledPopulation``) is sliced field by field; any other
    controller is wrapped in :class:`PaddedSlice`.
    """
    n = controller.n_individuals
    if (lo, hi) == (0, n):
        return controller
    if dataclasses.is_dataclass(controller):
        arrays = {f.name: getattr(controller, f.name) for f in dataclasses.fields(controller)
                  if isinstance(getattr(controller, f.name), np.ndarray)}
        if arrays and all(a.ndim > 0 and a.shape[0] == n for a in arrays.values()):
            return dataclasses.replace(controller, **{k: a[lo:hi].copy() for k, a in arrays.items()})
    return PaddedSlice(controller, lo, hi)


def _context() -> multiprocessing.context.BaseContext:
    """'fork' where the platform has it (no re-import per call), else 'spawn'."""
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def _child(fn: Callable[..., Any], job: tuple, reader: Connection, writer: Connection) -> None:
    """Worker process: run one block, send ``("ok", result)`` or ``("error", message)``, exit."""
    reader.close()  # only the parent reads: if it dies, the send fails instead of blocking
    try:
        out: tuple[str, Any] = ("ok", fn(*job))
    except Exception as e:  # reported by the parent, which raises
        out = ("error", f"{type(e).__name__}: {e}")
    try:
        writer.send(out)
    except BrokenPipeError:  # the parent is gone (a killed trial): nothing to report to
        pass
    writer.close()


def map_blocks(fn: Callable[..., Any], jobs: Sequence[tuple]) -> list[Any]:
    """``[fn(*job) for job in jobs]``, the first job here and each other one in its own process.

    A worker process lives for one block and then exits, so a trial killed mid-evaluation
    leaves no process behind for longer than one block; on an error here the workers are
    terminated. A failed worker raises ``RuntimeError`` with its message.
    """
    if len(jobs) == 1:
        return [fn(*jobs[0])]
    ctx = _context()
    started: list[tuple[multiprocessing.process.BaseProcess, Connection]] = []
    results: list[Any] = []
    try:
        for job in jobs[1:]:
            reader, writer = ctx.Pipe(duplex=False)
            proc = ctx.Process(target=_child, args=(fn, job, reader, writer), daemon=True)
            proc.start()
            writer.close()
            started.append((proc, reader))
        results.append(fn(*jobs[0]))
        for proc, reader in started:
            try:
                status, value = reader.recv()
            except EOFError:
                proc.join()
                raise RuntimeError(f"worker process {proc.pid} died (exit code {proc.exitcode})") from None
            if status != "ok":
                raise RuntimeError(f"worker process {proc.pid} failed: {value}")
            results.append(value)
        return results
    finally:  # after a success the workers have sent and are exiting; after an error, stop them
        for proc, reader in started:
            reader.close()
            proc.join(timeout=5.0 if len(results) == len(jobs) else 0.0)
            if proc.is_alive():
                proc.terminate()
                proc.join()
