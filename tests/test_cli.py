"""Bad input: one clear message naming the problem, exit status != 0, no partial output."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EXPERIMENTS, ROOT

from replication.cli import main


def _study_copy(tmp_path: Path, edit_config=None, edit_ini=None) -> Path:
    exp = tmp_path / "experiments"
    shutil.copytree(EXPERIMENTS / "neat_a1", exp / "neat_a1")
    cfg = exp / "neat_a1" / "config.yaml"
    if edit_config:
        cfg.write_text(edit_config(cfg.read_text()))
    if edit_ini:
        ini = exp / "neat_a1" / "neat-cartpole.ini"
        ini.write_text(edit_ini(ini.read_text()))
    return exp


def _run(args, tmp_path, experiments=None):
    env = dict(os.environ)
    if experiments:
        env["REPLICATION_EXPERIMENTS"] = str(experiments)
    return subprocess.run([sys.executable, "-m", "replication", *args], capture_output=True,
                          text=True, env=env, cwd=tmp_path)


TRIAL = ["trial", "neat_a1", "cartpole_plain", "--seed", "0", "--scale", "smoke", "--out", "out"]


@pytest.mark.parametrize("case,edit_config,edit_ini,message", [
    ("misspelled config key", lambda t: t.replace("max_generations: 30", "max_generation: 30", 1), None,
     "max_generation"),
    ("unknown scheme", lambda t: t.replace("task: cartpole", "task: cartpoel", 1), None, "cartpoel"),
    ("malformed INI", None, lambda t: t.replace("[DefaultGenome]", "[DefaultGenome"), "malformed INI"),
    ("misspelled INI key", None, lambda t: t.replace("node_add_prob", "node_ad_prob"), "node_ad_prob"),
    ("missing INI", None, None, "not found"),
])
def test_bad_config_is_one_clear_error_and_leaves_nothing(tmp_path, case, edit_config, edit_ini, message):
    exp = _study_copy(tmp_path, edit_config, edit_ini)
    if case == "missing INI":
        (exp / "neat_a1" / "neat-cartpole.ini").unlink()
    res = _run(TRIAL, tmp_path, exp)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and message in lines[0], res.stderr
    assert not (tmp_path / "out").exists()


def test_negative_seed_unknown_scale_unknown_condition(tmp_path, capsys):
    assert main(["trial", "neat_a1", "cartpole_plain", "--seed", "-1", "--scale", "smoke"]) == 2
    assert "--seed must be a non-negative integer" in capsys.readouterr().err
    assert main(["trial", "neat_a1", "cartpol", "--seed", "1", "--scale", "smoke"]) == 2
    assert "unknown condition 'cartpol'" in capsys.readouterr().err
    assert main(["trial", "no_such_study", "x", "--seed", "1"]) == 2
    assert "unknown study 'no_such_study'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["trial", "neat_a1", "cartpole_plain", "--seed", "1", "--scale", "huge"])
    assert exc.value.code == 2 and "invalid choice: 'huge'" in capsys.readouterr().err


def test_missing_results_file_names_it_and_writes_no_report(tmp_path, capsys):
    paper = tmp_path / "paper"
    assert main(["analyse", "neat_a1", "--scale", "smoke", "--results", str(tmp_path / "nothing"),
                 "--paper", str(paper)]) == 2
    err = capsys.readouterr().err
    assert f"--results = '{tmp_path / 'nothing'}': no such folder" in err  # not taken as empty
    (tmp_path / "nothing").mkdir()
    assert main(["analyse", "neat_a1", "--scale", "smoke", "--results", str(tmp_path / "nothing"),
                 "--paper", str(paper)]) == 2
    err = capsys.readouterr().err
    assert "missing results file" in err and "chunk_0.json" in err
    assert not paper.exists()


@pytest.mark.exhaustive
def test_snakemake_rejects_unknown_scale_and_config_key(tmp_path):
    for bad in ("scale=huge", "scael=quick"):
        res = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-n",
                              "--directory", str(tmp_path), "--config", bad], capture_output=True, text=True)
        assert res.returncode != 0
        assert ("huge" in res.stderr + res.stdout) or ("scael" in res.stderr + res.stdout)


def test_a_trial_job_imports_what_its_trials_run_and_not_the_analysis(tmp_path):
    """About 300 trial jobs start in a quick run: none of them imports pandas or matplotlib
    (the analysis side, ``replication.workflow``); the chunk still gets written."""
    probe = ("import runpy, sys\n"
             "sys.argv = ['replication', 'chunk', 'neat_esn_scaling', 'plain_4_unc', '--scale', 'smoke',"
             f" '--chunk', '0', '--out', {str(tmp_path)!r}]\n"
             "try:\n    runpy.run_module('replication', run_name='__main__')\n"
             "except SystemExit as exc:\n    assert not exc.code, exc.code\n"
             "print(sorted(m for m in ('pandas', 'matplotlib', 'replication.workflow') if m in sys.modules))\n")
    res = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT,
                         timeout=600)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip().splitlines()[-1] == "[]"
    assert (tmp_path / "chunk_0.json").is_file()
