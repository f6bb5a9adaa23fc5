"""One seeded trial: (study, condition, seed) -> per-generation log, champion, checkpoint, resume.

The runner knows no method and no task: it takes the condition's method from the registry
(``replication.algorithms``, the ask/tell protocol of ``algorithms/base.py``) and its task
(``replication.tasks``, a batched ``evaluate``), and loops ``ask`` -> evaluate -> ``tell`` until
the task is solved, the method stops by its own rule, or the budget (generations, fitness
evaluations) is spent.

Every random number of a trial comes from ``numpy.random.SeedSequence`` of (study, condition,
seed) through fixed spawn keys: the method's generator (neat-python's ``random`` state is seeded
from it), the input scheme (the ESN's weights), each generation's episodes, the champion's test
episodes. A generation's episodes are a function of (trial, generation) only, so a resumed trial
draws what an uninterrupted one drew.

Outputs in ``out_dir`` (written atomically: a temporary file, then ``os.replace``):

    seed_<s>.csv          generation, evaluations, steps, best, mean, std, best_nodes,
                          best_connections, n_species, then the method's extra columns
                          (deterministic: same seed, same bytes; empty cells where a method
                          has no such quantity)
    seed_<s>.json         the trial's summary and its champion, the sha256 of each of the
                          other deterministic files (``files``) and of its own canonical JSON
                          (``digest``; ``replication.integrity``)           (deterministic)
    seed_<s><suffix>      the method's artifacts, e.g. ``.genome.pkl``     (deterministic)
    seed_<s>.timing.csv   wall seconds per generation: its ask, evaluation and tell (in
                          lockstep, the trial's share of the shared evaluation, by rows);
                          kept apart: wall time is not reproducible
    seed_<s>.ckpt.pkl     checkpoint, at most every ``CHECKPOINT_SECONDS`` of wall time (env
                          ``REPLICATION_CHECKPOINT_SECONDS``; 0: each generation); removed
                          when the trial ends

A finished trial is reused only if its recorded fingerprint equals the condition's, which
covers the budget, the parameters, the method's files and the code of the modules it runs, and
its summary and the files it records match their digests; a truncated, edited or missing file
reruns the trial, and the log names it. An unreadable checkpoint (random bytes, truncated, a
pickle of something else) is named in a warning and the trial starts afresh.

A generation's bookkeeping (log row, checkpoint, message, fault injection) lives in
:class:`Trial`; :func:`run_trial` drives one, ``replication.lockstep`` drives a job's seeds
together with one batched evaluation per step, writing the same bytes per seed.
"""

from __future__ import annotations

import csv
import hashlib
import importlib
import io
import json
import os
import pickle
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from replication.algorithms.base import Algorithm, Setup
from replication.atomic import atomic_write
from replication.integrity import FILES_KEY, IntegrityError, read_json, sealed, sha256_bytes, summary_problem
from replication.protocols import BatchController
from replication.tasks.base import Evaluation

if TYPE_CHECKING:
    from replication.config import Condition

LOG_COLUMNS = ("generation", "evaluations", "steps", "best", "mean", "std", "best_nodes",
               "best_connections", "n_species")
CHECKPOINT_VERSION = 3
#: a checkpoint file: this line, the sha256 of the pickle that follows (hex) and a newline, then
#: the pickle: a truncated, edited or re-pickled checkpoint is recognised before it is unpickled
CHECKPOINT_MAGIC = b"replication checkpoint v3\n"
CHECKPOINT_KEYS = frozenset({"version", "trial", "algo", "rows", "timing", "totals", "solved"})
STREAM_METHOD, STREAM_INPUTS, STREAM_EVAL, STREAM_TEST = 0, 1, 2, 3
INPUTS_MODULE = "replication.inputs"
#: set to a generation number, the trial kills itself (SIGKILL) right after that generation's
#: checkpoint: how the tests kill a real process at a known point
KILL_ENV = "REPLICATION_KILL_AFTER_GENERATION"
#: seconds of wall time between a trial's checkpoints (default ``CHECKPOINT_SECONDS``; 0: every
#: generation, as the tests run). Pickling a population costs as much as a generation's
#: reproduction at 500 inputs; a killed trial redoes at most this much, to the same bytes.
CHECKPOINT_ENV = "REPLICATION_CHECKPOINT_SECONDS"
CHECKPOINT_SECONDS = 10.0
Evaluator = Callable[[BatchController, np.random.Generator, int], Evaluation]
#: a trial's seed is an integer in [0, SEED_LIMIT): one word of its SeedSequence, and the
#: ``seed_<s>`` of its file names stays short
SEED_LIMIT = 2**63


