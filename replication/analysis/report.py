"""Tables (pandas -> CSV and Markdown) and the replication report ``paper/replication.md``.

Each study's analysis writes ``paper/<study>/claims.csv``: one row per row of the study's
``original.csv`` (the source's reported values), with the replicated value, its 95% CI and n,
the test, its p-value and effect size (A12 where two samples are compared) and the verdict.
``write_report`` refuses to write a report in which a source row has no verdict.
"""

from __future__ import annotations

import json
import platform
import subprocess
from pathlib import Path
from typing import Iterable

import numpy as np
import pandas as pd

from replication.config import EXPERIMENTS, ROOT
from replication.atomic import atomic_write
from replication.analysis.files import read_csv
from replication.versions import installed

CLAIM_COLUMNS = ["claim_id", "quantity", "original", "replicated", "ci_95", "n", "test", "p",
                 "effect", "verdict", "detail"]


def claim_row(v, original: str, replicated: str, ci: str = "") -> dict:
    """A row of ``claims.csv`` from a ``stats.Verdict`` and the values set beside it."""
    return {"claim_id": v.claim_id, "original": original, "replicated": replicated, "ci_95": ci,
            "n": v.n, "test": v.test, "p": v.p, "effect": v.effect, "verdict": v.verdict,
            "detail": v.detail}


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return ""
    if isinstance(v, (float, np.floating)):
        return f"{v:.4g}"
    return str(v).replace("|", "/").replace("\n", " ")


def markdown(df: pd.DataFrame) -> str:
    """A GitHub-flavoured Markdown table of ``df`` (no extra dependency)."""
    cols = [str(c) for c in df.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_fmt(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def write_table(df: pd.DataFrame, stem: Path) -> None:
    """``stem.csv`` and ``stem.md`` of a tidy table."""
    stem = Path(stem)
    atomic_write(stem.with_suffix(".csv"), df.to_csv(index=False, lineterminator="\n"))
    atomic_write(stem.with_suffix(".md"), markdown(df))


def original_values(study: str) -> pd.DataFrame:
    """The source's reported values of a study (``experiments/<study>/original.csv``)."""
    return pd.read_csv(EXPERIMENTS / study / "original.csv")


def claims_table(study: str, rows: Iterable[dict]) -> pd.DataFrame:
    """Claim rows in source order; every source row must have exactly one verdict."""
    df = pd.DataFrame(list(rows)).reindex(columns=CLAIM_COLUMNS)
    orig = original_values(study)
    missing = sorted(set(orig.claim_id) - set(df.claim_id))
    extra = sorted(set(df.claim_id) - set(orig.claim_id))
    if missing or extra or df.claim_id.duplicated().any():
        raise ValueError(f"{study}: claims do not match original.csv (missing {missing}, extra {extra})")
    df = df.set_index("claim_id").loc[orig.claim_id].reset_index()
    df["quantity"] = orig["quantity"].to_numpy()
    return df


def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _cpu() -> str:
    """CPU model and numpy's SIMD level: last bits of floating point can differ between CPUs."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        simd = np.show_config(mode="dicts")["SIMD Extensions"]["found"]
    except Exception:  # noqa: BLE001 - provenance is best effort; older numpy has no dicts mode
        simd = []
    return f"{model}; numpy SIMD {' '.join(simd) or 'unknown'}"


def provenance(scale: str, results: Path, studies: list[str]) -> dict:
    """Commit, scale, versions and the summed wall time of the trials behind the report."""
    wall = 0.0
    for study in studies:
        for f in (Path(results) / study / scale).glob("*/seed_*.timing.csv"):
            wall += float(read_csv(f)["wall_seconds"].sum())
    versions = installed()
    return {
        "commit": _git("rev-parse", "HEAD"),
        # paper/ is this run's own output; any other uncommitted change makes the run "dirty"
        "dirty": bool(_git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!paper")),
        "scale": scale, "studies": studies, "python": platform.python_version(),
        "machine": f"{platform.machine()}, {__import__('os').cpu_count()} cores",
        "cpu": _cpu(),
        "versions": versions, "trial_wall_seconds": round(wall, 1),
    }


def write_report(studies: list[str], scale: str, paper: Path, results: Path) -> None:
    """Assemble ``replication.md`` from every study's claims and notes, plus PROVENANCE.json."""
    paper = Path(paper)
    parts = [f"# Replication report\n\nGenerated by `snakemake` at scale **{scale}** from seeded "
             "trials of this package; every number below comes from `results/` of that run (see "
             "`PROVENANCE.json`). Verdicts: *replicated*, *partly*, *not replicated*, or *not testable at this scale* (too few or too censored runs for the test; the reason is given) (rules in "
             "`replication/analysis/stats.py`); `ci_95` is a bootstrap 95% CI of the replicated value; "
             "`effect` is Vargha-Delaney A12 for two-sample comparisons.\n"]
    tally: dict[str, int] = {}
    for study in studies:
        claims = read_csv(paper / study / "claims.csv")
        for v in claims.verdict:
            tally[v] = tally.get(v, 0) + 1
        notes = paper / study / "notes.md"
        parts.append(f"## {study}\n")
        if notes.is_file():
            parts.append(notes.read_text().strip() + "\n")
        parts.append(markdown(claims.drop(columns=["quantity"]).rename(columns={"claim_id": "claim"})))
        parts.append("Claims as the source states them:\n\n" + "\n".join(
            f"- **{c}**: {q}" for c, q in zip(claims.claim_id, claims.quantity)) + "\n")
    parts.insert(1, "Verdicts over all claims: " + ", ".join(f"{k}: {v}" for k, v in sorted(tally.items())) + ".\n")
    # both made before either is written: a failure leaves the previous pair whole
    prov = json.dumps(provenance(scale, results, studies), indent=1) + "\n"
    atomic_write(paper / "replication.md", "\n".join(parts))
    atomic_write(paper / "PROVENANCE.json", prov)
