"""Bad ga_pso_robot_ball parameters through the CLI: one error naming the key, exit 2, no output."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
COND = "ga_pc07_pm001_n2"


@pytest.mark.parametrize("section,key,value", [
    ("method_params", "pc", 1.5), ("method_params", "colour", 1), ("task_params", "n_balls", -1),
    ("task_params", "ir_noise", -0.1)])
def test_bad_parameter_fails_loudly(tmp_path, section, key, value):
    exp = tmp_path / "experiments"
    shutil.copytree(ROOT / "experiments" / "ga_pso_robot_ball", exp / "ga_pso_robot_ball")
    shutil.copy(ROOT / "experiments" / "study.schema.yaml", exp)
    cfg_path = exp / "ga_pso_robot_ball" / "config.yaml"
    cfg = yaml.safe_load(cfg_path.read_text())
    cfg["conditions"][COND][section][key] = value
    cfg_path.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "replication", "trial", "ga_pso_robot_ball", COND,
                          "--seed", "0", "--scale", "smoke", "--out", str(out)], cwd=ROOT,
                         capture_output=True, text=True, env={**os.environ, "REPLICATION_EXPERIMENTS": str(exp)})
    assert res.returncode == 2
    assert key in res.stderr and res.stderr.count("error") == 1
    assert not out.exists()
