"""Analysis of ``cross_study``: every method on every task at equal cost. Findings of this
package, not claims of a source: ``claims.csv`` holds no rows.

Per trial, the best fitness within the task's budget: the best generation among those whose
cumulative evaluations do not exceed ``max_evaluations`` (a method whose last generation
overshoots the budget gets no credit for it, so every method spends at most the budget).
Normalised per task, ``(f - zero) / (best - zero)`` (:func:`normalise`; the anchors come from
the settings rule: 0 = the zero-output controller, 1 = the best known fitness). Tables: the
method x task table of the median normalised best with a bootstrap 95% CI (BCa, seeded), the
heat map of it, and per task a ranking with pairwise two-sided Mann-Whitney U tests,
Holm-corrected within the task (``replication.analysis.stats``). The anytime view
(``anytime``): every run's best-so-far curve from its per-generation log, the matrix read at two
slices of those curves (the budget rule's and the configured budget), P(best) per task, the
Friedman / Nemenyi summary over the tasks, the runs the pairwise tests would need, and EANT2's
structural generations per slice. It reads tables only.
"""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter

from replication.analysis import figures
from replication.analysis import stats as st
from replication.analysis.files import read_csv
from replication.analysis.report import claims_table, markdown, write_table
from replication.config import read_study
from replication.paths import EXPERIMENTS
from replication.studies.cross_study import anytime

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


