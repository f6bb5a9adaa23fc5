"""Why each verdict is what it is: the source's budget against this run's, the test's power, and
the reconstruction's diagnostics against the source's (Open Science Collaboration 2015;
Simonsohn 2015, "Small telescopes"; Lakens 2017 on equivalence).

A replication can only fail to replicate a claim that it could have shown. So every claim row
carries:

* ``source_budget``: what the source ran for the claim, citing its text, and ``budget_ratio``,
  this run's budget over the source's on the unit that bounds the claim (generations, fitness
  evaluations, world-steps ...; blank where no budget applies, e.g. a baseline computed exactly).
  Both come from ``experiments/<study>/claim_basis.csv`` (:data:`BASIS_COLUMNS`): the condition
  whose budget bounds the claim, the unit as a product of budget keys, the source's amount
  (blank: the paper scale's budget of that condition, which ``config.yaml`` sets to the
  source's).
* ``power``: the probability that the claim's test, at this run's n, gives "replicated" if the
  source's effect were true, where the study can derive it (a claim row's ``power`` value);
  blank where the source gives nothing to derive it from.
* ``reason``: ``setup`` if a diagnostic the claim rests on (``experiments/<study>/diagnostics.csv``,
  :data:`DIAGNOSTIC_COLUMNS`) differs from the source's, else ``budget`` if the budget ratio is
  below 1, else ``power`` if the power is below 0.8, else ``matched``.

The rule (:func:`explain`): only a claim whose reason is ``matched`` can be "not replicated"; a
"not replicated" claim short of budget or power is "not testable at this scale" (the test's own
outcome kept in the detail); one whose reconstruction differs is "differs by reconstruction",
naming the diagnostic. A significant result stands whatever the budget ("replicated" and
"partly" are kept, with their reason). ``testable_at`` names the smallest run that would test the
claim alone: its conditions and runs at the source's budget, and their core-hours at the
measured rates.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from replication.analysis import stats as st
from replication.config import SCALES, Condition, conditions
from replication.paths import EXPERIMENTS

BASIS_COLUMNS = ["claim_id", "condition", "unit", "source_amount", "source_budget", "better",
                 "setup", "test_conditions", "test_runs"]
DIAGNOSTIC_COLUMNS = ["name", "kind", "source", "detail"]
#: the budget keys a unit multiplies (``Condition`` fields)
UNIT_KEYS = ("max_generations", "max_evaluations", "episodes", "max_steps")
REASONS = ("matched", "budget", "power", "setup")
MIN_POWER = 0.8


class BasisError(ValueError):
    """A claim basis or diagnostics file that does not match its study (the message names it)."""


@dataclass(frozen=True)
class Diagnostic:
    """A check of the reconstruction against the source: the source's value, ours, and whether
    they agree. ``declared`` ones are known differences that no run can measure (a parameter the
    source never gives, a variant of an algorithm); they never agree."""

    name: str
    source: str
    replicated: str
    agrees: bool


def _read(path: Path, columns: list[str]) -> pd.DataFrame:
    if not path.is_file():
        raise BasisError(f"{path}: missing (every study declares its claims' basis)")
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    if list(df.columns) != columns:
        raise BasisError(f"{path}: columns {list(df.columns)}, expected {columns}")
    return df


def read_diagnostics(study: str, experiments: Path = EXPERIMENTS) -> pd.DataFrame:
    """``experiments/<study>/diagnostics.csv`` (may hold no rows), checked."""
    path = experiments / study / "diagnostics.csv"
    df = _read(path, DIAGNOSTIC_COLUMNS)
    for r in df.itertuples():
        if r.kind not in ("declared", "computed"):
            raise BasisError(f"{path}: diagnostic {r.name!r}: kind {r.kind!r} is none of declared, computed")
    if df.name.duplicated().any():
        raise BasisError(f"{path}: diagnostic {df.name[df.name.duplicated()].iloc[0]!r} is listed twice")
    return df


def read_basis(study: str, claim_ids: list[str], experiments: Path = EXPERIMENTS,
               scale: str = "paper") -> pd.DataFrame:
    """``experiments/<study>/claim_basis.csv``, one row per claim of ``claim_ids``, checked
    against the study's conditions, the budget keys and its diagnostics."""
    path = experiments / study / "claim_basis.csv"
    df = _read(path, BASIS_COLUMNS)
    if df.claim_id.duplicated().any():
        raise BasisError(f"{path}: claim_id {df.claim_id[df.claim_id.duplicated()].iloc[0]!r} is listed twice")
    missing, extra = sorted(set(claim_ids) - set(df.claim_id)), sorted(set(df.claim_id) - set(claim_ids))
    if missing or extra:
        raise BasisError(f"{path}: claims do not match original.csv (missing {missing}, extra {extra})")
    names = {c.name for c in conditions(study, scale, experiments)}
    diags = set(read_diagnostics(study, experiments).name)
    for r in df.itertuples():
        where = f"{path}: claim_id={r.claim_id!r}"
        if bool(r.condition) != bool(r.unit) or (r.source_amount and not r.condition):
            raise BasisError(f"{where}: condition and unit are given together (source_amount only with them)")
        if r.condition and r.condition not in names:
            raise BasisError(f"{where}: condition {r.condition!r} is not a condition of {study}")
        for key in filter(None, r.unit.split("*")):
            if key not in UNIT_KEYS:
                raise BasisError(f"{where}: unit key {key!r} is none of {', '.join(UNIT_KEYS)}")
        if r.source_amount:
            try:
                amount = float(r.source_amount)
            except ValueError:
                raise BasisError(f"{where}: source_amount {r.source_amount!r} is not a number") from None
            if not (math.isfinite(amount) and amount > 0):
                raise BasisError(f"{where}: source_amount {r.source_amount!r} must be a positive number")
        if r.better not in ("", "higher", "lower"):
            raise BasisError(f"{where}: better {r.better!r} is none of higher, lower (or blank)")
        for d in filter(None, r.setup.split(";")):
            if d not in diags:
                raise BasisError(f"{where}: setup {d!r} is not a diagnostic of diagnostics.csv")
        for c in r.test_conditions.split():
            if c not in names:
                raise BasisError(f"{where}: test condition {c!r} is not a condition of {study}")
        if r.test_runs and not (r.test_runs.isdigit() and int(r.test_runs) >= 1):
            raise BasisError(f"{where}: test_runs {r.test_runs!r} must be a positive integer")
    return df.set_index("claim_id")


