"""``python -m replication verify``: rerun a seeded sample of a report's trials, compare per-run values.

A report folder (the committed ``paper/``) holds per-run tables: one row per trial (condition,
seed) with values the trial's summary gives (generations, best fitness, sizes, ...). Which
table's column is which summary key is data: ``experiments/per_run_tables.csv`` (``study,
table, column, key``; study ``*``: every study's ``tables/trials.csv``, written for every study
by ``replication.workflow.analyse``). :func:`verify` draws trials from those rows with a seeded
generator, reruns each in a temporary folder (never ``results/`` or ``paper/``) and compares
every value the tables hold for it with the rerun's summary: exact equality (a float as the
CSV wrote it, ``repr``, read back; an empty cell equals a missing key or NaN).

The draw: studies in a seeded random order, taken in turn; in each, a condition uniformly among
those with a trial left that fits the remaining budget of estimated core-seconds, then one of
its seeds uniformly; until ``n`` trials are drawn or nothing fits. So every study and every
condition has its chance whatever its number of runs, a cheap trial and a costly one alike as
long as it fits the budget. A trial's estimate is its condition's quick-scale cost per run at
the study's measured rates (``replication.costs.run_core_hours``, an upper bound), scaled by
the generations (evaluations, where the budget caps them) the table records over the budget's, plus :data:`OVERHEAD_SECONDS`. With
``n = None`` (``--sample all``) every trial of the tables reruns, with no budget.

This module is handed the registry (``replication.study.Registry``); it never imports the studies.
"""

from __future__ import annotations

import csv
import json
import math
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from replication.paths import EXPERIMENTS

if TYPE_CHECKING:
    from replication.study import Registry

#: which column of which per-run table is which key of a trial's summary
SPEC_FILE = "per_run_tables.csv"
SPEC_COLUMNS = ("study", "table", "column", "key")
#: the per-run table every study's analysis writes (``replication.workflow.analyse``)
TRIALS_TABLE = "trials"
#: core-seconds added to each trial's estimate: building the condition, the task's first load
OVERHEAD_SECONDS = 1.0
#: default budget of estimated core-seconds of a drawn sample (measured: the default sample ends
#: in under 5 minutes on 2 shared cores, README.md)
DEFAULT_BUDGET = 150.0
DEFAULT_SAMPLE = 12

TrialKey = tuple[str, str, int]


@dataclass(frozen=True)
class Value:
    """One per-run value a report holds: its trial, table, column, summary key and text."""

    study: str
    condition: str
    seed: int
    table: str
    column: str
    key: str
    committed: str


@dataclass(frozen=True)
class Outcome:
    """A value checked: what the report holds, what the rerun gave, whether they agree."""

    value: Value
    now: str
    same: bool


def read_spec(path: Path | None = None) -> list[dict[str, str]]:
    """The rows of ``experiments/per_run_tables.csv``; ``ValueError`` naming file and row if bad."""
    path = Path(path or EXPERIMENTS / SPEC_FILE)
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != SPEC_COLUMNS:
            raise ValueError(f"{path}: columns must be {','.join(SPEC_COLUMNS)}, got {reader.fieldnames}")
        rows = list(reader)
    for i, row in enumerate(rows, start=2):
        empty = [k for k in SPEC_COLUMNS if not row[k]]
        if empty:
            raise ValueError(f"{path}: line {i}: empty {', '.join(empty)}")
    return rows


def read_values(paper: Path, registry: Registry, spec: list[dict[str, str]]
                ) -> tuple[dict[TrialKey, list[Value]], list[str]]:
    """Every per-run value of the report folder ``paper``, by trial, and a note per registered
    study whose folder holds none of the tables (its trials cannot be checked)."""
    values: dict[TrialKey, list[Value]] = {}
    notes = []
    for study in registry.names:
        found = False
        rows = [r for r in spec if r["study"] in ("*", study)]
        for table in dict.fromkeys(r["table"] for r in rows):
            path = Path(paper) / study / "tables" / f"{table}.csv"
            if not path.is_file():
                continue
            found = True
            with open(path, newline="") as f:
                reader = csv.DictReader(f)
                header = reader.fieldnames or []
                columns = [r for r in rows if r["table"] == table]
                missing = [c for c in ("condition", "seed", *(r["column"] for r in columns)) if c not in header]
                if missing:
                    raise ValueError(f"{path}: no column {', '.join(missing)} "
                                     f"(per-run table of {EXPERIMENTS / SPEC_FILE})")
                for line, rec in enumerate(reader, start=2):
                    try:
                        seed = int(rec["seed"])
                    except ValueError:
                        raise ValueError(f"{path}: line {line}: seed {rec['seed']!r} is not an integer") from None
                    key = (study, rec["condition"], seed)
                    values.setdefault(key, []).extend(
                        Value(study, rec["condition"], seed, table, r["column"], r["key"], rec[r["column"]])
                        for r in columns)
        if not found:
            notes.append(f"{study}: no per-run table in {Path(paper) / study / 'tables'}: not checked")
    return values, notes


