"""Faults of issue 33, one case a row: names used as paths, writes into the committed paper/ or
the source tree, missing inputs, data-table values, sizes that would exhaust memory, damaged
chunks and checkpoints, config files with repeated keys.

Every row runs ``python -m replication`` in-process (``replication.cli.main``) in a sandbox: a
fake repository (a copy of ``paper/`` and ``experiments/``) stands in for the real one
(``replication.guard.ROOT``, the study folders), the working directory is empty. Each asserts
the exit status, the one line ``error: ...`` naming the file or option, the key and the value,
and that nothing was written or damaged: checksums of the fake ``paper/``, ``experiments/``,
the working directory and the finished results before and after. The Snakemake rows run
``snakemake -n`` in a subprocess and are marked ``exhaustive``.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from conftest import EXPERIMENTS, ROOT

import replication.config
import replication.guard
from replication.cli import main
from replication.integrity import IntegrityError
from replication.trial import CHECKPOINT_MAGIC, TrialPaths, seal_checkpoint, unseal_checkpoint

# -- the sandbox ------------------------------------------------------------------------------


def tree_digest(folder: Path) -> dict[str, str]:
    """sha256 of every file under ``folder`` (relative paths), empty if it is missing."""
    folder = Path(folder)
    if not folder.exists():
        return {}
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def template(tmp_path_factory) -> Path:
    """A fake repository, made once: ``paper/`` and ``experiments/`` copied."""
    repo = tmp_path_factory.mktemp("repo")
    shutil.copytree(ROOT / "paper", repo / "paper")
    shutil.copytree(EXPERIMENTS, repo / "experiments",
                    ignore=shutil.ignore_patterns("README.md", "__pycache__"))
    for name in ("replication", "tests"):
        (repo / name).mkdir()
        (repo / name / "keep.txt").write_text("source\n")
    return repo


@dataclass
class Sandbox:
    repo: Path
    work: Path

    def state(self) -> dict[str, dict[str, str]]:
        return {"repo": tree_digest(self.repo), "work": tree_digest(self.work)}


@pytest.fixture
def sandbox(template, tmp_path, monkeypatch) -> Sandbox:
    repo = tmp_path / "repo"
    shutil.copytree(template, repo, symlinks=True)
    work = tmp_path / "work"
    work.mkdir()
    (work / "results").mkdir()
    (work / "results" / "finished.json").write_text('{"a finished result": 1}\n')
    (work / "a_file").write_text("not a folder\n")
    monkeypatch.setattr(replication.guard, "ROOT", repo)
    monkeypatch.setattr(replication.guard, "EXPERIMENTS", repo / "experiments")
    monkeypatch.setattr(replication.config, "EXPERIMENTS", repo / "experiments")
    monkeypatch.chdir(work)
    return Sandbox(repo, work)


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


@dataclass(frozen=True)
class Case:
    name: str
    argv: list[str]  # ``{repo}`` is the fake repository
    fragments: tuple[str, ...]  # the error line holds every one (``{repo}`` replaced)
    edit: Callable[[Path], None] | None = field(default=None, compare=False)  # of the fake repo


def _run(case: Case, sandbox: Sandbox, capsys) -> str:
    if case.edit is not None:
        case.edit(sandbox.repo)
    before = sandbox.state()
    argv = [a.replace("{repo}", str(sandbox.repo)) for a in case.argv]
    status = main(argv)
    line = _one_line(capsys.readouterr().err)
    assert status == 2, (status, line)
    for fragment in case.fragments:
        fragment = fragment.replace("{repo}", str(sandbox.repo))
        assert fragment in line, (fragment, line)
    assert sandbox.state() == before, "something was written or damaged"
    return line


# -- 1. names used as paths: study and condition names checked wherever they enter -----------

BAD_STUDY_NAMES = ["../experiments/neat_a1", "./neat_a1", "neat_a1/", "/tmp/neat_a1",
                   "NEAT_A1", "neat a1", "neat_a1/../neat_a1", "~/neat_a1", "..", "neat-a1"]
NAME_CASES = []
for _name in BAD_STUDY_NAMES:
    _why = "is not a name"
    NAME_CASES += [
        Case(f"trial study {_name!r}", ["trial", _name, "cartpole_plain", "--seed", "0", "--scale", "smoke"],
             (f"study {_name!r} {_why}",)),
        Case(f"chunk study {_name!r}", ["chunk", _name, "cartpole_plain", "--scale", "smoke",
                                        "--chunk", "0", "--out", "results/x"], (f"study {_name!r} {_why}",)),
        Case(f"budgets study {_name!r}", ["budgets", _name], (f"study {_name!r} {_why}",)),
    ]
for _name in BAD_STUDY_NAMES[:6]:
    NAME_CASES += [
        Case(f"analyse study {_name!r}", ["analyse", _name, "--scale", "smoke", "--results", "results",
                                          "--paper", "results/p"], (f"study {_name!r} is not a name",)),
        Case(f"settings study {_name!r}", ["settings", _name, "--out", "results/s"],
             (f"study {_name!r} is not a name",)),
        Case(f"report study {_name!r}", ["report", "neat_a1", _name, "--scale", "smoke", "--results",
                                         "results", "--paper", "results/p"], (f"study {_name!r} is not a name",)),
    ]
for _name in ["../cartpole_plain", "./cartpole_plain", "cartpole_plain/", "CARTPOLE_PLAIN", "no_such"]:
    NAME_CASES.append(Case(f"trial condition {_name!r}", ["trial", "neat_a1", _name, "--seed", "0",
                                                          "--scale", "smoke"],
                           ("neat_a1", f"unknown condition {_name!r}", "cartpole_plain")))
NAME_CASES += [
    Case("unknown study", ["trial", "no_such_study", "x", "--seed", "0", "--scale", "smoke"],
         ("unknown study 'no_such_study'", "config.yaml")),
    Case("settings of a study without settings", ["settings", "neat_a1", "--out", "results/s"],
         ("study 'neat_a1' has no settings tables", "eant2_servoing")),
    Case("settings of an unregistered study", ["settings", "no_such", "--out", "results/s"],
         ("unknown study 'no_such'",)),
    Case("cost of an unknown study", ["budgets", "no_such", "--cost"], ("unknown study 'no_such'",)),
    Case("bench of an unknown study", ["bench", "no_such", "--quick"], ("no benchmark for study 'no_such'",)),
]

# -- 2. writing where nothing may write ------------------------------------------------------

REFUSED = "is part of the repository"
WRITE_CASES = [
    Case(f"trial --out {where}", ["trial", "neat_a1", "cartpole_plain", "--seed", "0", "--scale", "smoke",
                                  "--out", f"{{repo}}/{where}"],
         ("--out", f"{{repo}}/{where}".removesuffix("/."), REFUSED))
    for where in ["paper", "paper/neat_a1", "experiments", "experiments/neat_a1/x", "replication",
                  "tests/out", "."]
] + [
    Case(f"chunk --out {where}", ["chunk", "neat_a1", "cartpole_plain", "--scale", "smoke", "--chunk", "0",
                                  "--out", f"{{repo}}/{where}"], ("--out", REFUSED))
    for where in ["paper/x", "experiments/neat_a1"]
] + [
    Case(f"analyse --paper {where}", ["analyse", "neat_a1", "--scale", "smoke", "--results", "results",
                                      "--paper", f"{{repo}}/{where}"], ("--paper", f"{{repo}}/{where}", REFUSED))
    for where in ["paper", "experiments", "paper/sub"]
] + [
    Case("report --paper paper", ["report", "neat_a1", "--scale", "smoke", "--results", "results",
                                  "--paper", "{repo}/paper"], ("--paper", REFUSED)),
    Case("settings --out experiments", ["settings", "eant2_servoing", "--out", "{repo}/experiments/s"],
         ("--out", REFUSED)),
    Case("pipeline-check --out paper", ["pipeline-check", "--seeds", "1", "--out", "{repo}/paper/x.csv"],
         ("--out", REFUSED)),
    Case("publish --committed experiments", ["publish", "--new", "{repo}/paper", "--committed",
                                             "{repo}/experiments"], ("--committed", "experiments", REFUSED)),
    Case("publish --committed replication", ["publish", "--new", "{repo}/paper", "--committed",
                                             "{repo}/replication"], ("--committed", REFUSED)),
    Case("publish --committed the repository", ["publish", "--new", "{repo}/paper", "--committed",
                                                "{repo}"], ("--committed", REFUSED)),
    Case("publish --committed paper/sub", ["publish", "--new", "results", "--committed",
                                           "{repo}/paper/sub"], ("--committed", REFUSED)),
    Case("publish onto its own folder", ["publish", "--new", "results", "--committed", "results"],
         ("--committed = 'results'", "the same folder")),
    Case("publish into its own folder", ["publish", "--new", "results", "--committed", "results/inner"],
         ("--committed = 'results/inner'", "nested")),
    Case("publish an incomplete report to paper", ["publish", "--new", "results", "--committed", "{repo}/paper"],
         ("not published", "replication.md is missing")),
    Case("compare --new paper", ["compare", "--new", "{repo}/paper", "--committed", "{repo}/paper"],
         ("--new", REFUSED)),
    Case("test-scores in experiments", ["test-scores", "{repo}/experiments/eant2_servoing"],
         ("folder", REFUSED)),
]

# -- 3. missing inputs are errors, never taken as empty --------------------------------------

MISSING_CASES = [
    Case("compare --new missing", ["compare", "--new", "results/nowhere", "--committed", "{repo}/paper"],
         ("--new = 'results/nowhere': no such folder",)),
    Case("compare --committed missing", ["compare", "--new", "results", "--committed", "nowhere"],
         ("--committed = 'nowhere': no such folder",)),
    Case("compare --new a file", ["compare", "--new", "a_file", "--committed", "{repo}/paper"],
         ("--new = 'a_file': not a folder",)),
    Case("publish --new missing", ["publish", "--new", "results/nowhere", "--committed", "{repo}/paper"],
         ("--new = 'results/nowhere': no such folder",)),
    Case("analyse --results missing", ["analyse", "neat_a1", "--scale", "smoke", "--results", "nowhere",
                                       "--paper", "results/p"], ("--results = 'nowhere': no such folder",)),
    Case("analyse --results a file", ["analyse", "neat_a1", "--scale", "smoke", "--results", "a_file",
                                      "--paper", "results/p"], ("--results = 'a_file': not a folder",)),
    Case("report --results missing", ["report", "neat_a1", "--scale", "smoke", "--results", "nowhere",
                                      "--paper", "results/p"], ("--results = 'nowhere': no such folder",)),
    Case("summary --paper missing", ["summary", "--paper", "nowhere"], ("--paper = 'nowhere': no such folder",)),
    Case("summary --paper a file", ["summary", "--paper", "a_file"], ("--paper = 'a_file': not a folder",)),
    Case("test-scores folder missing", ["test-scores", "results/nowhere"],
         ("folder = 'results/nowhere': no such folder",)),
]

# -- 4. values in data files -----------------------------------------------------------------


def _csv_edit(rel: str, old: str, new: str) -> Callable[[Path], None]:
    def edit(repo: Path) -> None:
        path = repo / "experiments" / rel
        text = path.read_text()
        assert old in text, (rel, old)
        path.write_text(text.replace(old, new, 1))
    return edit


def _quick_core_hours(study: str) -> str:
    """The committed quick core-hours of a study's scales.csv (generated by the cost table)."""
    for line in (EXPERIMENTS / study / "scales.csv").read_text().splitlines():
        if line.startswith("*,quick,"):
            return line.split(",")[2]
    raise AssertionError(f"{study}/scales.csv has no '*,quick' row")


