"""neat_esn_scaling, bad input: a non-positive or non-integer input count, a spectral radius <= 0,
an unknown input scheme. Each gives one clear error naming the key, exit status != 0 and no output."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EXPERIMENTS

STUDY = "neat_esn_scaling"
TRIAL = ["trial", STUDY, "random_50_unc", "--seed", "0", "--scale", "smoke", "--out", "out"]


def _broken_copy(tmp_path: Path, pattern: str, replacement: str) -> Path:
    """experiments/ with neat_esn_scaling/config.yaml edited once (the edit must apply)."""
    exp = tmp_path / "experiments"
    shutil.copytree(EXPERIMENTS / STUDY, exp / STUDY)
    shutil.copytree(EXPERIMENTS / "rules", exp / "rules")
    cfg = exp / STUDY / "config.yaml"
    text, k = re.subn(pattern, replacement, cfg.read_text(), count=1)
    assert k == 1, f"edit {pattern!r} did not apply"
    cfg.write_text(text)
    return exp


def _run(args: list[str], cwd: Path, experiments: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, REPLICATION_EXPERIMENTS=str(experiments))
    return subprocess.run([sys.executable, "-m", "replication", *args], capture_output=True, text=True,
                          env=env, cwd=cwd)


# every edit hits the condition that is run (random_50_unc) or, for the ESN keys, one of the
# ESN conditions: the whole file is validated before anything runs
CASES = [
    ("zero inputs", r"n_inputs: 50\b", "n_inputs: 0", "n_inputs"),
    ("negative inputs", r"n_inputs: 50\b", "n_inputs: -50", "n_inputs"),
    ("fractional inputs", r"n_inputs: 50\b", "n_inputs: 50.5", "n_inputs"),
    ("text inputs", r"n_inputs: 50\b", "n_inputs: fifty", "n_inputs"),
    ("zero spectral radius", r"spectral_radius: 0.9", "spectral_radius: 0", "spectral_radius"),
    ("negative spectral radius", r"spectral_radius: 0.9", "spectral_radius: -0.9", "spectral_radius"),
    ("unknown scheme", r"scheme: esn_only", "scheme: esn_onyl", "scheme"),
]


@pytest.mark.parametrize("case,pattern,replacement,key", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_clear_error_naming_the_key(tmp_path, case, pattern, replacement, key):
    exp = _broken_copy(tmp_path, pattern, replacement)
    res = _run(TRIAL, tmp_path, exp)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:"), res.stderr
    assert key in lines[0] and "config.yaml" in lines[0], lines[0]
    assert not (tmp_path / "out").exists()


def test_input_count_below_the_observations_is_refused(tmp_path):
    """Valid for the schema, impossible for the scheme: random needs at least the 4 observations."""
    exp = _broken_copy(tmp_path, r"n_inputs: 50\b", "n_inputs: 2")
    res = _run(TRIAL, tmp_path, exp)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "n_inputs" in lines[0] and "random" in lines[0], res.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.exhaustive
def test_snakemake_stops_on_a_broken_config_before_any_job(tmp_path):
    exp = _broken_copy(tmp_path, r"spectral_radius: 0.9", "spectral_radius: 0")
    env = dict(os.environ, REPLICATION_EXPERIMENTS=str(exp))
    res = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(exp / STUDY / "Snakefile"), "-n",
                          "--cores", "1", "--directory", str(tmp_path), "--config", "scale=smoke"],
                         capture_output=True, text=True, env=env)
    assert res.returncode != 0
    assert "spectral_radius" in res.stdout + res.stderr
    assert not (tmp_path / "results").exists()