def checkpoint_seconds() -> float:
    """Seconds between checkpoints: ``$REPLICATION_CHECKPOINT_SECONDS``, else the default."""
    text = os.environ.get(CHECKPOINT_ENV)
    if text is None:
        return CHECKPOINT_SECONDS
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not value >= 0.0:
        raise ValueError(f"{CHECKPOINT_ENV} must be a number of seconds >= 0, got {text!r}")
    return value


def seed_sequence(study: str, condition: str, seed: int) -> np.random.SeedSequence:
    """The root SeedSequence of a trial; strings enter through a stable hash (not ``hash``)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < SEED_LIMIT:
        raise ValueError(f"seed must be a non-negative integer below 2**63, got {seed!r}")
    words = [int.from_bytes(hashlib.sha256(s.encode()).digest()[:8], "little")
             for s in (study, condition)]
    return np.random.SeedSequence([*words, int(seed)])


def stream(root: np.random.SeedSequence, *key: int) -> np.random.Generator:
    """The generator of the named sub-stream ``key`` of a trial."""
    return np.random.default_rng(np.random.SeedSequence(root.entropy, spawn_key=tuple(key)))


def n_controller_inputs(cond: Condition) -> int:
    """Inputs the method's networks get: the input scheme's width, else the task's observation."""
    return int(cond.inputs["n_inputs"]) if cond.inputs else cond.task_spec.n_obs


def task_kwargs(cond: Condition) -> dict:
    """Keyword arguments of the task's evaluate: its parameters, ``max_steps`` if the budget sets it."""
    kwargs = dict(cond.task_params)
    if cond.max_steps is not None:
        kwargs["max_steps"] = cond.max_steps
    return kwargs


def make_evaluator(cond: Condition, root: np.random.SeedSequence) -> Evaluator:
    """``evaluate(controller, rng, n_episodes) -> Evaluation`` for the condition's task and inputs."""
    task = cond.task_spec
    kwargs = task_kwargs(cond)

    def run(ctrl: BatchController, rng: np.random.Generator, n_episodes: int) -> Evaluation:
        return task.evaluate(ctrl, rng, n_episodes=n_episodes, **kwargs)

    if not cond.inputs:
        return run
    # imported by name, not statement: the input pipeline is code of the trials that use one
    # only, and enters their fingerprint through ``Condition.code_modules``
    inputs = importlib.import_module(INPUTS_MODULE)
    spec = dict(cond.inputs)
    scheme = inputs.make_input_scheme(spec.pop("scheme"), task.n_obs, spec.pop("n_inputs"),
                                      stream(root, STREAM_INPUTS), **spec)
    return lambda ctrl, rng, n_episodes: run(inputs.pipeline(scheme, ctrl), rng, n_episodes)


def make_setup(cond: Condition) -> Setup:
    """The :class:`Setup` of the condition's method."""
    return Setup(params=cond.method_params, n_inputs=n_controller_inputs(cond),
                 n_outputs=cond.task_spec.n_out, base_dir=Path(cond.base_dir),
                 max_generations=cond.max_generations)


@dataclass(frozen=True)
class TrialPaths:
    """Where a trial's files live."""

    out_dir: Path
    seed: int

    def __getattr__(self, name: str) -> Path:
        suffix = {"log": ".csv", "champion": ".json", "genome": ".genome.pkl",
                  "timing": ".timing.csv", "checkpoint": ".ckpt.pkl"}.get(name)
        if suffix is None:
            raise AttributeError(name)
        return self.with_suffix(suffix)

    def with_suffix(self, suffix: str) -> Path:
        """The trial's file ``seed_<s><suffix>``."""
        return self.out_dir / f"seed_{self.seed}{suffix}"


