"""Tables (pandas -> CSV and Markdown) and the replication report ``paper/replication.md``.

Each study's analysis writes ``paper/<study>/claims.csv``: one row per row of the study's
``original.csv`` (the source's reported values), with the replicated value, its 95% CI and n,
the test, its p-value and effect size (A12 where two samples are compared) and the verdict.
``write_report`` refuses to write a report in which a source row has no verdict. The report
opens with a summary table (one row per study, generated from the claims; the README holds the
same table, filled by ``python -m replication summary --write``). Beside every claim that is
*not testable at this scale* it names the smallest scale that would test it and its cost, from
``experiments/<study>/scales.csv`` (``claim_id, scale, core_hours, basis``; the row ``*``
stands for every other claim: the scale at which the study's claims are testable). The figures'
labels in Snakemake's HTML report (``figure_labels``) come from ``experiments/<study>/figures.csv``
(``figure, source_figure, claim_id, what``) and the verdicts of ``claims.csv``. A study of
findings (``Study.findings``: no source, such as ``cross_study``) has an empty ``claims.csv``:
its section is headed as findings of this package, it has no claim table, and the summary table
leaves it out and says so.
"""

from __future__ import annotations

import json
import platform
import re
import subprocess
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np
import pandas as pd

from replication.analysis import stats as st
from replication.analysis.files import read_csv
from replication.atomic import atomic_write
from replication.config import SCALES
from replication.paths import EXPERIMENTS, ROOT
from replication.versions import installed

VERDICTS = ("replicated", "partly", "not replicated", "not testable at this scale")
NOT_TESTABLE = VERDICTS[-1]
SCALES_COLUMNS = ["claim_id", "scale", "core_hours", "basis"]
FIGURES_COLUMNS = ["figure", "source_figure", "claim_id", "what"]
SUMMARY_BEGIN = "<!-- summary: generated from paper/ by `python -m replication summary --write` -->"
SUMMARY_END = "<!-- /summary -->"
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


#: a number as the source writes it; a minus sign only where a number starts ("80-140" is two)
_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?")


def _original_rows(study: str) -> pd.DataFrame:
    return pd.read_csv(EXPERIMENTS / study / "original.csv", dtype=str,
                       keep_default_na=False).set_index("claim_id")


def original_text(study: str, claim_id: str) -> str:
    """The ``value`` cell of ``claim_id`` in the study's ``original.csv``, as the source writes it."""
    rows = _original_rows(study)
    if claim_id not in rows.index:
        raise ValueError(f"{EXPERIMENTS / study / 'original.csv'}: no row claim_id={claim_id!r}")
    return rows.loc[claim_id, "value"]


def original_numbers(study: str, claim_id: str) -> list[float]:
    """The numbers of the ``value`` cell of ``claim_id``, in order (``"80-140"`` -> [80, 140])."""
    return [float(m) for m in _NUMBER.findall(original_text(study, claim_id))]


def original_numbers_table(study: str) -> pd.DataFrame:
    """``experiments/<study>/original_numbers.csv``: (claim_id, name, value) of the numbers a row
    of ``original.csv`` writes inside its text (a table's cells); empty if the study has none."""
    path = EXPERIMENTS / study / "original_numbers.csv"
    if not path.is_file():
        return pd.DataFrame({"claim_id": [], "name": [], "value": []})
    return pd.read_csv(path, dtype={"claim_id": str, "name": str, "value": float})


def original_number(study: str, claim_id: str, name: str | None = None) -> float:
    """One value of the source: the ``value`` cell of ``claim_id`` if it is one number, or (with
    ``name``) the number ``name`` of ``claim_id`` in ``original_numbers.csv``."""
    if name is None:
        found = original_numbers(study, claim_id)
        if len(found) != 1:
            raise ValueError(f"{EXPERIMENTS / study / 'original.csv'}: claim_id={claim_id!r} value "
                             f"{original_text(study, claim_id)!r} is not one number")
        return found[0]
    named = original_numbers_table(study)
    hit = named[(named["claim_id"] == claim_id) & (named["name"] == name)]
    if len(hit) != 1:
        raise ValueError(f"{EXPERIMENTS / study / 'original_numbers.csv'}: {len(hit)} rows "
                         f"claim_id={claim_id!r} name={name!r} (need exactly 1)")
    return float(hit.value.iloc[0])


