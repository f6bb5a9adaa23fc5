"""What the Snakemake analysis rules call: load a condition's results, check them, analyse.

A trial job's side (a chunk of seeds, its chunk file ``chunk_<k>.json``) is
``replication.jobs``.

The analysis trusts nothing it reads: every trial summary of a chunk and every file it records
must match their digests, a manifest (``test_scores.done``) the files it lists, and every file
that fails to decode is named. It writes into a staging folder that replaces ``paper/<study>``
only when it has succeeded.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import pandas as pd

from replication.analysis.files import read_csv, verify_manifest
from replication.analysis.report import write_table
from replication.atomic import replace_dir
from replication.config import Condition, conditions
from replication.integrity import IntegrityError, chunk_problem, read_json, summary_problem
from replication.jobs import chunk_path
from replication.studies import get_study
from replication.trial import TrialPaths
from replication.verify import TRIALS_TABLE

#: an analysis input named so is a manifest: ``sha256sum`` lines of the files it vouches for
MANIFEST_SUFFIX = ".done"


def rerun_hint(study: str, scale: str, path: Path) -> str:
    """The command that reruns the job of ``path`` and what depends on it. (Deleting the file
    is not enough: Snakemake recreates a missing intermediate file only when a later output
    is out of date.)"""
    return f"snakemake {study} --forcerun {path} --config scale={scale}"


def chunk_identity(cond: Condition) -> dict:
    """What every trial summary of a chunk of ``cond`` says it is (its seed aside)."""
    return {"study": cond.study, "condition": cond.name, "scale": cond.scale}


def load_chunk(path: Path) -> list[dict]:
    """The trial summaries of a chunk file, each checked against its digest and the digests of
    the files it records; ``IntegrityError`` naming the file otherwise."""
    if not path.is_file():
        raise FileNotFoundError(f"missing results file {path} (run its Snakemake job first)")
    summaries = read_json(path)
    if not isinstance(summaries, list):
        raise IntegrityError(f"{path}: not a list of trial summaries")
    for i, summary in enumerate(summaries):
        problem = summary_problem(summary, path.parent)
        if problem is not None:
            seed = summary.get("seed", f"#{i}") if isinstance(summary, dict) else f"#{i}"
            raise IntegrityError(f"{path}: seed {seed}: {problem}")
    return summaries


def load_condition(results: Path, cond: Condition) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(per-trial summaries, per-generation logs) of a condition, tidy, seeds in order. Every
    trial's summary and deterministic files must match their digests; its timing file (read by
    some analyses, not reproducible, so not digested) must parse."""
    trials, logs = [], []
    for k in range(len(cond.chunks)):
        path = chunk_path(results, cond, k)
        try:
            chunk = load_chunk(path)
            seeds = [t.get("seed") for t in chunk]
            if seeds != list(cond.chunks[k]):
                raise IntegrityError(f"{path}: holds seeds {seeds}, job {k} of {cond.name} has "
                                     f"seeds {list(cond.chunks[k])}")
            problem = chunk_problem(path, {**chunk_identity(cond), "fingerprint": cond.fingerprint},
                                    cond.chunks[k])
            if problem is not None:  # another condition's, scale's or code's chunk
                raise IntegrityError(problem)
            trials.extend(chunk)
        except IntegrityError as exc:
            raise IntegrityError(f"{exc}; to rerun the job (damaged trials rerun, intact ones "
                                 f"are reused): {rerun_hint(cond.study, cond.scale, path)}") from None
    for t in trials:
        paths = TrialPaths(results / cond.name, t["seed"])
        if paths.timing.is_file():
            read_csv(paths.timing)
        log = read_csv(paths.log)
        log.insert(0, "seed", t["seed"])
        log.insert(0, "condition", cond.name)
        logs.append(log)
    return pd.DataFrame(trials), pd.concat(logs, ignore_index=True)


def load_study_results(study: str, scale: str, results: Path) -> dict[str, tuple[pd.DataFrame, pd.DataFrame]]:
    """Results of every condition of a study."""
    return {c.name: load_condition(results, c) for c in conditions(study, scale)}


def check_analysis_inputs(study: str, scale: str, results: Path) -> None:
    """The study's extra analysis inputs are intact: a manifest (``*.done``) matches the digests
    it lists, a CSV parses, every CSV of a folder (``settings/``) parses."""
    spec = get_study(study)
    inputs = [Path(results) / name for name in spec.analysis_inputs]
    if spec.has("settings"):
        inputs.append(Path(results) / "settings")
    for path in inputs:
        if path.suffix == MANIFEST_SUFFIX:
            try:
                verify_manifest(path)
            except IntegrityError as exc:
                raise IntegrityError(f"{exc}; to rerun its rule: "
                                     f"{rerun_hint(study, scale, path)}") from None
        elif path.is_dir():
            for f in sorted(path.glob("*.csv")):
                read_csv(f)
        elif path.suffix == ".csv" and path.is_file():
            read_csv(path)


#: the per-run values every study's report holds (what ``python -m replication verify`` checks)
TRIALS_COLUMNS = ("generations", "evaluations", "steps", "solved", "fitness", "nodes", "connections")


def trials_table(loaded: dict[str, tuple[pd.DataFrame, pd.DataFrame]]) -> pd.DataFrame:
    """One row per trial of every condition: condition, seed and :data:`TRIALS_COLUMNS` from its
    summary (``tables/trials.csv`` of every study; ``replication.verify`` reruns and compares)."""
    columns = ["condition", "seed", *TRIALS_COLUMNS]
    parts = [trials.assign(condition=name)[columns] for name, (trials, _) in loaded.items()]
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=columns)


def analyse(study: str, scale: str, results: Path, paper: Path) -> None:
    """Tables, figures and claim verdicts of a study into ``paper/<study>``, all or nothing.

    The inputs are checked first (digests, decodable files); the analysis writes into a staging
    folder beside ``paper/<study>``, which replaces it only when the analysis has succeeded: a
    failed analysis leaves the previous folder whole.
    """
    paper, results = Path(paper), Path(results)
    loaded = load_study_results(study, scale, results)
    check_analysis_inputs(study, scale, results)
    paper.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=paper, prefix=f".{study}.staging."))
    try:
        get_study(study).part("analysis").analyse(loaded, scale, staging, results)
        made = staging / study
        if not made.is_dir():
            raise RuntimeError(f"the analysis of {study} wrote nothing into {made}")
        write_table(trials_table(loaded), made / "tables" / TRIALS_TABLE)
        replace_dir(made, paper / study)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
