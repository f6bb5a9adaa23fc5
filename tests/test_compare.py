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


def test_rounding_is_told_from_change_and_counted_at_the_head(tmp_path):
    """A table whose cells moved only in the last bits (relative 1e-12) is 'within rounding', one
    with a larger change is not; a figure of a study whose tables are all within rounding is said
    to be too; COMPARISON.md counts both kinds at its head."""
    from replication.analysis.compare import LARGER, ROUNDED, markdown

    new, old = _paper(tmp_path, "new"), _paper(tmp_path, "old")
    t = new / "neat_a1" / "tables" / "cartpole_trials.csv"
    df = pd.read_csv(t)
    col = next(c for c in df.columns if pd.api.types.is_float_dtype(df[c]) and (df[c] != 0).any())
    df[col] = df[col] * (1 + 3e-15)
    write_table(df, t.with_suffix(""))
    png = sorted((new / "neat_a1").rglob("*.png"))[0]
    png.write_bytes(png.read_bytes() + b"\0")  # other bytes, the same pixels
    r = compare(new, old, registry())
    assert r["differ"]["neat_a1/tables/cartpole_trials.csv"].startswith(ROUNDED)
    assert r["differ"][str(png.relative_to(new))].startswith(ROUNDED)
    text = markdown(r, new, old)
    assert f"{len(r['differ'])} files: {len(r['differ'])} within rounding" in text

    df[col] = df[col] * 1.001
    write_table(df, t.with_suffix(""))
    r = compare(new, old, registry())
    assert r["differ"]["neat_a1/tables/cartpole_trials.csv"].startswith(LARGER)
    assert not r["differ"][str(png.relative_to(new))].startswith(ROUNDED)
    assert f"{len(r['differ'])} files: 0 within rounding" in markdown(r, new, old)


def test_a_native_run_is_said_at_the_head(tmp_path):
    """A run at REPLICATION_NUMERIC=native (or below the pin) says so at the head of COMPARISON.md."""
    import json

    from replication.analysis.compare import markdown

    new, old = _paper(tmp_path, "new"), _paper(tmp_path, "old")
    prov = json.loads((new / "PROVENANCE.json").read_text())
    prov["numeric"] = {"mode": "native", "level": None, "not_pinned": "REPLICATION_NUMERIC=native",
                       "numpy_dispatch": ["X86_V3", "X86_V4"], "openblas": "SkylakeX", "numba_cpu": "znver4"}
    (new / "PROVENANCE.json").write_text(json.dumps(prov))
    r = compare(new, old, registry())
    assert "PROVENANCE.json" not in r["differ"]
    head = markdown(r, new, old).split("- byte-identical")[0]
    assert "did not compute at the numeric pin: none (REPLICATION_NUMERIC=native)" in head
    assert "SkylakeX" in head