def _csv(rows: list[tuple], header: tuple[str, ...]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows([repr(v) if isinstance(v, float) else v for v in row] for row in rows)
    return buf.getvalue()


def log_columns(cond: Condition) -> tuple[str, ...]:
    """The columns of a trial's log: common ones, the method's extras, the task's counters."""
    return LOG_COLUMNS + cond.method_class.extra_columns + cond.task_spec.counters


def _row(gen: int, totals: list[int], stats, extra_columns: tuple[str, ...],
         counts: tuple[int, ...]) -> tuple:
    """One log row: the common columns, the method's extra ones (``None`` -> empty cell), then
    the task's failure counts of this generation."""
    unknown = set(stats.extra) - set(extra_columns)
    if unknown:
        raise ValueError(f"GenerationStats.extra has undeclared columns {sorted(unknown)}")
    return (gen, totals[0], totals[1], stats.best, stats.mean, stats.std, stats.best_nodes,
            stats.best_connections, stats.n_species, *(stats.extra.get(c) for c in extra_columns),
            *counts)


class Trial:
    """One trial between generations: its method, RNG streams, log rows and files.

    :func:`run_trial` drives one trial; ``replication.lockstep`` drives several in lockstep
    (one batched evaluation per step). Both call :meth:`ask`, evaluate on :meth:`eval_rng`,
    then :meth:`tell`, which does all of a generation's bookkeeping (log row, checkpoint,
    message, fault injection), so a trial's files do not depend on who drives it.
    """

    def __init__(self, cond: Condition, seed: int, out_dir: Path,
                 log: Callable[[str], None] | None = None) -> None:
        """Open the trial: ``summary`` is set if it finished already, else it is (re)started."""
        self.cond, self.seed, self.paths = cond, seed, TrialPaths(Path(out_dir), seed)
        self.log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
        self.tag = f"[{cond.study}/{cond.name} seed {seed}]"
        self.summary: dict | None = None
        fingerprint = cond.fingerprint
        if self.paths.champion.is_file():
            self.summary = self._reusable(fingerprint)
            if self.summary is not None:
                return
        self.root = seed_sequence(cond.study, cond.name, seed)
        self.method, self.counters = cond.method_class, cond.task_spec.counters
        self.evaluate = make_evaluator(cond, self.root)
        self._key = (cond.study, cond.name, seed, fingerprint)
        self._checkpointed = time.perf_counter()
        self._every = checkpoint_seconds()
        ck = self._checkpoint()
        algo = None if ck is None else self._resumed(ck)
        if algo is not None:
            self.algo = algo
            self.rows, self.timing, self.totals = ck["rows"], ck["timing"], ck["totals"]
            self.solved = ck["solved"]
            self.log(f"{self.tag} resuming at generation {self.algo.generation}")
        else:
            self.algo = self.method.create(make_setup(cond), stream(self.root, STREAM_METHOD))
            self.rows, self.timing, self.totals, self.solved = [], [], [0, 0], False

    def _reusable(self, fingerprint: str) -> dict | None:
        """The finished trial's summary if it is of this fingerprint and it and every file it
        records match their digests; else ``None``, and the log says why the trial reruns."""
        try:
            done = read_json(self.paths.champion)
        except IntegrityError as exc:
            self.log(f"{self.tag} {exc}: rerunning")
            return None
        if isinstance(done, dict) and done.get("fingerprint") != fingerprint:
            self.log(f"{self.tag} config or code changed since the last run: rerunning")
            return None
        problem = summary_problem(done, self.paths.out_dir)
        if problem is not None:
            self.log(f"{self.tag} {self.paths.champion}: {problem}: rerunning")
            return None
        return done

    def _resumed(self, ck: dict) -> Algorithm | None:
        """The method rebuilt from a checkpoint whose parts agree (its log rows, timings and
        totals are those of the generations its method state has done); else ``None`` and a
        warning naming the file: the trial starts afresh."""
        path = self.paths.checkpoint
        try:
            algo = self.method.from_state(make_setup(self.cond), ck["algo"])
            problem = checkpoint_problem(ck, algo.generation)
            if problem is None and isinstance(ck["algo"], dict):
                # a method that defaults a missing field would resume another run
                missing = sorted(set(algo.state_dict()) - set(ck["algo"]))
                problem = f"its method state lacks {missing}" if missing else None
        except Exception as exc:  # noqa: BLE001 - a field missing or of another type: any error
            problem = f"its method state does not load ({type(exc).__name__}: {exc})"
        if problem is not None:
            self.log(f"{self.tag} warning: {path} is not a consistent checkpoint ({problem}): "
                     "starting afresh".replace("\n", " "))
            return None
        return algo

    def _checkpoint(self) -> dict | None:
        """The trial's checkpoint, or ``None`` (no file; unsealed or not matching its seal,
        unreadable, of something else, or of another config or code: a warning naming the
        file, and the trial starts afresh)."""
        path = self.paths.checkpoint
        if not path.is_file():
            return None
        try:
            ck = pickle.loads(unseal_checkpoint(path.read_bytes()))
        except Exception as exc:  # noqa: BLE001 - random bytes, truncated, a class gone: any error
            self.log(f"{self.tag} warning: {path} is not a readable checkpoint "
                     f"({type(exc).__name__}: {exc}): starting afresh")
            return None
        if not isinstance(ck, dict) or not CHECKPOINT_KEYS <= ck.keys():
            self.log(f"{self.tag} warning: {path} holds a {type(ck).__name__}, not a checkpoint "
                     "of this runner: starting afresh")
            return None
        if ck["version"] != CHECKPOINT_VERSION or ck["trial"] != self._key:
            self.log(f"{self.tag} warning: {path} is a checkpoint of another config or code: "
                     "starting afresh")
            return None
        return ck

    @property
    def running(self) -> bool:
        """Not finished: unsolved, the method goes on, generations and evaluations are left."""
        budget = self.cond.max_evaluations
        return (self.summary is None and not self.solved and not self.algo.finished
                and self.algo.generation < self.cond.max_generations
                and (budget is None or self.totals[0] < budget))

    def ask(self) -> BatchController:
        """The population of the next generation (its time is counted to the generation)."""
        t0 = time.perf_counter()
        self._controller = self.algo.ask()
        self._spent = time.perf_counter() - t0
        return self._controller

    def eval_rng(self) -> np.random.Generator:
        """The episodes' stream of the current generation (a function of trial and generation)."""
        return stream(self.root, STREAM_EVAL, self.algo.generation)

    def tell(self, ev: Evaluation, eval_seconds: float) -> None:
        """Close the generation: method update, log row, checkpoint, message, fault injection.

        ``eval_seconds``: the wall time of this trial's evaluation (in lockstep, its share of
        the shared one); the generation's time is that plus its own ``ask`` and ``tell``.
        """
        t0 = time.perf_counter()
        cond, gen, totals = self.cond, self.algo.generation, self.totals
        stats = self.algo.tell(ev.fitness)
        totals[0] += self._controller.n_individuals * cond.episodes
        totals[1] += int(ev.steps)
        counts = tuple(int(np.sum(ev.terms[c])) for c in self.counters)
        self.rows.append(_row(gen, totals, stats, self.method.extra_columns, counts))
        self.timing.append((gen, self._spent + eval_seconds + time.perf_counter() - t0))
        self.solved = bool(stats.solved)
        kill = os.environ.get(KILL_ENV) == str(gen)
        if kill or time.perf_counter() - self._checkpointed >= self._every:
            ck = {"version": CHECKPOINT_VERSION, "trial": self._key,
                  "algo": self.algo.state_dict(), "rows": self.rows, "timing": self.timing,
                  "totals": totals, "solved": self.solved}
            atomic_write(self.paths.checkpoint, seal_checkpoint(pickle.dumps(ck, protocol=5)))
            self._checkpointed = time.perf_counter()
        species = "" if stats.n_species is None else f" species {stats.n_species}"
        self.log(f"{self.tag} gen {gen} evals {totals[0]} best {stats.best:.3f} "
                 f"mean {stats.mean:.3f}{species} ({self.timing[-1][1]:.2f} s)")
        if kill:  # fault injection: the tests' real SIGKILL
            os.kill(os.getpid(), signal.SIGKILL)

    def finish(self) -> dict:
        """Write the trial's files (once) and return its summary."""
        if self.summary is None:
            self.summary = _finish(self.cond, self.seed, self.paths, self.algo, self.rows,
                                   self.timing, self.solved, self.evaluate, self.root)
        return self.summary


def seal_checkpoint(payload: bytes) -> bytes:
    """The bytes of a checkpoint file: :data:`CHECKPOINT_MAGIC`, the payload's sha256, the payload."""
    return CHECKPOINT_MAGIC + sha256_bytes(payload).encode() + b"\n" + payload


def unseal_checkpoint(data: bytes) -> bytes:
    """The pickle of a checkpoint file if it matches its seal; ``IntegrityError`` otherwise."""
    if not data.startswith(CHECKPOINT_MAGIC):
        raise IntegrityError("no checkpoint seal (another runner's file, or not a checkpoint)")
    head, payload = data[len(CHECKPOINT_MAGIC):][:65], data[len(CHECKPOINT_MAGIC) + 65:]
    if head[64:] != b"\n" or head[:64].decode(errors="replace") != sha256_bytes(payload):
        raise IntegrityError("does not match its sha256 seal (truncated or edited)")
    return payload


def checkpoint_problem(ck: dict, generation: int) -> str | None:
    """Why a checkpoint's parts disagree, or ``None``: one log row and one timing row per
    generation done (numbered 0 ..), totals equal to the last row's, ``solved`` a bool."""
    rows, timing, totals = ck["rows"], ck["timing"], ck["totals"]
    if not isinstance(rows, list) or not isinstance(timing, list) or not isinstance(totals, list):
        return "rows, timing and totals must be lists"
    if len(rows) != generation or len(timing) != generation:
        return (f"{len(rows)} log rows and {len(timing)} timing rows, but its method state has "
                f"done {generation} generations")
    if [r[0] for r in rows] != list(range(generation)) or [t[0] for t in timing] != list(range(generation)):
        return "its rows are not generations 0 .. n-1 in order"
    if rows and list(totals) != [rows[-1][1], rows[-1][2]]:
        return f"totals {totals} differ from its last row's evaluations and steps"
    if not isinstance(ck["solved"], bool):
        return f"solved is {ck['solved']!r}, not a bool"
    return None


def run_trial(cond: Condition, seed: int, out_dir: Path, log: Callable[[str], None] | None = None
              ) -> dict:
    """Run (or resume, or skip if finished) one trial; returns the trial's summary."""
    trial = Trial(cond, seed, out_dir, log)
    while trial.running:
        controller = trial.ask()
        t0 = time.perf_counter()
        ev = trial.evaluate(controller, trial.eval_rng(), cond.episodes)
        trial.tell(ev, time.perf_counter() - t0)
    return trial.finish()


def _finish(cond: Condition, seed: int, paths: TrialPaths, algo: Algorithm, rows: list,
            timing: list, solved: bool, evaluate: Evaluator, root: np.random.SeedSequence) -> dict:
    if not rows:
        raise RuntimeError(f"{cond.study}/{cond.name} seed {seed}: the budget allows no generation")
    champ = algo.champion()
    record = {
        "study": cond.study, "condition": cond.name, "seed": seed, "scale": cond.scale,
        "fingerprint": cond.fingerprint, "method": cond.method, "task": cond.task,
        "solved": bool(solved), "generations": len(rows), "censored": not solved,
        "max_generations": cond.max_generations, "max_evaluations": cond.max_evaluations,
        "fitness": champ["fitness"], "nodes": champ["nodes"], "connections": champ["connections"],
        "evaluations": rows[-1][1], "steps": rows[-1][2], "champion": champ,
    }
    own = algo.summary()
    clash = sorted(set(own) & (set(record) | {"failures", "test_mean", "test_returns"}))
    if clash:  # a method's summary may add to the record, never replace what the runner says
        raise RuntimeError(f"method {cond.method!r}: summary() keys {clash} are the trial "
                           "record's own; rename them")
    summary = {k: v for k, v in record.items() if k != "champion"} | own | {"champion": champ}
    columns = log_columns(cond)
    counters = cond.task_spec.counters
    if counters:  # failures the task caught (worst fitness given), summed over the trial
        summary["failures"] = {c: int(sum(r[columns.index(c)] for r in rows)) for c in counters}
    if cond.test_episodes:
        test = evaluate(algo.champion_controller(), stream(root, STREAM_TEST), cond.test_episodes)
        summary["test_mean"] = float(test.returns.mean())
        summary["test_returns"] = [float(r) for r in test.returns[0]]
    # the deterministic files, with their digests recorded in the (self-checking) summary
    files = {paths.log: _csv(rows, columns).encode()}
    files.update({paths.with_suffix(suffix): data for suffix, data in algo.artifacts().items()})
    summary[FILES_KEY] = {p.name: sha256_bytes(data) for p, data in files.items()}
    summary = sealed(summary)
    for path, data in files.items():
        atomic_write(path, data)
    atomic_write(paths.timing, _csv(timing, ("generation", "wall_seconds")))
    atomic_write(paths.champion, json.dumps(summary, indent=1, sort_keys=True) + "\n")
    paths.checkpoint.unlink(missing_ok=True)
    return summary
