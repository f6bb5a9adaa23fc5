"""``python -m replication verify``: reruns drawn trials and compares a report's per-run values."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from replication.verify import draw, parse_sample, read_spec, same_value, text_of

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "paper"
TABLE = Path("neat_a1") / "tables" / "cartpole_trials.csv"


def _verify(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "replication", "verify", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


def test_values_compare_exactly_as_the_tables_write_them():
    assert same_value("0.1", 0.1) and not same_value("0.1", 0.1 + 2**-55)
    assert same_value("True", True) and not same_value("True", False)
    assert same_value("9", 9) and same_value("9.0", 9) and not same_value("10", 9)
    assert same_value("", None) and same_value("", float("nan")) and not same_value("", 0)
    assert not same_value("abc", 1.0)
    assert text_of(0.1) == "0.1" and text_of(None) == ""


def test_the_draw_is_seeded_within_budget_and_reaches_every_study():
    trials = [(s, c, k) for s in ("a", "b", "c") for c in ("x", "y") for k in range(5)]
    cost = {t: (50.0 if t[1] == "y" else 1.0) for t in trials}
    one = draw(trials, cost, 6, 7, 60.0)
    assert one == draw(trials, cost, 6, 7, 60.0)
    assert len(one) == 6 and len(set(one)) == 6
    assert {t[0] for t in one} == {"a", "b", "c"}
    assert sum(cost[t] for t in one) <= 60.0
    assert draw(trials, cost, None, 0, 0.0) == sorted(trials)


def test_bad_sample_is_an_error():
    for bad in ("0", "-2", "x"):
        with pytest.raises(ValueError, match="--sample"):
            parse_sample(bad)
    assert parse_sample("all") is None and parse_sample("3") == 3


def test_every_table_of_the_spec_is_a_per_run_table_with_its_columns():
    """The committed paper/'s tables have the columns the spec names (tables absent from it,
    ``trials.csv`` until the next full run writes it, are skipped)."""
    import csv

    for row in read_spec():
        studies = [p.name for p in PAPER.iterdir() if p.is_dir()] if row["study"] == "*" else [row["study"]]
        for study in studies:
            path = PAPER / study / "tables" / f"{row['table']}.csv"
            if path.is_file():
                header = next(csv.reader(open(path)))
                assert {"condition", "seed", row["column"]} <= set(header), (path, row)


@pytest.fixture
def one_row_paper(tmp_path: Path) -> Path:
    """A report folder holding one per-run row of the committed paper/: CartPole seed 0."""
    if not (PAPER / TABLE).is_file():
        pytest.skip("no committed paper/neat_a1/tables/cartpole_trials.csv")
    paper = tmp_path / "paper"
    (paper / TABLE).parent.mkdir(parents=True)
    shutil.copy(PAPER / "PROVENANCE.json", paper / "PROVENANCE.json")
    lines = (PAPER / TABLE).read_text().splitlines(keepends=True)
    row = next(line for line in lines if line.startswith("cartpole_plain,0,"))
    (paper / TABLE).write_text(lines[0] + row)
    return paper


def test_verify_passes_on_a_committed_row_and_fails_naming_an_edited_value(one_row_paper):
    ok = _verify("--sample", "1", "--paper-dir", str(one_row_paper))
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert "| neat_a1 | cartpole_plain | 0 | cartpole_trials.generations |" in ok.stdout
    assert "4 of 4 values the same" in ok.stdout
    path = one_row_paper / TABLE
    header, row = path.read_text().splitlines()
    cells = row.split(",")
    col = header.split(",").index("generations")
    committed = int(cells[col])
    cells[col] = str(committed + 1)
    path.write_text(header + "\n" + ",".join(cells) + "\n")
    bad = _verify("--sample", "1", "--paper-dir", str(one_row_paper))
    assert bad.returncode == 1, bad.stdout + bad.stderr
    assert (f"cartpole_plain seed 0 cartpole_trials.generations committed {committed + 1} "
            f"now {committed}") in bad.stdout


def test_a_small_sample_of_the_committed_paper_passes(tmp_path):
    """Two cheap trials drawn from a copy of the whole committed paper/ give its values."""
    if not (PAPER / "PROVENANCE.json").is_file():
        pytest.skip("no committed paper/")
    shutil.copytree(PAPER, tmp_path / "paper")
    run = _verify("--sample", "2", "--seed", "3", "--budget", "4", "--paper-dir", str(tmp_path / "paper"))
    assert run.returncode == 0, run.stdout + run.stderr
    assert "[2/2]" in run.stdout and "DIFFER" not in run.stdout


def test_verify_names_a_missing_report_folder(tmp_path):
    run = _verify("--paper-dir", str(tmp_path / "nope"))
    assert run.returncode == 2 and "--paper-dir" in run.stderr