def _scales(study: str, core: str | None, new: str) -> Callable[[Path], None]:
    core = _quick_core_hours(study) if core is None else core
    return _csv_edit(f"{study}/scales.csv", f"*,quick,{core},", f"*,quick,{new},")


REPORT = ["report", "neat_a1", "--scale", "smoke", "--results", "results", "--paper", "results/p"]
ANALYSE = ["analyse", "neat_a1", "--scale", "smoke", "--results", "results", "--paper", "results/p"]
DATA_CASES = [
    Case(f"scales.csv core_hours {v}", REPORT, ("neat_a1/scales.csv", "claim '*'", f"core_hours = {v!r}"),
         _scales("neat_a1", None, v))
    for v in ["-7", "nan", "inf", "-inf", "", "lots", "1e999", "-0.001"]
] + [
    Case("scales.csv scale unknown", REPORT, ("neat_a1/scales.csv", "claim '*'", "scale = 'huge'"),
         _csv_edit("neat_a1/scales.csv", "*,quick,", "*,huge,")),
    Case("scales.csv scale in capitals", ANALYSE, ("neat_a1/scales.csv", "scale = 'Quick'"),
         _csv_edit("neat_a1/scales.csv", "*,quick,", "*,Quick,")),
    Case("scales.csv duplicate claim", REPORT, ("neat_a1/scales.csv", "claim_id = '*' appears twice"),
         _csv_edit("neat_a1/scales.csv", "*,quick,2.5,", "*,paper,3,x\n*,quick,2.5,")),
    Case("scales.csv no '*' row", REPORT, ("neat_a1/scales.csv", "no row claim_id = '*'"),
         _csv_edit("neat_a1/scales.csv", "*,quick,", "other,quick,")),
    Case("scales.csv wrong columns", REPORT, ("neat_a1/scales.csv", "columns", "core_hours"),
         _csv_edit("neat_a1/scales.csv", "claim_id,scale,core_hours,basis", "claim_id,scale,hours,basis")),
    Case("scales.csv empty claim", REPORT, ("neat_a1/scales.csv", "claim_id = '' is empty"),
         _csv_edit("neat_a1/scales.csv", "*,quick,2.5,", ",paper,1,x\n*,quick,2.5,")),
    Case("scales.csv short row", REPORT, ("neat_a1/scales.csv", "line 3", "4 cells expected"),
         _csv_edit("neat_a1/scales.csv", "*,quick,2.5,", "*,quick,2.5,b\nx,paper\n*x,quick,2.5,")),
    Case("scales.csv of another study negative", ["report", "neat_a1", "eant2_servoing", "--scale", "smoke",
                                                  "--results", "results", "--paper", "results/p"],
         ("eant2_servoing/scales.csv", "core_hours = '-1'"), _scales("eant2_servoing", None, "-1")),
    Case("scales.csv missing", REPORT, ("neat_a1/scales.csv", "missing"),
         lambda repo: (repo / "experiments/neat_a1/scales.csv").unlink()),
] + [
    Case(f"rates.csv per_core_second {v}", ["budgets", "neat_a1", "--cost"],
         ("neat_a1/rates.csv", "unit 'cartpole_generations'", f"per_core_second = {v!r}"),
         _csv_edit("neat_a1/rates.csv", "cartpole_generations,86.744,", f"cartpole_generations,{v},"))
    for v in ["0", "-86.7", "nan", "inf", "fast", ""]
] + [
    Case("rates.csv duplicate unit", ["budgets", "--cost"], ("neat_a1/rates.csv", "unit = 'a1_steps' appears twice"),
         _csv_edit("neat_a1/rates.csv", "a1_steps,", "a1_steps,1,k,m,d\na1_steps,")),
] + [
    Case(f"original_numbers.csv value {v}", ANALYSE,
         ("neat_a1/original_numbers.csv", "claim 'cartpole_plain' name 'generations_mean'", f"value = {v!r}"),
         _csv_edit("neat_a1/original_numbers.csv", "cartpole_plain,generations_mean,10.01",
                   f"cartpole_plain,generations_mean,{v}"))
    for v in ["nan", "inf", "ten", ""]
] + [
    Case("original_numbers.csv duplicate", ANALYSE,
         ("neat_a1/original_numbers.csv", "('cartpole_plain', 'generations_mean')", "appears twice"),
         _csv_edit("neat_a1/original_numbers.csv", "cartpole_plain,num_n_mean,", "cartpole_plain,generations_mean,")),
]

