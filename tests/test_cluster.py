"""replication.cluster: a rule's Slurm job size from the table, capped by the site's runtime
ceiling, and the site's partition, account and QoS; a malformed table is one clear error."""

from __future__ import annotations

import pytest

from replication.cluster import job_size, load_sizes, site_resources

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
