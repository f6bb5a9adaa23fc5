"""One seeded trial: (study, condition, seed) -> per-generation log, champion, checkpoint, resume.

Every random number of a trial comes from ``numpy.random.SeedSequence`` of (study, condition,
seed) through fixed spawn keys: neat-python's ``random`` state, the input scheme (the ESN's
weights), each generation's episodes, the champion's test episodes. A generation's episodes are
a function of (trial, generation) only, so a resumed trial draws what an uninterrupted one drew.

Outputs in ``out_dir`` (written atomically: a temporary file, then ``os.replace``):

    seed_<s>.csv          generation, evaluations, steps, best, mean, std, best_nodes,
                          best_connections, n_species        (deterministic: same seed, same bytes)
    seed_<s>.json         the champion and the trial's summary   (deterministic)
    seed_<s>.genome.pkl   the champion as a neat-python genome   (deterministic)
    seed_<s>.timing.csv   wall seconds per generation (kept apart: wall time is not reproducible)
    seed_<s>.ckpt.pkl     checkpoint, each generation; removed when the trial ends
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import pickle
import sys
import tempfile
import time
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Callable

import numpy as np

from replication.algorithms.neat import Neat, load_config
from replication.config import Condition
from replication.nets.neat_compile import compile_population
from replication.tasks.base import Evaluation

LOG_COLUMNS = ("generation", "evaluations", "steps", "best", "mean", "std", "best_nodes",
               "best_connections", "n_species")
CHECKPOINT_VERSION = 1


def seed_sequence(study: str, condition: str, seed: int) -> np.random.SeedSequence:
    """The root SeedSequence of a trial; strings enter through a stable hash (not ``hash``)."""
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    words = [int.from_bytes(hashlib.sha256(s.encode()).digest()[:8], "little")
             for s in (study, condition)]
    return np.random.SeedSequence([*words, int(seed)])


def stream(root: np.random.SeedSequence, *key: int) -> np.random.Generator:
    """The generator of the named sub-stream ``key`` of a trial."""
    return np.random.default_rng(np.random.SeedSequence(root.entropy, spawn_key=tuple(key)))


STREAM_NEAT, STREAM_INPUTS, STREAM_EVAL, STREAM_TEST = 0, 1, 2, 3


def make_evaluator(cond: Condition, root: np.random.SeedSequence) -> Callable:
    """``evaluate(network, rng, n_episodes) -> Evaluation`` for the condition's task and inputs."""
    params = dict(cond.task_params)
    steps = {} if cond.max_steps is None else {"max_steps": cond.max_steps}
    if cond.task == "cartpole":
        from replication.tasks import cartpole as task
        n_obs = task.N_OBS
        run = partial(task.evaluate, alpha=params.get("alpha", 0.0), **steps)
    elif cond.task == "a1":
        from replication.tasks import a1 as task
        n_obs = 37
        run = partial(task.evaluate, **params, **steps)
    elif cond.task == "bipedal":
        from replication.tasks import bipedal as task
        n_obs = 24
        run = partial(task.evaluate, **steps)
    else:  # the schema forbids it; kept for direct callers
        raise ValueError(f"unknown task {cond.task!r}")
    if not cond.inputs:
        return lambda net, rng, n_episodes: run(net, rng, n_episodes=n_episodes)
    from replication.tasks.inputs import InputPipeline, make_input_scheme
    spec = dict(cond.inputs)
    scheme = make_input_scheme(spec.pop("scheme"), n_obs, spec.pop("n_inputs"),
                               stream(root, STREAM_INPUTS), **spec)
    return lambda net, rng, n_episodes: run(InputPipeline(scheme, net), rng, n_episodes=n_episodes)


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
        return self.out_dir / f"seed_{self.seed}{suffix}"


