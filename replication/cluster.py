"""The size of each cluster job and the site's settings applied to it.

``profiles/slurm/resources.yaml`` holds per rule the job size (``runtime`` in minutes,
``mem_mb``, ``cpus_per_task``); a site's settings are workflow config keys (``--configfile
site.yaml`` or ``--config key=value``): ``slurm_partition``, ``slurm_account``, ``slurm_qos``
and ``slurm_runtime_max`` (a ceiling in minutes). The workflow gives every rule that runs as a
Slurm job these resources, so a site's settings never replace a rule's size (Snakemake's
``--set-resources`` and ``--default-resources`` on the command line replace the profile's whole
setting), and a ``--set-resources RULE:KEY=VALUE`` on the command line changes only that rule.
"""

from __future__ import annotations

from pathlib import Path

import yaml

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


def job_size(sizes: dict[str, dict[str, int]], rule: str, config: dict) -> dict[str, int]:
    """A rule's job size from the table, its runtime capped by the site's ``slurm_runtime_max``
    (a trial cut by the cap resumes from its checkpoint in the next attempt)."""
    if rule not in sizes:
        raise KeyError(f"profiles/slurm/resources.yaml gives no job size for rule {rule}")
    size = dict(sizes[rule])
    ceiling = config.get(RUNTIME_MAX)
    if ceiling:
        size["runtime"] = min(size["runtime"], int(ceiling))
    return size