def _is_nan(x: object) -> bool:
    return isinstance(x, float) and math.isnan(x)


def text_of(now: object) -> str:
    """A summary value as a per-run table writes it (``repr`` of a float, empty for none)."""
    if now is None or _is_nan(now):
        return ""
    if isinstance(now, float):
        return repr(now)
    if isinstance(now, (list, dict)):
        return json.dumps(now, sort_keys=True)
    return str(now)


def same_value(committed: str, now: object) -> bool:
    """Whether a table's text and a summary's value are the same number, flag or text."""
    if committed == "" or now is None or _is_nan(now):
        return committed == "" and (now is None or _is_nan(now))
    if isinstance(now, bool):
        return committed == str(now)
    if isinstance(now, (int, float)):
        try:
            return float(committed) == float(now)
        except ValueError:
            return False
    return committed == text_of(now)


def estimates(registry: Registry, scale: str, trials: list[TrialKey],
              values: dict[TrialKey, list[Value]]) -> dict[TrialKey, float]:
    """Estimated core-seconds of each trial's rerun (the module docstring says how)."""
    from replication.config import conditions
    from replication.costs import run_core_hours

    per_run: dict[str, dict[str, float]] = {}
    caps: dict[tuple[str, str], tuple[str, float]] = {}
    for study in {t[0] for t in trials}:
        per_run[study] = run_core_hours(registry.get(study), scale)
        # the budget that bounds a run: its evaluations where the budget caps them, else generations
        caps.update({(study, c.name): ("evaluations", c.max_evaluations) if c.max_evaluations
                     else ("generations", c.max_generations) for c in conditions(study, scale)})
    out = {}
    for t in trials:
        study, name, _ = t
        if name not in per_run[study]:
            raise ValueError(f"{study}: condition {name!r} of the per-run tables is not a condition "
                             f"of experiments/{study}/config.yaml")
        key, cap = caps[(study, name)]
        done = [v.committed for v in values[t] if v.key == key]
        try:
            share = min(1.0, float(done[0]) / max(cap, 1)) if done else 1.0
        except ValueError:
            share = 1.0
        out[t] = per_run[study][name] * 3600 * share + OVERHEAD_SECONDS
    return out


def draw(trials: list[TrialKey], cost: dict[TrialKey, float], n: int | None, seed: int,
         budget: float) -> list[TrialKey]:
    """The sample: every trial (``n`` None), else ``n`` drawn as the module docstring says."""
    if n is None:
        return sorted(trials)
    if n < 1:
        raise ValueError(f"--sample must be a positive integer or 'all', got {n}")
    import numpy as np  # here: ``cli`` imports this module before numpy's pin is checked

    rng = np.random.default_rng(seed)
    tree: dict[str, dict[str, list[int]]] = {}
    for study, name, s in sorted(trials):
        tree.setdefault(study, {}).setdefault(name, []).append(s)
    studies = sorted(tree)
    order = [studies[i] for i in rng.permutation(len(studies))]
    picked: list[TrialKey] = []
    left = budget
    while len(picked) < n:
        took = False
        for study in order:
            fits = {c: [s for s in seeds if (study, c, s) not in picked and cost[(study, c, s)] <= left]
                    for c, seeds in tree[study].items()}
            names = [c for c, seeds in fits.items() if seeds]
            if not names:
                continue
            name = names[int(rng.integers(len(names)))]
            s = fits[name][int(rng.integers(len(fits[name])))]
            picked.append((study, name, s))
            left -= cost[(study, name, s)]
            took = True
            if len(picked) == n:
                break
        if not took:
            break
    return picked


