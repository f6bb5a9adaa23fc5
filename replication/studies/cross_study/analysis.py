"""Analysis of ``cross_study``: every method on every task at equal cost. Findings of this
package, not claims of a source: ``claims.csv`` holds no rows.

Per trial, the best fitness within the task's budget: the best generation among those whose
cumulative evaluations do not exceed ``max_evaluations`` (a method whose last generation
overshoots the budget gets no credit for it, so every method spends at most the budget).
Normalised per task, ``(f - zero) / (best - zero)`` (:func:`normalise`; the anchors come from
the settings rule: 0 = the zero-output controller, 1 = the best known fitness). Tables: the
method x task table of the median normalised best with a bootstrap 95% CI (BCa, seeded), the
heat map of it, and per task a ranking with pairwise two-sided Mann-Whitney U tests,
Holm-corrected within the task (``replication.analysis.stats``). It reads tables only.
"""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import numpy as np
import pandas as pd

from replication.analysis import figures
from replication.analysis import stats as st
from replication.analysis.files import read_csv
from replication.analysis.report import claims_table, markdown, write_table
from replication.config import read_study
from replication.paths import EXPERIMENTS

STUDY = "cross_study"
METHODS = ("neat", "eant2", "sane", "ga", "pso", "cmaes")
METHOD_LABEL = {"neat": "NEAT", "eant2": "EANT2", "sane": "SANE", "ga": "GA", "pso": "PSO",
                "cmaes": "CMA-ES"}
ALPHA = 0.05
#: seed of the bootstrap resampling (the CIs are part of the outputs' bytes); each cell draws from
#: its own generator, ``st.keyed_rng(BOOTSTRAP_SEED, task, method)``
BOOTSTRAP_SEED = 0


def fmt(v: float, digits: int) -> str:
    """``v`` to ``digits`` decimals, never '-0.00' (a value that rounds to 0 prints as 0)."""
    return f"{round(float(v), digits) + 0.0:.{digits}f}"


def condition_table(scale: str) -> pd.DataFrame:
    """condition, method, task and the task's budget of evaluations at ``scale``."""
    raw = read_study(STUDY)
    rows = [{"condition": name, "method": c["method"], "task": c["task"],
             "budget": int(raw["budgets"][scale][c["budget"]]["max_evaluations"])}
            for name, c in raw["conditions"].items()]
    return pd.DataFrame(rows)


def task_order(meta: pd.DataFrame) -> list[str]:
    """The tasks in config order."""
    return list(dict.fromkeys(meta.task))


def absent_cells() -> pd.DataFrame:
    """method, task, reason of every cell left out (``experiments/cross_study/absent.csv``)."""
    return read_csv(EXPERIMENTS / STUDY / "absent.csv")


def best_within_budget(log: pd.DataFrame, budget: int) -> tuple[float, int]:
    """(best fitness, evaluations spent) over the generations that end within ``budget``;
    (nan, 0) if even the first generation exceeds it."""
    within = log[log.evaluations <= budget]
    if within.empty:
        return float("nan"), 0
    return float(within.best.max()), int(within.evaluations.max())


def normalise(fitness: np.ndarray | float, zero: float, best: float) -> np.ndarray:
    """``(f - zero) / (best - zero)``: 0 = the zero-output controller, 1 = the best known."""
    if not np.isfinite(zero) or not np.isfinite(best) or best <= zero:
        raise ValueError(f"anchors must satisfy zero < best, got zero={zero!r}, best={best!r}")
    return (np.asarray(fitness, dtype=float) - zero) / (best - zero)


def run_table(results: dict, meta: pd.DataFrame, anchors: pd.DataFrame) -> pd.DataFrame:
    """One row per trial: best within budget, evaluations spent, normalised best."""
    anchor = anchors.set_index("task")
    rows = []
    for m in meta.itertuples(index=False):
        trials, logs = results[m.condition]
        for t in trials.itertuples():
            best, spent = best_within_budget(logs[logs.seed == t.seed], m.budget)
            rows.append({"condition": m.condition, "method": m.method, "task": m.task,
                         "seed": int(t.seed), "budget": m.budget, "evaluations": spent,
                         "evaluations_run": int(t.evaluations), "best": best,
                         "normalised": float(normalise(best, anchor.loc[m.task, "zero"],
                                                       anchor.loc[m.task, "best"]))})
    return pd.DataFrame(rows)


