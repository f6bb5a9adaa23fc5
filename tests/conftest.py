"""Shared fixtures: paths of the study configs, a seeded generator."""

import os
from pathlib import Path

# first, before numpy loads: the numeric pin (replication.numeric) in this process and, through
# os.environ, in the xdist workers and every subprocess a test starts
import replication  # noqa: F401

# isort: split
import numpy as np
import pytest

# every generation checkpointed, so the tests can stop a trial right after a known one (the
# default interval is tested on its own in test_trial.py); subprocesses inherit it
os.environ.setdefault("REPLICATION_CHECKPOINT_SECONDS", "0")

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ROOT / "experiments"
#: every test that steps the compiled gathering world runs on one xdist worker: numba compiles
#: it once per fresh clone (about 30 s, cached in ``__pycache__`` afterwards), not once per worker
GATHERING_WORLD = pytest.mark.xdist_group("gathering_world")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture
def cartpole_ini() -> Path:
    return EXPERIMENTS / "neat_a1" / "neat-cartpole.ini"


def trial_digest(paths, key: str) -> str:
    """sha256 of one output of a trial; the summary JSON without its fingerprint (which
    digests the code, so it changes with any code change, not with behaviour), its own digest
    (which covers the fingerprint) and its record of the other files' digests (pinned apart)."""
    import hashlib
    import json

    data = getattr(paths, key).read_bytes()
    if key == "champion":
        summary = json.loads(data)
        summary.pop("fingerprint")
        summary.pop("digest")
        summary.pop("files")
        data = json.dumps(summary, indent=1, sort_keys=True).encode()
    return hashlib.sha256(data).hexdigest()


def grown_genomes(ini: Path, n_genomes: int, seed: int, *, overrides: dict | None = None,
                  node_add: float, conn_add: float, conn_delete: float | None = None,
                  max_mutations: int):
    """``(genome_config, genomes)``: neat-python genomes of ``ini`` pushed through 0 to
    ``max_mutations`` mutations each at raised structural rates (hidden nodes, disabled links),
    drawn from Python's ``random`` seeded with ``seed``, as neat-python draws."""
    import random

    import neat

    from replication.algorithms.neat.algorithm import load_config

    gc = load_config(ini, overrides).genome_config
    gc.innovation_tracker = neat.innovation.InnovationTracker()
    gc.node_add_prob, gc.conn_add_prob = node_add, conn_add
    if conn_delete is not None:
        gc.conn_delete_prob = conn_delete
    random.seed(seed)
    genomes = []
    for key in range(n_genomes):
        g = neat.DefaultGenome(key)
        g.configure_new(gc)
        for _ in range(random.randint(0, max_mutations)):
            g.mutate(gc)
        genomes.append(g)
    return gc, genomes
