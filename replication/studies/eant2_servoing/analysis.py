"""Analysis of ``eant2_servoing`` (Siebel & Sommer 2007): tables, Figs 6-8 and a verdict per claim.

Tidy tables first (pure functions of the runner's trials and logs), figures and claims from
them; no task code is imported. "Size" is the number of connections (weights) of a network for
both methods (EANT2: the optimised weights of the linear genome; NEAT: enabled connection
genes). Read besides the runner's tables: the committed baselines
(``<results>/settings/baselines.csv``), each EANT2 trial's per-generation populations
(``seed_<s>.networks.json``) and, for Fig 8 and the train/test deviations, their scores on both
task sets (``seed_<s>.test_scores.csv``, written by ``python -m replication.studies.eant2_servoing.baselines
<results>/eant2`` after the trials).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from replication.analysis import figures
from replication.analysis import stats as st
from replication.analysis.basis import diagnostics, diagnostics_table
from replication.analysis.report import claims_table, original_number, original_numbers, write_table
from replication.atomic import atomic_write
from replication.paths import EXPERIMENTS
from replication.studies.eant2_servoing.claims import all_claims, eigenvalue_claim

STUDY = "eant2_servoing"
EANT2, GEN5, LONG = "eant2", "eant2_gen5", "eant2_long"
NEAT = ("neat_sparse_30", "neat_sparse_150")


def progress(logs: pd.DataFrame) -> pd.DataFrame:
    """Per log row: best fitness so far of the run and the size of the round's best network."""
    out = logs[["condition", "seed", "generation", "evaluations"]].copy()
    out["best_so_far"] = logs.groupby(["condition", "seed"], sort=False)["best"].cummax()
    out["size"] = logs["best_connections"]
    return out.reset_index(drop=True)


def on_grid(prog: pd.DataFrame, points: int = 60) -> pd.DataFrame:
    """``progress`` sampled at common evaluation counts (last row at or before each point)."""
    grid = np.linspace(0, float(prog.evaluations.max()), points + 1)[1:]
    rows = []
    for (cond, seed), run in prog.groupby(["condition", "seed"], sort=False):
        ev = run.evaluations.to_numpy()
        for x in grid[grid <= ev[-1] + 1e-9]:
            i = int(np.searchsorted(ev, x, side="right")) - 1
            if i >= 0:
                rows.append({"condition": cond, "seed": seed, "evaluations": float(x),
                             "best_so_far": float(run.best_so_far.iloc[i]),
                             "size": float(run["size"].iloc[i])})
    return pd.DataFrame(rows, columns=["condition", "seed", "evaluations", "best_so_far", "size"])


def eant_generations(logs: pd.DataFrame, finished: dict | None = None) -> pd.DataFrame:
    """EANT2 per run and structural generation g: best fitness so far at the end of g.

    ``complete``: a later generation started, or the run ended by its own rule after g
    (``finished[(condition, seed)]`` = generations it completed, the summary's ``eant_generations``).
    """
    rows = []
    for (cond, seed), run in logs.groupby(["condition", "seed"], sort=False):
        best = run["best"].cummax().to_numpy()
        gens = run["eant_generation"].to_numpy()
        done = (finished or {}).get((cond, int(seed)), 0)
        for g in np.unique(gens):
            last = int(np.flatnonzero(gens == g)[-1])
            rows.append({"condition": cond, "seed": int(seed), "eant_generation": int(g),
                         "evaluations": int(run.evaluations.iloc[last]), "best": float(best[last]),
                         "size": int(run.best_connections.iloc[last]),
                         "complete": bool(gens.max() > g or g < done)})
    return pd.DataFrame(rows, columns=["condition", "seed", "eant_generation", "evaluations",
                                       "best", "size", "complete"])


def finished_generations(trials: pd.DataFrame) -> dict:
    """(condition, seed) -> EANT2 generations a trial completed (its summary), for ``complete``."""
    if "eant_generations" not in trials:
        return {}
    d = trials.dropna(subset=["eant_generations"])
    return {(c, int(s)): int(g) for c, s, g in zip(d.condition, d.seed, d.eant_generations)}


def read_networks(results_dir: Path | None, cond: str, seeds) -> pd.DataFrame:
    """Every selected individual of every finished EANT2 generation (rank 0 = the best)."""
    rows = []
    for seed in seeds:
        path = None if results_dir is None else Path(results_dir) / cond / f"seed_{seed}.networks.json"
        if path is None or not path.is_file():
            continue
        for gen in json.loads(path.read_text()):
            for rank, ind in enumerate(gen):
                rows.append({"condition": cond, "seed": int(seed),
                             "eant_generation": ind["eant_generation"], "rank": rank,
                             "train": ind["fitness"], "size": ind["size"],
                             "genome": json.dumps(ind["genome"], sort_keys=True)})
    return pd.DataFrame(rows, columns=["condition", "seed", "eant_generation", "rank", "train",
                                       "size", "genome"])


