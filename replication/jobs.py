"""What a trial job of the workflow runs: one condition's chunk of seeds, then its chunk file.

A chunk file ``chunk_<k>.json`` is the job's declared output: it lists the summaries of its
seeds and is written (atomically) only when every seed has finished, so a killed job leaves no
chunk file and Snakemake reruns it; the rerun resumes each seed from its checkpoint. A job's
seeds run in lockstep where the task allows it (``replication.lockstep``), with the same bytes.

Kept apart from ``replication.workflow`` (which reads chunks back for the analysis, with
pandas) so that a trial job imports only what its trials run: a quick run starts about 300 of
them.
"""

from __future__ import annotations

import json
from pathlib import Path

from replication.atomic import atomic_write
from replication.config import Condition, condition
from replication.lockstep import run_trials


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
