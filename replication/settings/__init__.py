"""Tables computed from a study's task and method code without trials: the settings as run,
learning-free baselines. Per study a module ``<study>.py`` with ``tables() -> dict[str,
DataFrame]``; ``python -m replication settings <study>`` (the Snakemake rule ``settings``)
writes them as CSV files, so that the analysis, which imports no task or method module, can
show them."""

from __future__ import annotations

import importlib
from pathlib import Path

from replication.atomic import atomic_write


def write_settings(study: str, out: Path) -> list[Path]:
    """Write the study's settings tables as CSV files into ``out``."""
    tables = importlib.import_module(f"replication.settings.{study}").tables()
    paths = []
    for stem, df in tables.items():
        path = Path(out) / f"{stem}.csv"
        atomic_write(path, df.to_csv(index=False, lineterminator="\n"))
        paths.append(path)
    return paths