def read_test_scores(results_dir: Path | None, runs: dict) -> pd.DataFrame:
    """Fig 8's data of one EANT2 run: the first run (``runs`` = {condition: seeds}, in order)
    whose scores file has networks; train and test fitness per network."""
    for cond, seeds in runs.items():
        for seed in sorted(seeds):
            path = None if results_dir is None else Path(results_dir) / cond / f"seed_{seed}.test_scores.csv"
            if path is not None and path.is_file():
                d = pd.read_csv(path)
                if len(d):
                    return d.assign(seed=int(seed), condition=cond)
    return pd.DataFrame(columns=["eant_generation", "rank", "train", "size", "test",
                                 "train_check", "seed", "condition"])


def baselines(results_dir: Path | None) -> pd.DataFrame:
    """The learning-free baselines on both task sets (written by the rule ``settings``)."""
    if results_dir is None or not (Path(results_dir) / "settings" / "baselines.csv").is_file():
        raise FileNotFoundError(f"missing results file {results_dir}/settings/baselines.csv "
                                "(run its Snakemake job `settings` first)")
    return pd.read_csv(Path(results_dir) / "settings" / "baselines.csv")


def eigenvalues(results_dir: Path | None) -> np.ndarray:
    """The training inputs' covariance eigenvalues, largest first (written by the rule ``settings``)."""
    path = None if results_dir is None else Path(results_dir) / "settings" / "input_eigenvalues.csv"
    if path is None or not path.is_file():
        raise FileNotFoundError(f"missing results file {path} (run its Snakemake job `settings` first)")
    return pd.read_csv(path).eigenvalue.to_numpy(float)


def eigenvalue_parts(values: np.ndarray) -> list[tuple[str, float, float, str]]:
    """(name, source, ours, verdict by ``stats.number_rule``) of the intrinsic dimension and each of
    the source's non-zero eigenvalues: the diagnostic ``input_eigenvalues`` and its claim."""
    source = original_numbers(STUDY, "input_eigenvalues")
    dim = int((values > 1e-9 * values[0]).sum())
    parts = [("intrinsic dimension", float(len(source)), float(dim),
              "replicated" if dim == len(source) else "not replicated")]
    for k, (o, x) in enumerate(zip(source, values), start=1):
        parts.append((f"eigenvalue {k}", o, float(x), st.number_rule(o, float(x))[0]))
    return parts


def reconstruction_diagnostics(results_dir: Path | None, final: pd.DataFrame) -> dict[str, tuple[str, bool]]:
    """The computed diagnostics of ``diagnostics.csv``: the reconstruction against the source's own
    (the inputs' eigenvalues; whether a linear map tuned by CMA-ES, ``cmaes_linear``, already
    beats the best evolved networks the source reports, which would make the task easier)."""
    parts = eigenvalue_parts(eigenvalues(results_dir))
    text = "; ".join(f"{name} {x:.3g} (source {o:.3g})" for name, o, x, _ in parts)
    cal = pd.read_csv(EXPERIMENTS / STUDY / "calibration.csv")
    all_three = cal[cal.meets_eigenvalues & cal.meets_no_move & cal.meets_jacobian].candidate.unique()
    text += (f"; of {cal.candidate.nunique()} geometries tried (tables/calibration), "
             + (f"{', '.join(all_three)} meet the source's eigenvalues, no-move and Jacobian values"
                if len(all_three) else "none meets the source's eigenvalues, no-move and Jacobian "
                                       "values together"))
    out = {"input_eigenvalues": (text, all(v == "replicated" for *_, v in parts))}
    best = original_number(STUDY, "eant2_fitness_gen15")
    lin = final.loc[final.condition == "cmaes_linear", "fitness"].to_numpy(float)
    if len(lin):
        m = float(np.median(lin))
        out["task_difficulty"] = (f"linear map (cmaes_linear, {len(lin)} runs) median F {m:.4g} vs the "
                                  f"source's best evolved networks {best:g}", m <= best)
    else:
        out["task_difficulty"] = ("no cmaes_linear runs", True)
    return out


def fig6(grid: pd.DataFrame, base: pd.DataFrame) -> plt.Figure:
    fig = figures.curves(grid, "evaluations", "best_so_far", "condition",
                         title="Fig 6: best fitness vs fitness evaluations (median, IQR)",
                         ylabel="best fitness F (mm)")
    ax = fig.axes[0]
    tr = base[base.split == "train"].set_index("baseline")
    ax.axhline(tr.loc["jacobian", "F"], color="black", ls="--", lw=1, label="Image Jacobian")
    ax.axhline(tr.loc["no_move", "F"], color="grey", ls=":", lw=1, label="no move")
    ax.legend(loc="best")
    return fig


