"""The servoing calibration (``replication.studies.eant2_servoing.calibration``): its plain
fitness agrees with the task's closed form, its committed table is current, its rule can fail."""

from __future__ import annotations

import numpy as np
import pandas as pd

from replication.studies.eant2_servoing import baselines, calibration
from replication.tasks.servoing.data import Geometry, TaskSet, sample_tasks
from replication.tasks.servoing.task import task_fitness


def test_plain_fitness_equals_the_task_closed_form():
    d = sample_tasks(calibration.SEEDS[0])
    tasks = TaskSet.from_arrays(d["start"], d["teach"], d["teach_index"])
    moves = np.random.default_rng(0).normal(scale=30.0, size=tasks.start.shape)
    rms, bad = task_fitness(tasks, moves.copy())
    closed = float(-(rms + bad).mean())
    plain = calibration.fitness(tasks.start.copy(), tasks.goal, moves, Geometry().side)
    assert abs(plain - closed) < 1e-9
    jac = calibration.diagnostics(Geometry(), calibration.SEEDS[0])["jacobian"]
    assert abs(jac - baselines.summarise(tasks, baselines.jacobian_moves(tasks))["F"]) < 1e-9


def test_committed_table_rows_of_the_committed_geometry_are_current():
    table = pd.read_csv(calibration.TABLE)
    rows = table[table.candidate == "committed"]
    assert list(rows.seed) == list(calibration.SEEDS)
    for r in rows.itertuples():
        now = calibration.diagnostics(Geometry(), int(r.seed))
        for key, value in now.items():
            assert abs(getattr(r, key) - value) <= 1e-5 * max(1.0, abs(value)), key


def test_meets_fails_off_tolerance_and_passes_at_the_source():
    src = {f"eigenvalue_{k}": v for k, v in enumerate(calibration.SOURCE_EIGENVALUES, start=1)}
    at = pd.DataFrame([{**src, "no_move": calibration.SOURCE_NO_MOVE,
                        "jacobian": calibration.SOURCE_JACOBIAN}] * 2)
    assert all(calibration.meets(at).values())
    off = at.copy()
    off.loc[1, "eigenvalue_3"] *= 1.3
    off.loc[0, "jacobian"] -= 0.06
    flags = calibration.meets(off)
    assert not flags["meets_eigenvalues"] and not flags["meets_jacobian"] and flags["meets_no_move"]
