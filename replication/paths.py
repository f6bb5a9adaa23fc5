"""Where the package finds its data: the repository root, the study folders, the tasks' data.

A module of its own, importing nothing of the package, so that both the study configs
(``replication.config``) and a task that reads committed data files (the servoing task sets)
take the study folders from one place without an import cycle. ``REPLICATION_EXPERIMENTS``
points them elsewhere (tests run on an edited copy of ``experiments/``).
"""

from __future__ import annotations

import os
from pathlib import Path

#: the repository root (the folder holding ``replication/`` and ``experiments/``)
ROOT = Path(__file__).resolve().parents[1]
#: the study folders ``experiments/<study>/``
EXPERIMENTS = Path(os.environ.get("REPLICATION_EXPERIMENTS", ROOT / "experiments"))
#: the tasks' own data files, ``experiments/tasks/<family>/``: a task's data belong to no study
#: (the servoing task sets are read by ``eant2_servoing`` and ``cross_study`` alike)
TASK_DATA = EXPERIMENTS / "tasks"
