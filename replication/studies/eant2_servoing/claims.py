"""Verdicts of the ``eant2_servoing`` claims (one row per row of ``original.csv``) and the notes.

Numbers: ``stats.verdict_number`` (bootstrap CI of the mean, 25 % tolerance). Ranges ("80-140"):
replicated if the mean lies in the range, partly if its CI overlaps it. Comparisons: one-sided
Mann-Whitney (EANT2 > NEAT, each NEAT population size) and exact sign tests against the Jacobian's
F, Holm-corrected; "not testable at this scale" when the runs are too few for any outcome to
reach p < 0.05 after the correction, or when no run reached the generation a claim is about.
Generation-g values come from the ``eant2`` runs that completed g, else from the ``eant2_gen5``
runs (the same EANT2 settings, stopped after generation 5), else from the long run (the same
settings, another generation cap), which the row then names.
"""

from __future__ import annotations

import dataclasses
import math
from math import comb

import numpy as np
import pandas as pd
from scipy.stats import binomtest

from replication.analysis import stats as st
from replication.analysis.report import (
    claim_row,
    figures_claim,
    original_number,
    original_numbers,
    original_text,
)

STUDY = "eant2_servoing"
EANT2, GEN5, LONG, DENSE = "eant2", "eant2_gen5", "eant2_long", "neat_dense_150"
NEAT = ("neat_sparse_30", "neat_sparse_150")
N_OUT = 3
REPORT_SEED = 2007  # seeds the bootstrap CIs of the report, one generator per claim (st.keyed_rng)


def _rng(cid: str, *part: str) -> np.random.Generator:
    """A fresh generator of claim ``cid`` (or of one part of it): its CIs depend on its data alone,
    and the CI a row shows is the one its verdict used."""
    return st.keyed_rng(REPORT_SEED, cid, *part)


def _fmt_ci(x, ci: tuple[float, float] | None) -> str:
    """The CI column of a row: empty for fewer than 2 values or a constant sample."""
    x = np.asarray(x, float)
    if x.size < 2 or np.ptp(x) == 0 or ci is None:
        return ""
    return f"[{ci[0]:.4g}, {ci[1]:.4g}]"


def number(cid: str, original: float, sample, why_empty: str, original_text: str | None = None,
           note: str = "") -> dict:
    x = np.asarray(sample, float)
    if x.size == 0:
        v = st.not_testable(cid, "bootstrap 95% CI of the mean", why_empty, "n=0")
        return claim_row(v, original_text or f"{original:g}", "")
    if x.size == 1:  # one deterministic value (a baseline, one run): the deviation rule alone
        verdict, dev = st.number_rule(original, float(x[0]))
        v = st.Verdict(cid, verdict, "relative deviation of one value (tolerance 25%)", float(x[0]),
                       math.nan, dev if math.isfinite(dev) else None, "n=1",
                       f"original {original:.4g} vs replicated {x[0]:.4g}, deviation from the source "
                       f"{dev:+.0%}.", effect_name=st.DEVIATION)
    else:
        v = st.verdict_number(cid, original, x, _rng(cid), statistic="mean")
    if note:
        v = dataclasses.replace(v, detail=v.detail + " " + note)
    return claim_row(v, original_text or f"{original:g}", f"{x.mean():.4g}", _fmt_ci(x, v.ci))


def in_range(cid: str, lo: float, hi: float, sample, why_empty: str, text: str) -> dict:
    x = np.asarray(sample, float)
    test = "mean within the range / CI overlap"
    if x.size == 0:
        return claim_row(st.not_testable(cid, test, why_empty, "n=0"), text, "")
    m = float(x.mean())
    clo, chi = st.bootstrap_ci(x, np.mean, rng=_rng(cid)) if x.size > 1 and np.ptp(x) else (m, m)
    verdict = "replicated" if lo <= m <= hi else "partly" if clo <= hi and chi >= lo else "not replicated"
    v = st.Verdict(cid, verdict, test, m, math.nan, None, f"n={x.size}",
                   f"mean {m:.4g} [95% CI {clo:.4g}, {chi:.4g}] vs the source's range {lo:g} to {hi:g}.")
    return claim_row(v, text, f"{m:.4g}", _fmt_ci(x, (clo, chi)))


def _min_p_mwu(n1: int, n2: int) -> float:
    return 1.0 / comb(n1 + n2, n1) if n1 and n2 else 1.0


