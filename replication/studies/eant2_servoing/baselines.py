"""Learning-free baselines of the servoing task: the Image Jacobian and the best translation.

* Image Jacobian (Hutchinson, Hager & Corke 1996; Chaumette & Hutchinson 2006): one Gauss-Newton
  step ``move = -lambda J^+ (y - y*)`` with the interaction matrix of the 4 point features at
  the exact current depth (the text's "exact distance (z coordinate)"), undamped (lambda = 1,
  Siebel & Sommer 2007, Sec. 5.3.1: F = -0.61) and damped (0 < lambda < 1).
* Best translation per task: ``scipy.optimize.least_squares`` on the 8 image residuals, i.e.
  what any controller of this task could reach at most (badness aside).

The study's analysis reads tables only: the workflow's rule ``settings`` writes the baselines
table (``replication/studies/eant2_servoing/settings.py``), and the rule ``test_scores`` runs
``python -m replication.studies.eant2_servoing.baselines <results>/eant2``, which scores every network of each
EANT2 trial's ``seed_<s>.networks.json`` on both task sets (``seed_<s>.test_scores.csv``, Fig 8).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import least_squares

from replication.atomic import atomic_write
from replication.tasks.servoing.data import TaskSet, interaction_matrix, load_tasks, project
from replication.tasks.servoing.task import MOVE_SCALE_MM, PENALTY_MM, task_fitness


def jacobian_moves(tasks: TaskSet, damping: float = 1.0) -> np.ndarray:
    """(E, 3) camera-frame moves (mm) of the Image Jacobian step with gain ``damping``."""
    if not 0 < damping <= 1:
        raise ValueError(f"damping must be in (0, 1], got {damping}")
    y = project(tasks.start)
    J = interaction_matrix(y, tasks.start[:, 2])
    e = y - project(tasks.goal)
    return -damping * np.einsum("eij,ej->ei", np.linalg.pinv(J), e)


def pose_after(start: np.ndarray, move: np.ndarray) -> np.ndarray:
    """Camera pose after a camera-frame move (tx + dx, ty + dy, Z - dz)."""
    return start + move * np.array([1.0, 1.0, -1.0])


def best_translation(tasks: TaskSet) -> np.ndarray:
    """(E, 3) per-task least-squares moves minimising the remaining image error."""
    out = np.empty_like(tasks.start)
    for i, (s, g) in enumerate(zip(tasks.start, tasks.goal)):
        target = project(g)
        res = least_squares(lambda m: project(pose_after(s, m)) - target, np.zeros(3),  # noqa: B023
                            xtol=1e-12, ftol=1e-12, gtol=1e-12)
        out[i] = res.x
    return out


def summarise(tasks: TaskSet, moves: np.ndarray, penalty: float = PENALTY_MM) -> dict[str, float]:
    """F with and without the badness term, the per-task median error, share off the sensor."""
    rms, bad = task_fitness(tasks, moves, penalty)
    return {"F": float(-(rms + bad).mean()), "F_no_badness": float(-rms.mean()),
            "median_task_error": float(np.median(rms)),
            "share_tasks_badness": float((bad > 0).mean())}


def baseline_table(tasks: TaskSet, penalty: float = PENALTY_MM,
                   dampings: tuple[float, ...] = (0.25, 0.5, 0.75)) -> dict[str, dict[str, float]]:
    """Every learning-free baseline on ``tasks``: name -> :func:`summarise`."""
    table = {"no_move": summarise(tasks, np.zeros_like(tasks.start), penalty),
             "jacobian": summarise(tasks, jacobian_moves(tasks), penalty)}
    for lam in dampings:
        table[f"jacobian_damped_{lam:g}"] = summarise(tasks, jacobian_moves(tasks, lam), penalty)
    table["best_translation"] = summarise(tasks, best_translation(tasks), penalty)
    return table


def input_eigenvalues(tasks: TaskSet) -> np.ndarray:
    """Eigenvalues of the covariance of the 10 network inputs over the tasks, largest first: the
    source's check of the data set's intrinsic dimension (Siebel and Sommer 2007, sec. 4.1)."""
    return np.sort(np.linalg.eigvalsh(np.cov(tasks.obs.T)))[::-1]


# -- data files the analysis reads (it imports no task code) ---------------------------------


def eigenvalues_frame() -> pd.DataFrame:
    """:func:`input_eigenvalues` of the committed training tasks, one row per eigenvalue."""
    values = input_eigenvalues(load_tasks("train"))
    return pd.DataFrame({"rank": np.arange(1, values.size + 1), "eigenvalue": values})


def baselines_frame() -> pd.DataFrame:
    """Every learning-free baseline on both committed task sets, one row per (split, baseline)."""
    rows = []
    for split in ("train", "test"):
        for name, vals in baseline_table(load_tasks(split)).items():
            rows.append({"split": split, "baseline": name, **vals})
    return pd.DataFrame(rows)


def score_networks(generations: list, move_scale: float = MOVE_SCALE_MM) -> pd.DataFrame:
    """Train and test fitness of every network of an EANT2 ``.networks.json`` (Fig 8's data)."""
    from replication.nets.linear_genome import Genome, GenomeBatch, compile_genome
    from replication.tasks.servoing.task import evaluate

    rows = []
    for gen in generations:
        for rank, ind in enumerate(gen):
            g = Genome.from_dict(ind["genome"])
            net = GenomeBatch([(compile_genome(g, 10), np.array([g.weight]))])
            fit = {s: float(evaluate(net, None, 1, split=s, move_scale=move_scale).fitness[0])
                   for s in ("train", "test")}
            rows.append({"eant_generation": ind["eant_generation"], "rank": rank,
                         "train": ind["fitness"], "size": ind["size"], "test": fit["test"],
                         "train_check": fit["train"]})
    return pd.DataFrame(rows, columns=["eant_generation", "rank", "train", "size", "test",
                                       "train_check"])


def write_test_scores(condition_dir: Path) -> list[Path]:
    """``seed_<s>.test_scores.csv`` beside every ``seed_<s>.networks.json`` of a condition."""
    out = []
    for path in sorted(Path(condition_dir).glob("seed_*.networks.json")):
        target = path.with_name(path.name.replace(".networks.json", ".test_scores.csv"))
        atomic_write(target, score_networks(json.loads(path.read_text()))
                     .to_csv(index=False, lineterminator="\n"))
        out.append(target)
    return out



def test_scores(folder: str) -> None:
    """``python -m replication test-scores``: :func:`write_test_scores` in a condition's results
    folder, and the manifest of the files written on standard output (the rule keeps it)."""
    from replication.analysis.files import manifest
    from replication.guard import check_output
    from replication.places import existing_dir

    path = existing_dir(folder, "folder")
    check_output(path, "folder")
    print(manifest(write_test_scores(path), path), end="")
