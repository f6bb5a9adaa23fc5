"""Anytime view of ``cross_study``: best-so-far curves, the budget rule, P(best), the
critical-difference summary and the runs the pairwise tests would need.

Everything here reads the trials' own per-generation logs (``evaluations``, ``best``) or the
per-run table built from them; nothing reruns a trial. Randomness (the curves' bootstrap bands,
the P(best) resamples) comes only from ``stats.keyed_rng(seed, <quantity>, task, method)``, so
the same logs give the same bytes.

The budget rule (``experiments/cross_study/README.md``, "Budgets that discriminate"): the
candidates of a task are its configured budget halved 0..``HALVINGS`` times, kept where every run
of every present method has finished a generation; a cell is *at a bound* when its median
normalised best is within ``BOUND_TOL`` of 0 or 1 and its CI reaches that bound; a column is
*tied* when every present method has the same median and every CI reaches it. The rule's budget
is, among the untied candidates, the one with the fewest cells at a bound, the largest among
equals; where every candidate is tied, the configured budget (and the table says so).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd
import scipy.stats as sst

#: points of a task's curve grid (log-spaced evaluations from the first generation to the budget)
CURVE_POINTS = 40
#: bootstrap resamples of a curve's band and of P(best)
BAND_RESAMPLES = 1000
PBEST_RESAMPLES = 2000
#: halvings of the configured budget the rule tries
HALVINGS = 6
#: a median within this of a bound is at it
BOUND_TOL = 1e-3
#: the difference in normalised best the runs-per-cell table is sized for, and its power
POWER_DELTA = 0.1
POWER = 0.8


def best_so_far(log: pd.DataFrame, grid: np.ndarray) -> np.ndarray:
    """The best fitness among the generations that end within each budget of ``grid`` (nan
    before the first generation ends): the run's anytime curve."""
    ev = log.evaluations.to_numpy(dtype=float)
    order = np.argsort(ev, kind="stable")
    ev, best = ev[order], np.maximum.accumulate(log.best.to_numpy(dtype=float)[order])
    idx = np.searchsorted(ev, np.asarray(grid, dtype=float), side="right") - 1
    out = np.full(len(grid), np.nan)
    out[idx >= 0] = best[idx[idx >= 0]]
    return out


def task_grid(first: float, budget: int, points: int = CURVE_POINTS) -> np.ndarray:
    """Log-spaced integer evaluations from ``first`` (the earliest first generation) to ``budget``."""
    lo = max(1.0, min(float(first), float(budget)))
    return np.unique(np.round(np.geomspace(lo, budget, points)).astype(int))