def better_than_neat(final: pd.DataFrame, completed: int = -1) -> dict:
    """EANT2 vs each NEAT population at equal evaluations; ``completed`` = the last EANT2
    structural generation any run finished (-1: none, so no structural mutation took part)."""
    cid = "eant2_better_than_neat"
    e = final.loc[final.condition == EANT2, "fitness"].to_numpy(float)
    parts, minp = [], []
    for c in NEAT:
        n = final.loc[final.condition == c, "fitness"].to_numpy(float)
        if len(n) == 0:
            continue
        r = st.mann_whitney(e, n, "greater") if len(e) else None
        parts.append((f"EANT2 > {c} (A12={r.a12:.2f})" if r else c, r.p if r else math.nan,
                      bool(r and r.a12 > 0.5)))
        minp.append(_min_p_mwu(len(e), len(n)))
    rep = ", ".join(f"{c} median {final.loc[final.condition == c, 'fitness'].median():.4g}"
                    for c in (EANT2, *NEAT) if (final.condition == c).any())
    if not parts or np.max(st.holm(minp)) >= 0.05:
        v = st.not_testable(cid, "one-sided Mann-Whitney per NEAT population, Holm",
                f"runs too few for p < 0.05 after Holm (n = {len(e)} EANT2 runs)", f"n={len(e)}")
    else:
        v = st.verdict_from_tests(cid, parts)
    if completed < 0:  # say what was compared: EANT2 before its first structural step
        v = dataclasses.replace(v, detail=v.detail + (
            " At this scale no EANT2 run finished its structural generation 0: the EANT2 runs "
            "compared here are CMA-ES on EANT2's minimal networks, before any structural "
            "mutation; the structural part needs the paper scale."))
    return claim_row(v, "EANT2 > NEAT at equal evaluations", rep + " (final best F, equal budget)")


def beat_jacobian(final: pd.DataFrame, jac: float) -> dict:
    cid = "both_beat_jacobian"
    groups = {"EANT2": final.loc[final.condition == EANT2, "fitness"].to_numpy(float),
              "NEAT": final.loc[final.condition.isin(NEAT), "fitness"].to_numpy(float)}
    parts, minp = [], []
    for name, x in groups.items():
        if len(x) == 0:
            continue
        k = int((x > jac).sum())
        p = binomtest(k, len(x), 0.5, alternative="greater").pvalue
        parts.append((f"{name}: {k}/{len(x)} runs above F_J={jac:.3f} (sign test)", p, k > len(x) / 2))
        minp.append(0.5 ** len(x))
    rep = "; ".join(f"{n} mean {x.mean():.4g}" for n, x in groups.items() if len(x))
    if len(parts) < 2 or np.max(st.holm(minp)) >= 0.05:
        v = st.not_testable(cid, "exact sign tests vs the Jacobian's F, Holm",
                "runs too few for p < 0.05 after Holm", ", ".join(str(len(x)) for x in groups.values()))
    else:
        v = st.verdict_from_tests(cid, parts)
    return claim_row(v, original_text(STUDY, cid), rep + f" vs Jacobian {jac:.4g}")


def _gen_best(gens: pd.DataFrame, cond: str, g: int) -> np.ndarray:
    d = gens[(gens.condition == cond) & (gens.eant_generation == g) & gens.complete]
    return d.best.to_numpy(float)


def _why_gen(gens: pd.DataFrame, cond: str, g: int) -> str:
    d = gens[(gens.condition == cond) & gens.complete]
    last = int(d.eant_generation.max()) if len(d) else -1
    return (f"no {cond} run completed EANT2 generation {g} within this scale's evaluation budget "
            f"(last completed: {last if last >= 0 else 'none'})")


def _best_sizes(nets: pd.DataFrame, g: int) -> np.ndarray:
    if nets is None or nets.empty:
        return np.array([])
    return nets[(nets.eant_generation == g) & (nets["rank"] == 0)]["size"].to_numpy(float)


