"""profiles/slurm plans the paper scale as declared: a dry run (no Slurm needed) of the README's
cluster command lists every study's trial jobs with the resources the profile gives their rule,
and the gathering trials' worker pool is their job's cpus_per_task."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from replication.config import conditions
from replication.studies import STUDIES

ROOT = Path(__file__).resolve().parents[1]
CHECKED = ("mem_mb", "runtime", "cpus_per_task")



def _jobs(text: str) -> list[dict]:
    """Each job of a dry run's output: rule, wildcards, resources, shell command."""
    jobs, job = [], None
    for line in text.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):$", line.strip())
        if m and not line.startswith(" " * 8):
            job = {"rule": m.group(1), "resources": {}, "shell": ""}
            jobs.append(job)
        elif job is not None and line.strip().startswith("resources:"):
            for item in line.split(":", 1)[1].split(","):
                key, _, value = item.strip().partition("=")
                job["resources"][key] = value
        elif job is not None and line.strip().startswith("wildcards:"):
            job["wildcards"] = line.split(":", 1)[1].strip()
        elif job is not None and "-m replication chunk" in line:
            job["shell"] = line.strip()
    return jobs


@pytest.fixture(scope="module")
def dry_run(tmp_path_factory) -> list[dict]:
    pytest.importorskip("snakemake_executor_plugin_slurm",
                        reason="the profile's plugin options need pip install -e '.[cluster]'")
    work = tmp_path_factory.mktemp("work")
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(work),
         "-n", "--printshellcmds", "--workflow-profile", str(ROOT / "profiles" / "slurm"),
         "--config", "scale=paper"],
        cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    assert not (work / "results").exists()
    return _jobs(res.stdout + res.stderr)


def _declared(rule: str) -> dict[str, str]:
    profile = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    out = {k: str(v) for k, v in profile["default-resources"].items()}
    out.update({k: str(v) for k, v in profile.get("set-resources", {}).get(rule, {}).items()})
    return out


@pytest.mark.parametrize("study", STUDIES)
def test_every_trial_job_planned_with_the_profile_resources(dry_run, study):
    rule = f"{study}_trials"
    jobs = [j for j in dry_run if j["rule"] == rule]
    assert len(jobs) == sum(len(c.chunks) for c in conditions(study, "paper"))
    want = _declared(rule)
    assert set(CHECKED) <= set(want), f"profiles/slurm sets no {set(CHECKED) - set(want)} for {rule}"
    for job in jobs:
        got = {k: job["resources"].get(k) for k in CHECKED}
        assert got == {k: want[k] for k in CHECKED}, (job.get("wildcards"), got)
        # the trial's worker pool is the job's cores (REPLICATION_WORKERS; same bytes for any n)
        assert f"REPLICATION_WORKERS={want['cpus_per_task']} " in job["shell"], job["shell"]


def test_analysis_is_not_a_cluster_job():
    """The analysis, settings, test scores, report and the study targets run in the main
    snakemake process (localrule): only trials and the pipeline check become Slurm jobs."""
    text = "\n".join((ROOT / p).read_text() for p in
                     ("experiments/rules/study.smk", "experiments/eant2_servoing/Snakefile"))
    for name in ("STUDY", 'f"{STUDY}_analyse"', 'f"{STUDY}_settings"',
                 'f"eant2_servoing_test_scores_{_cond}"'):
        assert re.search(rf"name:\n\s+{re.escape(name)}\n\s+localrule: True\n", text), name
    root = (ROOT / "Snakefile").read_text().split("localrules:", 1)[1].split("\n\n", 1)[0]
    for rule in ["all", "report", "compare", "publish"]:
        assert re.search(rf"^\s+{rule},$", root, re.M), rule

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("slurm_profile"), pytest.mark.cluster, pytest.mark.exhaustive]