def curve_band(values: np.ndarray, rng: np.random.Generator,
               n_resamples: int = BAND_RESAMPLES) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Median over runs (rows) at each grid point (columns) and its 95% percentile-bootstrap
    band (runs resampled with replacement, the same resample at every point); nan where a run
    has no value yet."""
    n, g = values.shape
    med = np.full(g, np.nan)
    lo, hi = np.full(g, np.nan), np.full(g, np.nan)
    ok = ~np.isnan(values).any(axis=0)
    if n == 0 or not ok.any():
        return med, lo, hi
    v = values[:, ok]
    med[ok] = np.median(v, axis=0)
    idx = rng.integers(0, n, size=(n_resamples, n))
    boot = np.median(v[idx], axis=1)
    lo[ok], hi[ok] = np.percentile(boot, [2.5, 97.5], axis=0)
    return med, lo, hi


def candidates(budget: int, halvings: int = HALVINGS) -> list[int]:
    """The configured budget and its halvings, largest first."""
    return list(dict.fromkeys(int(round(budget / 2 ** k)) for k in range(halvings + 1)))


def at_bound(median: float, lo: float, hi: float, tol: float = BOUND_TOL) -> str:
    """'ceiling' or 'floor' where the median sits at 1 or 0 with its CI reaching it, else ''."""
    if not np.isfinite(median):
        return ""
    if abs(median - 1.0) <= tol and hi >= 1.0 - tol:
        return "ceiling"
    if abs(median) <= tol and lo <= tol:
        return "floor"
    return ""


def tied(cells: pd.DataFrame, tol: float = BOUND_TOL) -> bool:
    """Every present cell has the same median and every CI reaches it (a column that cannot
    tell any method from another)."""
    m = cells.median_normalised.to_numpy(dtype=float)
    if m.size < 2:
        return False
    same = np.ptp(m) <= tol
    touches = ((np.abs(cells.ci_low - m[0]) <= tol) | (np.abs(cells.ci_high - m[0]) <= tol)).all()
    return bool(same and touches)


def rule_rows(task: str, budgets: Sequence[int], cells_at: Callable[[int], pd.DataFrame | None],
              label: Callable[[str], str]) -> list[dict]:
    """One row per candidate budget of ``task``: valid (every run has a value), the cells at a
    bound, whether the column is tied, and which candidate the rule chooses."""
    rows = []
    for b in budgets:
        cells = cells_at(b)
        if cells is None:
            rows.append({"task": task, "budget": b, "valid": False, "at_bound": np.nan,
                         "cells_at_bound": "", "tied": False, "chosen": False})
            continue
        bounds = [(r.method, at_bound(r.median_normalised, r.ci_low, r.ci_high))
                  for r in cells.itertuples()]
        hit = [f"{label(m)} ({b_})" for m, b_ in bounds if b_]
        rows.append({"task": task, "budget": b, "valid": True, "at_bound": len(hit),
                     "cells_at_bound": ", ".join(hit), "tied": tied(cells), "chosen": False})
    pick = [r for r in rows if r["valid"] and not r["tied"]]
    if pick:
        best = min(pick, key=lambda r: (r["at_bound"], -r["budget"]))
    else:
        best = rows[0]
    best["chosen"] = True
    return rows


def p_best(samples: dict[str, np.ndarray], rng: np.random.Generator,
           n_resamples: int = PBEST_RESAMPLES) -> dict[str, float]:
    """P(method has the highest median): runs of every method resampled with replacement,
    the best median of each resample credited (ties split equally)."""
    names = list(samples)
    meds = np.empty((n_resamples, len(names)))
    for j, name in enumerate(names):
        x = np.asarray(samples[name], dtype=float)
        meds[:, j] = np.median(x[rng.integers(0, x.size, size=(n_resamples, x.size))], axis=1)
    top = np.isclose(meds, meds.max(axis=1, keepdims=True), rtol=0.0, atol=1e-12)
    share = (top / top.sum(axis=1, keepdims=True)).mean(axis=0)
    return {name: float(s) for name, s in zip(names, share)}


def nemenyi_cd(k: int, n: int, alpha: float = 0.05) -> float:
    """Nemenyi's critical difference of average ranks (Demsar 2006, eq. 2): q_alpha sqrt(k (k + 1)
    / (6 n)), q_alpha the studentized range quantile over sqrt 2 (scipy)."""
    q = float(sst.studentized_range.ppf(1.0 - alpha, k, math.inf)) / math.sqrt(2.0)
    return q * math.sqrt(k * (k + 1) / (6.0 * n))


def friedman_summary(medians: pd.DataFrame, alpha: float = 0.05) -> tuple[pd.DataFrame, dict]:
    """Average ranks (rank 1 = best median) of the methods (columns) over the tasks (rows), the
    Friedman test and Nemenyi's CD; the methods present on every task only."""
    ranks = medians.rank(axis=1, ascending=False, method="average")
    k, n = medians.shape[1], medians.shape[0]
    if k < 3 or n < 2:  # the Friedman test needs 3 methods and 2 tasks
        stat, p = float("nan"), float("nan")
    else:
        stat, p = sst.friedmanchisquare(*[medians[c].to_numpy() for c in medians.columns])
    avg = ranks.mean(axis=0)
    out = pd.DataFrame({"method": list(medians.columns), "average_rank": avg.to_numpy()})
    cd = nemenyi_cd(k, n, alpha) if k >= 2 and n >= 1 else float("nan")
    return out, {"k": k, "n": n, "chi2": float(stat), "p": float(p), "cd": cd}


def runs_needed(sd: float, delta: float = POWER_DELTA, power: float = POWER,
                alpha: float = 0.05) -> float:
    """Runs per cell for a two-sided Mann-Whitney test to detect a shift ``delta`` with ``power``
    at ``alpha``: the normal-theory two-sample n, 2 sd^2 (z_{1-alpha/2} + z_power)^2 / delta^2,
    divided by the test's asymptotic relative efficiency for normal data, 3 / pi (Lehmann 1975)."""
    if not np.isfinite(sd):
        return float("nan")
    if sd == 0:
        return 2.0
    z = sst.norm.ppf(1.0 - alpha / 2.0) + sst.norm.ppf(power)
    return float(math.ceil(2.0 * sd ** 2 * z ** 2 / delta ** 2 / (3.0 / math.pi)))