def cell_table(runs: pd.DataFrame, meta: pd.DataFrame, absent: pd.DataFrame,
               seed: int = BOOTSTRAP_SEED) -> pd.DataFrame:
    """The method x task table (long form): n, median best, median normalised best and its
    bootstrap 95% CI, median evaluations spent; absent cells with their reason. A cell's CI
    comes from its own generator (``seed``, task, method): it depends on that cell's runs alone."""
    rows = []
    for task in task_order(meta):
        for method in METHODS:
            cell = runs[(runs.task == task) & (runs.method == method)]
            why = absent[(absent.task == task) & (absent.method == method)].reason
            if cell.empty:
                rows.append({"task": task, "method": method, "n": 0, "median_best": np.nan,
                             "median_normalised": np.nan, "ci_low": np.nan, "ci_high": np.nan,
                             "evaluations": np.nan, "absent": why.iloc[0] if len(why) else "no condition"})
                continue
            x = cell.normalised.dropna().to_numpy()
            lo, hi = st.bootstrap_ci(x, np.median, rng=st.keyed_rng(seed, task, method))
            rows.append({"task": task, "method": method, "n": int(x.size),
                         "median_best": float(cell.best.median()),
                         "median_normalised": float(np.median(x)) if x.size else np.nan,
                         "ci_low": lo, "ci_high": hi,
                         "evaluations": float(cell.evaluations.median()), "absent": ""})
    return pd.DataFrame(rows)


def wide_table(cells: pd.DataFrame) -> pd.DataFrame:
    """Rows methods, columns tasks: 'median [lo, hi]' of the normalised best, 'absent'."""
    def text(r) -> str:
        if r.absent:
            return "absent"
        return f"{fmt(r.median_normalised, 3)} [{fmt(r.ci_low, 3)}, {fmt(r.ci_high, 3)}]"
    tasks = list(dict.fromkeys(cells.task))
    out = pd.DataFrame({"method": [METHOD_LABEL[m] for m in METHODS]})
    for task in tasks:
        sub = cells[cells.task == task].set_index("method")
        out[task] = [text(sub.loc[m]) for m in METHODS]
    return out


def pairwise_table(runs: pd.DataFrame, tasks: list[str]) -> pd.DataFrame:
    """Per task, every pair of present methods: two-sided Mann-Whitney U on the normalised
    best, A12 (a over b), p Holm-corrected over the task's pairs."""
    rows = []
    for task in tasks:
        sub = runs[runs.task == task]
        present = [m for m in METHODS if (sub.method == m).any()]
        block = []
        for a, b in combinations(present, 2):
            xa = sub.normalised[sub.method == a].dropna().to_numpy()
            xb = sub.normalised[sub.method == b].dropna().to_numpy()
            r = st.mann_whitney(xa, xb)
            block.append({"task": task, "a": a, "b": b, "n_a": r.n_a, "n_b": r.n_b, "U": r.u,
                          "p": r.p, "a12": r.a12})
        adj = st.holm([r["p"] for r in block])
        for r, p in zip(block, adj):
            r["p_holm"] = float(p)
            r["significant"] = bool(p < ALPHA)
        rows += block
    return pd.DataFrame(rows)


def ranking_table(cells: pd.DataFrame, pairs: pd.DataFrame) -> pd.DataFrame:
    """Per task, the present methods by median normalised best (rank 1 = best), with the
    methods each one beats and the ones it does not differ from (Holm-corrected, alpha 0.05);
    ``tied_with_top``: not significantly different from the rank-1 method."""
    rows = []
    for task in dict.fromkeys(cells.task):
        sub = cells[(cells.task == task) & (cells.absent == "")]
        order = sub.sort_values(["median_normalised", "method"], ascending=[False, True],
                                kind="stable").method.tolist()
        p = pairs[pairs.task == task]

        def sig(a: str, b: str, p: pd.DataFrame = p) -> tuple[bool, float]:
            """(Holm-significant, A12 of a over b) of the pair a, b."""
            r = p[((p.a == a) & (p.b == b)) | ((p.a == b) & (p.b == a))].iloc[0]
            a12 = r.a12 if r.a == a else 1.0 - r.a12
            return bool(r.significant), float(a12)
        for rank, m in enumerate(order, start=1):
            beats = [o for o in order if o != m and sig(m, o)[0] and sig(m, o)[1] > 0.5]
            same = [o for o in order if o != m and not sig(m, o)[0]]
            top = order[0]
            rows.append({"task": task, "rank": rank, "method": m,
                         "median_normalised": float(sub.set_index("method").loc[m, "median_normalised"]),
                         "beats": " ".join(beats), "no_difference": " ".join(same),
                         "tied_with_top": m == top or not sig(m, top)[0]})
    return pd.DataFrame(rows)


