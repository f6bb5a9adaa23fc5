"""A job's seeds stepped in lockstep: one batched evaluation per generation for all of them.

A CartPole generation of one NEAT population is a few milliseconds of numpy work spread over
500 Python-level steps, so its cost is per-step overhead, not arithmetic. Stepping the
populations of a job's seeds together (their controllers stacked along the population axis,
``replication.nets.concat``) pays that overhead once per step for all of them.

Each seed stays its own :class:`~replication.trial.Trial`: its own method state, RNG streams,
checkpoint, log and summary, written by the same code as :func:`~replication.trial.run_trial`
writes them, so its files are byte-identical to a run alone (``tests/test_lockstep.py``). Per
step, the unfinished trials (a resumed one may be at another generation: each draws from its
own generation's stream) ask, are evaluated by the task's ``evaluate_many`` in one call, and
tell; a trial that is solved or out of budget writes its files and drops out. Where
``evaluate_many`` is missing (tasks without it, input schemes, which draw random inputs for
the whole batch) the seeds run one after another; where the controllers cannot be stacked
exactly, each population of the step is evaluated on its own.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from replication.nets.concat import concat_controllers
from replication.trial import Trial, run_trial, task_kwargs

if TYPE_CHECKING:
    from replication.config import Condition


def lockstep_capable(cond: Condition) -> bool:
    """The condition's trials can share an evaluation: the task is row-separable, no input scheme."""
    return cond.task_spec.evaluate_many is not None and not cond.inputs


def _step(cond: Condition, trials: Sequence[Trial]) -> None:
    """One generation of each trial, their populations evaluated in one batched call."""
    controllers = [t.ask() for t in trials]
    t0 = time.perf_counter()
    batch = concat_controllers(controllers) if len(trials) > 1 else None
    if batch is None:
        evs, seconds = [], []
        for t, c in zip(trials, controllers):
            t0 = time.perf_counter()
            evs.append(t.evaluate(c, t.eval_rng(), cond.episodes))
            seconds.append(time.perf_counter() - t0)
    else:
        sizes = [c.n_individuals for c in controllers]
        evs = cond.task_spec.evaluate_many(
            batch, sizes, [t.eval_rng() for t in trials], n_episodes=cond.episodes,
            **task_kwargs(cond))
        shared = time.perf_counter() - t0  # stacking included: split by rows
        seconds = [shared * n / sum(sizes) for n in sizes]
    for t, ev, sec in zip(trials, evs, seconds):
        t.tell(ev, sec)


def run_trials_lockstep(cond: Condition, seeds: Sequence[int], out_dir: Path,
                        log: Callable[[str], None] | None = None) -> list[dict]:
    """Run (resume, or reuse) the trials of ``seeds`` in lockstep; their summaries in order."""
    trials = [Trial(cond, seed, out_dir, log) for seed in seeds]
    live = list(trials)
    while live:
        for t in live:
            if not t.running:
                t.finish()  # written as soon as done: a later kill cannot lose it
        live = [t for t in live if t.running]
        if live:
            _step(cond, live)
    return [t.finish() for t in trials]


def run_trials(cond: Condition, seeds: Sequence[int], out_dir: Path,
               log: Callable[[str], None] | None = None) -> list[dict]:
    """The trials of ``seeds``: in lockstep where the condition allows it, else one by one."""
    if len(seeds) > 1 and lockstep_capable(cond):
        return run_trials_lockstep(cond, seeds, out_dir, log)
    return [run_trial(cond, seed, out_dir, log) for seed in seeds]
