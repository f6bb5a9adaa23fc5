"""Calibrating the servoing reconstruction to the source's own diagnostics (Siebel and Sommer 2007).

The source gives three numbers about its task that do not depend on any learner: the
covariance eigenvalues of the training inputs (1.70, 0.71, 0.13, 0.04, sec. 4.1), the fitness
of no move (-0.85 mm, sec. 4.1) and of the Image Jacobian with the exact depth (about -0.61,
sec. 5.3.1). It does not give the camera, the marker square or how the poses were drawn, so
those are free (``replication.tasks.servoing.data.Geometry``). This module searches them with
CMA-ES (pycma) for a geometry that meets all three, over three weightings of the three, and
scores every candidate on four task-set seeds. A candidate *meets* a diagnostic when every
seed's value lies within the tolerance: each eigenvalue within 25 % of the source's (the
text gives two digits), each fitness within 0.05 mm.

``python -m replication.studies.eant2_servoing.calibration --write`` writes the candidates
table ``experiments/eant2_servoing/calibration.csv`` (about 3 CPU-minutes), which the
analysis copies into the report (``tables/calibration``). The search does not change the
task: the committed task sets are made with the default geometry, and the study README says
why (no candidate meets all three).
"""

from __future__ import annotations

import argparse
from dataclasses import asdict

import cma
import numpy as np
import pandas as pd

from replication.analysis.report import original_number, original_numbers
from replication.atomic import atomic_write
from replication.paths import EXPERIMENTS
from replication.tasks.servoing.data import (
    MIN_DEPTH_MM,
    TEST_SEED,
    TRAIN_SEED,
    Geometry,
    diagonals,
    interaction_matrix,
    on_sensor,
    project,
    sample_tasks,
)
from replication.tasks.servoing.task import PENALTY_MM

STUDY = "eant2_servoing"
#: the source's values (experiments/eant2_servoing/original.csv): sec. 4.1, 4.1, 5.3.1
SOURCE_EIGENVALUES = tuple(original_numbers(STUDY, "input_eigenvalues"))
SOURCE_NO_MOVE = original_number(STUDY, "start_error")
SOURCE_JACOBIAN = original_number(STUDY, "jacobian_baseline")
EIGENVALUE_TOLERANCE = 0.25  # relative
FITNESS_TOLERANCE_MM = 0.05
SEEDS = (TRAIN_SEED, TEST_SEED, 1, 2)
#: the weights of (eigenvalues, no move, Jacobian) in the search's loss, one search each
WEIGHTINGS = {"balanced": (1.0, 10.0, 10.0), "fitness_first": (1.0, 100.0, 100.0),
              "eigenvalues_only": (1.0, 0.0, 0.0)}
TABLE = EXPERIMENTS / STUDY / "calibration.csv"


def fitness(start: np.ndarray, goal: np.ndarray, moves: np.ndarray, side: float) -> float:
    """F of Eq. (1) by the plain projection of the 4 markers of side ``side`` (mm)."""
    pose = start + moves * np.array([1.0, 1.0, -1.0])
    touched = pose[:, 2] < MIN_DEPTH_MM
    pose[:, 2] = np.maximum(pose[:, 2], MIN_DEPTH_MM)
    y, goal_y = project(pose, side=side), project(goal, side=side)
    rms = np.sqrt(((goal_y - y).reshape(-1, 4, 2) ** 2).sum(axis=2).mean(axis=1))  # Eq. (2)
    badness = PENALTY_MM * np.where(touched, 4, 4 - on_sensor(y).sum(axis=1))
    return float(-(rms + badness).mean())  # Eq. (1)


def diagnostics(geometry: Geometry, seed: int) -> dict[str, float]:
    """The four largest input eigenvalues, no-move F and undamped Image-Jacobian F of the task
    set drawn with ``geometry`` from ``seed``."""
    d = sample_tasks(seed, geometry=geometry)
    start, goal = d["start"], d["teach"][d["teach_index"]]
    y, goal_y = project(start, side=geometry.side), project(goal, side=geometry.side)
    obs = np.concatenate([goal_y - y, diagonals(y)], axis=-1)
    eig = np.sort(np.linalg.eigvalsh(np.cov(obs.T)))[::-1]
    J = interaction_matrix(y, start[:, 2])
    jac = -np.einsum("eij,ej->ei", np.linalg.pinv(J), y - goal_y)
    out = {f"eigenvalue_{k}": float(eig[k - 1]) for k in range(1, 5)}
    out["no_move"] = fitness(start, goal, np.zeros_like(start), geometry.side)
    out["jacobian"] = fitness(start, goal, jac, geometry.side)
    return out