def _eant2_at(gens: pd.DataFrame, nets: dict, g: int) -> tuple[np.ndarray, np.ndarray, str]:
    """Best fitness and best size at EANT2 generation ``g``: the ``eant2`` runs that completed
    it; if none did, the ``eant2_gen5`` runs (the same settings, stopped after generation 5);
    then the long run (the same settings up to its generation cap). The third item is the
    row's note (which runs), or why nothing is there."""
    for cond in (EANT2, GEN5, LONG):
        fit = _gen_best(gens, cond, g)
        if len(fit):
            note = "" if cond == EANT2 else (
                f"No {EANT2} run completed generation {g} at this scale (they stop at the "
                f"comparison's equal budget): the value is from {cond} (the same EANT2 settings, "
                f"{'stopped after generation 5' if cond == GEN5 else 'the long run'}), n={len(fit)}.")
            return fit, _best_sizes(nets.get(cond), g), note
    return np.array([]), np.array([]), "; ".join(_why_gen(gens, c, g) for c in (EANT2, GEN5, LONG))


def all_claims(final: pd.DataFrame, logs: pd.DataFrame, gens: pd.DataFrame, nets: dict,
               scored: pd.DataFrame, base: pd.DataFrame, scale: str) -> tuple[list[dict], str]:
    tr = base[base.split == "train"].set_index("baseline")
    jac, still = float(tr.loc["jacobian", "F"]), float(tr.loc["no_move", "F"])
    calib = "Calibrated: the unknown geometry was chosen to meet this value (README.md)."
    def orig(cid: str, name: str | None = None) -> float:
        return original_number(STUDY, cid, name)

    def gen(cid: str, name: str = "generation") -> int:
        """A generation (or another whole count) of the source, from original_numbers.csv."""
        return int(orig(cid, name))

    rows = [number("start_error", orig("start_error"), [still], "", note=calib),
            number("jacobian_baseline", orig("jacobian_baseline"), [jac], "", note=calib + (
                f" Without the badness term {tr.loc['jacobian', 'F_no_badness']:.3f}, per-task median "
                f"{tr.loc['jacobian', 'median_task_error']:.3f} mm."))]
    neat = np.sort(final.loc[final.condition.isin(NEAT), "fitness"].to_numpy(float))
    half = len(neat) // 2
    gens_note = (f"NEAT generations reached: {int(final.loc[final.condition.isin(NEAT), 'generations'].max())}"
                 if len(neat) else "")
    source_gens = f" (source: ~{orig('neat_fitness_better_runs', 'generations'):g})."
    rows += [number("neat_fitness_better_runs", orig("neat_fitness_better_runs"),
                    neat[len(neat) - half:] if half else [],
                    "fewer than 2 NEAT runs", note=gens_note + source_gens),
             number("neat_fitness_worse_runs", orig("neat_fitness_worse_runs"), neat[:half] if half else [],
                    "fewer than 2 NEAT runs", note=gens_note + source_gens)]
    for cid in ("eant2_fitness_gen5", "eant2_fitness_gen15"):
        fit, _, note = _eant2_at(gens, nets, gen(cid))
        rows.append(number(cid, orig(cid), fit, note, note=note if len(fit) else ""))
    done = gens[(gens.condition == EANT2) & gens.complete] if len(gens) else gens
    completed = int(done.eant_generation.max()) if len(done) else -1
    rows += [better_than_neat(final, completed), beat_jacobian(final, jac), pop30_slightly_worse(final),
             neat_stagnates(logs, int(orig("neat_fitness_better_runs", "generations")))]
    sparse = final[final.condition.isin(NEAT)]
    rows += [number("neat_sparse_size", orig("neat_sparse_size"), sparse.connections, "no NEAT run"),
             number("neat_sparse_hidden", orig("neat_sparse_hidden"), sparse.nodes - N_OUT,
                    "no NEAT run")]
    dense = final[final.condition == DENSE]
    for cid, sample in (("neat_dense_size", dense.connections), ("neat_dense_fitness", dense.fitness)):
        bounds = original_numbers(STUDY, cid)  # "80-140", "-0.66 to -0.68"
        rows.append(in_range(cid, min(bounds), max(bounds), sample, "no dense NEAT run",
                             original_text(STUDY, cid)))
    for cid in ("eant2_size_gen5", "eant2_size_gen15"):
        _, sizes, note = _eant2_at(gens, nets, gen(cid))
        rows.append(number(cid, orig(cid), sizes, note, note=note if len(sizes) else ""))
    size = gen("size17_fitness_neat", "connections")
    n17 = logs[logs.condition.isin(NEAT) & (logs.best_connections == size)]
    rows.append(number("size17_fitness_neat", orig("size17_fitness_neat"),
                       n17.groupby("seed")["best"].max(),
                       f"no NEAT round whose best network has {size} connections"))
    # the source's size-17 networks are those of an EANT2 generation (0, original_numbers.csv)
    fit0, _, note0 = _eant2_at(gens, nets, gen("size17_fitness_eant2"))
    rows.append(number("size17_fitness_eant2", orig("size17_fitness_eant2"), fit0, note0,
                       note=note0 if len(fit0) else ""))
    ln = nets.get(LONG)
    g7 = gen("long_run_size_gen7")
    rows.append(number("long_run_size_gen7", orig("long_run_size_gen7"), _best_sizes(ln, g7),
                       _why_gen(gens, LONG, g7)))
    at_first, at_last = original_numbers(STUDY, "long_run_fitness")  # "-0.2288 / -0.2256"
    first, last = gen("long_run_fitness", "first_generation"), gen("long_run_fitness", "last_generation")
    parts = [st.verdict_number("long_run_fitness", o, x, _rng("long_run_fitness", f"gen{g}"))
             for o, g, x in ((at_first, first, _gen_best(gens, LONG, first)),
                             (at_last, last, _gen_best(gens, LONG, last)))
             if len(x)]
    if len(parts) < 2:
        v = st.not_testable("long_run_fitness", "bootstrap 95% CI of the mean", _why_gen(gens, LONG, last))
    else:
        v = st.Verdict("long_run_fitness", st.combine_verdicts([p.verdict for p in parts]),
                       parts[0].test, math.nan, math.nan, None, parts[0].n,
                       " / ".join(p.detail for p in parts))
    rows.append(claim_row(v, original_text(STUDY, "long_run_fitness"),
                          " / ".join(f"{p.statistic:.4g}" for p in parts)))
    dev = (100 * (scored.test - scored.train).abs() / scored.train.abs()).to_numpy(float) if len(scored) else np.array([])
    why = "no EANT2 population file (seed_<s>.networks.json) with a finished generation"
    run = (f" of {scored.condition.iloc[0]} seed {scored.seed.iloc[0]}"
           if dev.size and "condition" in scored else "")
    rows += [number("train_test_max_dev", orig("train_test_max_dev"), [dev.max()] if dev.size else [],
                    why, note=f"Over {dev.size} networks{run} "
                                   f"(source: {orig('train_test_max_dev', 'networks'):g})."),
             number("train_test_mean_dev", orig("train_test_mean_dev"), dev, why)]
    rows.append(claim_row(st.Verdict("setup", "partly", "configuration review", math.nan, math.nan,
                                     None, "", "tasks, inputs, outputs, sensor, EANT2 and NEAT settings "
                                     "as given; camera, markers, pose sampling, badness size, "
                                     "activations and NEAT's unlisted keys are choices (README.md)"),
                          "see quantity", "as configured"))
    rows.append(figures_claim(STUDY, rows, "Figs 6-8", "figures/fig6_best_fitness, fig7a_size, fig7b_long_run, "
                              "fig8_train_test", "the source's curves are not tabulated: each figure is "
                              "judged by the claim it shows"))
    notes = _notes(final, base, gens, dev, scale)
    return rows, notes