def rerun(study: str, name: str, seed: int, scale: str) -> dict:
    """The summary of a fresh run of the trial, in a temporary folder removed afterwards."""
    from replication.config import condition
    from replication.trial import run_trial

    cond = condition(study, name, scale)
    if seed not in cond.seeds:
        raise ValueError(f"{study}/{name}: seed {seed} of the per-run tables is not one of the "
                         f"condition's {cond.runs} seeds at scale {scale}")
    with tempfile.TemporaryDirectory(prefix="replication-verify-") as tmp:
        return run_trial(cond, seed, Path(tmp), log=lambda m: None)


def report_scale(paper: Path) -> str | None:
    """The scale ``paper/PROVENANCE.json`` names, or None without one."""
    path = Path(paper) / "PROVENANCE.json"
    if not path.is_file():
        return None
    return json.loads(path.read_text()).get("scale")


def verify(registry: Registry, paper: Path, scale: str = "quick", n: int | None = DEFAULT_SAMPLE,
           seed: int = 0, budget: float = DEFAULT_BUDGET,
           out: Callable[[str], None] = print) -> list[Outcome]:
    """Rerun a sample of the report's trials; every checked value with its outcome.

    A progress line per trial, then a table (study, condition, seed, value, committed, now,
    same) go to ``out``."""
    paper = Path(paper)
    if not paper.is_dir():
        raise FileNotFoundError(f"--paper-dir {str(paper)!r}: no such folder")
    made_at = report_scale(paper)
    if made_at is not None and made_at != scale:
        raise ValueError(f"{paper / 'PROVENANCE.json'}: the report is of scale {made_at!r}, not --scale {scale!r}")
    values, notes = read_values(paper, registry, read_spec())
    if not values:
        raise ValueError(f"{paper}: no per-run table of {EXPERIMENTS / SPEC_FILE} found")
    trials = sorted(values)
    cost = estimates(registry, scale, trials, values)
    picked = draw(trials, cost, n, seed, budget)
    for note in notes:
        out(f"note: {note}")
    est = sum(cost[t] for t in picked)
    out(f"verify: {len(picked)} of {len(trials)} trials of {paper} (seed {seed}; estimated "
        f"{est:.0f} core-s{'' if n is None else f' of a budget of {budget:.0f}'})")
    outcomes: list[Outcome] = []
    t_all = time.perf_counter()
    for i, t in enumerate(picked, start=1):
        t0 = time.perf_counter()
        summary = rerun(*t, scale)
        mine = [Outcome(v, text_of(summary.get(v.key)), same_value(v.committed, summary.get(v.key)))
                for v in values[t]]
        outcomes.extend(mine)
        bad = sum(not o.same for o in mine)
        out(f"[{i}/{len(picked)}] {t[0]}/{t[1]} seed {t[2]}: {len(mine)} values, "
            f"{'all same' if not bad else f'{bad} DIFFER'} ({time.perf_counter() - t0:.1f} s, "
            f"estimated {cost[t]:.1f})")
    out("")
    out(outcome_table(outcomes))
    bad = [o for o in outcomes if not o.same]
    out(f"\n{len(outcomes) - len(bad)} of {len(outcomes)} values the same in "
        f"{time.perf_counter() - t_all:.0f} s" + ("" if not bad else "; differ: " + "; ".join(
            f"{o.value.study}/{o.value.condition} seed {o.value.seed} {o.value.table}.{o.value.column} "
            f"committed {o.value.committed} now {o.now}" for o in bad)))
    return outcomes


def outcome_table(outcomes: list[Outcome]) -> str:
    """A Markdown table of the checked values."""
    lines = ["| study | condition | seed | value | committed | now | same? |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {o.value.study} | {o.value.condition} | {o.value.seed} | {o.value.table}."
              f"{o.value.column} | {o.value.committed} | {o.now} | {'yes' if o.same else 'NO'} |"
              for o in outcomes]
    return "\n".join(lines)


def parse_sample(text: str) -> int | None:
    """``--sample``: a positive integer, or ``all`` (None)."""
    if text == "all":
        return None
    try:
        n = int(text)
    except ValueError:
        raise ValueError(f"--sample must be a positive integer or 'all', got {text!r}") from None
    if n < 1:
        raise ValueError(f"--sample must be a positive integer or 'all', got {text!r}")
    return n


def main_exit(outcomes: list[Outcome]) -> int:
    """Exit status of ``verify``: 1 if any value differs, else 0."""
    return 1 if any(not o.same for o in outcomes) else 0

