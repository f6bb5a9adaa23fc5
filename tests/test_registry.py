"""The registries and what the runner derives from them: parameter validation at parse time,
code fingerprints that rerun exactly the trials whose code changed, analysis that imports no
method, task or network module, and a fresh clone whose `snakemake` plans the trials."""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from conftest import EXPERIMENTS, ROOT

from replication import config as cfg
from replication import trial
from replication.algorithms import METHODS, get_method
from replication.codehash import code_digest, module_closure, module_file
from replication.tasks import TASKS, get_task


@pytest.mark.parametrize("name", sorted(TASKS))
def test_every_task_declares_its_spec(name):
    spec = get_task(name)
    assert spec.name == name and spec.n_obs >= 1 and spec.n_out >= 1 and callable(spec.evaluate)
    jsonschema.Draft202012Validator.check_schema(spec.params_schema)
    assert spec.params_schema.get("additionalProperties") is False


@pytest.mark.parametrize("name", sorted(METHODS))
def test_every_method_declares_its_schema(name):
    method = get_method(name)
    assert method.name == name
    jsonschema.Draft202012Validator.check_schema(method.params_schema)
    assert method.params_schema.get("additionalProperties") is False


def test_unknown_method_or_task_names_the_known_ones():
    with pytest.raises(ValueError, match="unknown method 'neet'.*neat"):
        get_method("neet")
    with pytest.raises(ValueError, match="unknown task 'cartpoel'.*cartpole"):
        get_task("cartpoel")


def test_inputs_module_name_agrees():
    assert cfg.INPUTS_MODULE == trial.INPUTS_MODULE and cfg.RUNNER_MODULE == trial.__name__


def _copy_study(tmp_path: Path, study: str = "neat_a1") -> Path:
    exp = tmp_path / "experiments"
    shutil.copytree(EXPERIMENTS / study, exp / study)
    shutil.copytree(EXPERIMENTS / "rules", exp / "rules")
    return exp


@pytest.mark.parametrize("old,new,message", [
    ("method_params: {hidden: 0, sigma0: 0.5,", "method_params: {hiden: 0, sigma0: 0.5,",
     "conditions/cartpole_cmaes/method_params: Additional properties are not allowed ('hiden'"),
    ("sigma0: 0.5,", "sigma0: -0.5,", "conditions/cartpole_cmaes/method_params/sigma0"),
    ("task_params: {alpha: 0.1}", "task_params: {alpah: 0.1}",
     "conditions/cartpole_discount/task_params: Additional properties are not allowed ('alpah'"),
    ("method: cmaes", "method: cma", "'cma' is not one of"),
])
def test_bad_method_or_task_parameter_is_named(tmp_path, old, new, message):
    exp = _copy_study(tmp_path)
    path = exp / "neat_a1" / "config.yaml"
    assert old in path.read_text()
    path.write_text(path.read_text().replace(old, new, 1))
    with pytest.raises(cfg.StudyConfigError) as exc:
        cfg.load_study("neat_a1", exp)
    assert message in str(exc.value) and str(path) in str(exc.value)


@pytest.mark.exhaustive
def test_bad_ini_value_fails_the_dry_run_naming_file_key_and_value(tmp_path):
    """`pop_size = many` stops `snakemake -n` at parse time, before any job starts."""
    exp = _copy_study(tmp_path)
    ini = exp / "neat_a1" / "neat-cartpole.ini"
    text = ini.read_text()
    ini.write_text("\n".join("pop_size               = many" if line.startswith("pop_size") else line
                             for line in text.splitlines()) + "\n")
    work = tmp_path / "work"
    work.mkdir()
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "-s", str(ROOT / "Snakefile"),
                          "--directory", str(work), "--cores", "1", "neat_a1"],
                         env={**os.environ, "REPLICATION_EXPERIMENTS": str(exp)},
                         capture_output=True, text=True)
    assert res.returncode != 0
    out = res.stdout + res.stderr
    assert str(ini) in out and "pop_size" in out and "'many'" in out, out[-2000:]
    assert not (work / "results").exists()