def run_table(results: dict, meta: pd.DataFrame, anchors: pd.DataFrame,
              budgets: dict[str, int] | None = None) -> pd.DataFrame:
    """One row per trial: best within budget, evaluations spent, normalised best; ``budgets``
    (task -> evaluations) reads the runs at a smaller budget, a slice of their curves."""
    anchor = anchors.set_index("task")
    rows = []
    for m in meta.itertuples(index=False):
        trials, logs = results[m.condition]
        budget = int((budgets or {}).get(m.task, m.budget))
        for t in trials.itertuples():
            best, spent = best_within_budget(logs[logs.seed == t.seed], budget)
            rows.append({"condition": m.condition, "method": m.method, "task": m.task,
                         "seed": int(t.seed), "budget": budget, "evaluations": spent,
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


def wide_table(cells: pd.DataFrame, budgets: dict[str, int] | None = None) -> pd.DataFrame:
    """Rows methods, columns tasks: 'median [lo, hi]' of the normalised best, 'absent';
    with ``budgets`` the columns are named 'task @ budget'."""
    def text(r) -> str:
        if r.absent:
            return "absent"
        return f"{fmt(r.median_normalised, 3)} [{fmt(r.ci_low, 3)}, {fmt(r.ci_high, 3)}]"
    tasks = list(dict.fromkeys(cells.task))
    out = pd.DataFrame({"method": [METHOD_LABEL[m] for m in METHODS]})
    for task in tasks:
        sub = cells[cells.task == task].set_index("method")
        name = f"{task} @ {budgets[task]}" if budgets else task
        out[name] = [text(sub.loc[m]) for m in METHODS]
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


def curve_table(results: dict, meta: pd.DataFrame, anchors: pd.DataFrame,
                seed: int = BOOTSTRAP_SEED) -> pd.DataFrame:
    """The anytime curves: per task, method and grid point (``anytime.task_grid``, log-spaced
    evaluations), the runs with a value, the median normalised best-so-far and its 95% bootstrap
    band (``anytime.curve_band``; generator ``keyed_rng(seed, "curve", task, method)``)."""
    anchor = anchors.set_index("task")
    rows = []
    for task in task_order(meta):
        sub = meta[meta.task == task]
        first = min(float(results[c][1].evaluations.min()) for c in sub.condition)
        grid = anytime.task_grid(first, int(sub.budget.iloc[0]))
        for m in sub.itertuples(index=False):
            trials, logs = results[m.condition]
            vals = np.array([anytime.best_so_far(logs[logs.seed == s_], grid) for s_ in trials.seed])
            vals = normalise(vals, anchor.loc[task, "zero"], anchor.loc[task, "best"])
            med, lo, hi = anytime.curve_band(vals, st.keyed_rng(seed, "curve", task, m.method))
            have = (~np.isnan(vals)).sum(axis=0)
            rows += [{"task": task, "method": m.method, "evaluations": int(e), "runs": int(h),
                      "median_normalised": float(v), "band_low": float(a), "band_high": float(b)}
                     for e, h, v, a, b in zip(grid, have, med, lo, hi)]
    return pd.DataFrame(rows)


def budget_rule(results: dict, meta: pd.DataFrame, anchors: pd.DataFrame,
                absent: pd.DataFrame) -> pd.DataFrame:
    """The budget rule (``anytime``'s docstring, README "Budgets that discriminate") applied to
    the runs' curves: one row per task and candidate budget, ``chosen`` marking the rule's."""
    rows: list[dict] = []
    for task in task_order(meta):
        sub = meta[meta.task == task]

        def cells_at(b: int, task: str = task, sub: pd.DataFrame = sub) -> pd.DataFrame | None:
            runs = run_table(results, sub, anchors, {task: b})
            if runs.normalised.isna().any():
                return None
            cells = cell_table(runs, sub, absent)
            return cells[cells.absent == ""]
        rows += anytime.rule_rows(task, anytime.candidates(int(sub.budget.iloc[0])), cells_at,
                                  METHOD_LABEL.__getitem__)
    return pd.DataFrame(rows)


def slice_budgets(rule: pd.DataFrame) -> dict[str, int]:
    """task -> the rule's budget."""
    return {r.task: int(r.budget) for r in rule[rule.chosen].itertuples()}


def pbest_table(runs: pd.DataFrame, tasks: list[str], seed: int = BOOTSTRAP_SEED) -> pd.DataFrame:
    """P(best) of every present method per task (``anytime.p_best``; generator
    ``keyed_rng(seed, "p_best", task)``)."""
    rows = []
    for task in tasks:
        sub = runs[runs.task == task]
        samples = {m: sub.normalised[sub.method == m].dropna().to_numpy()
                   for m in METHODS if (sub.method == m).any()}
        pb = anytime.p_best(samples, st.keyed_rng(seed, "p_best", task))
        rows += [{"task": task, "method": m, "p_best": p} for m, p in pb.items()]
    return pd.DataFrame(rows)


def cd_table(cells: pd.DataFrame) -> tuple[pd.DataFrame, dict]:
    """Average ranks over the tasks of the methods present on every task, Friedman test and
    Nemenyi CD (Demsar 2006; ``anytime.friedman_summary``)."""
    present = cells[cells.absent == ""]
    grid = present.pivot(index="task", columns="method", values="median_normalised")
    grid = grid[[m for m in METHODS if m in grid.columns]].dropna(axis=1)
    out, summary = anytime.friedman_summary(grid, ALPHA)
    summary["left_out"] = [m for m in METHODS if m not in grid.columns]
    return out, summary


def power_table(runs: pd.DataFrame, tasks: list[str]) -> pd.DataFrame:
    """Per task: the pooled within-cell SD of the normalised best, the runs per cell a
    Mann-Whitney test needs for power 0.8 at a difference of 0.1 (at alpha 0.05, and at Holm's
    first step alpha / pairs), the runs configured, and whether they suffice."""
    rows = []
    for task in tasks:
        sub = runs[runs.task == task].dropna(subset=["normalised"])
        groups = [g.normalised.to_numpy() for _, g in sub.groupby("method") if len(g) > 1]
        sd = float(np.sqrt(np.mean([np.var(g, ddof=1) for g in groups])))
        k = len(groups)
        pairs = k * (k - 1) // 2
        runs_now = int(sub.groupby("method").size().min())
        n05 = anytime.runs_needed(sd)
        nholm = anytime.runs_needed(sd, alpha=ALPHA / max(pairs, 1))
        rows.append({"task": task, "pooled_sd": sd, "pairs": pairs, "runs": runs_now,
                     "runs_needed": n05, "runs_needed_holm": nholm,
                     "enough": bool(runs_now >= n05), "enough_holm": bool(runs_now >= nholm)})
    return pd.DataFrame(rows)


def structure_table(results: dict, meta: pd.DataFrame, budgets: dict[str, dict[str, int]]) -> pd.DataFrame:
    """EANT2 per run and slice: structural generations completed within the budget (the log's
    ``eant_generation`` of the last generation within it) and the champion's nodes."""
    rows = []
    for m in meta[meta.method == "eant2"].itertuples(index=False):
        trials, logs = results[m.condition]
        for name, by_task in budgets.items():
            b = int(by_task.get(m.task, m.budget))
            for s_ in trials.seed:
                within = logs[(logs.seed == s_) & (logs.evaluations <= b)]
                if within.empty:
                    continue
                last = within.iloc[-1]
                rows.append({"task": m.task, "slice": name, "budget": b, "seed": int(s_),
                             "structural_generations": int(last.eant_generation),
                             "best_nodes": int(within.loc[within.best.idxmax(), "best_nodes"])})
    return pd.DataFrame(rows)


def curves_figure(curves: pd.DataFrame, tasks: list[str], marks: dict[str, int],
                  title: str) -> figures.plt.Figure:
    """Median normalised best-so-far with its bootstrap band against evaluations (log x), one
    panel per task, one line per method; the rule's budget dotted."""
    plt = figures.plt
    cols = min(3, len(tasks))
    rows_ = int(np.ceil(len(tasks) / cols))
    with plt.rc_context(figures.STYLE):
        size = (3.4 * cols, 2.8 * rows_) if len(tasks) > 1 else (6.0, 3.8)
        fig, axes = plt.subplots(rows_, cols, figsize=size, squeeze=False)
        handles: dict[str, object] = {}
        for ax, task in zip(axes.ravel(), tasks):
            sub = curves[curves.task == task]
            for i, m in enumerate(METHODS):
                c = sub[sub.method == m]
                if c.empty:
                    continue
                colour = figures.COLORS[i % len(figures.COLORS)]
                ax.plot(c.evaluations, c.median_normalised, color=colour, label=METHOD_LABEL[m],
                        drawstyle="steps-post")
                ax.fill_between(c.evaluations, c.band_low, c.band_high, color=colour, alpha=0.15,
                                linewidth=0, step="post")
                handles.setdefault(METHOD_LABEL[m], ax.get_lines()[-1])
            if task in marks:
                ax.axvline(marks[task], color="0.3", linestyle=":", linewidth=1)
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.set_title(task)
            ax.set_xlabel("fitness evaluations")
            ax.set_ylabel("normalised best so far")
        for ax in axes.ravel()[len(tasks):]:
            ax.set_visible(False)
        names = [METHOD_LABEL[m] for m in METHODS if METHOD_LABEL[m] in handles]
        fig.legend([handles[n] for n in names], names, loc="lower center", ncol=len(names),
                   bbox_to_anchor=(0.5, -0.02))
        fig.suptitle(title)
        fig.tight_layout(rect=(0, 0.05, 1, 1))
        return fig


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


def notes(cells: pd.DataFrame, ranks: pd.DataFrame, anchors: pd.DataFrame, scale: str,
          extra: dict | None = None) -> str:
    """The study's section of the report: findings, not claims. ``cells`` and ``ranks`` hold
    both slices (column ``slice``: "rule", the rule's budget, and "budget", the configured one);
    ``extra`` the anytime tables (rule, p_best, cd, power, structure)."""
    x = extra or {}
    rule_cells, full_cells = cells[cells.slice == "rule"], cells[cells.slice == "budget"]
    rule_b = {r.task: int(r.slice_budget) for r in rule_cells.itertuples()}
    full_b = {r.task: int(r.slice_budget) for r in full_cells.itertuples()}
    lines = [
        "**Findings of this package, not claims of a source.** No source ran these cells: every "
        "method of the package on every task where its network fits, at the same budget of "
        "fitness evaluations per task (`experiments/cross_study/README.md`: methods, budgets, "
        "anchors, the absent cells and why). Values: the median over runs of the best fitness "
        "within a budget, normalised per task (0 = the zero-output controller, 1 = the best "
        "known fitness, `tables/anchors`), with a bootstrap 95% CI (BCa). These rows carry no "
        f"verdict and are not counted among the claims. Scale: {scale}.",
        "",
        "Anytime curves (figures `anytime` and `anytime_<task>`, table `curves`): the median "
        "normalised best-so-far of every method against fitness evaluations (log axis), with a "
        "95% bootstrap band, from the runs' own per-generation logs. The matrices below are two "
        "slices of these curves: at the budget the rule chooses (README, 'Budgets that "
        "discriminate'; dotted in the figures; every candidate in `tables/budget_rule`) and at "
        "the configured budget, the end of each curve.",
        "",
        "Median normalised best [95% CI] at the rule's budget (method x task, `task @ "
        "evaluations`; `tables/method_x_task`, long form `tables/cells`, slice `rule`):",
        "",
        markdown(wide_table(rule_cells, rule_b)),
        "At the configured budget (`tables/method_x_task_budget`, slice `budget`; figure `heat_map`):",
        "",
        markdown(wide_table(full_cells, full_b)),
    ]
    if "rule" in x:
        rule = x["rule"]
        lines += ["The rule's choice per task (cells at a bound: median within 0.001 of 0 or 1 "
                  "with the CI reaching it; a tied column: every method at one median with "
                  "every CI reaching it):", ""]
        for r in rule[rule.chosen].itertuples():
            other = rule[(rule.task == r.task) & rule.valid & ~rule.chosen]
            tied_all = bool(rule[(rule.task == r.task) & rule.valid].tied.all())
            at = r.cells_at_bound or "none"
            lines.append(f"- **{r.task}**: {r.budget} evaluations of {full_b[r.task]} "
                         f"({len(other) + 1} candidates); cells at a bound there: {at}"
                         + ("; every candidate is tied: the task cannot tell the methods apart "
                            "within this budget" if tied_all else "") + ".")
        lines.append("")
    lines += [
        "Per task at the rule's budget, the methods by median ('=' where the medians agree to 2 "
        "decimals), with P(best) (the share of bootstrap resamples of the runs in which the "
        "method has the highest median, ties split; `tables/p_best`); not distinguishable from "
        "the top: not significantly different from rank 1 (two-sided Mann-Whitney U, "
        "Holm-corrected over the task's pairs, alpha 0.05; every pair in `tables/pairwise`, "
        "both slices):",
        "",
    ]
    pb = x.get("p_best")
    rr = ranks[ranks.slice == "rule"]
    for task in dict.fromkeys(rr.task):
        sub = rr[rr.task == task]
        top = ", ".join(METHOD_LABEL[m] for m in sub.method[sub.tied_with_top])
        order = ranked_text(sub.method.tolist(), sub.median_normalised.tolist())
        probs = ""
        if pb is not None:
            p = pb[(pb.task == task) & (pb.slice == "rule")].set_index("method").p_best
            probs = "; P(best): " + ", ".join(f"{METHOD_LABEL[m]} {fmt(p[m], 2)}"
                                              for m in sub.method)
        lines.append(f"- **{task}**: {order}; not distinguishable from the top: {top}{probs}.")
    lines.append("")
    if "cd" in x:
        avg, cd = x["cd"]
        ranks_txt = ", ".join(f"{METHOD_LABEL[r.method]} {fmt(r.average_rank, 2)}"
                              for r in avg.sort_values(["average_rank", "method"]).itertuples())
        left = ", ".join(METHOD_LABEL[m] for m in cd["left_out"]) or "none"
        lines += [
            f"Critical-difference summary over the tasks (Demsar 2006; `tables/cd`), at the "
            f"rule's budgets, methods present on every task ({cd['k']} methods, {cd['n']} tasks; "
            f"left out: {left}): average ranks {ranks_txt}; Friedman chi2 = {fmt(cd['chi2'], 2)}, "
            f"p = {cd['p']:.3g}; Nemenyi CD (alpha 0.05) = {fmt(cd['cd'], 2)} ranks. With "
            f"{cd['n']} tasks the CD is {fmt(cd['cd'] / max(cd['k'] - 1, 1), 2)} of the "
            "whole rank range, and Demsar's chi-square approximation of the Friedman test wants "
            "more tasks (he suggests N > 10, k > 5): read it as a summary, not a test that can "
            "separate methods.",
            "",
        ]
    if "power" in x:
        pw = x["power"]
        lines += ["Runs per cell against what power 0.8 for a difference of 0.1 normalised "
                  "needs (pooled within-cell SD of the configured budget's runs; Mann-Whitney via "
                  "the normal-theory n over its efficiency 3/pi; `tables/power`):", ""]
        for r in pw.itertuples():
            lines.append(f"- **{r.task}**: SD {fmt(r.pooled_sd, 3)}, {r.runs} runs; needs "
                         f"{fmt(r.runs_needed, 0)} at alpha 0.05 "
                         f"({'enough' if r.enough else 'not enough'}), {fmt(r.runs_needed_holm, 0)} "
                         f"at Holm's first step (alpha 0.05 / {r.pairs}; "
                         f"{'enough' if r.enough_holm else 'not enough'}).")
        lines.append("")
    if "structure" in x and not x["structure"].empty:
        sg = x["structure"]
        lines += ["EANT2's structural generations completed within the budget (`tables/"
                  "eant2_structure`; 0 = still exploiting its first, minimal network):", ""]
        for task in dict.fromkeys(sg.task):
            parts = []
            for name in ("rule", "budget"):
                g = sg[(sg.task == task) & (sg.slice == name)]
                if g.empty:
                    continue
                parts.append(f"{int(g.budget.iloc[0])} evaluations: median "
                             f"{fmt(g.structural_generations.median(), 1)} (range "
                             f"{int(g.structural_generations.min())}-"
                             f"{int(g.structural_generations.max())}), champion nodes median "
                             f"{fmt(g.best_nodes.median(), 1)}")
            lines.append(f"- **{task}**: " + "; ".join(parts) + ".")
        lines.append("")
    return "\n".join(lines)


def sliced(frames: dict[str, pd.DataFrame], budgets: dict[str, dict[str, int]]) -> pd.DataFrame:
    """The per-slice tables stacked, with columns ``slice`` and ``slice_budget`` first."""
    out = []
    for name, df in frames.items():
        df = df.copy()
        df.insert(0, "slice_budget", [budgets[name].get(t, np.nan) for t in df.task])
        df.insert(0, "slice", name)
        out.append(df)
    return pd.concat(out, ignore_index=True)


def analyse(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, paper: Path,
            results_dir: Path | None = None) -> None:
    """Tables, curves, heat map, rankings, an empty claims table and the notes into
    ``paper/cross_study``."""
    out = Path(paper) / STUDY
    meta = condition_table(scale)
    tasks = task_order(meta)
    anchors = read_csv(Path(results_dir) / "settings" / "anchors.csv")
    absent = absent_cells()
    rule = budget_rule(results, meta, anchors, absent)
    budgets = {"rule": slice_budgets(rule),
               "budget": {t: int(meta[meta.task == t].budget.iloc[0]) for t in tasks}}
    runs = {name: run_table(results, meta, anchors, b) for name, b in budgets.items()}
    cells = {name: cell_table(r, meta, absent) for name, r in runs.items()}
    pairs = {name: pairwise_table(r, tasks) for name, r in runs.items()}
    ranks = {name: ranking_table(cells[name], pairs[name]) for name in runs}
    pbest = {name: pbest_table(r, tasks) for name, r in runs.items()}
    curves = curve_table(results, meta, anchors)
    cd_avg, cd = cd_table(cells["rule"])
    cd_rows = cd_avg.assign(k=cd["k"], tasks=cd["n"], friedman_chi2=cd["chi2"], friedman_p=cd["p"],
                            nemenyi_cd=cd["cd"], left_out=" ".join(cd["left_out"]))
    power = power_table(runs["budget"], tasks)
    structure = structure_table(results, meta, budgets)
    all_cells, all_ranks = sliced(cells, budgets), sliced(ranks, budgets)
    all_pbest = sliced(pbest, budgets)
    write_table(anchors, out / "tables" / "anchors")
    write_table(runs["budget"], out / "tables" / "runs")
    write_table(all_cells, out / "tables" / "cells")
    write_table(wide_table(cells["rule"], budgets["rule"]), out / "tables" / "method_x_task")
    write_table(wide_table(cells["budget"], budgets["budget"]), out / "tables" / "method_x_task_budget")
    write_table(sliced(pairs, budgets), out / "tables" / "pairwise")
    write_table(all_ranks, out / "tables" / "rankings")
    write_table(all_pbest, out / "tables" / "p_best")
    write_table(rule, out / "tables" / "budget_rule")
    write_table(cd_rows, out / "tables" / "cd")
    write_table(power, out / "tables" / "power")
    write_table(structure, out / "tables" / "eant2_structure")
    write_table(curves, out / "tables" / "curves")
    figures.save(heat_map(cells["budget"], f"every method on every task at equal cost ({scale})"),
                 out / "figures" / "heat_map")
    figures.save(curves_figure(curves, tasks, budgets["rule"],
                               f"anytime curves, every task ({scale}; dotted: the rule's budget)"),
                 out / "figures" / "anytime")
    for task in tasks:
        figures.save(curves_figure(curves, [task], budgets["rule"],
                                   f"{task}: anytime curves ({scale})"),
                     out / "figures" / f"anytime_{task}")
    write_table(claims_table(STUDY, [], scale), out / "claims")
    extra = {"rule": rule, "p_best": all_pbest, "cd": (cd_avg, cd), "power": power,
             "structure": structure}
    (out / "notes.md").write_text(notes(all_cells, all_ranks, anchors, scale, extra))