def _notes(final: pd.DataFrame, base: pd.DataFrame, gens: pd.DataFrame, dev: np.ndarray,
           scale: str) -> str:
    lines = [f"# eant2_servoing: notes ({scale} scale)", "",
             "Baselines (no learning), F in mm (higher is better):", ""]
    for r in base.itertuples():
        lines.append(f"- {r.split} {r.baseline}: F {r.F:.4f}, without badness {r.F_no_badness:.4f}, "
                     f"per-task median error {r.median_task_error:.4f} mm, tasks with badness "
                     f"{r.share_tasks_badness:.1%}")
    lines += ["", "Final best fitness per condition (equal evaluation budget within a budget):", ""]
    for c, d in final.groupby("condition", sort=False):
        lines.append(f"- {c}: n={len(d)}, median {d.fitness.median():.4f}, "
                     f"min {d.fitness.min():.4f}, max {d.fitness.max():.4f}, "
                     f"evaluations {int(d.evaluations.max())}, median size {d.connections.median():g}")
    done = gens[gens.complete]
    lines += ["", f"EANT2 structural generations completed: "
              f"{int(done.eant_generation.max()) + 1 if len(done) else 0} at most.",
              f"Train/test deviation over {dev.size} networks: "
              + (f"max {dev.max():.3f} %, mean {dev.mean():.3f} %." if dev.size else "n/a."), ""]
    return "\n".join(lines)


