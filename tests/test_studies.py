"""Every registered study meets the study contract (``replication/study.py``; the parts are
listed in ``replication/studies/__init__.py``), no module calls another module's private helper, and the source's values live in the study's data
files (``experiments/<study>/original*.csv``), never in its analysis code."""

from __future__ import annotations

import ast
import importlib
import inspect
import math
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from conftest import EXPERIMENTS, ROOT

from replication.analysis.report import original_numbers_table, original_values
from replication.studies import PARTS, STUDIES, Study, get_study

PACKAGE = ROOT / "replication"


# -- the contract ------------------------------------------------------------------------------
@pytest.mark.parametrize("study", STUDIES)
def test_spec_is_a_study_of_its_name(study):
    spec = importlib.import_module(f"replication.studies.{study}").SPEC
    assert isinstance(spec, Study) and spec.name == study
    assert get_study(study) is spec


def _params(func) -> list[str]:
    return list(inspect.signature(func).parameters)


@pytest.mark.parametrize("study", STUDIES)
def test_parts_have_the_contract_signatures(study):
    spec = get_study(study)
    assert spec.has("analysis"), f"{study}: no analysis module"
    assert _params(spec.part("analysis").analyse) == ["results", "scale", "paper", "results_dir"]
    if spec.has("settings"):
        tables = spec.part("settings").tables
        assert all(p.default is not p.empty for p in inspect.signature(tables).parameters.values())
    if spec.has("bench"):
        assert _params(spec.part("bench").run) == ["quick"]
    for part in PARTS:
        if spec.has(part):
            assert callable(getattr(spec.part(part), PARTS[part]))


@pytest.mark.parametrize("study", STUDIES)
def test_commands_run_functions_that_take_their_arguments(study):
    """A study's own subcommand names a function of its package whose parameters are the
    command's arguments, and ``python -m replication`` offers it (built from the declaration)."""
    from replication.cli import build_parser

    spec = get_study(study)
    choices = build_parser()._subparsers._group_actions[0].choices
    for cmd in spec.commands:
        assert _params(spec.command(cmd)) == [a.dest for a in cmd.arguments], (study, cmd.name)
        assert cmd.name in choices, f"{study}: {cmd.name} is not a subcommand"


def test_cli_writes_no_study_command():
    """``cli.py`` imports no study's module: the studies' commands come from their declarations."""
    text = (PACKAGE / "cli.py").read_text()
    assert not re.findall(r"replication\.studies\.[a-z]\w+", text)


@pytest.mark.parametrize("study", STUDIES)
def test_study_folder_has_its_files(study):
    for name in ("config.yaml", "original.csv", "README.md", "Snakefile"):
        assert (EXPERIMENTS / study / name).is_file(), f"experiments/{study}/{name} is missing"


@pytest.mark.parametrize("study", STUDIES)
def test_wall_clock_globs_match_committed_outputs(study):
    folder = ROOT / "paper" / study
    for pattern in get_study(study).wall_clock:
        assert list(folder.glob(pattern)), f"{study}: wall_clock {pattern!r} matches nothing in {folder}"


@pytest.fixture(scope="module")
def dry_run_of_the_report(tmp_path_factory) -> str:
    """``snakemake -n -F report`` at smoke scale: every job the report needs, with its inputs."""
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "-F", "-s", str(ROOT / "Snakefile"),
                          "--directory", str(tmp_path_factory.mktemp("work")), "--cores", "1",
                          "--config", "scale=smoke", "--", "report"], capture_output=True, text=True)
    assert res.returncode == 0, (res.stdout + res.stderr)[-2000:]
    return res.stdout


def test_analysis_inputs_are_made_by_a_rule(dry_run_of_the_report):
    """The dry run plans every declared analysis input as some rule's output (it fails naming a
    file no rule makes)."""
    targets = [f"results/{s}/smoke/{name}" for s in STUDIES for name in get_study(s).analysis_inputs]
    assert targets
    outputs = re.findall(r"\n\s+output: ([^\n]*)", dry_run_of_the_report)
    for t in targets:
        assert any(t in o.split(", ") for o in outputs), t


