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
import math
import platform
import re
import subprocess
from collections.abc import Callable, Collection, Iterable, Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from replication.analysis import basis
from replication.analysis import stats as st
from replication.analysis.files import read_csv
from replication.atomic import atomic_write
from replication.config import SCALES
from replication.datafiles import check_scales
from replication.paths import EXPERIMENTS, ROOT
from replication.versions import installed

VERDICTS = st.VERDICTS
NOT_TESTABLE, DIFFERS = st.NOT_TESTABLE, st.DIFFERS
#: the summary's columns: a claim per verdict, "not replicated" only where the run matched the
#: source (``analysis.basis``); configuration reviews (claim ``setup``) counted apart
SUMMARY_VERDICTS = {"replicated": "replicated", "partly": "partly",
                    "not replicated": "not replicated (matched budget, power and setup)",
                    DIFFERS: "differs by reconstruction",
                    NOT_TESTABLE: "not testable at this scale (budget or power)"}
SETUP_CLAIM = "setup"
SCALES_COLUMNS = ["claim_id", "scale", "core_hours", "basis"]
FIGURES_COLUMNS = ["figure", "source_figure", "claim_id", "what"]
SUMMARY_BEGIN = "<!-- summary: generated from paper/ by `python -m replication summary --write` -->"
SUMMARY_END = "<!-- /summary -->"
CLAIM_COLUMNS = ["claim_id", "quantity", "original", "replicated", "ci_95", "n", "test", "p",
                 "effect", "effect_stat", "power", "verdict", "reason", "source_budget",
                 "budget_ratio", "testable_at", "detail"]