def eigenvalue_claim(parts: list[tuple[str, float, float, str]]) -> dict:
    """The claim ``input_eigenvalues``: the intrinsic dimension and each eigenvalue of the
    training inputs' covariance against the source's, each part by ``stats.number_rule``
    (computed exactly: n = 1 data set, no CI)."""
    cid = "input_eigenvalues"
    verdict = st.combine_verdicts([v for *_, v in parts])
    detail = " / ".join(f"{name}: {v} (source {o:.3g}, here {x:.3g}"
                        + (f", deviation {st.relative_deviation(o, x):+.0%})" if name != "intrinsic dimension" else ")")
                        for name, o, x, v in parts)
    v = st.Verdict(cid, verdict, "relative deviation of each value (tolerance 25%); dimension exact",
                   math.nan, math.nan, None, "n=1", detail)
    return claim_row(v, original_text(STUDY, cid), ", ".join(f"{x:.3g}" for _, _, x, _ in parts[1:])
                     + f" (dimension {parts[0][2]:.0f})")


def pop30_slightly_worse(final: pd.DataFrame, rel_margin: float = 0.1) -> dict:
    """Sec. 5.3: "in most cases the smaller population only performed slightly worse": NEAT at
    population 30 against 150 at equal evaluations, as equivalence (rank TOST) within a margin
    of ``rel_margin`` of the population-150 runs' median fitness, and its direction."""
    cid = "neat_pop30_slightly_worse"
    a = final.loc[final.condition == NEAT[0], "fitness"].to_numpy(float)
    b = final.loc[final.condition == NEAT[1], "fitness"].to_numpy(float)
    if len(a) < 2 or len(b) < 2:
        v = st.not_testable(cid, "rank TOST", "fewer than 2 runs of a NEAT population", f"n={len(a)} vs {len(b)}")
        return claim_row(v, original_text(STUDY, cid), "")
    margin = rel_margin * abs(float(np.median(b)))
    v = st.verdict_equivalence(cid, a, b, margin) if margin > 0 else st.not_testable(
        cid, "rank TOST", "the population-150 median is 0: no margin", f"n={len(a)} vs {len(b)}")
    v = dataclasses.replace(v, detail=v.detail + f" Margin {rel_margin:.0%} of the population-150 median; "
                            f"medians {np.median(a):.4g} (30) vs {np.median(b):.4g} (150), the smaller "
                            f"population {'worse' if np.median(a) < np.median(b) else 'not worse'}.")
    return claim_row(v, original_text(STUDY, cid), f"median {np.median(a):.4g} (30) vs {np.median(b):.4g} (150)")


def neat_stagnates(logs: pd.DataFrame, from_generation: int, rel_margin: float = 0.1) -> dict:
    """Sec. 5.3.1: NEAT's best fitness does not improve significantly from about generation
    25 000 to 100 000: per sparse NEAT run that reached ``from_generation``, the best so far
    there against the run's final best, as equivalence (rank TOST) within ``rel_margin`` of the
    earlier median."""
    cid = "neat_stagnates"
    runs = logs[logs.condition.isin(NEAT)]
    at, end = [], []
    for _, run in runs.groupby(["condition", "seed"], sort=False):
        best = run.best.cummax().to_numpy(float)
        reached = run.generation.to_numpy() >= from_generation
        if reached.any():
            at.append(best[np.argmax(reached)])
            end.append(best[-1])
    last = int(runs.generation.max()) if len(runs) else 0
    if len(at) < 2:
        v = st.not_testable(cid, "rank TOST", f"{len(at)} NEAT runs reached generation {from_generation} "
                            f"(the longest reached {last})", f"n={len(at)}")
        return claim_row(v, original_text(STUDY, cid), f"runs reach generation {last}")
    margin = rel_margin * abs(float(np.median(at)))
    v = st.verdict_equivalence(cid, np.array(end), np.array(at), margin)
    return claim_row(v, original_text(STUDY, cid), f"median best {np.median(at):.4g} at generation "
                     f"{from_generation} vs {np.median(end):.4g} at the end ({last})")