def test_method_and_ini_sizes_must_match_the_task(tmp_path):
    exp = _copy_study(tmp_path)
    path = exp / "neat_a1" / "config.yaml"
    path.write_text(path.read_text().replace("method_params: {ini: neat-a1-radical.ini}",
                                             "method_params: {ini: neat-cartpole.ini}", 1))
    with pytest.raises(cfg.StudyConfigError, match="a1_radical.*1 outputs.*'a1'.*12 outputs"):
        cfg.load_study("neat_a1", exp)


# -- code fingerprints ----------------------------------------------------------------------
def _all_conditions(scale: str = "smoke") -> list[cfg.Condition]:
    return [c for s in ("neat_a1", "neat_esn_scaling") for c in cfg.conditions(s, scale)]


def test_trials_never_run_analysis_code():
    for c in _all_conditions():
        mods = module_closure(c.code_modules)
        assert not [m for m in mods if m.split(".")[1] in
                    ("studies", "analysis", "workflow", "config", "cli")], mods


def test_a_module_change_reruns_exactly_the_trials_that_run_it(tmp_path):
    conds = _all_conditions()
    before = {c.name: code_digest(c.code_modules) for c in conds}
    tree = tmp_path / "src"
    shutil.copytree(ROOT / "replication", tree / "replication",
                    ignore=shutil.ignore_patterns("__pycache__"))

    def changed(edit: str, text: str = "\n_EDITED = 1\n") -> set[str]:
        (tree / "replication" / edit).write_text((tree / "replication" / edit).read_text() + text)
        after = {c.name: code_digest(c.code_modules, tree) for c in conds}
        (tree / "replication" / edit).write_text((ROOT / "replication" / edit).read_text())
        return {n for n in before if after[n] != before[n]}

    assert {c.name for c in conds} == set(before)
    assert changed("trial.py", "\n# a comment changes no code\n") == set()
    assert changed("studies/neat_a1/analysis.py") == set() and changed("analysis/figures.py") == set()
    assert changed("analysis/stats.py") == set() and changed("analysis/report.py") == set()
    assert changed("algorithms/cmaes.py") == {"cartpole_cmaes"}
    assert changed("tasks/locomotion/a1.py") == {"a1_conservative", "a1_radical"}
    with_inputs = {c.name for c in conds if c.inputs}  # the input pipeline imports the ESN
    assert changed("nets/esn.py") == with_inputs and changed("inputs.py") == with_inputs
    assert with_inputs and "cartpole_plain" not in with_inputs
    neat = {c.name for c in conds if c.method == "neat"}
    assert changed("nets/neat_compile.py") == neat
    assert changed("trial.py") == set(before)
    assert changed("algorithms/__init__.py") == set()  # registering a method reruns nothing


def test_finished_trial_is_reused_unless_its_fingerprint_changed(tmp_path, monkeypatch):
    c = cfg.condition("neat_a1", "cartpole_cmaes", "smoke")
    logs: list[str] = []
    first = trial.run_trial(c, 0, tmp_path, log=logs.append)
    assert trial.run_trial(c, 0, tmp_path, log=logs.append) == first and len(logs) == first["generations"]
    monkeypatch.setattr(cfg.Condition, "fingerprint", property(lambda self: "changed-code"))
    trial.run_trial(c, 0, tmp_path, log=logs.append)
    assert any("config or code changed" in m for m in logs)


def test_cmaes_trial_leaves_numpy_global_state_untouched(tmp_path):
    np.random.seed(123)
    state = np.random.get_state()[1].copy()
    summary = trial.run_trial(cfg.condition("neat_a1", "cartpole_cmaes", "smoke"), 0, tmp_path,
                              log=lambda m: None)
    assert summary["generations"] >= 2
    assert (np.random.get_state()[1] == state).all()


def test_max_evaluations_stops_the_trial(tmp_path):
    import dataclasses

    c = dataclasses.replace(cfg.condition("neat_a1", "cartpole_cmaes", "smoke"), max_evaluations=20)
    s = trial.run_trial(c, 3, tmp_path, log=lambda m: None)
    assert s["evaluations"] >= 20 and s["evaluations"] - 20 < 8 or s["solved"]


