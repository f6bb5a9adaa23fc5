"""profiles/slurm plans the paper scale as declared: a dry run (no Slurm needed) of the README's
cluster command, with a site file (partition, account, QoS, a runtime ceiling) and a
command-line ``--set-resources`` for one rule, lists every study's trial jobs with the size
profiles/slurm/resources.yaml gives their rule (capped by the ceiling), the site's settings on
top and the one override on its one rule only (a grouped rule's runtime its share of the
ceiling); the gathering trials' worker pool is their job's cpus_per_task; the Slurm jobs planned
(group jobs and jobs of their own) are replication.cluster's count, at most 300."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from replication.cluster import MAX_PAPER_JOBS, load_groups, load_sizes, slurm_jobs
from replication.config import conditions
from replication.studies import STUDIES

ROOT = Path(__file__).resolve().parents[1]
CHECKED = ("mem_mb", "runtime", "cpus_per_task", "slurm_partition", "slurm_account", "qos")
SITE = {"slurm_partition": "compute", "slurm_account": "myproj", "slurm_qos": "normal",
        "slurm_runtime_max": 600}
#: one rule's resource set on the command line: it must change that rule's value only
OVERRIDE = ("neat_sane_gathering_trials", "cpus_per_task", 4)



def _jobs(text: str) -> list[dict]:
    """Each job of a dry run's output: rule, wildcards, resources, shell command, and the group
    job it belongs to (``group``: its number in the output, or ``None``: a job of its own)."""
    jobs, job, groups = [], None, 0
    for line in text.splitlines():
        if re.search(r"\] Group job \w+ \(jobs in lexicogr\. order\):$", line):
            groups += 1
            continue
        m = re.match(r"^(?:local)?rule (\w+):$", line.strip())
        if m and not line.startswith(" " * 8):
            job = {"rule": m.group(1), "resources": {}, "shell": "",
                   "group": groups if line.startswith("    ") else None}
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
    site = work / "site.yaml"
    site.write_text(yaml.safe_dump(SITE))
    rule, key, value = OVERRIDE
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(work),
         "-n", "--printshellcmds", "--workflow-profile", str(ROOT / "profiles" / "slurm"),
         "--configfile", str(site), "--set-resources", f"{rule}:{key}={value}",
         "--config", "scale=paper"],
        cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    assert not (work / "results").exists()
    return _jobs(res.stdout + res.stderr)


def _declared(rule: str) -> dict[str, str]:
    """What a job of the rule must get: its size, the runtime capped, the site's settings, the
    command line's one override."""
    size = load_sizes(ROOT / "profiles" / "slurm" / "resources.yaml")[rule]
    out = {k: str(v) for k, v in size.items()}
    # a grouped rule's members run in turn: each gets its share of the ceiling
    members = load_groups(ROOT / "profiles" / "slurm").get(rule, 1)
    out["runtime"] = str(min(size["runtime"], SITE["slurm_runtime_max"] // members))
    out.update(slurm_partition=SITE["slurm_partition"], slurm_account=SITE["slurm_account"],
               qos=SITE["slurm_qos"])
    if rule == OVERRIDE[0]:
        out[OVERRIDE[1]] = str(OVERRIDE[2])
    return out


def test_profile_sets_no_per_rule_resources():
    """A profile's set-resources is replaced whole by a command line's: the profile has none,
    the workflow gives every job its size (resources.yaml)."""
    profile = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    assert "set-resources" not in profile
    sizes = load_sizes(ROOT / "profiles" / "slurm" / "resources.yaml")
    assert {f"{s}_trials" for s in STUDIES} | {"neat_a1_pipeline_check"} == set(sizes)


@pytest.mark.parametrize("study", STUDIES)
def test_every_trial_job_planned_with_the_profile_resources(dry_run, study):
    rule = f"{study}_trials"
    jobs = [j for j in dry_run if j["rule"] == rule]
    assert len(jobs) == sum(len(c.chunks) for c in conditions(study, "paper"))
    want = _declared(rule)
    for job in jobs:
        got = {k: job["resources"].get(k) for k in CHECKED}
        assert got == {k: want[k] for k in CHECKED}, (job.get("wildcards"), got)
        # the trial's worker pool is the job's cores (REPLICATION_WORKERS; same bytes for any n)
        assert f"REPLICATION_WORKERS={want['cpus_per_task']} " in job["shell"], job["shell"]


def test_planned_slurm_jobs_are_the_groups_and_within_the_limit(dry_run):
    """The dry run's Slurm jobs (each group job, and each job of its own of a rule that runs on
    Slurm) are what replication.cluster counts from the budgets and the profile, at most
    MAX_PAPER_JOBS; a group holds jobs of one grouped rule, at most group-components of them."""
    sizes = load_sizes(ROOT / "profiles" / "slurm" / "resources.yaml")
    groups = load_groups(ROOT / "profiles" / "slurm")
    slurm = [j for j in dry_run if j["rule"] in sizes]
    alone = [j for j in slurm if j["group"] is None]
    members: dict[int, list[str]] = {}
    for j in slurm:
        if j["group"] is not None:
            members.setdefault(j["group"], []).append(j["rule"])
    assert not {j["rule"] for j in alone} & set(groups)
    for rules in members.values():
        assert len(set(rules)) == 1 and rules[0] in groups and len(rules) <= groups[rules[0]], rules
    planned = len(alone) + len(members)
    counts = slurm_jobs(list(STUDIES), "paper")
    assert planned == sum(n for _, n in counts.values()), counts
    assert planned <= MAX_PAPER_JOBS


def test_pipeline_check_job_has_its_size_and_the_site(dry_run):
    jobs = [j for j in dry_run if j["rule"] == "neat_a1_pipeline_check"]
    assert len(jobs) == 1
    want = _declared("neat_a1_pipeline_check")
    assert {k: jobs[0]["resources"].get(k) for k in CHECKED} == {k: want[k] for k in CHECKED}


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