# -- 5. sizes that would exhaust memory: bounded, named at parse time ------------------------


def _text_edit(rel: str, old: str, new: str) -> Callable[[Path], None]:
    return _csv_edit(rel, old, new)


def _trial(study: str, cond: str) -> list[str]:
    return ["trial", study, cond, "--seed", "0", "--scale", "smoke"]


SIZE_CASES = [
    Case("INI pop_size 1e20", _trial("neat_a1", "cartpole_plain"),
         ("neat-cartpole.ini", "[NEAT] pop_size = '100000000000000000000'", "<= 100000"),
         lambda repo: _ini_set(repo / "experiments/neat_a1/neat-cartpole.ini", "pop_size", "100000000000000000000")),
    Case("INI pop_size 100001", _trial("neat_a1", "cartpole_plain"),
         ("neat-cartpole.ini", "[NEAT] pop_size = '100001'", "<= 100000"),
         lambda repo: _ini_set(repo / "experiments/neat_a1/neat-cartpole.ini", "pop_size", "100001")),
    Case("INI num_hidden 1e9", _trial("neat_a1", "cartpole_plain"),
         ("neat-cartpole.ini", "[DefaultGenome] num_hidden = '1000000000'", "<= 10000"),
         lambda repo: _ini_set(repo / "experiments/neat_a1/neat-cartpole.ini", "num_hidden", "1000000000")),
    Case("INI elitism 1e9", _trial("neat_a1", "cartpole_plain"),
         ("neat-cartpole.ini", "[DefaultReproduction] elitism = '1000000000'", "<= 100000"),
         lambda repo: _ini_set(repo / "experiments/neat_a1/neat-cartpole.ini", "elitism", "1000000000")),
    Case("cmaes popsize 1e9", _trial("neat_a1", "cartpole_cmaes"),
         ("config.yaml", "cartpole_cmaes/method_params", "1000000000"),
         _text_edit("neat_a1/config.yaml", "sigma0: 0.5", "sigma0: 0.5, popsize: 1000000000")),
    Case("budget runs 1e6", _trial("neat_a1", "cartpole_plain"),
         ("config.yaml", "budgets/smoke/cartpole/runs", "1000000"),
         _text_edit("neat_a1/config.yaml", "cartpole: {runs: 4,", "cartpole: {runs: 1000000,")),
]