def fig8(scored: pd.DataFrame) -> plt.Figure:
    d = scored.sort_values(["train", "eant_generation", "rank"]).reset_index(drop=True)
    with plt.rc_context(figures.STYLE):
        fig, ax = plt.subplots()
        ax.plot(d.index, d.train, label="training tasks", color=figures.COLORS[0])
        ax.plot(d.index, d.test, label="test tasks", color=figures.COLORS[1], ls="--")
        ax.set_xlabel("network (sorted by training fitness)")
        ax.set_ylabel("fitness F (mm)")
        run = f" ({d.condition.iloc[0]} seed {d.seed.iloc[0]})" if "condition" in d and len(d) else ""
        ax.set_title(f"Fig 8: training vs test fitness, every network of one EANT2 run{run}")
        ax.legend(loc="best")
    return fig


def fig7b(best: pd.DataFrame) -> plt.Figure:
    """Size of the best network per EANT2 generation of the long run (``eant_generation``, ``size``)."""
    with plt.rc_context(figures.STYLE):
        fig, ax = plt.subplots()
        ax.plot(best.eant_generation, best["size"], marker="o", ms=3)
        ax.set_xlabel("EANT2 generation")
        ax.set_ylabel("size of the best network (connections)")
        ax.set_title("Fig 7b: the long EANT2 run")
    return fig


def long_run_sizes(nets: pd.DataFrame, gens: pd.DataFrame) -> pd.DataFrame:
    """Fig 7b's data: the top-ranked network per generation (populations file, else the log)."""
    if len(nets):
        d = nets[(nets.seed == nets.seed.min()) & (nets["rank"] == 0)]
    else:
        d = gens[(gens.condition == LONG)]
        d = d[d.seed == d.seed.min()] if len(d) else d
    return d[["eant_generation", "size"]].reset_index(drop=True)


def analyse(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, paper: Path,
            results_dir: Path | None = None) -> None:
    """Write tables, figures, claims and notes of the study into ``paper/eant2_servoing``."""
    out = Path(paper) / STUDY
    tdir, fdir = out / "tables", out / "figures"
    logs = pd.concat([results[c][1] for c in results], ignore_index=True)
    trials = pd.concat([results[c][0].assign(condition=c) for c in results], ignore_index=True)
    main = [c for c in results if c not in (GEN5, LONG, "neat_dense_150")]  # the equal-budget ones
    prog = progress(logs)
    grid = on_grid(prog[prog.condition.isin(main)])
    base = baselines(results_dir)
    done = finished_generations(trials)
    gens = pd.concat([eant_generations(results[c][1], done) for c in (EANT2, GEN5, LONG) if c in results],
                     ignore_index=True)
    nets = {c: read_networks(results_dir, c, results[c][0].seed) for c in (EANT2, GEN5, LONG)
            if c in results}
    # the long run first (the source's Fig 8 is one run's networks through generation 15)
    scored = read_test_scores(results_dir, {c: results[c][0].seed for c in (LONG, EANT2) if c in results})
    final = trials[["condition", "seed", "fitness", "nodes", "connections", "evaluations",
                    "generations"]].copy()
    write_table(base, tdir / "baselines")
    write_table(final, tdir / "final")
    write_table(grid, tdir / "progress_grid")
    write_table(gens, tdir / "eant2_generations")
    write_table(scored, tdir / "fig8_train_test")
    figures.save(fig6(grid, base), fdir / "fig6_best_fitness")
    figures.save(figures.curves(grid, "evaluations", "size", "condition",
                                title="Fig 7a: size of the best network vs fitness evaluations",
                                ylabel="connections"), fdir / "fig7a_size")
    long_best = long_run_sizes(nets.get(LONG, read_networks(None, LONG, [])), gens)
    write_table(long_best, tdir / "fig7b_long_run")
    figures.save(fig7b(long_best), fdir / "fig7b_long_run")
    if len(scored):
        figures.save(fig8(scored), fdir / "fig8_train_test")
    rows, notes = all_claims(final, logs, gens, nets, scored, base, scale)
    rows.append(eigenvalue_claim(eigenvalue_parts(eigenvalues(results_dir))))
    computed = reconstruction_diagnostics(results_dir, final)
    write_table(diagnostics_table(diagnostics(STUDY, computed)), tdir / "diagnostics")
    # the geometries tried against the source's diagnostics (calibration.py; committed data)
    write_table(pd.read_csv(EXPERIMENTS / STUDY / "calibration.csv"), tdir / "calibration")
    claims = claims_table(STUDY, rows, scale, computed)
    write_table(claims, out / "claims")
    atomic_write(out / "notes.md", notes)
