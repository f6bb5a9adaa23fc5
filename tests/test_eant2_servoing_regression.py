"""Regression tests of the eant2_servoing study: one smoke trial pinned, and the study's
comparison claims on fixed seeds at a small budget (statistical regression tests).

The smoke trial's counts and sizes are pinned exactly, its fitness values to a relative 1e-8:
numpy and OpenBLAS choose SIMD kernels by CPU, and two CPUs were seen to differ in the 11th
digit here (same-machine byte equality is tests/test_conformance.py's job).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.stats import binomtest

from replication.algorithms.base import Setup
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.neat.algorithm import Neat
from replication.analysis import stats as st
from replication.studies.eant2_servoing.baselines import jacobian_moves, summarise
from replication.tasks.servoing import task as servoing
from replication.trial import STREAM_METHOD, seed_sequence, stream

STUDY_DIR = Path(__file__).resolve().parents[1] / "experiments" / "eant2_servoing"
CONFIG = yaml.safe_load((STUDY_DIR / "config.yaml").read_text())
REL = 1e-8  # across CPUs; see the module docstring


def _run(cls, params: dict, cond: str, seed: int, move_scale: float, max_evals: int,
         max_rounds: int = 10**9) -> tuple[object, list[tuple]]:
    root = seed_sequence("eant2_servoing", cond, seed)
    algo = cls.create(Setup(params, 10, 3, STUDY_DIR), stream(root, STREAM_METHOD))
    evals, rows = 0, []
    while evals < max_evals and len(rows) < max_rounds:
        c = algo.ask()
        st_ = algo.tell(servoing.evaluate(c, None, 1, move_scale=move_scale).fitness)
        evals += c.n_individuals
        rows.append((evals, st_.best, st_.mean, st_.std, st_.best_connections))
    return algo, rows


def test_smoke_trial_of_eant2_exactly():
    """The condition ``eant2`` at smoke scale, seed 0 (3 rounds of the 60 CMA-ES runs)."""
    cond = CONFIG["conditions"]["eant2"]
    budget = CONFIG["budgets"]["smoke"][cond["budget"]]
    algo, rows = _run(Eant2, cond["method_params"], "eant2", 0, cond["task_params"]["move_scale"],
                      budget["max_evaluations"], budget["max_generations"])
    assert [r[0] for r in rows] == [682, 1364, 2046]
    assert [r[1] for r in rows] == pytest.approx(
        [-0.3865551576122154, -0.6413423253788806, -0.3124065383966006], rel=REL)
    assert rows[1][2] == pytest.approx(-2.5584081187375998, rel=REL) and rows[2][4] == 11
    assert algo.champion()["fitness"] == pytest.approx(-0.3124065383966006, rel=REL)


SMALL = {"population": 3, "cma_max_iterations": 40}  # a small EANT2, so 5 runs take seconds
BUDGET = 4000


def _eant2_finals() -> np.ndarray:
    return np.array([_run(Eant2, SMALL, "eant2", s, 100.0, BUDGET)[0].champion()["fitness"]
                     for s in range(5)])


def test_claims_on_fixed_seeds():
    """EANT2 beats the Image Jacobian (sign test) and NEAT at the same evaluations (MWU)."""
    eant2 = _eant2_finals()
    jac = summarise(servoing.task_set("train"), jacobian_moves(servoing.task_set("train")))["F"]
    assert binomtest(int((eant2 > jac).sum()), len(eant2), 0.5, alternative="greater").pvalue < 0.05
    neat = np.array([_run(Neat, {"ini": "neat-servoing.ini"}, "neat_sparse_30", s, 300.0, BUDGET)[0]
                     .champion()["fitness"] for s in range(5)])
    assert st.mann_whitney(eant2, neat, "greater").p < 0.05
    assert np.all(neat > -0.85)  # NEAT improves on not moving


def test_smoke_trial_through_the_runner(tmp_path):
    """The registered runner gives the same smoke trial, row for row."""
    from replication import trial
    from replication.config import condition

    s = trial.run_trial(condition("eant2_servoing", "eant2", "smoke"), 0, tmp_path, log=lambda m: None)
    assert s["fitness"] == pytest.approx(-0.3124065383966006, rel=REL) and s["evaluations"] == 2046
    log = (tmp_path / "seed_0.csv").read_text().splitlines()
    assert log[3].startswith("2,2046,")
    assert float(log[3].split(",")[3]) == pytest.approx(-0.3124065383966006, rel=REL)