def _ini_set(path: Path, key: str, value: str) -> None:
    import re

    text, n = re.subn(rf"^{key}\s*=.*$", f"{key} = {value}", path.read_text(), flags=re.M)
    assert n == 1, key
    path.write_text(text)


for _ini in ["../neat_a1/neat-cartpole.ini", "/etc/neat-cartpole.ini", "sub/neat-cartpole.ini",
             "./neat-cartpole.ini"]:
    NAME_CASES.append(Case(f"INI path {_ini!r}", _trial("neat_a1", "cartpole_plain"),
                           ("config.yaml", "conditions/cartpole_plain/method_params/ini", repr(_ini)),
                           _text_edit("neat_a1/config.yaml", "method_params: {ini: neat-cartpole.ini}",
                                      f"method_params: {{ini: '{_ini}'}}")))

CASES = NAME_CASES + WRITE_CASES + MISSING_CASES + DATA_CASES + SIZE_CASES


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_fault_is_one_line_exit_2_and_writes_nothing(sandbox, capsys, case):
    _run(case, sandbox, capsys)


def test_the_table_has_at_least_100_distinct_rows():
    assert len({c.name for c in CASES}) == len(CASES) >= 100


# -- 6. damaged chunks: found by content, every run ------------------------------------------

CHUNK_COND = ("neat_a1", "cartpole_plain", "smoke")


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """The first job of two neat_a1 smoke conditions, run once (``results/``-like folder)."""
    from replication.config import condition
    from replication.jobs import run_chunk

    results = tmp_path_factory.mktemp("results")
    for name in ("cartpole_plain", "cartpole_discount"):
        cond = condition("neat_a1", name, "smoke")
        run_chunk("neat_a1", name, "smoke", 0, results / cond.name)
    return results


