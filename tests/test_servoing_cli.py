"""Bad input to the eant2_servoing study: one error naming it, exit status != 0, no output."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("edit, word", [
    (lambda c: c["conditions"]["eant2"]["method_params"].update(popsiz=4), "popsiz"),
    (lambda c: c["conditions"]["eant2"]["task_params"].update(sensor_width=0.0), "sensor_width"),
    (lambda c: c["conditions"]["eant2"]["method_params"].update(cma_runs=0), "cma_runs"),
])
def test_bad_config_fails_with_one_error(tmp_path, edit, word):
    exp = tmp_path / "experiments"
    shutil.copytree(ROOT / "experiments" / "rules", exp / "rules")
    shutil.copytree(ROOT / "experiments" / "eant2_servoing", exp / "eant2_servoing")
    shutil.copy(ROOT / "experiments" / "study.schema.yaml", exp / "study.schema.yaml")
    cfg_path = exp / "eant2_servoing" / "config.yaml"
    cfg = yaml.safe_load(cfg_path.read_text())
    edit(cfg)
    cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "replication", "trial", "eant2_servoing", "eant2",
                          "--seed", "0", "--scale", "smoke", "--out", str(out)],
                         env={**os.environ, "REPLICATION_EXPERIMENTS": str(exp)},
                         capture_output=True, text=True, cwd=ROOT)
    assert run.returncode != 0
    errors = [line for line in run.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and word in errors[0], run.stderr[-500:]
    assert not out.exists() or not any(out.iterdir())
