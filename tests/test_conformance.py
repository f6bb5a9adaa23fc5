"""One conformance test for every registered method: same seed same bytes, a SIGKILLed trial
resumes to the same bytes, 1 and 2 Snakemake cores give the same bytes.

Each method is run on the first condition that uses it in the study configs (smoke budget, a
few generations), copied into a temporary study ``conformance`` (``REPLICATION_EXPERIMENTS``
points the runner there). A method joins by registration: nothing here names one.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
import yaml
from conftest import EXPERIMENTS, ROOT

from replication.algorithms import METHODS
from replication.config import read_study
from replication.tasks import get_task
from replication.trial import KILL_ENV, TrialPaths

GENERATIONS = 4


def _first_conditions() -> dict[str, tuple[str, dict, dict]]:
    """method -> (study, condition, smoke budget) of the first condition that uses it."""
    found: dict[str, tuple[str, dict, dict]] = {}
    for cfg in sorted(EXPERIMENTS.glob("*/config.yaml")):
        raw = read_study(cfg.parent.name)
        for cond in raw["conditions"].values():
            found.setdefault(cond["method"], (cfg.parent.name, cond,
                                              raw["budgets"]["smoke"][cond["budget"]]))
    return found


@pytest.fixture(scope="module")
def experiments(tmp_path_factory) -> Path:
    """A study 'conformance' with one short condition per registered method."""
    root = tmp_path_factory.mktemp("experiments")
    shutil.copytree(EXPERIMENTS / "rules", root / "rules")
    shutil.copy(EXPERIMENTS / "environment.yaml", root / "environment.yaml")
    study = root / "conformance"
    study.mkdir()
    conditions, budgets = {}, {}
    for method, (src_study, cond, budget) in sorted(_first_conditions().items()):
        for f in (EXPERIMENTS / src_study).iterdir():  # the files its parameters may name
            if f.is_file() and f.suffix not in (".yaml", ".md", ".csv") and f.name != "Snakefile":
                shutil.copy(f, study / f.name)
        for f in get_task(cond["task"]).data_files:  # task sets, read from their study's folder
            (root / f.relative_to(EXPERIMENTS)).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(f, root / f.relative_to(EXPERIMENTS))
        cond = {**cond, "budget": method}
        conditions[method] = cond
        budgets[method] = {**budget, "runs": 2, "seeds_per_job": 2,
                           "max_generations": GENERATIONS}
    config = {"study": "conformance", "conditions": conditions,
              "budgets": {s: budgets for s in ("smoke", "quick", "paper")}}
    (study / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    (study / "Snakefile").write_text('STUDY = "conformance"\n\n\ninclude: "../rules/study.smk"\n')
    return root


def _env(experiments: Path, **extra: str) -> dict:
    return {**os.environ, "REPLICATION_EXPERIMENTS": str(experiments), **extra}


def _trial(experiments: Path, method: str, out: Path, seed: int = 0, **env: str):
    cmd = [sys.executable, "-m", "replication", "trial", "conformance", method, "--seed",
           str(seed), "--scale", "smoke", "--out", str(out)]
    return subprocess.run(cmd, env=_env(experiments, **env), capture_output=True, text=True)


def _digests(out: Path, seed: int = 0) -> dict[str, str]:
    files = sorted(p for p in out.glob(f"seed_{seed}*") if ".timing" not in p.name)
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


def test_every_registered_method_is_used_by_a_study():
    assert set(METHODS) <= set(_first_conditions())


@pytest.mark.parametrize("method", sorted(METHODS))
def test_a_methods_summary_leaves_the_trial_record_intact(experiments, tmp_path, method):
    """A method's ``summary()`` is merged into the trial's record: none of its keys may replace
    the record's own (a CMA-ES ``condition`` once replaced the condition's name, and the
    analysis rightly refused the chunk as damaged)."""
    run = _trial(experiments, method, tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    record = json.loads((tmp_path / "seed_0.json").read_text())
    assert (record["study"], record["condition"], record["seed"], record["scale"]) == \
        ("conformance", method, 0, "smoke")
    assert record["method"] == method and 1 <= record["generations"] <= GENERATIONS
    assert record["fitness"] == record["champion"]["fitness"]


@pytest.mark.exhaustive
@pytest.mark.parametrize("method", sorted(METHODS))
def test_same_seed_same_bytes_and_sigkill_resumes(experiments, tmp_path, method):
    if method not in _first_conditions():
        pytest.fail(f"method {method!r} is registered but no study config uses it")
    clean = _trial(experiments, method, tmp_path / "a")
    assert clean.returncode == 0, clean.stderr[-2000:]
    assert _trial(experiments, method, tmp_path / "b").returncode == 0
    reference = _digests(tmp_path / "a")
    assert {"seed_0.csv", "seed_0.json"} <= set(reference)
    assert _digests(tmp_path / "b") == reference
    other = _trial(experiments, method, tmp_path / "c", seed=1)
    assert other.returncode == 0 and _digests(tmp_path / "c", 1)["seed_1.csv"] != reference["seed_0.csv"]

    killed = _trial(experiments, method, tmp_path / "k", **{KILL_ENV: "1"})
    paths = TrialPaths(tmp_path / "k", 0)
    assert killed.returncode == -9, killed.stderr[-2000:]
    assert paths.checkpoint.exists() and not paths.champion.exists()
    assert not list((tmp_path / "k").glob(".*.tmp")), "no half-written file may survive"
    resumed = _trial(experiments, method, tmp_path / "k")
    assert resumed.returncode == 0 and "resuming at generation 2" in resumed.stderr
    assert _digests(tmp_path / "k") == reference


@pytest.mark.exhaustive
def test_one_and_two_snakemake_cores_give_the_same_bytes(experiments, tmp_path):
    methods = sorted(_first_conditions())
    targets = [f"results/conformance/smoke/{m}/chunk_0.json" for m in methods]
    digests = []
    for cores in (1, 2):
        work = tmp_path / f"cores{cores}"
        work.mkdir()
        run = subprocess.run(
            [sys.executable, "-m", "snakemake", "-s", str(experiments / "conformance" / "Snakefile"),
             "--directory", str(work), "--cores", str(cores), *targets, "--config", "scale=smoke"],
            env=_env(experiments), capture_output=True, text=True, cwd=ROOT)
        assert run.returncode == 0, run.stderr[-3000:]
        files = sorted(p for p in (work / "results").rglob("*") if p.is_file()
                       and ".snakemake" not in p.parts and "timing" not in p.name and p.suffix != ".log")
        digests.append({str(p.relative_to(work)): hashlib.sha256(p.read_bytes()).hexdigest()
                        for p in files})
    assert len(digests[0]) >= 4 * len(methods) and digests[0] == digests[1]

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("conformance")]


def test_a_summary_that_would_replace_a_record_key_is_refused(tmp_path, monkeypatch):
    """The runner, not the method, owns the record's keys: a clash stops the trial with the
    method and the keys named, and no record is written."""
    from replication.algorithms.cmaes import CmaEs
    from replication.config import condition
    from replication.trial import run_trial

    cond = replace(condition("neat_a1", "cartpole_cmaes", "smoke"), max_generations=2)
    monkeypatch.setattr(CmaEs, "summary", lambda self: {"sigma": 1.0, "condition": 2.9})
    with pytest.raises(RuntimeError, match=r"'cmaes'.*\['condition'\]"):
        run_trial(cond, 0, tmp_path)
    assert not (tmp_path / "seed_0.json").exists()