def original_table(study: str, name: str) -> pd.DataFrame:
    """A table of the source, ``experiments/<study>/original_<name>.csv``, every cell as text
    (setting labels such as ``0.10`` stay as written; convert the value columns)."""
    return pd.read_csv(EXPERIMENTS / study / f"original_{name}.csv", dtype=str, keep_default_na=False)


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
    """CPU model and numpy's SIMD dispatch in this process: last bits of floating point can
    differ between CPUs (``replication.numeric`` fixes the dispatch at its pin)."""
    import replication.numeric as numeric

    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}; numpy SIMD {' '.join(numeric.numpy_dispatch()) or 'baseline'}"


def provenance(scale: str, results: Path, studies: list[str]) -> dict:
    """Commit, scale, versions, the numeric level (``replication.numeric``: every job inherits
    the report process's) and the summed wall time of the trials behind the report."""
    import replication.numeric as numeric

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
        # the numeric level (pinned or native) and what numpy, OpenBLAS and numba chose
        "numeric": numeric.state(),
        "versions": versions, "trial_wall_seconds": round(wall, 1),
    }


def _study_csv(study: str, name: str, columns: list[str]) -> pd.DataFrame:
    """``experiments/<study>/<name>`` with exactly ``columns``; errors name the file."""
    path = EXPERIMENTS / study / name
    df = pd.read_csv(path, keep_default_na=False, dtype=str)
    if list(df.columns) != columns:
        raise ValueError(f"{path}: columns {list(df.columns)}, expected {columns}")
    return df


def scale_needs(study: str) -> dict[str, dict]:
    """Per claim (``*``: every other), the smallest scale that tests it and its cost in core-hours."""
    path = EXPERIMENTS / study / "scales.csv"
    needs = {}
    for row in _study_csv(study, "scales.csv", SCALES_COLUMNS).to_dict("records"):
        if row["scale"] not in (*SCALES, "none"):
            raise ValueError(f"{path}: claim {row['claim_id']!r}: scale {row['scale']!r} is none of "
                             f"{', '.join(SCALES)}, none")
        if row["scale"] != "none":
            try:
                row["core_hours"] = float(row["core_hours"])
            except ValueError:
                raise ValueError(f"{path}: claim {row['claim_id']!r}: core_hours {row['core_hours']!r} "
                                 "is not a number") from None
        needs[row["claim_id"]] = row
    if "*" not in needs:
        raise ValueError(f"{path}: no row '*' (the scale that tests the study's other claims)")
    return needs


def _hours(h: float) -> str:
    return f"{h:.2g}" if h < 1 else f"{h:,.0f}"


def needs_text(study: str, claim_id: str, scale: str, needs: dict[str, dict] | None = None) -> str:
    """'paper scale, ~50 core-hours (why)' for a claim not testable at ``scale``.

    A claim that ``scales.csv`` says is testable at ``scale`` or below is an error: the file no
    longer matches the run."""
    needs = scale_needs(study) if needs is None else needs
    row = needs.get(claim_id, needs["*"])
    if row["scale"] == "none":
        return f"no scale: {row['basis']}"
    if SCALES.index(row["scale"]) <= SCALES.index(scale):
        raise ValueError(f"{EXPERIMENTS / study / 'scales.csv'}: claim {claim_id!r} is not testable at "
                         f"scale {scale}, but the file says {row['scale']!r} tests it")
    return f"{row['scale']} scale, ~{_hours(row['core_hours'])} core-hours ({row['basis']})"


def _ids(claims: pd.DataFrame, verdict: str) -> str:
    ids = claims.claim_id[claims.verdict == verdict]
    return ", ".join(f"`{c}`" for c in ids) if len(ids) else "none"


def is_findings(study: str) -> bool:
    """Whether ``study`` is a registered study of findings (``Study.findings``): no source, no
    claims, a report section of findings."""
    from replication.studies import STUDIES, get_study

    return study in STUDIES and get_study(study).findings


