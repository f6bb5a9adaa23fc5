"""A trial's fingerprint changes exactly when something it runs or reads changes: the task data
files of its task (the servoing task sets), the code of a module in its closure (not a docstring
or a comment), and the study rules that run code outside a trial carry that code's digest."""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import EXPERIMENTS, ROOT

from replication import config as cfg
from replication.codehash import code_digest, module_closure
from replication.studies import STUDIES

FINGERPRINTS = ("import json\nfrom replication.config import conditions\nfrom replication.studies import STUDIES\n"
                "print(json.dumps({f'{s}/{c.name}': [c.task, c.fingerprint] for s in STUDIES "
                "for c in conditions(s, 'smoke')}))\n")


def _fingerprints(experiments: Path) -> dict[str, list[str]]:
    """``study/condition -> [task, fingerprint]`` of every smoke condition, computed in a fresh
    interpreter whose study folders are ``experiments``."""
    res = subprocess.run([sys.executable, "-c", FINGERPRINTS], capture_output=True, text=True,
                         env={**__import__("os").environ, "REPLICATION_EXPERIMENTS": str(experiments)})
    assert res.returncode == 0, res.stderr[-2000:]
    return json.loads(res.stdout)


def _scale_teach(experiments: Path, factor: float = 1.05) -> None:
    path = experiments / "tasks" / "servoing" / "tasks_train.npz"
    with np.load(path) as d:
        data = {k: d[k] for k in d.files}
    data["teach"] = data["teach"] * factor
    np.savez_compressed(path, **data)


@pytest.fixture
def experiments_copy(tmp_path) -> Path:
    exp = tmp_path / "experiments"
    shutil.copytree(EXPERIMENTS, exp)
    return exp


def test_servoing_task_file_edit_changes_exactly_the_servoing_fingerprints(experiments_copy):
    before = _fingerprints(experiments_copy)
    assert before == _fingerprints(EXPERIMENTS)  # a copy of the same bytes: the same trials
    _scale_teach(experiments_copy)
    after = _fingerprints(experiments_copy)
    assert set(after) == set(before)
    changed = {k for k in before if after[k][1] != before[k][1]}
    servoing = {k for k, (task, _) in before.items() if task == "servoing"}
    assert servoing and changed == servoing
    assert {"eant2_servoing", "cross_study"} <= {k.split("/")[0] for k in changed}


@pytest.mark.exhaustive
def test_servoing_trial_reruns_after_its_task_file_changed(experiments_copy, tmp_path):
    """A real trial, twice (the second is reused), then the task file is edited: it reruns."""
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "replication", "trial", "eant2_servoing", "cmaes_linear", "--seed", "0",
           "--scale", "smoke", "--out", str(out)]
    env = {**__import__("os").environ, "REPLICATION_EXPERIMENTS": str(experiments_copy)}

    def run() -> subprocess.CompletedProcess:
        res = subprocess.run(cmd, env=env, capture_output=True, text=True)
        assert res.returncode == 0, res.stderr[-2000:]
        return res

    first = run()
    assert re.search(r"gen 0 ", first.stderr), first.stderr[-2000:]
    summary = json.loads((out / "seed_0.json").read_text())
    second = run()
    assert " gen " not in second.stderr and "rerunning" not in second.stderr, second.stderr[-2000:]
    assert json.loads((out / "seed_0.json").read_text()) == summary
    _scale_teach(experiments_copy)
    third = run()
    assert "config or code changed since the last run: rerunning" in third.stderr, third.stderr[-2000:]
    assert re.search(r"gen 0 ", third.stderr)
    assert json.loads((out / "seed_0.json").read_text())["fingerprint"] != summary["fingerprint"]


# -- code edits -----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def all_conditions() -> list[cfg.Condition]:
    return [c for s in STUDIES for c in cfg.conditions(s, "smoke")]


@pytest.fixture
def tree(tmp_path) -> Path:
    root = tmp_path / "src"
    shutil.copytree(ROOT / "replication", root / "replication", ignore=shutil.ignore_patterns("__pycache__"))
    return root


