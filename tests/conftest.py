"""Shared fixtures: paths of the study configs, a seeded generator."""

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ROOT / "experiments"


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture
def cartpole_ini() -> Path:
    return EXPERIMENTS / "neat_a1" / "neat-cartpole.ini"