def _chunk_damage(kind: str, results: Path) -> None:
    plain, discount = results / "cartpole_plain", results / "cartpole_discount"
    path = plain / "chunk_0.json"
    data = json.loads(path.read_text())
    if kind == "copied from another condition":
        shutil.copy(discount / "chunk_0.json", path)
    elif kind == "a seed dropped":
        path.write_text(json.dumps(data[:-1]))
    elif kind == "seeds reordered":
        path.write_text(json.dumps(data[::-1]))
    elif kind == "a summary edited":
        data[0]["generations"] += 1
        path.write_text(json.dumps(data))
    elif kind == "truncated":
        path.write_bytes(path.read_bytes()[:100])
    elif kind == "a trial log edited":
        log = plain / "seed_0.csv"
        log.write_text(log.read_text() + "0\n")
    elif kind == "not a list":
        path.write_text("{}")
    elif kind == "scale relabelled":
        for s in data:
            s["scale"] = "quick"
        path.write_text(json.dumps(data))


CHUNK_FAULTS = ["copied from another condition", "a seed dropped", "seeds reordered", "a summary edited",
                "truncated", "a trial log edited", "not a list", "scale relabelled"]


@pytest.mark.parametrize("kind", CHUNK_FAULTS)
def test_a_damaged_chunk_is_found_by_content_on_every_run(finished, tmp_path, capsys, kind):
    """The parse-time check names it every time, and the analysis's parameter differs from any
    value a run recorded (so it reruns and fails naming it); the analysis refuses it; nothing is
    written."""
    from replication.config import condition
    from replication.snakecheck import damage_param, mark_damaged_chunks
    from replication.workflow import load_condition

    results = tmp_path / "results"
    shutil.copytree(finished, results)
    _chunk_damage(kind, results)
    path = results / "cartpole_plain" / "chunk_0.json"
    cond = condition(*CHUNK_COND)
    before = tree_digest(results)
    params = set()
    for _ in range(2):  # every run, not once
        problems = mark_damaged_chunks([cond, condition("neat_a1", "cartpole_discount", "smoke")], results)
        err = capsys.readouterr().err.strip().splitlines()
        assert len(problems) == 1 and len(err) == 1 and str(path) in err[0], err
        assert err[0].startswith("warning: ") and "snakemake neat_a1 --forcerun" in err[0]
        params.add(damage_param(problems))
    assert len(params) == 2 and "" not in params
    with pytest.raises(IntegrityError, match=str(path)):
        load_condition(results, cond)
    assert tree_digest(results) == before


