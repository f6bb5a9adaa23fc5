"""Figures are pure and byte-stable; tables and the claims check; workflow chunk errors."""

import hashlib

import numpy as np
import pandas as pd
import pytest

from replication.analysis import figures
from replication.analysis.report import claims_table, markdown, original_values
from replication.config import StudyConfigError, condition
from replication.jobs import run_chunk


def _digests(paths):
    return [hashlib.sha256(p.read_bytes()).hexdigest() for p in paths]


def test_figures_are_byte_identical_for_the_same_table(tmp_path):
    df = pd.DataFrame({"g": ["a"] * 20 + ["b"] * 20, "v": np.arange(40.0), "x": list(range(20)) * 2})
    a = figures.save(figures.distributions(df, "g", "v", reference={"a": 3.0}), tmp_path / "one")
    b = figures.save(figures.distributions(df, "g", "v", reference={"a": 3.0}), tmp_path / "two")
    assert _digests(a) == _digests(b)
    c = figures.save(figures.curves(df, "x", "v", "g"), tmp_path / "curve")
    assert all(p.stat().st_size > 1000 for p in c)
    assert b"CreationDate" not in c[1].read_bytes()


def test_markdown_table():
    md = markdown(pd.DataFrame({"a": [1.23456789, np.nan], "b": ["x|y", "z"]}))
    assert md.splitlines() == ["| a | b |", "|---|---|", "| 1.235 | x/y |", "|  | z |"]


def test_claims_table_demands_one_verdict_per_source_row():
    ids = list(original_values("neat_a1").claim_id)
    rows = [{"claim_id": c, "verdict": "replicated"} for c in ids]
    assert list(claims_table("neat_a1", rows[::-1], "quick").claim_id) == ids
    with pytest.raises(ValueError, match="missing"):
        claims_table("neat_a1", rows[1:], "quick")


def test_chunk_out_of_range_and_condition_fingerprint(tmp_path):
    with pytest.raises(ValueError, match="out of range"):
        run_chunk("neat_a1", "cartpole_plain", "smoke", 7, tmp_path)
    with pytest.raises(StudyConfigError, match="unknown scale"):
        condition("neat_a1", "cartpole_plain", "huge")
    a = condition("neat_a1", "cartpole_discount", "smoke").fingerprint
    b = condition("neat_a1", "cartpole_discount_small", "smoke").fingerprint
    assert a != b and a == condition("neat_a1", "cartpole_discount", "smoke").fingerprint
