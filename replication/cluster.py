"""The size of each cluster job and the site's settings applied to it.

``profiles/slurm/resources.yaml`` holds per rule the job size (``runtime`` in minutes,
``mem_mb``, ``cpus_per_task``); a site's settings are workflow config keys (``--configfile
site.yaml`` or ``--config key=value``): ``slurm_partition``, ``slurm_account``, ``slurm_qos``
and ``slurm_runtime_max`` (a ceiling in minutes). The workflow gives every rule that runs as a
Slurm job these resources, so a site's settings never replace a rule's size (Snakemake's
``--set-resources`` and ``--default-resources`` on the command line replace the profile's whole
setting), and a ``--set-resources RULE:KEY=VALUE`` on the command line changes only that rule.

The profile groups the short trials jobs of some rules (``groups``, ``group-components``): one
Slurm job runs several of them in turn; :func:`slurm_jobs` counts the Slurm jobs a scale submits
(the README's cost block shows them, a test holds the paper scale to :data:`MAX_PAPER_JOBS`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import yaml

from replication.paths import ROOT

#: the job size every rule of the table must give (the Slurm plugin's resource names)
SIZE_KEYS = ("runtime", "mem_mb", "cpus_per_task")
#: site config key -> the Slurm plugin's resource name
SITE_RESOURCES = {"slurm_partition": "slurm_partition", "slurm_account": "slurm_account",
                  "slurm_qos": "qos"}
#: the site config key of the runtime ceiling (minutes)
RUNTIME_MAX = "slurm_runtime_max"
#: the executors that run a job on this machine with its threads as its cores
LOCAL_EXECUTORS = frozenset({"local", "touch"})


def load_sizes(path: str | Path) -> dict[str, dict[str, int]]:
    """The job size of each rule, checked: every rule gives each of :data:`SIZE_KEYS` as a
    positive integer and nothing else (a typo would silently size nothing)."""
    path = Path(path)
    table = yaml.safe_load(path.read_text()) or {}
    if not isinstance(table, dict):
        raise ValueError(f"{path}: expected a mapping of rule -> job size, got {type(table).__name__}")
    for rule, size in table.items():
        if not isinstance(size, dict) or set(size) != set(SIZE_KEYS):
            raise ValueError(f"{path}: {rule}: expected exactly the keys {', '.join(SIZE_KEYS)},"
                             f" got {size!r}")
        for key, value in size.items():
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"{path}: {rule}.{key} = {value!r}: expected a positive integer")
    return table


def site_resources(config: dict) -> dict[str, str]:
    """The Slurm resources a site's config keys set (partition, account, QoS); a key that is
    absent or empty sets nothing, so the plugin's and the cluster's defaults apply."""
    return {resource: str(config[key]) for key, resource in SITE_RESOURCES.items()
            if config.get(key) not in (None, "")}


def job_size(sizes: dict[str, dict[str, int]], rule: str, config: dict, members: int = 1) -> dict[str, int]:
    """A rule's job size from the table, its runtime capped by the site's ``slurm_runtime_max``
    (a trial cut by the cap resumes from its checkpoint in the next attempt). A rule grouped
    ``members`` jobs to a Slurm job (:func:`group_size`: they run one after another) gets a
    share of the cap, so that the group's runtime stays within it."""
    if rule not in sizes:
        raise KeyError(f"profiles/slurm/resources.yaml gives no job size for rule {rule}")
    size = dict(sizes[rule])
    ceiling = config.get(RUNTIME_MAX)
    if ceiling:
        size["runtime"] = min(size["runtime"], max(int(ceiling) // members, 1))
    return size


# -- grouped jobs: many short trial jobs in one Slurm job each -----------------------------
#: the workflow profile's keys that group a rule's jobs (Snakemake's ``--groups RULE=GROUP`` and
#: ``--group-components GROUP=N``): the Slurm plugin submits each group job as one Slurm job
GROUPS_KEY, COMPONENTS_KEY = "groups", "group-components"
#: the Slurm plugin (2.8.0) runs a group job's members one after another (its job step runs
#: snakemake with ``--jobs 1``); Snakemake sizes a group so only when the main process has
#: ``cores: 1`` (else as if its members ran at once: their cores and memory summed, the longest
#: runtime), so a profile that groups must set it
GROUP_CORES = 1
#: the Slurm workflow profile (its config.yaml and resources.yaml)
PROFILE = ROOT / "profiles" / "slurm"
#: at most this many Slurm jobs at the paper scale (issue 34: per-user submit limits, ``jobs: 200``)
MAX_PAPER_JOBS = 300


def _pairs(path: Path, key: str, value: object) -> dict[str, str]:
    """``A=B`` items of a profile list as a mapping; one clear error for anything else."""
    if value is None:
        return {}
    if not isinstance(value, list) or not all(isinstance(v, str) and v.count("=") == 1 for v in value):
        raise ValueError(f"{path}: {key} = {value!r}: expected a list of NAME=VALUE items")
    return dict(v.split("=") for v in value)


def load_groups(profile: str | Path) -> dict[str, int]:
    """Rule -> how many of its jobs one Slurm job runs, from a workflow profile's
    ``config.yaml`` (``groups`` and ``group-components``); rules not listed are one job each.
    Checked: each grouped rule's group is named after the rule (so that ``--group-components
    RULE=N`` on the command line resizes exactly that rule) and has a positive count, and the
    profile sets ``cores`` to :data:`GROUP_CORES` (the group is then sized as it runs)."""
    path = Path(profile) / "config.yaml"
    table = yaml.safe_load(path.read_text()) or {}
    groups = _pairs(path, GROUPS_KEY, table.get(GROUPS_KEY))
    components = _pairs(path, COMPONENTS_KEY, table.get(COMPONENTS_KEY))
    out = {}
    for rule, group in groups.items():
        if group != rule:
            raise ValueError(f"{path}: {GROUPS_KEY}: {rule}={group}: expected the group named after"
                             f" its rule ({rule}={rule})")
        count = components.get(group, "")
        if not count.isdigit() or int(count) < 1:
            raise ValueError(f"{path}: {COMPONENTS_KEY}: {group}={count or '(missing)'}:"
                             " expected a positive integer")
        out[rule] = int(count)
    if unknown := sorted(set(components) - set(groups)):
        raise ValueError(f"{path}: {COMPONENTS_KEY}: {', '.join(unknown)}: no such group in {GROUPS_KEY}")
    if out and table.get("cores") != GROUP_CORES:
        raise ValueError(f"{path}: cores = {table.get('cores')!r}: expected {GROUP_CORES} in a profile"
                         " with groups (a group job's members run one after another)")
    return out


def group_members(rule: str, groups: Mapping[str, str], components: Mapping[str, int]) -> int:
    """How many jobs of ``rule`` one Slurm job runs under Snakemake's group settings as given
    (``--groups``, ``--group-components``: the profile's or the command line's)."""
    group = groups.get(rule)
    return int(components.get(group, 1)) if group is not None else 1


def group_size(size: dict[str, int], members: int) -> dict[str, int]:
    """The size of one Slurm job running ``members`` jobs of one rule one after another, as
    Snakemake 9 sizes a group job of independent members under ``cores: 1``: a member's cores
    and memory, the members' runtimes summed."""
    return {"runtime": size["runtime"] * members, "mem_mb": size["mem_mb"],
            "cpus_per_task": size["cpus_per_task"]}


def submitted(jobs: int, members: int) -> int:
    """Slurm jobs for ``jobs`` jobs of a rule grouped ``members`` to a job (the last one partial)."""
    return -(-jobs // members)


def study_jobs(study: str, scale: str, sizes: dict[str, dict[str, int]],
               experiments: Path | None = None) -> dict[str, int]:
    """Jobs per rule of a study that run on Slurm: its trials rule's chunks and one job of each
    other rule of ``sizes`` named after the study (today ``neat_a1_pipeline_check``)."""
    from replication.config import conditions

    trials = f"{study}_trials"
    out = {trials: sum(len(c.chunks) for c in conditions(study, scale, experiments))}
    out.update({rule: 1 for rule in sizes if rule != trials and rule.startswith(f"{study}_")})
    return out


def slurm_jobs(studies: list[str], scale: str, profile: str | Path = PROFILE,
               experiments: Path | None = None) -> dict[str, tuple[int, int]]:
    """Per study: (its jobs that run on Slurm, the Slurm jobs submitted for them once grouped by
    the profile's ``groups``), from its budgets' chunks (``seeds_per_job``) and the profile."""
    sizes = load_sizes(Path(profile) / "resources.yaml")
    groups = load_groups(profile)
    out = {}
    for study in studies:
        jobs = study_jobs(study, scale, sizes, experiments)
        out[study] = (sum(jobs.values()),
                      sum(submitted(n, groups.get(rule, 1)) for rule, n in jobs.items()))
    return out


def jobs_table(studies: list[str], scale: str = "paper", profile: str | Path = PROFILE,
               experiments: Path | None = None) -> str:
    """The README's table of Slurm jobs per study at ``scale`` (the cost block's second table):
    jobs, Slurm jobs submitted, and the size of one trials job as submitted."""
    sizes = load_sizes(Path(profile) / "resources.yaml")
    groups = load_groups(profile)
    counts = slurm_jobs(studies, scale, profile, experiments)
    lines = [f"Slurm jobs at the {scale} scale (`profiles/slurm`: `groups`, `group-components`"
             " and `resources.yaml`; a trials job is one chunk of `seeds_per_job` seeds; runtimes"
             " without a site's `slurm_runtime_max`):", "",
             "| study | jobs | Slurm jobs submitted | one Slurm job of trials |", "|---|---|---|---|"]
    for study in studies:
        rule = f"{study}_trials"
        members = groups.get(rule, 1)
        size = group_size(sizes[rule], members) if rule in sizes else None
        what = "" if size is None else (
            f"{members} trials jobs in turn: " if members > 1 else "1 trials job: ") + (
            f"{size['cpus_per_task']} core{'s' if size['cpus_per_task'] > 1 else ''},"
            f" {size['mem_mb']} MB, {size['runtime']} min")
        jobs, slurm = counts[study]
        lines.append(f"| `{study}` | {jobs} | {slurm} | {what} |")
    lines.append(f"| all | {sum(j for j, _ in counts.values())} | {sum(s for _, s in counts.values())} | |")
    return "\n".join(lines)
