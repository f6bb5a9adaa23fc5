"""The values of a study's data tables checked against their meaning, one line naming the file,
the row's key, the column and the value.

``experiments/<study>/scales.csv`` (the scale that tests a claim and its cost), ``rates.csv``
(measured rates of the work units) and ``original_numbers.csv`` (the source's numbers) are read
by the report and the cost table; a negative cost, a rate of zero, a NaN or a repeated key would
otherwise be printed as it is. The workflow checks every study's tables when it is parsed
(:func:`check_study_data`); ``replication.analysis.report.scale_needs`` can call
:func:`check_scales` on the file it reads.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

SCALES = ("smoke", "quick", "paper")
SCALES_COLUMNS = ["claim_id", "scale", "core_hours", "basis"]
RATES_COLUMNS = ["unit", "per_core_second", "bench_key", "machine", "date"]
NUMBERS_COLUMNS = ["claim_id", "name", "value"]


class DataFileError(ValueError):
    """A data table whose columns or values do not mean what they must; the message names it."""


def _rows(path: Path, columns: list[str]) -> list[dict[str, str]]:
    """The rows of a CSV with exactly ``columns``; ``DataFileError`` naming the file otherwise."""
    path = Path(path)
    try:
        with path.open(encoding="utf-8", newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = reader.fieldnames
    except (UnicodeDecodeError, csv.Error) as exc:
        raise DataFileError(f"{path}: not a readable CSV ({exc})") from None
    if header != columns:
        raise DataFileError(f"{path}: columns {header}, expected {columns}")
    for i, row in enumerate(rows, 2):
        if None in row or None in row.values():
            raise DataFileError(f"{path}: line {i}: {len(columns)} cells expected")
    return rows


def _number(path: Path, where: str, column: str, text: str, *, positive: bool = False) -> float:
    """``text`` as a finite number >= 0 (> 0 with ``positive``); else ``DataFileError``."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    bound_ok = value > 0 if positive else value >= 0
    if not (math.isfinite(value) and bound_ok):
        need = "a finite number > 0" if positive else "a finite number >= 0"
        raise DataFileError(f"{path}: {where}: {column} = {text!r} is not {need}")
    return value


def _unique(path: Path, key: str, seen: set, value: object) -> None:
    if value in seen:
        raise DataFileError(f"{path}: {key} = {value!r} appears twice (which row holds?)")
    seen.add(value)


def check_scales(path: Path) -> None:
    """``scales.csv``: exact columns, one row per claim (the row ``*`` present), a scale of
    smoke, quick, paper or none, and for a scale a cost in core-hours that is finite and >= 0."""
    seen: set = set()
    for row in _rows(path, SCALES_COLUMNS):
        claim = row["claim_id"]
        where = f"claim {claim!r}"
        if not claim.strip():
            raise DataFileError(f"{path}: claim_id = {claim!r} is empty")
        _unique(path, "claim_id", seen, claim)
        if row["scale"] not in (*SCALES, "none"):
            raise DataFileError(f"{path}: {where}: scale = {row['scale']!r} is none of "
                                f"{', '.join(SCALES)}, none")
        if row["scale"] != "none":
            _number(path, where, "core_hours", row["core_hours"])
    if "*" not in seen:
        raise DataFileError(f"{path}: no row claim_id = '*' (the scale that tests the study's "
                            "other claims)")


def check_rates(path: Path) -> None:
    """``rates.csv``: exact columns, one row per unit, a rate that is finite and > 0."""
    seen: set = set()
    for row in _rows(path, RATES_COLUMNS):
        _unique(path, "unit", seen, row["unit"])
        _number(path, f"unit {row['unit']!r}", "per_core_second", row["per_core_second"],
                positive=True)


def check_numbers(path: Path) -> None:
    """``original_numbers.csv``: exact columns, one row per (claim, name), a finite value."""
    seen: set = set()
    for row in _rows(path, NUMBERS_COLUMNS):
        key = (row["claim_id"], row["name"])
        _unique(path, "(claim_id, name)", seen, key)
        try:
            value = float(row["value"])
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise DataFileError(f"{path}: claim {key[0]!r} name {key[1]!r}: value = "
                                f"{row['value']!r} is not a finite number")


CHECKS = {"scales.csv": check_scales, "rates.csv": check_rates, "original_numbers.csv": check_numbers}


def check_study_data(folder: Path) -> None:
    """Every checked table of a study folder (:data:`CHECKS`) that exists; ``scales.csv`` must."""
    folder = Path(folder)
    if not (folder / "scales.csv").is_file():
        raise DataFileError(f"{folder / 'scales.csv'}: missing")
    for name, check in CHECKS.items():
        if (folder / name).is_file():
            check(folder / name)


#: files of a study folder that no rule's output depends on: prose, the rules themselves (their
#: code is Snakemake's own trigger), the measured rates (the cost table only) and the list of
#: episode animations (read by the workflow's animation rules, ``replication.animate``)
NOT_READ = ("README.md", "Snakefile", "rates.csv", "animations.csv")


def study_reads(folder: Path, data_files: list[str | Path]) -> list[str]:
    """What a study's settings, analysis and test-score rules may read, declared as their inputs:
    the study schema, every data file of the study folder (:data:`NOT_READ` aside) and the
    tasks' data files of its conditions (``data_files``: the servoing task sets, also read by
    ``cross_study``). ``tests/test_rule_inputs.py`` traces each rule's reads against this."""
    folder = Path(folder)
    files = {str(folder.parent / "study.schema.yaml")}
    files.update(str(p) for p in folder.iterdir() if p.is_file() and p.name not in NOT_READ
                 and not p.name.startswith("."))
    files.update(str(Path(p)) for p in data_files)
    return sorted(files)
