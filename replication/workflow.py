"""What the Snakemake rules call: run a job's chunk of seeds, load a condition's results, analyse.

A chunk file ``chunk_<k>.json`` is the job's declared output: it lists the summaries of its
seeds and is written (atomically) only when every seed has finished, so a killed job leaves no
chunk file and Snakemake reruns it; the rerun resumes each seed from its checkpoint. A job's
seeds run in lockstep where the task allows it (``replication.lockstep``), with the same bytes.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from replication.config import Condition, condition, conditions
from replication.atomic import atomic_write
from replication.lockstep import run_trials
from replication.studies import get_study


def chunk_path(results: Path, cond: Condition, chunk: int) -> Path:
    """Declared output of one job."""
    return results / cond.name / f"chunk_{chunk}.json"


def run_chunk(study: str, name: str, scale: str, chunk: int, out: Path) -> Path:
    """Run the seeds of job ``chunk`` of a condition, then write the chunk file."""
    cond = condition(study, name, scale)
    if not 0 <= chunk < len(cond.chunks):
        raise ValueError(f"--chunk {chunk} out of range: {name} has {len(cond.chunks)} chunks")
    summaries = run_trials(cond, cond.chunks[chunk], Path(out))
    path = Path(out) / f"chunk_{chunk}.json"
    atomic_write(path, json.dumps(summaries, indent=1, sort_keys=True) + "\n")
    return path


def load_condition(results: Path, cond: Condition) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(per-trial summaries, per-generation logs) of a condition, tidy, seeds in order."""
    trials, logs = [], []
    for k in range(len(cond.chunks)):
        path = chunk_path(results, cond, k)
        if not path.is_file():
            raise FileNotFoundError(f"missing results file {path} (run its Snakemake job first)")
        trials.extend(json.loads(path.read_text()))
    for t in trials:
        log = pd.read_csv(results / cond.name / f"seed_{t['seed']}.csv")
        log.insert(0, "seed", t["seed"])
        log.insert(0, "condition", cond.name)
        logs.append(log)
    return pd.DataFrame(trials), pd.concat(logs, ignore_index=True)


def load_study_results(study: str, scale: str, results: Path) -> dict[str, tuple[pd.DataFrame, pd.DataFrame]]:
    """Results of every condition of a study."""
    return {c.name: load_condition(results, c) for c in conditions(study, scale)}


def analyse(study: str, scale: str, results: Path, paper: Path) -> None:
    """Tables, figures and claim verdicts of a study into ``paper`` (its own folder)."""
    get_study(study).part("analysis").analyse(load_study_results(study, scale, results), scale, Path(paper), Path(results))