def atomic_write(path: Path, data: bytes | str) -> None:
    """Write ``data`` to ``path`` so that a reader never sees half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _csv(rows: list[tuple], header: tuple[str, ...]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows([repr(v) if isinstance(v, float) else v for v in row] for row in rows)
    return buf.getvalue()


def genome_to_dict(genome, genome_config) -> dict:
    """A neat-python genome as plain JSON-able data (every gene attribute, innovations kept)."""
    return {
        "key": genome.key,
        "fitness": genome.fitness,
        "nodes": [{"key": k, **{a.name: getattr(n, a.name) for a in n._gene_attributes}}
                  for k, n in sorted(genome.nodes.items())],
        "connections": [{"in": c.key[0], "out": c.key[1], "innovation": c.innovation,
                         "weight": c.weight, "enabled": bool(c.enabled)}
                        for _, c in sorted(genome.connections.items())],
        "num_inputs": genome_config.num_inputs,
    }


def genome_from_dict(data: dict):
    """The neat-python ``DefaultGenome`` of :func:`genome_to_dict` (fresh objects, canonical pickle)."""
    import neat

    genome = neat.DefaultGenome(data["key"])
    genome.fitness = data["fitness"]
    for n in data["nodes"]:
        gene = neat.genes.DefaultNodeGene(n["key"])
        for name, value in n.items():
            if name != "key":
                setattr(gene, name, value)
        genome.nodes[n["key"]] = gene
    for c in data["connections"]:
        gene = neat.genes.DefaultConnectionGene((c["in"], c["out"]), innovation=c["innovation"])
        gene.weight, gene.enabled = c["weight"], c["enabled"]
        genome.connections[gene.key] = gene
    return genome


def run_trial(cond: Condition, seed: int, out_dir: Path, log: Callable[[str], None] | None = None
              ) -> dict:
    """Run (or resume, or skip if finished) one trial; returns the champion summary."""
    log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    paths = TrialPaths(Path(out_dir), seed)
    fingerprint = cond.fingerprint
    if paths.champion.is_file() and paths.log.is_file():
        done = json.loads(paths.champion.read_text())
        if done.get("fingerprint") == fingerprint:
            return done
        log(f"[{cond.study}/{cond.name} seed {seed}] config changed since the last run: rerunning")
    root = seed_sequence(cond.study, cond.name, seed)
    config = load_config(cond.ini, cond.neat)
    evaluate = make_evaluator(cond, root)
    ck = pickle.loads(paths.checkpoint.read_bytes()) if paths.checkpoint.is_file() else None
    if ck is not None and (ck.get("version") != CHECKPOINT_VERSION
                           or ck.get("trial") != (cond.study, cond.name, seed, fingerprint)):
        log(f"[{cond.study}/{cond.name} seed {seed}] checkpoint of another config: starting afresh")
        ck = None
    if ck is not None:
        algo = Neat.from_state(config, ck["neat"])
        rows, timing, totals = ck["rows"], ck["timing"], ck["totals"]
        log(f"[{cond.study}/{cond.name} seed {seed}] resuming at generation {algo.generation}")
    else:
        neat_seed = int(stream(root, STREAM_NEAT).integers(2**63))
        algo, rows, timing, totals = Neat(config, neat_seed), [], [], [0, 0]
    solved = bool(rows) and rows[-1][3] >= config.fitness_threshold and not config.no_fitness_termination
    while not solved and algo.generation < cond.max_generations:
        t0 = time.perf_counter()
        gen = algo.generation
        genomes = algo.ask()
        net = compile_population(genomes, config.genome_config)
        ev: Evaluation = evaluate(net, stream(root, STREAM_EVAL, gen), cond.episodes)
        stats = algo.tell(ev.fitness)
        totals[0] += len(genomes) * cond.episodes
        totals[1] += int(ev.steps)
        b = int(np.argmax(ev.fitness))
        rows.append((gen, totals[0], totals[1], stats.best, stats.mean, stats.std,
                     int(net.n_hidden[b] + net.n_outputs), int(net.n_connections[b]),
                     stats.n_species))
        timing.append((gen, time.perf_counter() - t0))
        solved = stats.solved
        ck = {"version": CHECKPOINT_VERSION, "trial": (cond.study, cond.name, seed, fingerprint),
              "neat": algo.state_dict(), "rows": rows, "timing": timing, "totals": totals}
        atomic_write(paths.checkpoint, pickle.dumps(ck, protocol=5))
        log(f"[{cond.study}/{cond.name} seed {seed}] gen {gen} best {stats.best:.3f} "
            f"mean {stats.mean:.3f} species {stats.n_species} ({timing[-1][1]:.2f} s)")
    return _finish(cond, seed, paths, algo, config, rows, timing, solved, evaluate, root)


def _finish(cond, seed, paths, algo, config, rows, timing, solved, evaluate, root) -> dict:
    champ = algo.best_genome
    net = compile_population([champ], config.genome_config)
    summary = {
        "study": cond.study, "condition": cond.name, "seed": seed, "scale": cond.scale,
        "fingerprint": cond.fingerprint,
        "solved": bool(solved), "generations": len(rows), "censored": not solved,
        "max_generations": cond.max_generations, "fitness": champ.fitness,
        "nodes": int(net.n_hidden[0] + net.n_outputs), "hidden": int(net.n_hidden[0]),
        "connections": int(net.n_connections[0]),
        "inputs_used": [int(i) for i in np.flatnonzero(net.input_used[0])],
        "evaluations": rows[-1][1], "steps": rows[-1][2],
        "spawn_fixes": algo.reproduction.spawn_fixes, "extinctions": algo.extinctions,
        "genome": genome_to_dict(champ, config.genome_config),
    }
    if cond.test_episodes:
        test = evaluate(net, stream(root, STREAM_TEST), cond.test_episodes)
        summary["test_mean"] = float(test.returns.mean())
        summary["test_returns"] = [float(r) for r in test.returns[0]]
    atomic_write(paths.log, _csv(rows, LOG_COLUMNS))
    # rebuilt from its JSON so the pickle's bytes do not depend on object sharing in memory
    canonical = json.loads(json.dumps(summary["genome"]))  # fresh objects, no shared strings
    atomic_write(paths.genome, pickle.dumps(genome_from_dict(canonical), protocol=5))
    atomic_write(paths.timing, _csv(timing, ("generation", "wall_seconds")))
    atomic_write(paths.champion, json.dumps(summary, indent=1, sort_keys=True) + "\n")
    paths.checkpoint.unlink(missing_ok=True)
    return summary