def test_an_edit_to_a_study_data_table_reruns_its_analysis_and_the_report(dry_run_of_the_report):
    """The source's values, the scales and the figure list are inputs of the study's analysis,
    and every scales.csv an input of the report (its testable_at column): an edited table can
    never leave a report made from the old one."""
    jobs = {m.group(1): m.group(2)
            for m in re.finditer(r"rule (\w+):\n\s+input: ([^\n]*)", dry_run_of_the_report)}
    for s in STUDIES:
        # (animations.csv feeds the animation rules, read when the workflow is parsed: their
        # params; no analysis reads it)
        tables = sorted(p for p in (EXPERIMENTS / s).glob("*.csv")
                        if p.name not in ("rates.csv", "units.csv", "animations.csv"))
        assert {"original.csv", "scales.csv"} <= {p.name for p in tables}, s
        for p in tables:
            assert str(p) in jobs[f"{s}_analyse"].split(", "), (s, p.name)
        assert str(EXPERIMENTS / s / "scales.csv") in jobs["report"].split(", "), s


# -- private helpers stay private ----------------------------------------------------------------
def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _dotted(node: ast.AST) -> str | None:
    """``a.b.c`` of a Name/Attribute chain, or None."""
    names = []
    while isinstance(node, ast.Attribute):
        names.append(node.attr)
        node = node.value
    if not isinstance(node, ast.Name):
        return None
    return ".".join([node.id, *reversed(names)])


