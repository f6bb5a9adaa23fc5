"""replication.cluster: a rule's Slurm job size from the table, capped by the site's runtime
ceiling, and the site's partition, account and QoS; a malformed table is one clear error. The
profile's job groups: how many jobs a Slurm job runs, the size of a group job (its members in
turn), and the paper scale's Slurm jobs within the limit (issue 34: at most about 300)."""

from __future__ import annotations

import pytest

from replication.cluster import (
    MAX_PAPER_JOBS,
    PROFILE,
    group_members,
    group_size,
    job_size,
    load_groups,
    load_sizes,
    site_resources,
    slurm_jobs,
    submitted,
)

SIZES = {"a_trials": {"runtime": 300, "mem_mb": 2000, "cpus_per_task": 2}}


def test_size_kept_and_runtime_capped():
    assert job_size(SIZES, "a_trials", {}) == SIZES["a_trials"]
    assert job_size(SIZES, "a_trials", {"slurm_runtime_max": 0}) == SIZES["a_trials"]
    assert job_size(SIZES, "a_trials", {"slurm_runtime_max": 60}) == {
        "runtime": 60, "mem_mb": 2000, "cpus_per_task": 2}
    assert job_size(SIZES, "a_trials", {"slurm_runtime_max": 900})["runtime"] == 300
    assert SIZES["a_trials"]["runtime"] == 300  # the table is not changed
    with pytest.raises(KeyError, match="b_trials"):
        job_size(SIZES, "b_trials", {})


def test_site_resources_only_what_is_set():
    assert site_resources({}) == {}
    assert site_resources({"slurm_partition": "", "slurm_account": 123456, "slurm_qos": "long"}) == {
        "slurm_account": "123456", "qos": "long"}


@pytest.mark.parametrize("text, fragment", [
    ("r:\n  runtime: 10\n  mem_mb: 1\n", "expected exactly the keys"),
    ("r:\n  runtime: 10\n  mem_mb: 1\n  cpus_per_task: 1\n  cpus: 2\n", "expected exactly the keys"),
    ("r:\n  runtime: 0\n  mem_mb: 1\n  cpus_per_task: 1\n", "r.runtime = 0"),
    ("r:\n  runtime: 2h\n  mem_mb: 1\n  cpus_per_task: 1\n", "r.runtime = '2h'"),
    ("- r\n", "expected a mapping"),
])
def test_malformed_table_named(tmp_path, text, fragment):
    path = tmp_path / "resources.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match="resources.yaml") as err:
        load_sizes(path)
    assert fragment in str(err.value)


def test_committed_table_loads():
    from replication.paths import ROOT
    sizes = load_sizes(ROOT / "profiles" / "slurm" / "resources.yaml")
    assert sizes["neat_sane_gathering_trials"]["cpus_per_task"] == 2


def test_deployment_method_refused(capsys):
    """Jobs run the Python that runs snakemake: a conda environment or container would be used
    by no job, so asking for one ends the workflow in one line naming the option."""
    from replication.snakecheck import check_deployment
    check_deployment(())  # none: nothing to say
    with pytest.raises(SystemExit) as err:
        check_deployment(["CONDA"])
    assert err.value.code == 2
    line = capsys.readouterr().err.strip()
    assert line.startswith("error: --software-deployment-method conda: not supported")
    assert "\n" not in line


def test_grouped_rule_gets_a_share_of_the_ceiling():
    """A group job's members run in turn: each gets ceiling // members, the group stays within."""
    assert job_size(SIZES, "a_trials", {}, members=4)["runtime"] == 300  # no ceiling: no cut
    assert job_size(SIZES, "a_trials", {"slurm_runtime_max": 600}, members=4)["runtime"] == 150
    assert job_size(SIZES, "a_trials", {"slurm_runtime_max": 2400}, members=4)["runtime"] == 300
    assert job_size(SIZES, "a_trials", {"slurm_runtime_max": 3}, members=4)["runtime"] == 1


def test_group_size_is_its_members_in_turn():
    assert group_size(SIZES["a_trials"], 1) == SIZES["a_trials"]
    assert group_size(SIZES["a_trials"], 4) == {"runtime": 1200, "mem_mb": 2000, "cpus_per_task": 2}
    assert [submitted(n, 4) for n in (1, 4, 5, 8, 9)] == [1, 1, 2, 2, 3]


def test_group_members_from_the_group_settings():
    groups, components = {"a_trials": "a_trials"}, {"a_trials": 12}
    assert group_members("a_trials", groups, components) == 12
    assert group_members("b_trials", groups, components) == 1
    assert group_members("a_trials", groups, {}) == 1


def _profile(tmp_path, text):
    (tmp_path / "config.yaml").write_text(text)
    return tmp_path


@pytest.mark.parametrize("text, fragment", [
    ("cores: 1\ngroups: [a_trials=g]\ngroup-components: [g=2]\n", "expected the group named after its rule"),
    ("cores: 1\ngroups: [a_trials=a_trials]\n", "a_trials=(missing)"),
    ("cores: 1\ngroups: [a_trials=a_trials]\ngroup-components: [a_trials=0]\n", "a_trials=0"),
    ("cores: 1\ngroups: [a_trials=a_trials]\ngroup-components: [a_trials=2, b=3]\n", "b: no such group"),
    ("groups: [a_trials=a_trials]\ngroup-components: [a_trials=2]\n", "cores = None: expected 1"),
    ("cores: 4\ngroups: [a_trials=a_trials]\ngroup-components: [a_trials=2]\n", "cores = 4: expected 1"),
    ("cores: 1\ngroups: a_trials\n", "expected a list of NAME=VALUE items"),
])
def test_malformed_groups_named(tmp_path, text, fragment):
    with pytest.raises(ValueError, match="config.yaml") as err:
        load_groups(_profile(tmp_path, text))
    assert fragment in str(err.value)


def test_groups_load(tmp_path):
    assert load_groups(_profile(tmp_path, "executor: slurm\n")) == {}  # no groups, no cores needed
    groups = load_groups(PROFILE)  # the committed profile groups some rules, with cores: 1
    assert groups and all(n > 1 for n in groups.values())
    assert set(groups) <= set(load_sizes(PROFILE / "resources.yaml"))


def test_paper_scale_submits_at_most_300_slurm_jobs():
    """The paper scale's Slurm jobs, from the budgets' chunks and the profile's groups, stay
    within the limit (the profile's dry run gives the same count: tests/test_slurm_profile.py)."""
    from replication.studies import STUDIES

    counts = slurm_jobs(list(STUDIES), "paper")
    total = sum(n for _, n in counts.values())
    assert total <= MAX_PAPER_JOBS, counts
    assert sum(j for j, _ in counts.values()) > total  # grouping is what brings it there