MODULES = ["replication/nets/esn.py", "replication/tasks/servoing/data.py", "replication/algorithms/cmaes.py",
           "replication/paths.py", "replication/inputs.py", "replication/tasks/gathering/world.py",
           "replication/algorithms/neat/fast_species.py", "replication/trial.py"]


def _digests(conds: list[cfg.Condition], root: Path | None = None) -> dict[str, str]:
    """``study/condition -> code digest`` (computed once per distinct module list)."""
    memo: dict[tuple[str, ...], str] = {}
    for c in conds:
        mods = tuple(c.code_modules)
        if mods not in memo:
            memo[mods] = code_digest(mods, *([root] if root else []))
    return {f"{c.study}/{c.name}": memo[tuple(c.code_modules)] for c in conds}


@pytest.mark.parametrize("module", MODULES)
def test_docstring_or_comment_edit_changes_no_fingerprint(all_conditions, tree, module):
    path = tree / module
    text = path.read_text()
    assert text.lstrip().startswith('"""'), f"{module} has no module docstring to edit"
    edited = text.replace('"""', '"""Edited docstring. ', 1) + "\n# an edited comment\n"
    path.write_text(edited.replace("\n\n\ndef ", "\n\n\n# a comment before a function\ndef ", 1))
    assert _digests(all_conditions, tree) == _digests(all_conditions)


@pytest.mark.parametrize("module", MODULES)
def test_code_edit_changes_exactly_the_fingerprints_of_trials_that_run_it(all_conditions, tree, module):
    name = module[:-3].replace("/", ".")
    runs_it = {f"{c.study}/{c.name}" for c in all_conditions if name in module_closure(c.code_modules)}
    assert runs_it != {f"{c.study}/{c.name}" for c in all_conditions} or name == "replication.trial"
    assert runs_it, f"no trial runs {name}"
    path = tree / module
    path.write_text(path.read_text() + "\n_EDITED = 1\n")
    before, after = _digests(all_conditions), _digests(all_conditions, tree)
    assert {k for k in before if after[k] != before[k]} == runs_it


def test_analysis_edits_change_no_trial(all_conditions, tree):
    for module in ("replication/analysis/stats.py", "replication/analysis/report.py",
                   "replication/analysis/figures.py", "replication/studies/neat_a1/analysis.py"):
        path = tree / module
        path.write_text(path.read_text() + "\n_EDITED = 1\n")
    assert _digests(all_conditions, tree) == _digests(all_conditions)


# -- rules that run code outside a trial ----------------------------------------------------------
def _rule_block(snakefile: Path, rule_name: str) -> str:
    """The text of the rule whose ``name:`` is ``rule_name`` (an f-string's literal prefix)."""
    blocks = re.split(r"\n\s*rule:\s*\n", snakefile.read_text())
    hits = [b for b in blocks if re.search(r'name:\s*\n\s*f?"' + re.escape(rule_name), b)]
    assert len(hits) == 1, f"{snakefile}: {len(hits)} rules named {rule_name!r}"
    return hits[0]


@pytest.mark.parametrize("study,rule_name,module", [
    ("neat_a1", "neat_a1_pipeline_check", "replication.studies.neat_a1.bench"),
    ("eant2_servoing", "eant2_servoing_test_scores_", "replication.studies.eant2_servoing.baselines"),
])
def test_study_rules_carry_the_digest_of_the_code_they_run(study, rule_name, module):
    block = _rule_block(EXPERIMENTS / study / "Snakefile", rule_name)
    params = block.split("params:", 1)[1].split("conda:", 1)[0]
    found = re.findall(r"code=code_digest\(\[([^\]]*)\]\)", params)
    assert found, f"{study}/Snakefile: rule {rule_name} has no code=code_digest([...]) param"
    named = [m.strip().strip("\"'") for m in found[0].split(",") if m.strip()]
    assert module in named and all(importlib.util.find_spec(m) for m in named)
    assert re.fullmatch(r"[0-9a-f]{16}", code_digest(named))

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("fingerprints")]