def test_intact_chunks_are_not_touched(finished, tmp_path, capsys):
    from replication.config import condition
    from replication.snakecheck import damage_param, mark_damaged_chunks

    results = tmp_path / "results"
    shutil.copytree(finished, results)
    path = results / "cartpole_plain" / "chunk_0.json"
    os.utime(path, (1, 1))
    assert mark_damaged_chunks([condition(*CHUNK_COND)], results) == []
    assert path.stat().st_mtime == 1 and capsys.readouterr().err == ""
    assert damage_param([]) == ""


# -- 7. checkpoints: verified as trial outputs are -------------------------------------------


class _Stop(Exception):
    pass


@pytest.fixture(scope="module")
def killed(tmp_path_factory) -> tuple[Path, Path]:
    """(a clean finished trial, a trial stopped after its third generation's checkpoint)."""
    from replication.config import condition
    from replication.trial import run_trial

    base = tmp_path_factory.mktemp("ckpt")
    cond = condition(*CHUNK_COND)
    run_trial(cond, 1, base / "clean", log=lambda m: None)
    seen = []

    def stop_after_three(msg: str) -> None:
        seen.append(msg)
        if len(seen) == 3:
            raise _Stop

    with pytest.raises(_Stop):
        run_trial(cond, 1, base / "killed", log=stop_after_three)
    return base / "clean", base / "killed"


