"""Analysis of ``neat_sane_gathering`` (Jang 2015, NEAT vs SANE on collective gathering).

Per run: the best team's score (the trial's champion fitness), its "% of maximum efficiency"
(the score's collection term, approximated by min(score, 100): the two differ only when every
resource is home, where the time bonus is added), the population-mean score of the last
generation and the convergence time (first generation at which the run's best-so-far reaches
90% of its final value, as a fraction of the generations run). Figures: Fig. 10 (best and mean
per generation, environment 1), Fig. 11 (boxplots of the best and of the final population mean
per environment and method). Tables 1-4: the settings as run. Claims: ``_claims``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from replication.analysis import figures
from replication.analysis.basis import diagnostics, diagnostics_table
from replication.analysis.report import claims_table, write_table
from replication.atomic import atomic_write
from replication.studies.neat_sane_gathering.claims import all_claims

STUDY = "neat_sane_gathering"
METHODS = ("neat", "sane")
ENVS = (1, 2, 3)
LABEL = {"neat": "NEAT", "sane": "SANE"}


def cell(method: str, env: int) -> str:
    """Condition name of a (method, environment) cell."""
    return f"{method}_env{env}"


def convergence_fraction(log: pd.DataFrame, level: float = 0.9) -> float:
    """First generation where the best-so-far reaches ``level`` of its final value, / generations.

    NaN when the run never scored above 0 (no progress to measure).
    """
    best = log.sort_values("generation").best.cummax().to_numpy()
    if best.size == 0 or best[-1] <= 0:
        return float("nan")
    first = int(np.argmax(best >= level * best[-1]))
    return first / max(best.size - 1, 1)


def runs_table(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]]) -> pd.DataFrame:
    """One row per run of every cell: best, efficiency, final population mean, convergence."""
    rows = []
    for method in METHODS:
        for env in ENVS:
            name = cell(method, env)
            if name not in results:
                continue
            trials, logs = results[name]
            for t in trials.itertuples():
                log = logs[logs.seed == t.seed]
                last = log[log.generation == log.generation.max()]
                rows.append({"condition": name, "method": method, "environment": env, "seed": int(t.seed),
                             "generations": int(t.generations), "best": float(t.fitness),
                             "efficiency": float(min(t.fitness, 100.0)),
                             "final_mean": float(last["mean"].iloc[0]) if len(last) else float("nan"),
                             "convergence": convergence_fraction(log)})
    return pd.DataFrame(rows, columns=["condition", "method", "environment", "seed", "generations", "best",
                                       "efficiency", "final_mean", "convergence"])


def fig10_table(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], env: int = 1) -> pd.DataFrame:
    """Long table of best and mean fitness per generation and run, one series per method."""
    parts = []
    for method in METHODS:
        name = cell(method, env)
        if name not in results:
            continue
        logs = results[name][1]
        for stat in ("best", "mean"):
            parts.append(pd.DataFrame({"series": f"{LABEL[method]} {stat}", "seed": logs.seed,
                                       "generation": logs.generation, "fitness": logs[stat]}))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(
        columns=["series", "seed", "generation", "fitness"])


def _write_figures(runs: pd.DataFrame, fig10: pd.DataFrame, out: Path) -> None:
    if len(fig10):
        figures.save(figures.curves(fig10, "generation", "fitness", "series",
                                    title="Fig. 10: best and mean fitness per generation, environment 1 "
                                          "(median, IQR over runs)", ylabel="team score"),
                     out / "figures" / "fig10_convergence_env1")
    order = [f"{LABEL[m]} env{e}" for e in ENVS for m in METHODS]
    box = runs.assign(cell=[f"{LABEL[m]} env{e}" for m, e in zip(runs.method, runs.environment)])
    for value, name, title in (("best", "fig11_best", "Fig. 11 (left): best team per run"),
                               ("final_mean", "fig11_final_mean", "Fig. 11 (right): population mean, last generation")):
        figures.save(figures.distributions(box, "cell", value, order=[o for o in order if o in set(box.cell)],
                                           title=title, ylabel="team score"), out / "figures" / name)


def analyse(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, paper: Path,
            results_dir: Path | None = None) -> None:
    """Write tables, figures, claims and notes into ``paper/neat_sane_gathering``."""
    out = Path(paper) / STUDY
    runs = runs_table(results)
    write_table(runs, out / "tables" / "runs")
    fig10 = fig10_table(results)
    _write_figures(runs, fig10, out)
    if results_dir is not None:  # Tables 1-4 as run, written by the trial side (rule settings)
        for f in sorted((Path(results_dir) / "settings").glob("*.csv")):
            write_table(pd.read_csv(f, keep_default_na=False), out / "tables" / f.stem)
    write_table(diagnostics_table(diagnostics(STUDY, {})), out / "tables" / "diagnostics")
    claims = claims_table(STUDY, all_claims(runs, scale), scale)  # CIs: claims.REPORT_SEED, keyed per claim
    write_table(claims, out / "claims")
    n = runs.groupby("condition").size()
    gens = int(runs.generations.max()) if len(runs) else 0
    notes = (f"Scale {scale}: {', '.join(f'{c} {k} runs' for c, k in n.items())}; up to {gens} generations "
             "per run (the source: 20 runs of 250 generations, 5 episodes of 10000 steps per evaluation). "
             "The world is reduced (8 m arena, 4 robots, episodes of the budget's length; "
             "`experiments/neat_sane_gathering/README.md`), so the efficiency numbers measure a shorter, "
             "smaller task than the source's and the verdicts on them say how far this budget gets, not whether "
             "the source's 250-generation values hold. Efficiency = min(best score, 100), the collection term of "
             "the score. Figures and tables: `paper/neat_sane_gathering/`.")
    atomic_write(out / "notes.md", notes + "\n")
