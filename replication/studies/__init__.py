"""The study registry: the registered studies, handed by the entry points to the framework.

A study is two places side by side: ``experiments/<name>/`` holds its data (``config.yaml``,
INIs and task files, ``original.csv`` with the source's values, ``README.md`` with every
assumption), and the package ``replication/studies/<name>/`` holds its code:

``__init__.py``
    ``SPEC = Study(name, ...)``: the study's declarations (:class:`replication.study.Study`).
    Imports nothing but that module, so reading a declaration imports no task, method or analysis code.
``analysis.py``
    ``analyse(results, scale, paper, results_dir) -> None``: tables, figures and
    ``claims.csv`` from the tidy results of every condition (``results[name] = (trials,
    logs)``). It reads tables only: it imports no task, method or network module. The
    source's values it tests against come from ``experiments/<name>/original*.csv``
    (``replication.analysis.report.original_number`` and friends), never from literals.
``claims.py`` (optional)
    the claim verdicts, where the analysis splits them out.
``settings.py`` (optional)
    ``tables() -> dict[str, DataFrame]``: tables computed from the study's task and method
    code without trials (the settings as run, learning-free baselines); the Snakemake rule
    ``<study>_settings`` writes them for the analysis.
``bench.py``
    ``run(quick: bool) -> dict``: the speed figures ``python -m replication bench <name>``
    prints; never a timed test. ``rates(quick: bool) -> dict``: the figures that are the
    rates of the study's work units (``experiments/<name>/units.csv``), which
    ``bench --write-rates`` keeps in ``experiments/<name>/rates.csv``.
``costs.py``
    ``unit_of(condition) -> str``: the unit each condition's work is counted in, one of the
    units declared as data in ``experiments/<name>/units.csv`` (``unit, kind, bench_key,
    basis``: ``replication.costs.Unit``). ``replication.costs.work`` counts each condition's
    trials and units from ``config.yaml``; with the rates, the cost table of
    ``python -m replication budgets --cost``.

Every study declares its wall-clock outputs, so the comparison with the committed ``paper/``
shows them beside and never counts them as differences. ``tests/test_studies.py`` checks that
every registered study meets this contract.
"""

from __future__ import annotations

import importlib
from pathlib import Path

from replication.study import PARTS, Analyse, Registry, Results, Study

__all__ = ["PARTS", "STUDIES", "Analyse", "Registry", "Results", "Study", "get_study", "registry",
           "run_benchmark", "with_bench", "write_settings"]

#: the registered studies, in report order (the root Snakefile takes this list)
STUDIES: tuple[str, ...] = ("neat_a1", "neat_esn_scaling", "eant2_servoing", "ga_pso_robot_ball",
                            "neat_sane_gathering", "cross_study")


def get_study(name: str) -> Study:
    """The registered study ``name``; ``ValueError`` naming the known ones otherwise."""
    if name not in STUDIES:
        raise ValueError(f"unknown study {name!r}; known: {', '.join(STUDIES)}")
    spec = importlib.import_module(f"{__name__}.{name}").SPEC
    if not isinstance(spec, Study) or spec.name != name:
        raise TypeError(f"{__name__}.{name}.SPEC must be Study(name={name!r}, ...)")
    return spec


def registry() -> Registry:
    """Every registered study's declaration, in report order: what the entry points hand to the
    framework (which never imports this package)."""
    return Registry(tuple(get_study(s) for s in STUDIES))


def write_settings(name: str, out: Path) -> list[Path]:
    """Write the study's settings tables as CSV files into ``out``."""
    from replication.atomic import atomic_write

    spec = get_study(name)
    if not spec.has("settings"):
        having = [s for s in STUDIES if get_study(s).has("settings")]
        raise ValueError(f"study {name!r} has no settings tables "
                         f"(replication/studies/{name}/settings.py); studies with: {', '.join(having)}")
    paths = []
    for stem, df in spec.part("settings").tables().items():
        path = Path(out) / f"{stem}.csv"
        atomic_write(path, df.to_csv(index=False, lineterminator="\n"))
        paths.append(path)
    return paths


def with_bench() -> list[str]:
    """The studies that have a benchmark."""
    return [s for s in STUDIES if get_study(s).has("bench")]


def run_benchmark(name: str, quick: bool = False) -> dict:
    """Run a study's benchmark and print its figures, one per line."""
    if name not in with_bench():
        raise ValueError(f"no benchmark for study {name!r}; known: {', '.join(with_bench())}")
    res = get_study(name).part("bench").run(quick=quick)
    width = max(len(k) for k in res)
    for k, v in res.items():
        print(f"{k:<{width}}  {v:.4g}" if isinstance(v, float) else f"{k:<{width}}  {v}")
    return res