def _repickle(edit: Callable[[dict], None]) -> Callable[[Path], None]:
    def damage(path: Path) -> None:
        ck = pickle.loads(unseal_checkpoint(path.read_bytes()))
        edit(ck)
        path.write_bytes(seal_checkpoint(pickle.dumps(ck)))
    return damage


def _del(ck: dict, key: str) -> None:
    del ck[key]


CHECKPOINT_FAULTS = {
    "rows cut, re-pickled and re-sealed": (_repickle(lambda ck: ck["rows"].pop()), "log rows"),
    "timing cut": (_repickle(lambda ck: ck["timing"].pop()), "timing rows"),
    "rows reordered": (_repickle(lambda ck: ck["rows"].reverse()), "not generations 0 .. n-1"),
    "totals changed": (_repickle(lambda ck: ck["totals"].__setitem__(0, 1)), "totals"),
    "solved not a bool": (_repickle(lambda ck: ck.__setitem__("solved", "no")), "solved is 'no'"),
    "a field of the method state missing": (_repickle(lambda ck: ck["algo"].popitem()), "method state"),
    "the method state not a dict": (_repickle(lambda ck: ck.__setitem__("algo", [1, 2])), "does not load"),
    "rows cut, seal kept": (lambda p: p.write_bytes(p.read_bytes()[:-40]), "does not match its sha256 seal"),
    "one byte flipped": (lambda p: p.write_bytes(p.read_bytes()[:-1] + bytes([p.read_bytes()[-1] ^ 1])),
                         "seal"),
    "unsealed pickle": (lambda p: p.write_bytes(unseal_checkpoint(p.read_bytes())), "no checkpoint seal"),
    "an old version's": (_repickle(lambda ck: ck.__setitem__("version", 2)), "another config or code"),
    "a key missing": (_repickle(lambda ck: _del(ck, "totals")), "not a checkpoint of this runner"),
}


@pytest.mark.parametrize("case", list(CHECKPOINT_FAULTS),
                         ids=list(CHECKPOINT_FAULTS))
def test_a_damaged_checkpoint_is_named_in_one_line_and_the_trial_starts_afresh(killed, tmp_path, case):
    from replication.config import condition
    from replication.trial import run_trial

    clean, stopped = killed
    out = tmp_path / "trial"
    shutil.copytree(stopped, out)
    path = TrialPaths(out, 1).checkpoint
    assert path.read_bytes().startswith(CHECKPOINT_MAGIC)
    damage, fragment = CHECKPOINT_FAULTS[case]
    damage(path)
    msgs: list[str] = []
    run_trial(condition(*CHUNK_COND), 1, out, log=msgs.append)
    first = msgs[0]
    assert "\n" not in first and str(path) in first and fragment in first, first
    assert " gen 0 " in msgs[1], msgs[:2]  # afresh, not resumed
    clean_files = {k: v for k, v in tree_digest(clean).items() if "timing" not in k}
    assert {k: v for k, v in tree_digest(out).items() if "timing" not in k} == clean_files