def heat_map(cells: pd.DataFrame, title: str) -> figures.plt.Figure:
    """Methods x tasks, colour = median normalised best (clipped to [0, 1] for the colour
    only), each cell annotated with its value; absent cells grey."""
    plt = figures.plt
    tasks = list(dict.fromkeys(cells.task))
    grid = np.full((len(METHODS), len(tasks)), np.nan)
    for r in cells.itertuples():
        if not r.absent:
            grid[METHODS.index(r.method), tasks.index(r.task)] = r.median_normalised
    with plt.rc_context({**figures.STYLE, "axes.grid": False}):
        fig, ax = plt.subplots(figsize=(6.0, 3.8))
        cmap = plt.get_cmap("viridis").copy()
        cmap.set_bad("0.85")
        im = ax.imshow(np.ma.masked_invalid(np.clip(grid, 0.0, 1.0)), cmap=cmap, vmin=0.0,
                       vmax=1.0, aspect="auto")
        for i in range(len(METHODS)):
            for j in range(len(tasks)):
                v = grid[i, j]
                ax.text(j, i, "absent" if np.isnan(v) else fmt(v, 2), ha="center", va="center",
                        fontsize=8, color="black" if np.isnan(v) or v > 0.6 else "white")
        ax.set_xticks(range(len(tasks)), tasks)
        ax.set_yticks(range(len(METHODS)), [METHOD_LABEL[m] for m in METHODS])
        fig.colorbar(im, ax=ax, label="median normalised best (0 = zero output, 1 = best known)")
        ax.set_title(title)
        return fig


def ranked_text(methods: list[str], medians: list[float]) -> str:
    """'CMA-ES (0.90) > GA (0.50) = PSO (0.50)': '=' where the printed medians are equal."""
    out = ""
    for i, (m, v) in enumerate(zip(methods, medians)):
        if i:
            out += " = " if fmt(v, 2) == fmt(medians[i - 1], 2) else " > "
        out += f"{METHOD_LABEL[m]} ({fmt(v, 2)})"
    return out


def notes(cells: pd.DataFrame, ranks: pd.DataFrame, anchors: pd.DataFrame, scale: str) -> str:
    """The study's section of the report: findings, not claims."""
    lines = [
        "**Findings of this package, not claims of a source.** No source ran these cells: every "
        "method of the package on every task where its network fits, at the same budget of "
        "fitness evaluations per task (`experiments/cross_study/README.md`: methods, budgets, "
        "anchors, the absent cells and why). Values: the median over runs of the best fitness "
        "within the budget, normalised per task (0 = the zero-output controller, 1 = the best "
        "known fitness, `tables/anchors`), with a bootstrap 95% CI (BCa). These rows carry no "
        f"verdict and are not counted among the claims. Scale: {scale}.",
        "",
        "Median normalised best [95% CI] (method x task; `tables/cells`, figure `heat_map`):",
        "",
        markdown(wide_table(cells)),
        "Per task, the methods by median ('=' where the medians agree to 2 decimals); "
        "not distinguishable from the top: not significantly "
        "different from rank 1 (two-sided Mann-Whitney U, Holm-corrected over the task's pairs, "
        "alpha 0.05; every pair in `tables/pairwise`):",
        "",
    ]
    for task in dict.fromkeys(ranks.task):
        sub = ranks[ranks.task == task]
        top = ", ".join(METHOD_LABEL[m] for m in sub.method[sub.tied_with_top])
        order = ranked_text(sub.method.tolist(), sub.median_normalised.tolist())
        lines.append(f"- **{task}**: {order}; not distinguishable from the top: {top}.")
    return "\n".join(lines) + "\n"


def analyse(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, paper: Path,
            results_dir: Path | None = None) -> None:
    """Tables, heat map, rankings, an empty claims table and the notes into ``paper/cross_study``."""
    out = Path(paper) / STUDY
    meta = condition_table(scale)
    anchors = read_csv(Path(results_dir) / "settings" / "anchors.csv")
    runs = run_table(results, meta, anchors)
    cells = cell_table(runs, meta, absent_cells())
    pairs = pairwise_table(runs, task_order(meta))
    ranks = ranking_table(cells, pairs)
    write_table(anchors, out / "tables" / "anchors")
    write_table(runs, out / "tables" / "runs")
    write_table(cells, out / "tables" / "cells")
    write_table(wide_table(cells), out / "tables" / "method_x_task")
    write_table(pairs, out / "tables" / "pairwise")
    write_table(ranks, out / "tables" / "rankings")
    figures.save(heat_map(cells, f"every method on every task at equal cost ({scale})"),
                 out / "figures" / "heat_map")
    write_table(claims_table(STUDY, [], scale), out / "claims")
    (out / "notes.md").write_text(notes(cells, ranks, anchors, scale))
