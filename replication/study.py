"""The contract every study meets, and the registry the framework is handed.

A study declares itself in ``replication/studies/<name>/__init__.py`` as ``SPEC =
Study(name, ...)``; the entry points (the Snakefiles, ``replication/cli.py``,
``replication/workflow.py``) collect the declarations (``replication.studies.registry()``) and
pass a :class:`Study` or a :class:`Registry` to the framework (costs, compare, versions, the
report), which never imports ``replication.studies``: dependencies point one way. A study's
parts (analysis, settings, bench, costs) are modules its declaration names
(:meth:`Study.module_name`), loaded when the framework asks for one. A study's own subcommands
of ``python -m replication`` (:class:`Command`) are declared with it and dispatched by the
entry point, which writes none of them.
"""

from __future__ import annotations

import importlib
import importlib.util
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # reading the declarations (``python -m replication``'s parser) loads no pandas
    import pandas as pd

#: the module of each part of a study package, and the function it must define
PARTS: Mapping[str, str] = {"analysis": "analyse", "settings": "tables", "bench": "run",
                            "costs": "unit_of"}
#: the package that holds the registered studies' code (a name: nothing here imports it)
STUDIES_PACKAGE = "replication.studies"

Results = Mapping[str, "tuple[pd.DataFrame, pd.DataFrame]"]
Analyse = Callable[[Results, str, Path, Path], None]


@dataclass(frozen=True)
class Argument:
    """One argument of a study's :class:`Command`: ``name`` as argparse takes it (``"--seeds"`` a
    required option, ``"folder"`` a positional), the ``type`` that converts its text, its ``help``."""

    name: str
    type: Callable[[str], object] = str
    help: str = ""

    @property
    def dest(self) -> str:
        """The keyword the command's function takes it by (``--max-seeds`` -> ``max_seeds``)."""
        return self.name.lstrip("-").replace("-", "_")


@dataclass(frozen=True)
class Command:
    """A subcommand of ``python -m replication`` that belongs to one study (``Study.commands``):
    ``function`` of the study's module ``module`` runs it, called with its :class:`Argument`
    values by keyword. It checks its own places (``replication.places``) before any work."""

    name: str
    help: str
    module: str
    function: str
    arguments: tuple[Argument, ...] = ()


@dataclass(frozen=True)
class Study:
    """What a study declares in ``replication/studies/<name>/__init__.py`` as ``SPEC``.

    ``wall_clock``: globs (relative to the study's report folder) of outputs that hold wall-clock
    seconds; ``wall_clock_claims``: claim ids whose values are timings; ``wall_clock_columns``:
    table columns of timings. ``analysis_inputs``: files under ``results/<name>/<scale>/``
    besides the trial chunks that the analysis reads (outputs of the study's own rules).
    ``findings``: the study replicates no source: its rows are findings of this package, so
    its ``original.csv`` and ``claims.csv`` hold no rows, its report section says so, and the
    summary of verdicts leaves it out (``replication.analysis.report``). ``commands``: the
    study's own subcommands of ``python -m replication`` (the rules outside trials call them).
    """

    name: str
    wall_clock: tuple[str, ...] = ()
    wall_clock_claims: tuple[str, ...] = ()
    wall_clock_columns: tuple[str, ...] = ()
    analysis_inputs: tuple[str, ...] = ()
    findings: bool = False
    commands: tuple[Command, ...] = ()

    def module_name(self, part: str) -> str:
        """The module of ``part`` (a key of :data:`PARTS`) of this study."""
        if part not in PARTS:
            raise ValueError(f"unknown study part {part!r}; known: {', '.join(PARTS)}")
        return f"{STUDIES_PACKAGE}.{self.name}.{part}"

    def has(self, part: str) -> bool:
        """Whether the study has the (optional) part; a study without a package (an ad-hoc
        study of the tests) has none."""
        if importlib.util.find_spec(f"{STUDIES_PACKAGE}.{self.name}") is None:
            return False
        return importlib.util.find_spec(self.module_name(part)) is not None

    def part(self, part: str) -> ModuleType:
        """The imported module of ``part``."""
        return importlib.import_module(self.module_name(part))

    def command(self, cmd: Command) -> Callable[..., None]:
        """The function that runs ``cmd``, one of :attr:`commands` (its module imported now)."""
        if cmd not in self.commands:
            raise ValueError(f"{cmd.name!r} is no command of study {self.name!r}")
        return getattr(importlib.import_module(f"{STUDIES_PACKAGE}.{self.name}.{cmd.module}"),
                       cmd.function)


@dataclass(frozen=True)
class Registry:
    """The registered studies' declarations in report order, as the entry points hand them down."""

    studies: tuple[Study, ...]

    @property
    def names(self) -> tuple[str, ...]:
        """The study names, in report order."""
        return tuple(s.name for s in self.studies)

    def __contains__(self, name: object) -> bool:
        return name in self.names

    def __iter__(self) -> Iterator[Study]:
        return iter(self.studies)

    def get(self, name: str) -> Study:
        """The study ``name``; ``ValueError`` naming the known ones otherwise."""
        for s in self.studies:
            if s.name == name:
                return s
        raise ValueError(f"unknown study {name!r}; known: {', '.join(self.names)}")
