"""Shared fixtures: paths of the study configs, a seeded generator."""

import os
from pathlib import Path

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