def test_an_intact_checkpoint_resumes(killed, tmp_path):
    from replication.config import condition
    from replication.trial import run_trial

    clean, stopped = killed
    out = tmp_path / "trial"
    shutil.copytree(stopped, out)
    msgs: list[str] = []
    run_trial(condition(*CHUNK_COND), 1, out, log=msgs.append)
    assert "resuming at generation 3" in msgs[0]
    clean_files = {k: v for k, v in tree_digest(clean).items() if "timing" not in k}
    assert {k: v for k, v in tree_digest(out).items() if "timing" not in k} == clean_files


# -- 8. under Snakemake: refused when parsed, one line, nothing written -----------------------


def _snakemake(work: Path, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-n", "-c1",
                           "--directory", str(work), *args], capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(ROOT), **(env or {})})


def _error_lines(res: subprocess.CompletedProcess) -> list[str]:
    return [line for line in (res.stdout + res.stderr).splitlines() if "error" in line.lower()]


SNAKEMAKE_CASES = {
    "paper_dir the committed paper": (lambda w: ["neat_a1", "--config", "scale=smoke", f"paper_dir={ROOT}/paper"],
                                      ("error: paper_dir", "is part of the repository")),
    "paper_dir in experiments": (lambda w: ["neat_a1", "--config", "scale=smoke",
                                            f"paper_dir={ROOT}/experiments/out"],
                                 ("error: paper_dir", "is part of the repository")),
    "publish at smoke": (lambda w: ["publish", "--config", "scale=smoke"],
                         ("error: publish: scale = 'smoke'", "default scale 'quick'")),
    "configfile with a repeated key": (lambda w: ["neat_a1", "--configfile", str(w / "c.yaml")],
                                       ("error: ", "c.yaml", "duplicate key 'scale'")),
    "bad study config": (lambda w: ["neat_a1", "--config", "scale=smoke"], ("error: ", "config.yaml",
                                                                           "duplicate key")),
    "a scale the workflow schema rejects": (lambda w: ["neat_a1", "--config", "scale=huge"],
                                            ("error: workflow.schema.yaml: --config scale = 'huge'",
                                             "is not one of")),
    "a key the workflow schema does not know": (lambda w: ["neat_a1", "--config", "scael=smoke"],
                                                ("error: workflow.schema.yaml: --config", "'scael' was unexpected")),
    "a negative runtime ceiling": (lambda w: ["neat_a1", "--config", "scale=smoke", "slurm_runtime_max=-5"],
                                   ("error: workflow.schema.yaml: --config slurm_runtime_max = -5",
                                    "minimum")),
    "a software deployment method": (lambda w: ["neat_a1", "--software-deployment-method", "conda",
                                                "--config", "scale=smoke"],
                                     ("error: --software-deployment-method conda: not supported",)),
}


@pytest.mark.exhaustive
@pytest.mark.parametrize("case", list(SNAKEMAKE_CASES))
def test_snakemake_refuses_at_parse_time_in_one_line(tmp_path, case):
    work = tmp_path / "work"
    work.mkdir()
    (work / "c.yaml").write_text("scale: smoke\nscale: quick\n")
    env = None
    if case == "bad study config":
        exp = tmp_path / "experiments"
        shutil.copytree(EXPERIMENTS, exp)
        cfg = exp / "neat_a1" / "config.yaml"
        cfg.write_text(cfg.read_text().replace("  cartpole_plain:\n", "  cartpole_plain:\n    budget: x\n", 1))
        env = {"REPLICATION_EXPERIMENTS": str(exp)}
    before = {"paper": tree_digest(ROOT / "paper"), "experiments": tree_digest(EXPERIMENTS)}
    args, fragments = SNAKEMAKE_CASES[case]
    res = _snakemake(work, *args(work), env=env)
    errors = _error_lines(res)
    assert res.returncode == 2, res.stdout + res.stderr
    assert len(errors) == 1, errors
    for fragment in fragments:
        assert fragment in errors[0], (fragment, errors[0])
    assert "Traceback" not in res.stderr
    assert {"paper": tree_digest(ROOT / "paper"), "experiments": tree_digest(EXPERIMENTS)} == before
    assert not (work / "results").exists()
