"""The regenerated-vs-committed comparison: identical files, differing cells, timings ignored."""

import shutil

import pandas as pd
from conftest import ROOT

from replication.analysis.compare import compare, publish
from replication.analysis.report import write_table
from replication.studies import registry


def _paper(tmp_path, name):
    folder = tmp_path / name
    shutil.copytree(ROOT / "paper", folder, ignore=shutil.ignore_patterns(".snakemake_timestamp"))
    return folder


def test_a_copy_is_identical_and_a_changed_cell_is_reported(tmp_path):
    new, old = _paper(tmp_path, "new"), _paper(tmp_path, "old")
    r = compare(new, old, registry())
    assert r["differ"] == {} and len(r["identical"]) > 20 and not r["only_new"]
    t = new / "neat_a1" / "tables" / "cartpole_trials.csv"
    df = pd.read_csv(t)
    df.loc[0, "generations"] += 3
    write_table(df, t.with_suffix(""))
    r = compare(new, old, registry())
    assert set(r["differ"]) == {"neat_a1/tables/cartpole_trials.csv", "neat_a1/tables/cartpole_trials.md"}
    assert "1 of" in r["differ"]["neat_a1/tables/cartpole_trials.csv"]
    assert "largest numeric difference 3" in r["differ"]["neat_a1/tables/cartpole_trials.csv"]


def test_wall_clock_columns_are_shown_not_compared(tmp_path):
    new, old = _paper(tmp_path, "new"), _paper(tmp_path, "old")
    t = new / "neat_esn_scaling" / "tables" / "runs.csv"
    df = pd.read_csv(t)
    df["s_per_generation"] = df["s_per_generation"] * 2
    write_table(df, t.with_suffix(""))
    r = compare(new, old, registry())
    assert r["differ"] == {} and "neat_esn_scaling/tables/runs.csv" in r["wall_clock"]


def test_publish_replaces_the_folder(tmp_path):
    new, old = _paper(tmp_path, "new"), tmp_path / "old"
    (old / "stale").mkdir(parents=True)
    (old / "stale" / "x.csv").write_text("a\n")
    files = publish(new, old, registry())
    assert "replication.md" in files and not (old / "stale").exists()
