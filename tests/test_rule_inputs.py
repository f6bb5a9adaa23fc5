"""Every rule lists every file it reads: each rule's reads are traced while the code it runs
runs (Python's ``open`` audit events, in a fresh process, so no cache hides a read), and every
file of the repository it opens must be one of the rule's inputs (``STUDY_READS`` of
``experiments/rules/study.smk``: ``replication.datafiles.study_reads``). A trial rule's reads
enter through its ``params.fingerprint`` (the config, the INI, the task files, the code:
``tests/test_fingerprints.py``). The exhaustive test checks the Snakefile's jobs list them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EXPERIMENTS, ROOT

from replication.config import conditions
from replication.datafiles import NOT_READ, study_reads
from replication.studies import STUDIES, get_study

TRACE = r"""
import json, os, sys
from pathlib import Path
root = Path(sys.argv[1]).resolve()
reads, on = set(), [False]
def hook(event, args):
    if on[0] and event == "open" and isinstance(args[0], (str, bytes, os.PathLike)):
        path = Path(os.fsdecode(args[0])).resolve()
        if root in path.parents and path.is_file():
            reads.add(str(path))
sys.addaudithook(hook)
import importlib
module, function, *rest = sys.argv[2:]
fn = getattr(importlib.import_module(module), function)
on[0] = True
fn(*rest)
on[0] = False
print(json.dumps(sorted(reads)))
"""


def traced_reads(module: str, function: str, *args: str) -> set[str]:
    """The files under the repository that ``module.function(*args)`` opens, in a fresh process."""
    res = subprocess.run([sys.executable, "-c", TRACE, str(ROOT), module, function, *args],
                         capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)},
                         cwd=ROOT, check=True)
    return set(json.loads(res.stdout.strip().splitlines()[-1]))


def declared(study: str) -> set[str]:
    data = sorted({str(f) for c in conditions(study, "smoke") for f in c.task_spec.data_files})
    return {str(Path(p).resolve()) for p in study_reads(EXPERIMENTS / study, data)}


SETTINGS = [s for s in STUDIES if get_study(s).has("settings")]


@pytest.mark.parametrize("study", SETTINGS)
def test_the_settings_rule_lists_every_file_its_code_reads(tmp_path, study):
    reads = traced_reads("replication.studies", "write_settings", study, str(tmp_path))
    data = {r for r in reads if Path(r).is_relative_to(EXPERIMENTS.resolve())}
    assert data, f"{study}: the trace saw no data file (is the hook working?)"
    missing = data - declared(study)
    assert not missing, f"{study}_settings reads {sorted(missing)} but does not list them as inputs"


def test_a_study_folder_file_is_declared_unless_no_rule_reads_it():
    for study in STUDIES:
        files = {str(p.resolve()) for p in (EXPERIMENTS / study).iterdir() if p.is_file()}
        undeclared = {f for f in files - declared(study) if Path(f).name not in NOT_READ}
        assert not undeclared, (study, undeclared)


def test_the_servoing_task_sets_are_inputs_of_both_studies_that_read_them():
    for study in ("eant2_servoing", "cross_study"):
        names = {Path(p).name for p in declared(study)}
        assert {"tasks_train.npz", "tasks_test.npz"} <= names, (study, names)


@pytest.mark.exhaustive
def test_the_snakefile_jobs_list_the_declared_reads(tmp_path):
    """A dry run of every settings and test-score job: each lists the declared reads."""
    work = tmp_path / "work"
    work.mkdir()
    targets = [f"{s}_settings" for s in SETTINGS] + ["eant2_servoing_test_scores_eant2"]
    res = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-n", "-c1",
                          "--forceall", "--directory", str(work), *targets, "--config", "scale=smoke"],
                         capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert res.returncode == 0, res.stdout + res.stderr
    jobs = res.stdout.split("\nrule ")
    for target in targets:
        block = next(b for b in jobs if b.startswith(f"{target}:"))
        study = "eant2_servoing" if target.startswith("eant2_servoing") else target.removesuffix("_settings")
        inputs = block.split("input: ", 1)[1].split("\n", 1)[0]
        for path in declared(study):
            assert path in inputs or os.path.relpath(path, work) in inputs, (target, path)