def diagnostics(study: str, computed: Mapping[str, tuple[str, bool]],
                experiments: Path = EXPERIMENTS) -> list[Diagnostic]:
    """Every diagnostic of ``diagnostics.csv``: a ``computed`` one takes the study's measurement
    (``computed[name] = (replicated value as text, agrees)``), a ``declared`` one never agrees."""
    path = experiments / study / "diagnostics.csv"
    table = read_diagnostics(study, experiments)
    want = set(table.name[table.kind == "computed"])
    if set(computed) != want:
        raise BasisError(f"{path}: computed diagnostics {sorted(want)}, but the analysis measured "
                         f"{sorted(computed)}")
    return [Diagnostic(r.name, r.source, computed[r.name][0], bool(computed[r.name][1]))
            if r.kind == "computed" else Diagnostic(r.name, r.source, r.detail, False)
            for r in table.itertuples()]


def diagnostics_table(diags: list[Diagnostic]) -> pd.DataFrame:
    """The diagnostics as a table (``tables/diagnostics``)."""
    return pd.DataFrame([{"diagnostic": d.name, "source": d.source, "replicated": d.replicated,
                          "agrees": d.agrees} for d in diags],
                        columns=["diagnostic", "source", "replicated", "agrees"])


def amount(cond: Condition, unit: str) -> float:
    """This run's budget of ``cond`` on ``unit`` (a ``*``-product of budget keys); a key the
    budget leaves open (no evaluation cap) is an error."""
    value = 1.0
    for key in unit.split("*"):
        v = getattr(cond, key)
        if v is None:
            raise BasisError(f"{cond.study}/{cond.name}: the budget sets no {key} (unit {unit!r})")
        value *= float(v)
    return value


def run_hours(study: str, experiments: Path = EXPERIMENTS) -> dict[str, float]:
    """Core-hours of one run of each condition at the paper scale, from
    ``experiments/<study>/run_costs.csv`` (written with scales.csv by ``python -m replication
    budgets --cost --write`` from the measured rates; a test keeps it current)."""
    path = experiments / study / "run_costs.csv"
    table = _read(path, ["condition", "core_hours_per_run"])
    out = {}
    for r in table.itertuples():
        try:
            hours = float(r.core_hours_per_run)
        except ValueError:
            hours = math.nan
        if not (math.isfinite(hours) and hours >= 0):
            raise BasisError(f"{path}: condition {r.condition!r}: core_hours_per_run "
                             f"{r.core_hours_per_run!r} must be a non-negative number")
        out[r.condition] = hours
    return out