def _private_uses(path: Path) -> list[str]:
    """``from replication.x import _name`` and ``x._name`` (x a replication module bound by an
    import) in one module, where x is not the module itself."""
    me, tree = _module_name(path), ast.parse(path.read_text())
    bound: dict[str, str] = {}  # local name -> replication module it is bound to
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("replication"):
            for a in node.names:
                if a.name.startswith("_") and node.module != me:
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: from {node.module} import {a.name}")
                bound[a.asname or a.name] = f"{node.module}.{a.name}"
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("replication"):
                    bound[a.asname or a.name.split(".")[0]] = a.name if a.asname else a.name.split(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
            base = _dotted(node.value)
            if base is None:
                continue
            head, _, rest = base.partition(".")
            if head in bound:
                target = ".".join(filter(None, [bound[head], rest]))
                if target != me:
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {base}.{node.attr}")
    return found


def test_no_module_uses_another_modules_private_names():
    found = [f for p in sorted(PACKAGE.rglob("*.py")) for f in _private_uses(p)]
    assert not found, "\n".join(found)


def test_private_use_scan_finds_a_private_call(tmp_path):
    """The scan itself: both forms are found."""
    mod = PACKAGE / "studies" / "neat_a1" / "_probe.py"
    src = ("from replication.analysis import stats as st\n"
           "from replication.analysis.stats import _CONST\n"
           "import replication.analysis.stats\n"
           "st._x(); replication.analysis.stats._y()\n")
    mod.write_text(src)
    try:
        found = _private_uses(mod)
    finally:
        mod.unlink()
    assert len(found) == 3, found


# -- the source's values come from the data files ------------------------------------------------
#: constants of the statistics, not the source's values (tolerances, levels, quantiles)
STAT_CONSTANTS = {0.0, 1.0, 0.5, 0.05, 0.025, 0.975, 0.95, 0.25, 0.1, 0.9, 0.01, 0.001}
NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?")


def _significant_digits(x: float) -> int:
    digits = f"{abs(x):.15g}".replace(".", "").lstrip("0").rstrip("0")
    return len(digits.split("e")[0])


def _data_values(study: str) -> set[float]:
    """Every number in the study's original*.csv files (cells and numbers inside text cells)."""
    values = set()
    for path in sorted((EXPERIMENTS / study).glob("original*.csv")):
        df = pd.read_csv(path, dtype=str, keep_default_na=False)
        for text in [*df.columns, *df.drop(columns=["source"], errors="ignore").to_numpy().ravel()]:
            values.update(_numbers(str(text)))
    return values


#: figure, table, section and equation numbers are references, not values
REFERENCE = re.compile(r"\b(?:Figs?|Tables?|Eqs?|[Ss]ec)\.? ?\d+(?:\.\d+)?(?:[-/]\d+(?:\.\d+)?)*")


def _numbers(text: str) -> list[float]:
    """The numbers written in a text, references (Fig. 7.3, Table 7.1) left out."""
    return [float(m) for m in NUMBER.findall(REFERENCE.sub("", text))]


def _strings(node: ast.AST) -> list[str]:
    """The string constants of an expression (f-strings' literal parts included)."""
    return [n.value for n in ast.walk(node) if isinstance(n, ast.Constant) and isinstance(n.value, str)]


def _original_texts(tree: ast.AST) -> list[tuple[int, str]]:
    """The texts the code writes into claims.csv's ``original`` column: ``claim_row``'s second
    argument and the value of an ``"original"`` key of a row dict."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and (_dotted(node.func) or "").endswith("claim_row"):
            arg = node.args[1] if len(node.args) > 1 else next(
                (k.value for k in node.keywords if k.arg == "original"), None)
            if arg is not None:
                out += [(node.lineno, s) for s in _strings(arg)]
        elif isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                if isinstance(k, ast.Constant) and k.value == "original":
                    out += [(node.lineno, s) for s in _strings(v)]
    return out


def _number(node: ast.AST) -> bool:
    """A float or integer constant (``True``/``False`` are ints to Python, not numbers here)."""
    return isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
        and not isinstance(node.value, bool)


def _literals(tree: ast.AST) -> list[tuple[int, float, str]]:
    """(line, value, how) of the float and integer literals of a module (a unary minus applied)
    and of the numbers in the texts it writes as the source's values (``_original_texts``). An
    integer given as a keyword argument (``s=12``, ``fontsize=6``) is a style, not a value."""
    out = []
    negated = {id(k.value) for node in ast.walk(tree) if isinstance(node, ast.Call)
               for k in node.keywords if _number(k.value) and isinstance(k.value.value, int)}
    for node in ast.walk(tree):
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) and _number(node.operand):
            out.append((node.lineno, -node.operand.value, "number"))
            negated.add(id(node.operand))
    for node in ast.walk(tree):
        if _number(node) and id(node) not in negated:
            out.append((node.lineno, node.value, "number"))
    out += [(line, v, "original text") for line, text in _original_texts(tree) for v in _numbers(text)]
    return out


def _claim_code(study: str) -> list[Path]:
    folder = PACKAGE / "studies" / study
    return [p for p in (folder / "analysis.py", folder / "claims.py") if p.is_file()]


@pytest.mark.parametrize("study", STUDIES)
def test_no_source_value_is_a_literal_of_the_analysis(study):
    """A float or integer literal, or a number in a text written as the source's value, of 2+
    significant digits that equals one of the source's values must be read from the data files
    (a generation, a network size or a run count of the source as much as a fitness)."""
    data = _data_values(study) - STAT_CONSTANTS
    found = []
    for path in _claim_code(study):
        for line, value, how in _literals(ast.parse(path.read_text())):
            if _significant_digits(value) >= 2 and value in data:
                found.append(f"{path.relative_to(ROOT)}:{line}: {value:g} ({how})")
    assert not found, "\n".join(found)


def test_literal_scan_finds_a_typed_source_value():
    tree = ast.parse('"""-0.85 in a docstring is fine"""\nx = -0.85\ny = f"ratio {3.5}"\n'
                     'claim_row(v, "F > -0.61 (Fig. 7.3)", "4.11")\nr = {"original": f"{x} or 2.738"}\n'
                     'g = at(gens, -106, 17) if True else None\nax.scatter(x, y, s=12)\n')
    assert sorted(v for _, v, _ in _literals(tree)) == [-106, -0.85, -0.61, 2.738, 3.5, 17]


@pytest.mark.parametrize("study", STUDIES)
def test_named_numbers_are_the_sources(study):
    """Each number of ``original_numbers.csv`` is written in its claim's row of original.csv
    (so the two files cannot drift apart)."""
    named = original_numbers_table(study)
    orig = original_values(study).set_index("claim_id")
    for r in named.itertuples():
        assert r.claim_id in orig.index, f"{study}: original_numbers.csv names unknown claim {r.claim_id!r}"
        text = f"{orig.loc[r.claim_id, 'quantity']} {orig.loc[r.claim_id, 'value']}"
        assert any(math.isclose(float(m), r.value) for m in NUMBER.findall(text)), (
            f"{study}: {r.claim_id}/{r.name} = {r.value:g} is not in original.csv's row")


def test_ga_pso_tables_are_the_sources():
    """Tables 7.1 and 7.2 (original_table7_*.csv) cell by cell as written in original.csv."""
    orig = original_values("ga_pso_robot_ball").set_index("claim_id").quantity
    for claim, name in (("ga_tuning", "original_table7_1.csv"), ("pso_tuning", "original_table7_2.csv")):
        table = pd.read_csv(EXPERIMENTS / "ga_pso_robot_ball" / name, dtype=str)
        for row in table.itertuples(index=False):
            assert f"({row[0]},{row[1]}) {' '.join(row[2:])}" in orig[claim], (name, row)


# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("studies")]