def summary_rows(studies: list[str], scale: str, paper: Path) -> pd.DataFrame:
    """One row per study: the scale, the claims per verdict and a generated headline."""
    rows = []
    for study in studies:
        if is_findings(study):
            continue
        claims = pd.read_csv(Path(paper) / study / "claims.csv")
        unknown = sorted(set(claims.verdict) - set(VERDICTS))
        if unknown:
            raise ValueError(f"{Path(paper) / study / 'claims.csv'}: verdict {unknown[0]!r} is none of "
                             f"{', '.join(VERDICTS)}")
        counts = {v: int((claims.verdict == v).sum()) for v in VERDICTS}
        headline = (f"replicated: {_ids(claims, 'replicated')}; "
                    f"not replicated: {_ids(claims, 'not replicated')}")
        rows.append({"study": f"`{study}`", "scale": scale, **counts, "headline": headline})
    return pd.DataFrame(rows)


def summary_table(studies: list[str], scale: str, paper: Path) -> str:
    """The summary table (Markdown) that opens replication.md and sits in the README; a
    findings study has no claims and no row: a line below the table names it."""
    table = markdown(summary_rows(studies, scale, paper))
    findings = [f"`{s}`" for s in studies if is_findings(s)]
    if findings:
        table += (f"\nNot in this table: {', '.join(findings)}, findings of this package, not "
                  "claims of a source (no verdicts; its section below).\n")
    return table


def summary_block(paper: Path) -> str:
    """The README's marked summary block, from a report folder (its PROVENANCE.json and claims)."""
    prov = json.loads((Path(paper) / "PROVENANCE.json").read_text())
    table = summary_table(prov["studies"], prov["scale"], paper)
    return "\n".join([SUMMARY_BEGIN, "", table, SUMMARY_END])


def readme_summary_block(readme: Path) -> str | None:
    """The generated summary block inside a README, or ``None`` if it has none."""
    text = Path(readme).read_text()
    if SUMMARY_BEGIN not in text or SUMMARY_END not in text:
        return None
    return text[text.index(SUMMARY_BEGIN):text.index(SUMMARY_END) + len(SUMMARY_END)]


def figure_rows(study: str) -> dict[str, dict]:
    """``experiments/<study>/figures.csv`` by figure stem: the source's figure and the claim shown."""
    path = EXPERIMENTS / study / "figures.csv"
    rows = {r["figure"]: r for r in _study_csv(study, "figures.csv", FIGURES_COLUMNS).to_dict("records")}
    known = set(original_values(study).claim_id)
    for r in rows.values():
        if r["claim_id"] and r["claim_id"] not in known:
            raise ValueError(f"{path}: figure {r['figure']!r}: claim_id {r['claim_id']!r} "
                             "not in original.csv")
    return rows


def figures_claim(study: str, rows: list[dict], original: str, replicated: str, note: str = "") -> dict:
    """The claim row ``figures``: a regenerated figure shows what the source's figure shows when
    the claim it shows replicates, so the row combines the verdicts of the claims that the
    figures of a source figure show (``figures.csv``; rows whose ``source_figure`` is "none ..."
    are figures beyond the source). Parts "not testable at this scale" are left out, as in
    ``stats.combine_verdicts``; ``note`` is appended to the detail."""
    verdict_of = {r["claim_id"]: r["verdict"] for r in rows}
    shown: dict[str, list[str]] = {}
    for r in figure_rows(study).values():
        if r["claim_id"] and not str(r["source_figure"]).startswith("none"):
            figs = shown.setdefault(r["claim_id"], [])
            if r["source_figure"] not in figs:
                figs.append(r["source_figure"])
    missing = sorted(set(shown) - set(verdict_of))
    if missing:
        raise ValueError(f"{EXPERIMENTS / study / 'figures.csv'}: claims {missing} have no claim row")
    parts = [(" + ".join(figs), claim, verdict_of[claim]) for claim, figs in shown.items()]
    untested = sum(v == "not testable at this scale" for *_, v in parts)
    detail = " / ".join(f"{figs} ({claim}): {v}" for figs, claim, v in parts)
    if untested and untested < len(parts):
        detail += f" [{untested} part(s) not testable, left out]"
    if note:
        detail += f"; {note}"
    return {"claim_id": "figures", "original": original, "replicated": replicated, "ci_95": "",
            "n": f"{len(parts)} parts", "test": "verdicts of the claims each figure shows",
            "p": float("nan"), "effect": None,
            "verdict": st.combine_verdicts([v for *_, v in parts]), "detail": detail}