def geometry_of(x: np.ndarray) -> Geometry:
    """The search's coordinates (logs of ratios to the default geometry; offsets in tenths)."""
    g = Geometry()
    return Geometry(side=g.side * np.exp(x[0]),
                    teach_depth_spread=min(g.teach_depth_spread * np.exp(x[1]), 0.7 * g.teach_depth),
                    teach_lateral=(g.teach_lateral[0] * np.exp(x[2]), g.teach_lateral[1] * np.exp(x[3])),
                    start_lateral_ratio=g.start_lateral_ratio * np.exp(x[4]),
                    start_depth_ratio=(g.start_depth_ratio[0] * np.exp(x[5]),
                                       g.start_depth_ratio[0] * np.exp(x[5])
                                       + (g.start_depth_ratio[1] - g.start_depth_ratio[0]) * np.exp(x[6])),
                    start_offset=(0.1 * x[7], 0.1 * x[8]))


def loss(d: dict[str, float], weights: tuple[float, float, float]) -> float:
    """Squared log-ratios of the eigenvalues plus weighted squared relative fitness errors."""
    eig = np.array([d[f"eigenvalue_{k}"] for k in range(1, 5)])
    if not np.all(eig > 0):
        return 1e3
    return float(weights[0] * np.sum(np.log(eig / np.array(SOURCE_EIGENVALUES)) ** 2)
                 + weights[1] * (d["no_move"] / SOURCE_NO_MOVE - 1) ** 2
                 + weights[2] * (d["jacobian"] / SOURCE_JACOBIAN - 1) ** 2)


def search(weights: tuple[float, float, float], evaluations: int, seed: int = 1) -> Geometry:
    """The geometry pycma finds for ``weights`` on the training seed's task set."""
    def f(x: np.ndarray) -> float:
        try:
            return loss(diagnostics(geometry_of(x), TRAIN_SEED), weights)
        except (ValueError, np.linalg.LinAlgError):  # no visible poses, a singular Jacobian
            return 1e3

    es = cma.CMAEvolutionStrategy(np.zeros(9), 0.5, {"seed": seed, "maxfevals": evaluations,
                                                     "verbose": -9})
    while not es.stop():
        xs = es.ask()
        es.tell(xs, [f(x) for x in xs])
    return geometry_of(es.result.xbest)


def meets(rows: pd.DataFrame) -> dict[str, bool]:
    """Whether every seed's value of each diagnostic lies within its tolerance."""
    eig = all(abs(rows[f"eigenvalue_{k}"] / o - 1).max() <= EIGENVALUE_TOLERANCE
              for k, o in enumerate(SOURCE_EIGENVALUES, start=1))
    return {"meets_eigenvalues": eig,
            "meets_no_move": bool((rows.no_move - SOURCE_NO_MOVE).abs().max() <= FITNESS_TOLERANCE_MM),
            "meets_jacobian": bool((rows.jacobian - SOURCE_JACOBIAN).abs().max()
                                   <= FITNESS_TOLERANCE_MM)}


def candidates(evaluations: int = 2000) -> pd.DataFrame:
    """The committed geometry and the best of each weighting's search, every one on
    :data:`SEEDS`: one row per (candidate, seed), with its geometry and whether it meets."""
    cands = {"committed": Geometry()}
    for name, w in WEIGHTINGS.items():
        cands[f"search_{name}"] = search(w, evaluations)
    rows = []
    for name, g in cands.items():
        per_seed = pd.DataFrame([{"seed": s, **diagnostics(g, s)} for s in SEEDS])
        flags = meets(per_seed)
        geo = {k: (" ".join(f"{v:.4g}" for v in val) if isinstance(val, tuple) else round(val, 4))
               for k, val in asdict(g).items()}
        for r in per_seed.to_dict("records"):
            rows.append({"candidate": name, **geo, **r, **flags})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=int, default=2000, help="pycma evaluations per search")
    ap.add_argument("--write", action="store_true", help=f"write {TABLE.name} into the study folder")
    args = ap.parse_args(argv)
    table = candidates(args.evaluations)
    text = table.to_csv(index=False, lineterminator="\n", float_format="%.6g")
    if args.write:
        atomic_write(TABLE, text)
    print(text)


if __name__ == "__main__":
    main()
