"""Analysis of ``neat_esn_scaling`` (Villa, NEAT + random / ESN inputs, Sec. V) and its benchmark.

``analyse`` turns the trials into the tables behind Figs 1-4 of the text, the winners' sizes
and test returns, the seconds per generation, and one verdict per row of ``original.csv``
(the claims are in :mod:`replication.studies.neat_esn_scaling.claims`). Runs that hit their
generation cap are right-censored: every table and figure counts them, and rank tests count
them at the cap (see ``at_common_cap``). ``bench`` prints the per-generation cost split.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from replication.analysis import figures
from replication.analysis import stats as st
from replication.analysis.basis import diagnostics, diagnostics_table
from replication.analysis.report import claims_table, write_table
from replication.config import read_study
from replication.studies.neat_esn_scaling import claims
from replication.studies.neat_esn_scaling.cells import (
    IC_LABEL,
    IC_ORDER,
    INPUT_COUNTS,
    N_OBS,
    SCHEME_LABEL,
    STUDY,
    cell,
    reservoir_counts,
    text_seconds,
    timing_cell,
)


def condition_table(scale: str) -> pd.DataFrame:
    """Scheme, input count, initial connection, reservoir and budget of every condition.

    Read from the validated config in one pass (``config.conditions`` re-reads the file once
    per condition, which takes seconds for this study's 64 conditions).
    """
    raw = read_study(STUDY)
    rows = []
    for name, c in raw["conditions"].items():
        inputs, budget = c["inputs"], raw["budgets"][scale][c["budget"]]
        ic = c["method_params"].get("overrides", {}).get("DefaultGenome", {}).get(
            "initial_connection", "partial_direct 0.5" if c["task"] == "bipedal" else "unconnected")
        rows.append({"condition": name, "task": c["task"], "scheme": inputs["scheme"],
                     "n_inputs": int(inputs["n_inputs"]), "initial_connection": IC_LABEL[ic],
                     "reservoir": float(inputs.get("reservoir", 70 if inputs["scheme"] == "esn_reduction" else np.nan)),
                     "cap": budget["max_generations"], "max_steps": budget.get("max_steps", np.nan)})
    return pd.DataFrame(rows)


def run_table(results: dict, meta: pd.DataFrame, results_dir: Path | None) -> pd.DataFrame:
    """One row per trial: outcome, winner size, random inputs used, test return, s/generation."""
    rows = []
    for m in meta.itertuples():
        trials = results[m.condition][0]
        for t in trials.itertuples():
            used = np.asarray(t.inputs_used, dtype=int)
            timing = None if results_dir is None else Path(results_dir) / m.condition / f"seed_{t.seed}.timing.csv"
            secs = (float(pd.read_csv(timing).wall_seconds.mean()) if timing is not None and timing.is_file()
                    else np.nan)
            rows.append({**m._asdict(), "seed": t.seed, "generations": int(t.generations),
                         "solved": bool(t.solved), "censored": bool(t.censored), "fitness": t.fitness,
                         "connections": int(t.connections), "hidden": int(t.hidden),
                         "inputs_used": len(used), "extra_inputs_used": int((used >= N_OBS[m.task]).sum()),
                         "test_mean": getattr(t, "test_mean", np.nan), "s_per_generation": secs,
                         "spawn_fixes": int(t.spawn_fixes), "extinctions": int(t.extinctions)})
    df = pd.DataFrame(rows).drop(columns=["Index"])
    return df


def generations_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Generations to solve per condition, censored runs counted at the cap (and counted)."""
    rows = []
    keys = ["condition", "task", "scheme", "reservoir", "n_inputs", "initial_connection"]
    for key, g in runs.groupby(keys, sort=False, dropna=False):
        s = st.censored_summary(g.generations, g.censored, cap=float(g.cap.iloc[0]))
        rows.append({**dict(zip(keys, key)), "runs": s["n"], "censored": s["n_censored"],
                     "cap": int(g.cap.iloc[0]), **{k: s[k] for k in ("mean", "std", "min", "q25", "median", "q75", "max")},
                     "median_is_lower_bound": s["median_is_lower_bound"]})
    return pd.DataFrame(rows)


def winners_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Size, extra inputs used and test return of the winners (solved runs) per condition."""
    keys = ["condition", "scheme", "reservoir", "n_inputs", "initial_connection"]
    cp = runs[runs.task == "cartpole"]
    out = cp.groupby(keys, sort=False, dropna=False).agg(
        runs=("seed", "size"), winners=("solved", "sum"))
    w = cp[cp.solved].groupby(keys, sort=False, dropna=False).agg(
        connections_mean=("connections", "mean"), connections_median=("connections", "median"),
        hidden_mean=("hidden", "mean"), extra_inputs_used_mean=("extra_inputs_used", "mean"),
        test_mean=("test_mean", "mean"), test_median=("test_mean", "median"))
    return out.join(w).reset_index()


#: the schemes and input counts of the text's seconds per generation (original_numbers.csv)
def timing_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Median over runs of the mean wall seconds per generation, beside the text's values."""
    text = text_seconds()
    rows = []
    for scheme in ("random", "esn_combined", "esn_only"):
        for n in INPUT_COUNTS:
            for ic in IC_ORDER:
                g = timing_cell(runs, scheme, n, ic)
                rows.append({"scheme": SCHEME_LABEL[scheme], "n_inputs": n, "initial_connection": ic,
                             "runs": int(g.s_per_generation.notna().sum()),
                             "s_per_generation_median": g.s_per_generation.median(),
                             "text_s_per_generation": text.get((scheme, n), np.nan)})
    return pd.DataFrame(rows)


def _scheme_frame(runs: pd.DataFrame, scheme: str) -> pd.DataFrame:
    """Cells of one Fig. 1-3 panel: the scheme at 50/100/500 plus its 4-input point."""
    if scheme == "esn_only":
        df = cell(runs, "esn_only", reservoir=10.0)
    else:
        df = pd.concat([cell(runs, "plain", 4), cell(runs, scheme)])
    order = {ic: i for i, ic in enumerate(IC_ORDER)}
    return df.sort_values(["initial_connection", "n_inputs", "seed"],
                          key=lambda s: s.map(order) if s.name == "initial_connection" else s)


def generations_figure(df: pd.DataFrame, group: str, title: str) -> figures.plt.Figure:
    """Generations to solve vs inputs: median and IQR over runs, every run as a point (open =
    censored at the cap), and the number of censored runs written beside each cell."""
    fig = figures.curves(df, "n_inputs", "generations", group, title=title, log=True,
                         xlabel="inputs to NEAT", ylabel="generations to solve (censored at cap)")
    ax = fig.axes[0]
    ax.set_xscale("log")
    ax.set_xticks(INPUT_COUNTS, [str(n) for n in INPUT_COUNTS])
    jitter = np.random.default_rng(0)
    for i, (_, part) in enumerate(df.groupby(group, sort=False)):
        color = figures.COLORS[i % 10]
        x = part.n_inputs.to_numpy(float) * np.exp(jitter.uniform(-0.08, 0.08, len(part)))
        cens = part.censored.to_numpy(bool)
        ax.scatter(x[~cens], part.generations[~cens], s=7, color=color, alpha=0.5)
        ax.scatter(x[cens], part.generations[cens], s=14, facecolors="none", edgecolors=color)
        for n, g in part.groupby("n_inputs"):
            k = int(g.censored.sum())
            if k:
                ax.annotate(f"{k}/{len(g)} cens. (cap {int(g.cap.max())})", (n, float(g.generations.max())),
                            fontsize=6, color=color, xytext=(-20, 6 + 8 * i), textcoords="offset points")
            if 2 * k >= len(g):  # the median is a censored value: a lower bound
                ax.scatter([n], [g.generations.median()], marker="^", s=40, color=color, zorder=6)
    ax.set_ylim(top=float(df.generations.max()) * 3.0)  # room for the censoring notes
    ax.text(0.99, 0.01, "open: censored run (counted at its cap); triangle: median is a lower bound",
            transform=ax.transAxes, ha="right", va="bottom", fontsize=6)
    return fig


def _figures(runs: pd.DataFrame, logs: pd.DataFrame, out: Path) -> None:
    fdir, tdir = out / "figures", out / "tables"
    panels = (("fig1_random_inputs", "random", "Fig. 1: NEAT with random extra inputs (CartPole)"),
              ("fig2_combined_inputs", "esn_combined", "Fig. 2: observations + ESN read-outs (4 = plain)"),
              ("fig3_esn_only_inputs", "esn_only", "Fig. 3: ESN read-outs only (reservoir 10)"))
    for stem, scheme, title in panels:
        df = _scheme_frame(runs, scheme)
        write_table(generations_table(df), tdir / stem)
        figures.save(generations_figure(df, "initial_connection", title), fdir / stem)
    res = pd.concat([cell(runs, "esn_only", None, ic)[lambda d, ic=ic: d.n_inputs.isin(reservoir_counts(runs, ic))]
                     for ic in IC_ORDER])
    short = {"unconnected": "unc", "partial 0.5": "part", "full": "full"}
    res["cell"] = res.initial_connection.map(short) + " r" + res.reservoir.astype(int).astype(str)
    order = [f"{short[ic]} r{r}" for ic in IC_ORDER for r in (2, 10, 20)]
    write_table(generations_table(res.sort_values(["initial_connection", "reservoir", "n_inputs"])),
                tdir / "fig3b_reservoir_sizes")
    counts = sorted(int(n) for n in res.n_inputs.unique())
    figures.save(figures.distributions(res, "cell", "generations", order=order, log=True,
                                       title=f"Fig. 3b: ESN-only, reservoir 2 / 10 / 20 at {counts} inputs "
                                             f"({int(res.censored.sum())} of {len(res)} runs censored at the cap)",
                                       ylabel="generations to solve"), fdir / "fig3b_reservoir_sizes")
    bip = runs[runs.task == "bipedal"]
    blogs = logs[logs.condition.isin(bip.condition.unique())].merge(
        bip[["condition", "scheme"]].drop_duplicates(), on="condition")
    blogs["scheme"] = blogs.scheme.map(SCHEME_LABEL)
    write_table(blogs.groupby(["scheme", "generation"]).best.describe().reset_index(), tdir / "fig4_bipedal_curves")
    figures.save(figures.curves(blogs, "generation", "best", "scheme", ylabel="best fitness",
                                title=f"Fig. 4: BipedalWalker, best fitness per generation (median, IQR; "
                                      f"{len(bip) // max(bip.scheme.nunique(), 1)} runs, episodes of "
                                      f"{bip.max_steps.max():.0f} steps)"),
                 fdir / "fig4_bipedal")
    b = bip.assign(scheme=bip.scheme.map(SCHEME_LABEL))
    figures.save(figures.distributions(b, "scheme", "fitness", order=["random", "ESN-only", "plain", "ESN-combined"],
                                       title="Fig. 4b: BipedalWalker, best fitness per run", ylabel="best fitness"),
                 fdir / "fig4b_bipedal_final")
    test = runs[(runs.scheme == "random") & runs.solved].copy()
    short = {"unconnected": "unc", "partial 0.5": "part", "full": "full"}
    test["cell"] = test.initial_connection.map(short) + " " + test.n_inputs.astype(str)
    figures.save(figures.distributions(test, "cell", "test_mean",
                                       order=[f"{short[ic]} {n}" for n in (50, 100, 500) for ic in IC_ORDER],
                                       title=f"{len(test)} winners with random inputs: mean return on fresh "
                                             "test episodes (runs not solved within the cap have no winner)",
                                       ylabel="test return (500 = perfect)"), fdir / "test_of_winners")
    tim = timing_table(runs).dropna(subset=["s_per_generation_median"])
    tim["cell"] = tim.scheme + " / " + tim.initial_connection
    fig = figures.curves(tim.rename(columns={"s_per_generation_median": "s"}), "n_inputs", "s", "cell",
                         log=True, xlabel="inputs to NEAT", ylabel="seconds per generation (median over runs)",
                         title="Seconds per generation (this machine; the text: 1.0-1.2 s at 4, 3.5-5.3 s at 500)")
    fig.axes[0].set_xscale("log")
    fig.axes[0].set_xticks(INPUT_COUNTS, [str(n) for n in INPUT_COUNTS])
    fig.axes[0].legend(loc="upper left", fontsize=6)
    figures.save(fig, fdir / "generation_times")


def analyse(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, paper: Path,
            results_dir: Path | None = None) -> None:
    """Tables, figures, claims and notes of the study into ``paper/neat_esn_scaling``."""

    out = Path(paper) / STUDY
    meta = condition_table(scale)
    runs = run_table(results, meta, results_dir)
    logs = pd.concat([results[c][1] for c in meta.condition], ignore_index=True)
    write_table(runs, out / "tables" / "runs")
    write_table(generations_table(runs), out / "tables" / "generations")
    write_table(winners_table(runs), out / "tables" / "winners")
    write_table(timing_table(runs), out / "tables" / "generation_times")
    _figures(runs, logs, out)
    rows, tables = claims.claim_rows(runs, scale)
    for name, df in tables.items():
        write_table(df, out / "tables" / name)
    write_table(diagnostics_table(diagnostics(STUDY, {})), out / "tables" / "diagnostics")
    table = claims_table(STUDY, rows, scale)
    write_table(table, out / "claims")
    (out / "notes.md").write_text(claims.notes(runs, scale) + "\n")