# -- analysis reads tables -------------------------------------------------------------------
def _closure_stopping_at(names: list[str], leaves: set[str]) -> set[str]:
    """The ``replication`` modules ``names`` import, statically, not looking into ``leaves``:
    the config reader is one (it validates methods and tasks when a study is loaded, which
    reading a study's tables with ``read_study`` does not do)."""
    seen, todo = set(), list(names)
    while todo:
        name = todo.pop()
        path = module_file(name)
        if name in seen or not path.is_file():
            continue
        seen.add(name)
        if name in leaves:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                todo += [a.name for a in node.names if a.name.startswith("replication")]
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("replication"):
                todo += [node.module] + [f"{node.module}.{a.name}" for a in node.names]
    return seen


def test_study_analyses_import_no_task_method_or_network_module():
    """A study's analysis (and claims) read tables: their import closure holds no task, method,
    network or runner module (settings, bench and baselines may: they compute, not analyse)."""
    forbidden = ("replication.tasks.", "replication.algorithms.", "replication.nets.", "replication.trial",
                 "replication.lockstep", "replication.workers")
    paths = sorted((ROOT / "replication" / "studies").glob("*/analysis.py"))
    paths += sorted((ROOT / "replication" / "studies").glob("*/claims.py"))
    assert len(paths) >= 5
    for path in paths:
        name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        bad = sorted(m for m in _closure_stopping_at([name], {"replication.config"}) if m.startswith(forbidden))
        assert not bad, f"{path.relative_to(ROOT)} imports {bad}"


def test_a_trial_job_imports_only_its_own_method_and_task():
    """A job loads its own condition (``condition``): neat_a1's NEAT CartPole job imports
    neither the CMA-ES method (its sibling's) nor MuJoCo (the A1 task), a second or more of
    start-up each; loading the whole study checks, and so imports, every condition's."""
    code = ("import sys; from replication.config import condition, conditions; "
            "condition('neat_a1', 'cartpole_plain', 'quick'); "
            "print('replication.algorithms.cmaes' in sys.modules, 'mujoco' in sys.modules); "
            "conditions('neat_a1', 'quick'); print('replication.algorithms.cmaes' in sys.modules, 'mujoco' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "False", "True", "True"]


# -- a fresh clone ----------------------------------------------------------------------------
@pytest.mark.exhaustive
def test_fresh_clone_snakemake_plans_the_trials(tmp_path):
    """No results/: a plain `snakemake -n` plans every study's trials, the report and the comparison."""
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"],
                           cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    clone = tmp_path / "clone"
    for f in files:
        if (ROOT / f).is_file():
            (clone / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / f, clone / f)
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n"], cwd=clone, capture_output=True,
                         text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    out = res.stdout + res.stderr
    assert "Nothing to be done" not in out
    for job in ("neat_a1_trials", "neat_esn_scaling_trials", "report", "compare"):
        assert job in out
    assert "results/quick/paper/replication.md" in out
    # never over paper/ (the comparison reads the committed paper/: its files are inputs)
    outputs = [line.strip().removeprefix("output:").strip() for line in out.splitlines()
               if line.strip().startswith("output:")]
    assert outputs and not [o for o in outputs if o.startswith("paper/") or ", paper/" in o]
    assert "paper/replication.md" in next(line for line in out.splitlines() if "input:" in line
                                          and "paper/replication.md" in line)


# -- documentation kept with the configs ----------------------------------------------------
@pytest.mark.parametrize("study", sorted(p.parent.name for p in EXPERIMENTS.glob("*/config.yaml")))
def test_study_readme_budget_table_matches_the_config(study):
    """`python -m replication budgets <study> --write` regenerates the table after a change."""
    table = cfg.readme_budget_table(EXPERIMENTS / study / "README.md")
    assert table is not None, f"{study}/README.md has no generated budget table"
    assert table == cfg.budget_table(study)


def test_project_files_do_not_point_outside_the_clone():
    tracked = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"],
                             cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for f in tracked:
        path = ROOT / f
        if path.suffix in (".md", ".py", ".yaml", ".ini", ".smk") and path.is_file():
            assert "../" "shared" not in path.read_text(errors="ignore"), f
