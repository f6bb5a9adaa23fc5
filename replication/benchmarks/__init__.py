"""Benchmarks: one module per study, ``replication/benchmarks/<study>.py`` with ``run(quick) -> dict``.

Each prints what it measures (``python -m replication bench <study>``); none is a timed test.
"""

from __future__ import annotations

import importlib
import pkgutil


def known() -> list[str]:
    """The studies that have a benchmark module."""
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def run_benchmark(study: str, quick: bool = False) -> dict:
    """Run a study's benchmark and print its figures, one per line."""
    if study not in known():
        raise ValueError(f"no benchmark for study {study!r}; known: {', '.join(known())}")
    res = importlib.import_module(f"replication.benchmarks.{study}").run(quick=quick)
    width = max(len(k) for k in res)
    for k, v in res.items():
        print(f"{k:<{width}}  {v:.4g}" if isinstance(v, float) else f"{k:<{width}}  {v}")
    return res