def claim_row(v, original: str, replicated: str, ci: str = "", power: float | None = None) -> dict:
    """A row of ``claims.csv`` from a ``stats.Verdict`` and the values set beside it; ``power``:
    the test's power at this run's n if the source's effect were true, where the study can
    derive it (``analysis.basis``)."""
    return {"claim_id": v.claim_id, "original": original, "replicated": replicated, "ci_95": ci,
            "n": v.n, "test": v.test, "p": v.p, "effect": v.effect,
            "effect_stat": v.effect_name if v.effect is not None else "",
            "power": math.nan if power is None else float(power), "verdict": v.verdict,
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


def claims_table(study: str, rows: Iterable[dict], scale: str,
                 computed: Mapping[str, tuple[str, bool]] | None = None,
                 run_hours: Mapping[str, float] | None = None) -> pd.DataFrame:
    """Claim rows in source order, each with why its verdict is what it is (``basis.explain``:
    budget, power, reconstruction; ``computed``: the study's measured diagnostics, see
    ``basis.diagnostics``; ``run_hours`` defaults to the cost table's per-run core-hours at the
    paper scale, ``experiments/<study>/run_costs.csv``); every source row must have exactly one
    verdict."""
    rows = list(rows)
    df = pd.DataFrame(rows).reindex(columns=CLAIM_COLUMNS)
    orig = original_values(study)
    missing = sorted(set(orig.claim_id) - set(df.claim_id))
    extra = sorted(set(df.claim_id) - set(orig.claim_id))
    if missing or extra or df.claim_id.duplicated().any():
        raise ValueError(f"{study}: claims do not match original.csv (missing {missing}, extra {extra})")
    if not len(df):
        return df
    diagnostics = basis.diagnostics(study, computed or {})
    df = df.set_index("claim_id").loc[orig.claim_id].reset_index()
    df["quantity"] = orig["quantity"].to_numpy()
    df["effect_stat"] = df["effect_stat"].astype(object).where(df["effect_stat"].notna(), "")
    if run_hours is None:
        run_hours = basis.run_hours(study)
    out = basis.explain(study, scale, df, list(diagnostics), run_hours)
    fig = out.index[(out.claim_id == "figures") & (out.test == FIGURES_TEST)]
    if len(fig):  # the figures row combines the gated verdicts of the claims its figures show
        row = out.loc[fig[0]]
        note = next((r.get("note", "") for r in rows if r.get("claim_id") == "figures"), "")
        again = figures_claim(study, out.drop(index=fig).to_dict("records"), row.original,
                              row.replicated, note)
        redo = basis.explain(study, scale, pd.DataFrame([again]).reindex(columns=CLAIM_COLUMNS),
                             list(diagnostics), run_hours, claim_ids=list(orig.claim_id))
        out.loc[fig[0]] = redo.iloc[0].reindex(out.columns)
    return out.reindex(columns=CLAIM_COLUMNS)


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
    check_scales(path)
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


def summary_rows(studies: list[str], scale: str, paper: Path,
                 findings: Collection[str] = ()) -> pd.DataFrame:
    """One row per study (``findings``, studies without a source, left out): the scale, the claims
    per verdict, "not replicated" (at a matched budget, power and setup) apart from "differs by
    reconstruction" and "not testable at this scale", the configuration review apart from the
    sources' results, and a headline naming the replicated and the not replicated claims."""
    rows = []
    for study in studies:
        if study in findings:
            continue
        path = Path(paper) / study / "claims.csv"
        claims = read_csv(path)
        unknown = sorted(set(claims.verdict) - set(VERDICTS))
        if unknown:
            raise ValueError(f"{path}: verdict {unknown[0]!r} is none of {', '.join(VERDICTS)}")
        review = claims[claims.claim_id == SETUP_CLAIM]
        results = claims[claims.claim_id != SETUP_CLAIM]
        counts = {label: int((results.verdict == v).sum()) for v, label in SUMMARY_VERDICTS.items()}
        headline = (f"replicated: {_ids(results, 'replicated')}; "
                    f"not replicated at a matched budget: {_ids(results, 'not replicated')}; "
                    f"differs by reconstruction: {_ids(results, DIFFERS)}")
        rows.append({"study": f"`{study}`", "scale": scale, **counts,
                     "configuration review": review.verdict.iloc[0] if len(review) else "",
                     "headline": headline})
    return pd.DataFrame(rows)


def summary_table(studies: list[str], scale: str, paper: Path, findings: Collection[str] = ()) -> str:
    """The summary table (Markdown) that opens replication.md and sits in the README; a
    findings study has no claims and no row: a line below the table names it."""
    table = markdown(summary_rows(studies, scale, paper, findings))
    named = [f"`{s}`" for s in studies if s in findings]
    if named:
        table += (f"\nNot in this table: {', '.join(named)}, findings of this package, not "
                  "claims of a source (no verdicts; its section below).\n")
    return table


def summary_block(paper: Path) -> str:
    """The README's marked summary block, from a report folder (its PROVENANCE.json, which lists
    the studies and the findings studies, and their claims)."""
    prov = json.loads((Path(paper) / "PROVENANCE.json").read_text())
    table = summary_table(prov["studies"], prov["scale"], paper, prov.get("findings", ()))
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


FIGURES_TEST = "verdicts of the claims each figure shows"


def figures_claim(study: str, rows: list[dict], original: str, replicated: str, note: str = "") -> dict:
    """The claim row ``figures``: a regenerated figure shows what the source's figure shows when
    the claim it shows replicates, so the row combines the verdicts of the claims that the
    figures of a source figure show (``figures.csv``; rows whose ``source_figure`` is "none ..."
    are figures beyond the source). Parts the run could not show ("not testable at this scale",
    "differs by reconstruction") are left out, as in ``stats.combine_verdicts``; ``note`` is
    appended to the detail. :func:`claims_table` combines them again after the other rows'
    verdicts are gated by their basis, so the row never counts a part the run could not show."""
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
    untested = sum(v in st.UNDECIDED for *_, v in parts)
    detail = " / ".join(f"{figs} ({claim}): {v}" for figs, claim, v in parts)
    if untested and untested < len(parts):
        detail += f" [{untested} part(s) the run could not show, left out]"
    if note:
        detail += f"; {note}"
    return {"claim_id": "figures", "original": original, "replicated": replicated, "ci_95": "",
            "n": f"{len(parts)} parts", "test": FIGURES_TEST,
            "p": float("nan"), "effect": None, "effect_stat": "",
            "verdict": st.combine_verdicts([v for *_, v in parts]), "detail": detail, "note": note}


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


REPORT_HEAD = (
    "Verdicts: *replicated*; *partly*; *not replicated*, only where the run could have shown the "
    "claim (the source's budget, power >= 0.8 where it can be derived, and a reconstruction whose "
    "diagnostics agree with the source's: `reason` `matched`); *differs by reconstruction*, where a "
    "diagnostic the claim rests on differs from the source's (named in the row and in the study's "
    "diagnostics table); *not testable at this scale*, where the budget or the power fell short or "
    "the runs were too few or too censored for the test (the test's own outcome is kept in the "
    "detail, and `testable_at` names the smallest run that would test the claim and its cost). "
    "Rules: `replication/analysis/stats.py` and `replication/analysis/basis.py`. Columns: `ci_95` "
    "a bootstrap 95% CI of the replicated value; `effect` the statistic `effect_stat` names "
    "(Vargha-Delaney A12 for two samples; for a reported number the signed deviation from the "
    "source's value, relative to it); `power` the probability that the test gives *replicated* at "
    "this run's n if the source's effect were true, simulated from the source's values with this "
    "run's spread (blank where the source gives nothing to derive it from); `source_budget` what "
    "the source ran, and `budget_ratio` this run's budget over it, on the unit that bounds the "
    "claim; `reason` `matched`, `budget`, `power` or `setup`.\n")


def _testable_at(study: str, claims: pd.DataFrame, scale: str) -> list[str]:
    """Each claim's ``testable_at``: the basis's smallest run, else (a claim its study gated
    for another reason) the scale of ``scales.csv`` that tests it."""
    needs = scale_needs(study)
    return [str(t) if isinstance(t, str) and t else
            needs_text(study, c, scale, needs) if v == NOT_TESTABLE else ""
            for c, v, t in zip(claims.claim_id, claims.verdict, claims.testable_at)]


def write_report(studies: list[str], scale: str, paper: Path, results: Path,
                 findings: Collection[str] = ()) -> None:
    """Assemble ``replication.md`` from every study's claims, diagnostics and notes, plus
    PROVENANCE.json; ``findings``: the studies of findings of this package (no source)."""
    paper = Path(paper)
    parts = ["# Replication report\n", f"Generated by `snakemake` at scale **{scale}** from seeded "
             "trials of this package; every number below comes from `results/` of that run (see "
             "`PROVENANCE.json`). " + REPORT_HEAD]
    tally: dict[str, int] = {}
    for study in studies:
        claims = read_csv(paper / study / "claims.csv")
        if study in findings:
            if len(claims):
                raise ValueError(f"{paper / study / 'claims.csv'}: a findings study has no claims, "
                                 f"but the file holds {len(claims)} rows")
            parts.append(f"## {study}: findings of this package, not claims of a source\n")
            notes = paper / study / "notes.md"
            if notes.is_file():
                parts.append(notes.read_text().strip() + "\n")
            continue
        missing = [c for c in CLAIM_COLUMNS if c not in claims.columns]
        if missing:
            raise ValueError(f"{paper / study / 'claims.csv'}: no column(s) {', '.join(missing)} "
                             "(an analysis older than this report writer: rerun it)")
        for v in claims.verdict:
            tally[v] = tally.get(v, 0) + 1
        notes = paper / study / "notes.md"
        parts.append(f"## {study}\n")
        if notes.is_file():
            parts.append(notes.read_text().strip() + "\n")
        calibration = paper / study / "calibration.md"
        if calibration.is_file():
            parts.append(calibration.read_text().strip() + "\n")
        diags = paper / study / "tables" / "diagnostics.csv"
        if diags.is_file():
            table = read_csv(diags)
            if len(table):
                parts.append("Reconstruction against the source's own diagnostics (a claim resting on "
                             "one that does not agree reads *differs by reconstruction* where it "
                             "would otherwise be *not replicated*):\n\n" + markdown(table))
        table = claims.drop(columns=["quantity"]).rename(columns={"claim_id": "claim"})
        table["testable_at"] = _testable_at(study, claims, scale)
        parts.append(markdown(table))
        parts.append("Claims as the source states them:\n\n" + "\n".join(
            f"- **{c}**: {q}" for c, q in zip(claims.claim_id, claims.quantity)) + "\n")
    parts.insert(2, "Verdicts over all claims (configuration reviews included): "
                 + ", ".join(f"{k}: {v}" for k, v in sorted(tally.items())) + ".\n")
    parts.insert(1, "Summary (generated from the claims below; configuration reviews, the claims "
                    "`setup`, counted apart from the sources' results; a *not testable* claim's row "
                    "names the smallest run that would test it and its cost, column `testable_at`):\n\n"
                 + summary_table(studies, scale, paper, findings))
    # both made before either is written: a failure leaves the previous pair whole
    prov = json.dumps(provenance(scale, results, studies) | {"findings": sorted(findings)}, indent=1) + "\n"
    atomic_write(paper / "replication.md", "\n".join(parts))
    atomic_write(paper / "PROVENANCE.json", prov)