def _hours(h: float) -> str:
    return f"{h:.2g}" if h < 1 else f"{h:,.0f}"


def testable_at(study: str, row: pd.Series, run_hours: Mapping[str, float],
                experiments: Path = EXPERIMENTS) -> str:
    """The smallest run that tests the claim alone: its conditions and runs at the paper scale's
    (the sources') budget and their core-hours (``run_hours``: per run, at the measured rates)."""
    conds = row.test_conditions.split()
    if not conds:
        return ""
    paper = {c.name: c for c in conditions(study, "paper", experiments)}
    runs = {c: int(row.test_runs) if row.test_runs else paper[c].runs for c in conds}
    hours = sum(runs[c] * run_hours[c] for c in conds)
    each = ", ".join(f"{c} x {runs[c]}" for c in conds)
    return f"paper scale, {each} runs at the source's budget, ~{_hours(hours)} core-hours"


def explain(study: str, scale: str, claims: pd.DataFrame, diags: list[Diagnostic],
            run_hours: Mapping[str, float], experiments: Path = EXPERIMENTS,
            claim_ids: list[str] | None = None) -> pd.DataFrame:
    """``claims`` with ``source_budget``, ``budget_ratio``, ``power``, ``reason`` and
    ``testable_at``, and each verdict gated by its reason (module docstring); ``claim_ids``:
    every claim of the study, where ``claims`` holds only some."""
    if scale not in SCALES:
        raise ValueError(f"scale {scale!r} is none of {', '.join(SCALES)}")
    basis = read_basis(study, list(claims.claim_id) if claim_ids is None else claim_ids, experiments)
    conds = {c.name: c for c in conditions(study, scale, experiments)}
    paper = {c.name: c for c in conditions(study, "paper", experiments)}

    def source_amount(b: pd.Series) -> float:
        """The source's budget on the claim's unit: given, else the paper scale's (the sources'
        budgets, config.yaml)."""
        return float(b.source_amount) if b.source_amount else amount(paper[b.condition], b.unit)

    by_name = {d.name: d for d in diags}
    out = claims.copy()
    if "power" not in out:
        out["power"] = math.nan
    cols: dict[str, list] = {k: [] for k in ("source_budget", "budget_ratio", "reason", "testable_at")}
    verdicts, details = [], []
    for r in out.itertuples(index=False):
        b = basis.loc[r.claim_id]
        ratio = amount(conds[b.condition], b.unit) / source_amount(b) if b.condition else math.nan
        power = float(r.power) if r.power is not None and r.power == r.power else math.nan
        off = [by_name[d] for d in filter(None, b.setup.split(";")) if not by_name[d].agrees]
        reason = ("setup" if off else "budget" if ratio < 1 else
                  "power" if power < MIN_POWER else "matched")
        verdict, detail = r.verdict, str(r.detail)
        if b.better and r.effect_stat == st.DEVIATION and r.effect == r.effect and r.effect is not None:
            dev = float(r.effect)
            if abs(dev) > 0.25 and (dev > 0) == (b.better == "higher"):
                detail += f" The replication does better than the source ({dev:+.0%}; {b.better} is better)."
        if verdict == "not replicated" and reason == "setup":
            verdict = st.DIFFERS
            detail = ("differs by reconstruction: " + "; ".join(
                f"{d.name} (source {d.source}; here {d.replicated})" for d in off)
                + f". At this scale the test gave: not replicated; {detail}")
        elif verdict == "not replicated" and reason in ("budget", "power"):
            verdict = st.NOT_TESTABLE
            short = (f"budget {ratio:.2g} of the source's ({b.unit})" if reason == "budget"
                     else f"power {power:.2f} < {MIN_POWER}")
            detail = f"not testable at this scale ({short}). At this scale the test gave: not replicated; {detail}"
        elif off and verdict != "not replicated":
            detail += " Reconstruction differs: " + "; ".join(d.name for d in off) + "."
        verdicts.append(verdict)
        details.append(detail)
        cols["source_budget"].append(b.source_budget)
        cols["budget_ratio"].append(ratio)
        cols["reason"].append(reason)
        cols["testable_at"].append(testable_at(study, b, run_hours, experiments)
                                   if reason in ("budget", "power") or verdict == st.NOT_TESTABLE else "")
    out["verdict"], out["detail"] = verdicts, details
    for k, v in cols.items():
        out[k] = v
    return out
