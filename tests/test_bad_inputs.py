"""Bad values caught before any work: one line ``error: ...`` naming the file, the key and the
value, exit status 2, nothing written.

``CASES`` is the table: each row edits one file of a temporary copy of ``experiments/`` and
names the fragments the error line must contain. The rows run ``python -m replication trial``
in-process (``replication.cli.main``) on the copy; a few run in a subprocess (the servoing task
sets are found through ``REPLICATION_EXPERIMENTS`` at import) and a few through
``snakemake -n``, which must fail when the workflow is parsed.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest
from conftest import EXPERIMENTS, ROOT

import replication.config
from replication.cli import main

CARTPOLE_INI = "neat_a1/neat-cartpole.ini"
NEAT_A1 = "neat_a1/config.yaml"
SERVOING = "eant2_servoing/config.yaml"
ROBOT_BALL = "ga_pso_robot_ball/config.yaml"
ESN = "neat_esn_scaling/config.yaml"
GATHERING = "neat_sane_gathering/config.yaml"


def ini(key: str, value: str) -> Callable[[str], str]:
    """Set ``key = value`` in an INI (the key occurs exactly once)."""
    def edit(text: str) -> str:
        new, n = re.subn(rf"^{key}\s*=.*$", f"{key} = {value}", text, flags=re.M)
        assert n == 1, key
        return new
    return edit


def sub(old: str, new: str, count: int = 1) -> Callable[[str], str]:
    """Replace the first ``count`` occurrences of ``old`` (which must occur)."""
    def edit(text: str) -> str:
        assert old in text, old
        return text.replace(old, new, count)
    return edit


@dataclass(frozen=True)
class Case:
    name: str
    file: str  # relative to experiments/
    edit: Callable[[str], str]
    fragments: tuple[str, ...]  # the error line contains every one
    study: str = "neat_a1"
    condition: str = "cartpole_plain"


def _ini(name: str, key: str, value: str, section: str, why: str) -> Case:
    return Case(name, CARTPOLE_INI, ini(key, value),
                ("neat-cartpole.ini", f"[{section}] {key} = '{value}'", why))


_SMOKE_CARTPOLE = "cartpole: {runs: 4, max_generations: 30, seeds_per_job: 4}"


def _line_of(file: str, text: str) -> int:
    """The 1-based line of the committed config holding ``text`` (where an error must point)."""
    lines = (ROOT / "experiments" / file).read_text().splitlines()
    return next(n for n, line in enumerate(lines, 1) if text in line)


CASES = [
    # NEAT INI: sizes and counts
    _ini("pop_size negative", "pop_size", "-5", "NEAT", "integer >= 1"),
    _ini("pop_size zero", "pop_size", "0", "NEAT", "integer >= 1"),
    _ini("pop_size not an int", "pop_size", "1.5", "NEAT", "not an int"),
    _ini("num_outputs zero", "num_outputs", "0", "DefaultGenome", "integer >= 1"),
    _ini("num_hidden negative", "num_hidden", "-1", "DefaultGenome", "integer >= 0"),
    _ini("max_stagnation zero", "max_stagnation", "0", "DefaultStagnation", "integer >= 1"),
    _ini("min_species_size zero", "min_species_size", "0", "DefaultReproduction", "integer >= 1"),
    _ini("elitism negative", "elitism", "-1", "DefaultReproduction", "integer >= 0"),
    # NEAT INI: finite numbers
    _ini("weight_max_value nan", "weight_max_value", "nan", "DefaultGenome", "finite"),
    _ini("weight_min_value -inf", "weight_min_value", "-inf", "DefaultGenome", "finite"),
    _ini("compatibility_threshold nan", "compatibility_threshold", "nan", "DefaultSpeciesSet", "finite"),
    _ini("fitness_threshold inf", "fitness_threshold", "inf", "NEAT", "finite"),
    _ini("bias_init_mean nan", "bias_init_mean", "nan", "DefaultGenome", "finite"),
    _ini("weight_mutate_rate not a float", "weight_mutate_rate", "often", "DefaultGenome", "not a float"),
    # NEAT INI: probabilities
    _ini("conn_add_prob 7.5", "conn_add_prob", "7.5", "DefaultGenome", "probability must be in [0, 1]"),
    _ini("node_delete_prob negative", "node_delete_prob", "-0.1", "DefaultGenome", "probability"),
    _ini("weight_mutate_rate 1.5", "weight_mutate_rate", "1.5", "DefaultGenome", "probability"),
    _ini("bias_replace_rate nan", "bias_replace_rate", "nan", "DefaultGenome", "finite"),
    _ini("enabled_rate_to_true_add 2", "enabled_rate_to_true_add", "2", "DefaultGenome", "probability"),
    _ini("survival_threshold 1.2", "survival_threshold", "1.2", "DefaultReproduction", "probability"),
    # NEAT INI: spreads, powers, distances >= 0
    _ini("bias_init_stdev negative", "bias_init_stdev", "-1", "DefaultGenome", ">= 0"),
    _ini("weight_mutate_power negative", "weight_mutate_power", "-0.5", "DefaultGenome", ">= 0"),
    _ini("compatibility coefficient negative", "compatibility_weight_coefficient", "-1",
         "DefaultGenome", ">= 0"),
    _ini("compatibility_threshold negative", "compatibility_threshold", "-2", "DefaultSpeciesSet", ">= 0"),
    # NEAT INI: min <= max (neat-python's own message printed a literal {self.name})
    Case("weight min > max", CARTPOLE_INI, ini("weight_min_value", "20"),
         ("neat-cartpole.ini", "weight_min_value = '20' is above", "weight_max_value = '10'")),
    Case("bias min > max", CARTPOLE_INI, ini("bias_min_value", "40"),
         ("neat-cartpole.ini", "bias_min_value = '40' is above", "bias_max_value = '30.0'")),
    Case("time_constant min > max", CARTPOLE_INI, ini("time_constant_min_value", "11"),
         ("neat-cartpole.ini", "time_constant_min_value = '11' is above", "time_constant_max_value")),
    # NEAT INI: choices neat-python checks mid-run or never
    _ini("init type misspelled", "bias_init_type", "gauss", "DefaultGenome", "gaussian, normal, uniform"),
    _ini("fitness_criterion the driver ignores", "fitness_criterion", "min", "NEAT", "one of max"),
    _ini("species_fitness_func unknown", "species_fitness_func", "best", "DefaultStagnation", "one of"),
    _ini("activation option unknown", "activation_options", "tanh foo", "DefaultGenome",
         "unknown function 'foo'"),
    _ini("enabled_default unknown", "enabled_default", "maybe", "DefaultGenome", "one of true"),
    _ini("feed_forward not a bool", "feed_forward", "sure", "DefaultGenome", "not a bool"),
    # NEAT INI: encoding
    Case("INI not UTF-8", CARTPOLE_INI, lambda t: t.replace("# not given: 0.92 defaults", "# caf\udce9", 1),
         ("neat-cartpole.ini: not UTF-8", "\\xe9")),
    # overrides in the study config get the INI's checks, and say where the value came from
    Case("override pop_size 0", NEAT_A1,
         sub("method_params: {ini: neat-cartpole.ini}",
             "method_params: {ini: neat-cartpole.ini, overrides: {NEAT: {pop_size: 0}}}"),
         ("config.yaml", "neat-cartpole.ini", "[NEAT] pop_size = '0' (override in the study config)")),
    Case("override conn_add_prob 2", NEAT_A1,
         sub("method_params: {ini: neat-cartpole.ini}",
             "method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {conn_add_prob: 2}}}"),
         ("neat-cartpole.ini", "[DefaultGenome] conn_add_prob = '2' (override", "probability")),
    # study config: non-finite numbers (JSON schema's number admits them)
    Case("task alpha .nan", NEAT_A1, sub("task_params: {alpha: 0.0}", "task_params: {alpha: .nan}"),
         ("config.yaml", "conditions/cartpole_plain/task_params/alpha", "nan is not a finite number")),
    Case("task alpha .inf", NEAT_A1, sub("task_params: {alpha: 0.0}", "task_params: {alpha: .inf}"),
         ("config.yaml", "conditions/cartpole_plain/task_params/alpha", "inf is not a finite number")),
    Case("cmaes sigma0 .nan", NEAT_A1, sub("sigma0: 0.5", "sigma0: .nan"),
         ("config.yaml", "conditions/cartpole_cmaes/method_params/sigma0", "nan"), condition="cartpole_cmaes"),
    Case("cmaes sigma0 .inf", NEAT_A1, sub("sigma0: 0.5", "sigma0: .inf"),
         ("config.yaml", "conditions/cartpole_cmaes/method_params/sigma0", "inf"), condition="cartpole_cmaes"),
    Case("cmaes fitness_threshold -.inf", NEAT_A1, sub("fitness_threshold: 499.5", "fitness_threshold: -.inf"),
         ("config.yaml", "cartpole_cmaes/method_params/fitness_threshold", "-inf"), condition="cartpole_cmaes"),
    Case("eant2 sigma0 .nan", SERVOING, sub("sigma0: 0.5", "sigma0: .nan"),
         ("config.yaml", "conditions/eant2/method_params/sigma0", "nan"), study="eant2_servoing",
         condition="eant2"),
    Case("eant2 cma_min_std .inf", SERVOING, sub("cma_min_std: 5.0e-5", "cma_min_std: .inf"),
         ("config.yaml", "conditions/eant2/method_params/cma_min_std", "inf"), study="eant2_servoing",
         condition="eant2"),
    Case("servoing move_scale .nan", SERVOING, sub("move_scale: 100.0", "move_scale: .nan"),
         ("config.yaml", "conditions/eant2/task_params/move_scale", "nan"), study="eant2_servoing",
         condition="eant2"),
    Case("esn spectral_radius .nan", ESN, sub("spectral_radius: 0.9", "spectral_radius: .nan"),
         ("config.yaml", "combined_50_unc/inputs/spectral_radius", "nan"), study="neat_esn_scaling",
         condition="combined_50_unc"),
    # study config: method probabilities and ranges (the methods' schemas)
    Case("ga pc above 1", ROBOT_BALL, sub("pc: 0.7", "pc: 1.7"),
         ("config.yaml", "ga_pc07_pm001_n2/method_params/pc", "1.7"), study="ga_pso_robot_ball",
         condition="ga_pc07_pm001_n2"),
    Case("ga pm .nan", ROBOT_BALL, sub("pm: 0.01", "pm: .nan"),
         ("config.yaml", "ga_pc07_pm001_n2/method_params/pm", "nan"), study="ga_pso_robot_ball",
         condition="ga_pc07_pm001_n2"),
    Case("sane breed above 1", GATHERING, sub("breed: 0.25", "breed: 1.5"),
         ("config.yaml", "sane_env1/method_params/breed", "1.5"), study="neat_sane_gathering",
         condition="sane_env1"),
    # study config: duplicate keys (YAML keeps the last one silently)
    Case("duplicate key in a condition", NEAT_A1, sub("  cartpole_plain:\n", "  cartpole_plain:\n    budget: x\n"),
         ("config.yaml", "line 13", "duplicate key 'budget' (first at line 8")),
    Case("duplicate key in a budget", NEAT_A1,
         sub("cartpole: {runs: 4, max_generations: 30, seeds_per_job: 4}",
             "cartpole: {runs: 4, max_generations: 30, seeds_per_job: 4, runs: 5}"),
         ("config.yaml", f"line {_line_of(NEAT_A1, _SMOKE_CARTPOLE)}",
          f"duplicate key 'runs' (first at line {_line_of(NEAT_A1, _SMOKE_CARTPOLE)}")),
    Case("duplicate condition", NEAT_A1, sub("  cartpole_discount:\n", "  cartpole_plain:\n"),
         ("config.yaml", "duplicate key 'cartpole_plain'")),
    # study config: sizes, seeds, encoding
    Case("runs above the bound", NEAT_A1,
         sub("cartpole: {runs: 4,", "cartpole: {runs: 1000000,"),
         ("config.yaml", "budgets/smoke/cartpole/runs", "1000000")),
    Case("config not UTF-8", NEAT_A1, lambda t: "# caf\udce9\n" + t, ("config.yaml: not UTF-8", "\\xe9")),
]


def _experiments(tmp_path: Path) -> Path:
    exp = tmp_path / "experiments"
    shutil.copytree(EXPERIMENTS, exp, ignore=shutil.ignore_patterns("README.md", "original.csv"))
    return exp


def _edit(exp: Path, case: Case) -> None:
    path = exp / case.file
    text = case.edit(path.read_text(encoding="utf-8"))
    path.write_bytes(text.encode("utf-8", "surrogateescape"))  # \udce9: the lone byte 0xe9


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_value_is_one_line_naming_file_key_value_and_writes_nothing(tmp_path, monkeypatch, capsys, case):
    exp = _experiments(tmp_path)
    _edit(exp, case)
    monkeypatch.setattr(replication.config, "EXPERIMENTS", exp)
    monkeypatch.chdir(tmp_path)
    status = main(["trial", case.study, case.condition, "--seed", "0", "--scale", "smoke"])
    line = _one_line(capsys.readouterr().err)
    assert status == 2
    for fragment in case.fragments:
        assert fragment in line, (fragment, line)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["experiments"]  # no results/


def test_the_table_is_long_enough_and_every_committed_config_still_loads():
    from replication.studies import STUDIES

    assert len(CASES) >= 40 and len({c.name for c in CASES}) == len(CASES)

    for study in STUDIES:
        replication.config.load_study(study)


TRIAL = ["trial", "neat_a1", "cartpole_plain", "--scale", "smoke"]


@pytest.mark.parametrize("argv,fragments", [
    (TRIAL + ["--seed", str(10**300)], ("--seed", "below 2**63", "1000000000")),
    (TRIAL + ["--seed", str(2**63)], ("--seed", "below 2**63", str(2**63))),
    (TRIAL + ["--seed", "0", "--out", "a_file/out"], ("output folder a_file/out", "not writable")),
    (TRIAL + ["--seed", "0", "--out", "a_file"], ("output folder a_file", "not writable")),
    (["chunk", "neat_a1", "cartpole_plain", "--scale", "smoke", "--chunk", "0", "--out", "a_file/x"],
     ("output folder a_file/x", "not writable")),
    (["analyse", "neat_a1", "--scale", "smoke", "--results", "results", "--paper", "a_file/paper"],
     ("output folder a_file/paper", "not writable")),
])
def test_bad_seed_or_unwritable_output_fails_before_any_work(tmp_path, monkeypatch, capsys, argv, fragments):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a_file").write_text("not a folder\n")
    assert main(argv) == 2
    line = _one_line(capsys.readouterr().err)
    for fragment in fragments:
        assert fragment in line, (fragment, line)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_unwritable_default_results_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "results").write_text("a file where the results folder would go\n")
    assert main(TRIAL + ["--seed", "0"]) == 2
    assert "output folder results/neat_a1/smoke/cartpole_plain is not writable" in _one_line(
        capsys.readouterr().err)
    assert (tmp_path / "results").read_text().startswith("a file")


def _env(exp: Path) -> dict:
    return {**os.environ, "REPLICATION_EXPERIMENTS": str(exp), "PYTHONPATH": str(ROOT)}


@pytest.mark.parametrize("damage,fragment", [
    (lambda p: p.unlink(), "tasks_train.npz is missing"),
    (lambda p: p.write_bytes(p.read_bytes()[:1000]), "tasks_train.npz: not a readable task set"),
    (lambda p: p.write_bytes(b"not a numpy file"), "tasks_train.npz: not a readable task set"),
], ids=["missing", "truncated", "garbage"])
def test_missing_or_corrupt_task_data_file(tmp_path, damage, fragment):
    exp = _experiments(tmp_path)
    damage(exp / "tasks" / "servoing" / "tasks_train.npz")
    res = subprocess.run([sys.executable, "-m", "replication", "trial", "eant2_servoing", "eant2",
                          "--seed", "0", "--scale", "smoke"], capture_output=True, text=True,
                         env=_env(exp), cwd=tmp_path)
    assert res.returncode == 2
    line = _one_line(res.stderr)
    assert fragment in line and "conditions/eant2" in line, line
    assert not (tmp_path / "results").exists()


def test_file_size_limit_is_one_line_naming_the_file(tmp_path):
    """``ulimit -f``: the trial is computed, then its first write too large names the file."""
    res = subprocess.run(["bash", "-c", f"ulimit -f 1; exec {sys.executable} -m replication "
                          "trial neat_a1 cartpole_plain --seed 0 --scale smoke --out out"],
                         capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)},
                         cwd=tmp_path)
    assert res.returncode == 2
    last = res.stderr.strip().splitlines()[-1]
    assert re.fullmatch(r"error: cannot write out/seed_0\.\w+(\.\w+)?: File too large", last), last
    assert not (tmp_path / "out" / "seed_0.json").exists()  # the trial is not recorded as done


SNAKEMAKE_CASES = [c for c in CASES if c.name in (
    "weight_max_value nan", "conn_add_prob 7.5", "cmaes sigma0 .nan", "duplicate key in a condition")]


def _snakemake(tmp_path: Path, exp: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-n",
                           "--directory", str(tmp_path / "work"), "--config", "scale=smoke", *extra],
                          capture_output=True, text=True, env=_env(exp))


@pytest.mark.parametrize("case", [pytest.param(c, id=c.name, marks=[pytest.mark.exhaustive] if i else [])
                                  for i, c in enumerate(SNAKEMAKE_CASES)])
def test_snakemake_dry_run_fails_at_parse_time(tmp_path, case):
    exp = _experiments(tmp_path)
    _edit(exp, case)
    (tmp_path / "work").mkdir()
    res = _snakemake(tmp_path, exp)
    out = res.stdout + res.stderr
    assert res.returncode != 0, out
    for fragment in case.fragments:
        assert fragment in out, (fragment, out)
    assert not (tmp_path / "work" / "results").exists()


@pytest.mark.exhaustive
def test_snakemake_dry_run_fails_on_a_missing_data_file(tmp_path):
    exp = _experiments(tmp_path)
    (exp / "tasks" / "servoing" / "tasks_train.npz").unlink()
    (tmp_path / "work").mkdir()
    res = _snakemake(tmp_path, exp)
    assert res.returncode != 0 and "tasks_train.npz is missing" in res.stdout + res.stderr


@pytest.mark.exhaustive
def test_snakemake_missing_configfile_names_it(tmp_path):
    """Snakemake reads ``--configfile`` before any Snakefile runs: its own traceback, whose last
    line names the file, and a non-zero exit; nothing of ours can run first."""
    (tmp_path / "work").mkdir()
    res = _snakemake(tmp_path, EXPERIMENTS, "--configfile", str(tmp_path / "nope.yaml"))
    out = (res.stdout + res.stderr).strip()
    assert res.returncode != 0
    assert "No such file or directory" in out and "nope.yaml" in res.stdout.strip().splitlines()[-1]
