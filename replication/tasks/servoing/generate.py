"""Write the servoing task sets (``tasks_train.npz``, ``tasks_test.npz``) from the seeded sampler.

``python -m replication.tasks.servoing.generate`` writes them into the task's data folder
(``data.DATA_DIR``, ``experiments/tasks/servoing/``). Its own module: it needs both the geometry (``data``) and the arm
(``arm``, which reads the geometry), so neither of those imports the other back.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from replication.tasks.servoing.arm import Arm
from replication.tasks.servoing.data import DATA_DIR, TEST_SEED, TRAIN_SEED, sample_tasks


def write_task_files(out_dir: Path = DATA_DIR, check_reachable: bool = True) -> list[Path]:
    """Generate and write ``tasks_train.npz`` / ``tasks_test.npz`` (seeds TRAIN_SEED / TEST_SEED).

    With ``check_reachable`` every pose is solved by the arm's inverse kinematics
    (:mod:`replication.tasks.servoing.arm`) and the joint angles are stored with it. Both sets
    are computed before anything is written: an unreachable pose leaves no partial output.
    """
    sets = {}
    for split, seed in (("train", TRAIN_SEED), ("test", TEST_SEED)):
        data = sample_tasks(seed)
        if check_reachable:
            arm = Arm()
            try:
                data["teach_q"] = np.array([arm.solve(p) for p in data["teach"]])
                data["start_q"] = np.array([arm.solve(p) for p in data["start"]])
            finally:
                arm.close()
        sets[split] = (seed, data)
    paths = []
    for split, (seed, data) in sets.items():
        path = Path(out_dir) / f"tasks_{split}.npz"
        np.savez_compressed(path, seed=np.int64(seed), **data)
        paths.append(path)
    return paths


if __name__ == "__main__":
    import sys

    try:
        for p in write_task_files():
            print(p)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