def figure_label(study: str, claims_csv: Path, figure: str) -> dict[str, str]:
    """Labels of one figure in Snakemake's report: source figure, claim, its verdict, what it shows."""
    rows = figure_rows(study)
    if figure not in rows:
        raise ValueError(f"{EXPERIMENTS / study / 'figures.csv'}: no row for figure {figure!r}")
    r = rows[figure]
    verdict = "no claim (beyond the source)"
    if r["claim_id"]:
        claims = pd.read_csv(claims_csv).set_index("claim_id")
        verdict = str(claims.loc[r["claim_id"], "verdict"])
    return {"figure": figure, "source figure": r["source_figure"], "claim": r["claim_id"] or "-",
            "verdict": verdict, "shows": r["what"]}


def figure_labels(study: str) -> Callable:
    """``labels=`` of a study's figures in Snakemake's report, evaluated when the report is built."""
    def labels(wildcards, output) -> dict[str, str]:
        return figure_label(study, Path(output.claims), wildcards.name)
    return labels


def write_report(studies: list[str], scale: str, paper: Path, results: Path) -> None:
    """Assemble ``replication.md`` from every study's claims and notes, plus PROVENANCE.json."""
    paper = Path(paper)
    parts = ["# Replication report\n", f"Generated by `snakemake` at scale **{scale}** from seeded "
             "trials of this package; every number below comes from `results/` of that run (see "
             "`PROVENANCE.json`). Verdicts: *replicated*, *partly*, *not replicated*, or *not testable at this scale* (too few or too censored runs for the test; the reason is given) (rules in "
             "`replication/analysis/stats.py`); `ci_95` is a bootstrap 95% CI of the replicated value; "
             "`effect` is Vargha-Delaney A12 for two-sample comparisons.\n"]
    tally: dict[str, int] = {}
    for study in studies:
        claims = read_csv(paper / study / "claims.csv")
        if is_findings(study):
            if len(claims):
                raise ValueError(f"{paper / study / 'claims.csv'}: a findings study has no claims, "
                                 f"but the file holds {len(claims)} rows")
            parts.append(f"## {study}: findings of this package, not claims of a source\n")
            notes = paper / study / "notes.md"
            if notes.is_file():
                parts.append(notes.read_text().strip() + "\n")
            continue
        for v in claims.verdict:
            tally[v] = tally.get(v, 0) + 1
        notes = paper / study / "notes.md"
        parts.append(f"## {study}\n")
        if notes.is_file():
            parts.append(notes.read_text().strip() + "\n")
        calibration = paper / study / "calibration.md"
        if calibration.is_file():
            parts.append(calibration.read_text().strip() + "\n")
        needs = scale_needs(study)
        table = claims.drop(columns=["quantity"]).rename(columns={"claim_id": "claim"})
        table.insert(table.columns.get_loc("verdict") + 1, "testable_at",
                     [needs_text(study, c, scale, needs) if v == NOT_TESTABLE else ""
                      for c, v in zip(claims.claim_id, claims.verdict)])
        parts.append(markdown(table))
        parts.append("Claims as the source states them:\n\n" + "\n".join(
            f"- **{c}**: {q}" for c, q in zip(claims.claim_id, claims.quantity)) + "\n")
    parts.insert(2, "Verdicts over all claims: " + ", ".join(f"{k}: {v}" for k, v in sorted(tally.items())) + ".\n")
    parts.insert(1, "Summary (generated from the claims below; a *not testable* claim's row names "
                    "the smallest scale that would test it and its cost, column `testable_at`):\n\n"
                 + summary_table(studies, scale, paper))
    # both made before either is written: a failure leaves the previous pair whole
    prov = json.dumps(provenance(scale, results, studies), indent=1) + "\n"
    atomic_write(paper / "replication.md", "\n".join(parts))
    atomic_write(paper / "PROVENANCE.json", prov)
