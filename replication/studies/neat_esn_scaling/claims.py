"""Verdicts of ``neat_esn_scaling``: one row per row of ``experiments/neat_esn_scaling/original.csv``.

Every claim is a test decided before the data were seen (README.md): trends over the input
counts by Jonckheere-Terpstra, "comparable" by a rank TOST with a stated margin, orderings by
one-sided Mann-Whitney tests, several parts of one claim combined with Holm's correction
(``stats.verdict_from_tests``) or, for equivalence parts, by the intersection-union rule (all
parts must hold; no correction needed). Generations of censored runs count at the cap; all
samples of one test are truncated at the lowest cap among them (``at_common_cap``).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
from scipy import stats as sps

from replication.analysis import stats as st
from replication.analysis.report import claim_row, figures_claim, original_number, original_text
from replication.studies.neat_esn_scaling.cells import (
    IC_ORDER,
    INPUT_COUNTS,
    STUDY,
    at_common_cap,
    cell,
    reservoir_counts,
    text_seconds,
    timing_cell,
)

#: equivalence margin of "comparable to 4 inputs": half the 4-input median, at least 1 generation
REL_MARGIN, MIN_MARGIN = 0.5, 1.0
RATIO_TOL = 0.25
REPORT_SEED = 20231201  # seeds the bootstrap CIs of the report, one generator per claim part (st.keyed_rng)
#: original_numbers.csv's name of the winners' connections the text gives per start
CONNECTIONS_NAME = {"unconnected": "connections_unconnected", "partial 0.5": "connections_partial",
                    "full": "connections_full"}


def _combine(claim_id: str, parts: list[tuple[str, st.Verdict]], test: str) -> st.Verdict:
    """All parts replicated -> replicated; none replicated or partly -> not replicated."""
    verdicts = [v.verdict for _, v in parts if v.verdict != "not testable at this scale"]
    verdict = st.combine_verdicts(verdicts)
    untested = sum(v.verdict == "not testable at this scale" for _, v in parts)
    detail = " / ".join(f"{name}: {v.verdict}" + (f" ({v.detail})" if v.detail else "") for name, v in parts)
    if untested and verdicts:
        detail += f" [{untested} part(s) not testable, left out]"
    return st.Verdict(claim_id, verdict, test, math.nan, math.nan, None, f"{len(parts)} parts", detail)


def _parts_from(claim_id: str, parts: list[tuple[str, st.Verdict, bool, dict]],
                alpha: float = 0.05) -> st.Verdict:
    """Holm over directional parts ``(description, verdict, direction ok, cells)``: the p of each
    part's own one-sided test, its direction from its effect. A part that is significant after
    Holm counts (a censored run counts at the cap, so the test was conservative); a part that
    is not, from cells ``stats.underpowered`` names (too few runs, too many censored), could not
    have shown the claim and is left out as "not testable", like a part without data. The
    verdict is over the parts left: all significant -> replicated, some -> partly, none -> not
    replicated; no part left -> not testable at this scale."""
    kept = [(d, v, ok, c) for d, v, ok, c in parts if v.verdict != "not testable at this scale"]
    dropped = [f"{d} ({v.detail.rstrip('.')})" for d, v, ok, c in parts if v.verdict == "not testable at this scale"]
    # Holm over the parts that take part only: an underpowered part that is not significant is
    # left out and the correction redone without it (dropping parts only lowers the others' p)
    while True:
        adj = st.holm([v.p for _, v, _, _ in kept]) if kept else np.array([])
        out = [i for i, ((_, _, ok, cells), pa) in enumerate(zip(kept, adj))
               if not (pa < alpha and ok) and st.underpowered(cells)]
        if not out:
            break
        for i in reversed(out):
            d, v, ok, cells = kept.pop(i)
            dropped.append(f"{d} (p_holm={adj[i]:.3g} before it was left out, {st.underpowered(cells)})")
    counted = [bool(pa < alpha and ok) for (_, _, ok, _), pa in zip(kept, adj)]
    shown = [f"{d}: {v.test}, {v.n} (p_holm={pa:.3g}{'' if ok else ', wrong direction'})"
             for (d, v, ok, _), pa in zip(kept, adj)]
    test = f"Holm over {len(kept)} parts"
    if not counted:
        return st.not_testable(claim_id, test, "no part could show the claim: " + "; ".join(dropped),
                                f"{len(parts)} parts")
    k = sum(counted)
    all_side = all(ok for _, _, ok, _ in kept)
    verdict = "replicated" if k == len(counted) else "partly" if k or all_side else "not replicated"
    detail = f"{k}/{len(counted)} parts significant: " + "; ".join(shown) + "."
    if not k and all_side:
        detail += " Every part points the claimed way, none significantly."
    if dropped:
        detail += " Not testable, left out: " + "; ".join(dropped) + "."
    return st.Verdict(claim_id, verdict, test, float(k), float(np.nanmax(adj)), None,
                      f"{len(parts)} parts", detail)


def _cells_list(frames: list[pd.DataFrame]) -> list[tuple[int, int]]:
    """(runs, censored runs) of each cell of a list."""
    return [(len(f), int(f.censored.sum())) for f in frames]


def _cells(**frames: pd.DataFrame) -> dict[str, tuple[int, int]]:
    """(runs, censored runs) of each named cell, for ``stats.power_gate``."""
    return {k.replace("_", " "): c for k, c in zip(frames, _cells_list(list(frames.values())))}


def _n_only(**frames: pd.DataFrame) -> dict[str, tuple[int, int]]:
    """(runs, 0) of each named cell: for measures that censoring does not cut (fitness, sizes)."""
    return {k.replace("_", " "): (len(f), 0) for k, f in frames.items()}


def _med(df: pd.DataFrame) -> str:
    if not len(df):
        return "-"
    k = int(df.censored.sum())
    return f"{df.generations.median():g}" + (f" ({k}/{len(df)} cens.)" if k else "")


def random_slowdown(runs: pd.DataFrame) -> dict:
    """Generations grow with random inputs: JT (increasing) over 4/50/100/500 per start."""
    cid, parts, rep = "random_inputs_slow_down", [], []
    for ic in IC_ORDER:
        cells = [cell(runs, "plain", 4, ic)] + [cell(runs, "random", n, ic) for n in INPUT_COUNTS[1:]]
        v = st.verdict_trend(cid, at_common_cap(*cells), INPUT_COUNTS, "increasing")
        parts.append((ic, v, (v.effect or 0) > 0, {f"{n} inputs": c for n, c in zip(INPUT_COUNTS, _cells_list(cells))}))
        rep.append(f"{ic}: " + " / ".join(_med(c) for c in cells))
    v = _parts_from(cid, parts)
    return claim_row(v, "grows with inputs (Fig. 1)", "median generations at 4/50/100/500 inputs: " + "; ".join(rep))


def unconnected_fewest(runs: pd.DataFrame) -> dict:
    """Random inputs kept by the evolved networks: unconnected < partial < full (JT at 100 and
    500 inputs, champions of every run: at quick scale few runs solve within the cap);
    unconnected winners return more on fresh test episodes than partial and full ones."""
    cid, parts, rep = "unconnected_fewest_random", [], []
    rnd = runs[runs.scheme == "random"]
    for n in (100, 500):
        cells = [cell(rnd, "random", n, ic) for ic in IC_ORDER]
        groups = [c.extra_inputs_used for c in cells]
        v = st.verdict_trend(cid, groups, [0, 1, 2], "increasing")
        parts.append((f"random inputs used at {n} (unc < part < full)", v, (v.effect or 0) > 0,
                      dict(zip(IC_ORDER, _cells_list(cells)))))
        rep.append(f"{n} inputs: random inputs used " + " / ".join(
            f"{g.mean():.1f} (n={len(g)})" if len(g) else "-" for g in groups))
    win = rnd[rnd.solved & rnd.n_inputs.isin([50, 100, 500])]
    unc = win[win.initial_connection == "unconnected"].test_mean
    for other in ("partial 0.5", "full"):
        oth = win[win.initial_connection == other].test_mean
        v = st.verdict_difference(cid, unc, oth, "greater")
        parts.append((f"test return of winners unconnected > {other}", v, (v.effect or 0.5) > 0.5,
                      {"unconnected winners": (len(unc), 0), f"{other} winners": (len(oth), 0)}))
    rep.append("test return of winners (50/100/500 pooled) " + " / ".join(
        f"{win[win.initial_connection == ic].test_mean.mean():.1f} (n={int((win.initial_connection == ic).sum())})"
        for ic in IC_ORDER) + " (unc/part/full; 500 = perfect)")
    v = _parts_from(cid, parts)
    return claim_row(v, "unconnected uses fewest random inputs and tests best; full uses most", "; ".join(rep))


def _margin(base: np.ndarray) -> float:
    return max(REL_MARGIN * float(np.median(base)), MIN_MARGIN)


def combined_recovers(runs: pd.DataFrame) -> dict:
    """ESN-combined at 100 and 500 inputs comparable to 4 inputs: rank TOST per start and n."""
    cid, parts, rep = "esn_combined_recovers", [], []
    for ic in IC_ORDER:
        base = cell(runs, "plain", 4, ic)
        for n in (100, 500):
            comb, rnd = cell(runs, "esn_combined", n, ic), cell(runs, "random", n, ic)
            a, b = at_common_cap(comb, base)
            if len(a) and len(b):
                v = st.verdict_equivalence(cid, a, b, margin=_margin(b))
                v = st.power_gate(v, _cells(combined=comb, four_inputs=base), always=True)
            else:
                v = st.not_testable(cid, "rank TOST", "a cell has no runs")
            parts.append((f"{ic} {n}", v))
            rep.append(f"{ic} {n}: {_med(comb)} vs 4 inputs {_med(base)} (random {_med(rnd)})")
    v = _combine(cid, parts, f"rank TOST per start and input count, margin max({REL_MARGIN} x 4-input "
                             f"median, {MIN_MARGIN:g} generation); all parts must hold (intersection-union)")
    return claim_row(v, "comparable to 4 inputs (Fig. 2)", "median generations " + "; ".join(rep))


def combined_small(runs: pd.DataFrame) -> dict:
    """Connections of winners with 500 combined inputs: 3 (unconnected), 250 (partial), 500 (full).
    Each start's CI comes from its own generator (the claim and the start), the same for the
    verdict and the CI column."""
    cid, parts, rep, cis = "esn_combined_unconnected_small", [], [], []
    text = {ic: int(original_number(STUDY, cid, CONNECTIONS_NAME[ic])) for ic in IC_ORDER}
    for ic, original in text.items():
        c = cell(runs, "esn_combined", 500, ic)
        w = c[c.solved].connections
        v = st.verdict_number(cid, original, w, st.keyed_rng(REPORT_SEED, cid, ic), statistic="mean")
        v = st.power_gate(v, {f"{ic} winners": (len(w), 0)}, always=True)
        parts.append((f"{ic} (text {original})", v))
        lo, hi = v.ci or (math.nan, math.nan)  # the CI the verdict used (none: no winners)
        rep.append(f"{ic} {w.mean():.1f} ({len(w)} winners of {len(c)})")
        cis.append(f"[{lo:.3g}, {hi:.3g}]")
    v = _combine(cid, parts, "bootstrap 95% CI of the mean connections of winners, per start")
    u, p, f = (text[ic] for ic in IC_ORDER)
    return claim_row(v, f"{u} (unconnected); {p} partial, {f} full", "mean connections " + "; ".join(rep),
                     "; ".join(cis))


def esn_only_trend(runs: pd.DataFrame) -> dict:
    """ESN-only: fewer generations with more inputs (JT decreasing, reservoir 10); reservoir 2
    needs more and 20 fewer generations than 10; still more generations than ESN-combined."""
    cid, parts, rep = "esn_only_trend", [], []
    for ic in IC_ORDER:
        cells = [cell(runs, "esn_only", n, ic, 10.0) for n in INPUT_COUNTS]
        v = st.verdict_trend(cid, at_common_cap(*cells), INPUT_COUNTS, "decreasing")
        parts.append((f"{ic} trend", v, (v.effect or 0) < 0,
                      {f"r10 {n} inputs": c for n, c in zip(INPUT_COUNTS, _cells_list(cells))}))
        ns = reservoir_counts(runs, ic)
        pooled = {r: cell(runs, "esn_only", None, ic, r) for r in (2.0, 10.0, 20.0)}
        pooled = {r: p[p.n_inputs.isin(ns)] for r, p in pooled.items()}
        g2, g10, g20 = at_common_cap(pooled[2.0], pooled[10.0], pooled[20.0])
        v2 = st.verdict_difference(cid, g2, g10, "greater")
        v20 = st.verdict_difference(cid, g20, g10, "less")
        parts.append((f"{ic} r2 > r10 (n={ns})", v2, (v2.effect or 0.5) > 0.5,
                      _cells(r2=pooled[2.0], r10=pooled[10.0])))
        parts.append((f"{ic} r20 < r10 (n={ns})", v20, (v20.effect or 0.5) < 0.5,
                      _cells(r20=pooled[20.0], r10=pooled[10.0])))
        only = cell(runs, "esn_only", None, ic, 10.0)
        only, comb = only[only.n_inputs > 4], cell(runs, "esn_combined", None, ic)
        a, b = at_common_cap(only, comb)
        vc = st.verdict_difference(cid, a, b, "greater")
        parts.append((f"{ic} ESN-only > combined (50/100/500)", vc, (vc.effect or 0.5) > 0.5,
                      _cells(ESN_only=only, combined=comb)))
        rep.append(f"{ic}: r10 at 4/50/100/500 " + " / ".join(_med(c) for c in cells)
                   + f"; r2/r10/r20 at {ns} " + " / ".join(_med(p) for p in pooled.values()))
    v = _parts_from(cid, parts)
    return claim_row(v, "fewer generations with more inputs; r2 worse, r20 better than r10; worse than combined",
                "median generations " + "; ".join(rep))


def bipedal_order(runs: pd.DataFrame, scale: str) -> dict:
    """BipedalWalker best fitness: random < ESN-only < plain ~ combined; plain nets simpler."""
    cid = "bipedal_order"
    b = runs[runs.task == "bipedal"]
    f = {s: b[b.scheme == s] for s in ("random", "esn_only", "plain", "esn_combined")}
    top = pd.concat([f["plain"], f["esn_combined"]])
    order = st.verdict_trend(cid, [f["random"].fitness, f["esn_only"].fitness, top.fitness], [0, 1, 2])
    order = st.power_gate(order, _n_only(**f))
    sd = float(f["plain"].fitness.std()) if len(f["plain"]) > 1 else math.nan
    if np.isfinite(sd) and sd > 0 and len(f["esn_combined"]):
        eq = st.verdict_equivalence(cid, f["esn_combined"].fitness, f["plain"].fitness, margin=0.5 * sd)
        eq = st.power_gate(eq, _n_only(plain=f["plain"], combined=f["esn_combined"]), always=True)
    else:
        eq = st.not_testable(cid, "rank TOST", "fewer than 2 plain runs or no spread: no margin")
    simpler = st.power_gate(st.verdict_difference(cid, f["plain"].connections, f["esn_combined"].connections,
                                                  "less"), _n_only(plain=f["plain"], combined=f["esn_combined"]))
    v = _combine(cid, [("order random < ESN-only < plain+combined (JT)", order),
                       ("plain ~ combined (TOST, margin 0.5 SD of plain)", eq),
                       ("plain nets smaller than combined", simpler)],
                 "Jonckheere-Terpstra; rank TOST; Mann-Whitney U (less)")
    steps, gens = int(b.max_steps.max()), int(b.cap.max())
    if steps < 1600 or gens < 100:  # the claim is about walking: a cut episode cannot show it
        v = dataclasses.replace(v, verdict="not testable at this scale", detail=(
            f"short-budget proxy at scale {scale}: {len(f['plain'])} runs per scheme, {gens} generations, "
            f"episodes cut at {steps} steps (the text: 10 runs, 100 generations here, 1600 steps), too short "
            f"to walk; the proxy gave: {v.verdict}; " + v.detail))
    rep = "median best fitness " + ", ".join(f"{k} {g.fitness.median():.3g}" for k, g in f.items()) + \
          "; median connections " + ", ".join(f"{k} {g.connections.median():g}" for k, g in f.items())
    return claim_row(v, "random < esn_only < plain ~ combined", rep)


def reduction_fails(runs: pd.DataFrame) -> dict:
    """ESN reduction (100 -> reservoir 70 -> 20): more than 100 generations (one-sided sign test)."""
    cid = "esn_reduction_fails"
    red = cell(runs, "esn_reduction")
    limit = int(original_number(STUDY, cid, "generations_more_than"))
    test = f"one-sided sign test: share of runs needing > {limit} generations above 1/2"
    if not len(red) or red.cap.min() <= limit:
        cap = red.cap.min() if len(red) else "-"
        v = st.not_testable(cid, test, f"generation cap {cap} does not exceed {limit}")
        return claim_row(v, original_text(STUDY, cid), f"median {_med(red)}")
    k, n = int((red.generations > limit).sum()), len(red)
    bt = sps.binomtest(k, n, 0.5, alternative="greater")
    verdict = "replicated" if bt.pvalue < 0.05 else "partly" if 2 * k > n else "not replicated"
    if verdict != "replicated" and n < st.MIN_RUNS:  # stats.power_gate's rule: too few runs to show it
        verdict = "not testable at this scale"
    ctx = "; ".join(f"{ic}: {_med(cell(red, 'esn_reduction', None, ic))} vs random 100 "
                    f"{_med(cell(runs, 'random', 100, ic))}" for ic in IC_ORDER)
    detail = (f"{k} of {n} runs needed more than {limit} generations (censored runs at cap {int(red.cap.min())} "
              f"count as > {limit}), p={bt.pvalue:.3g}; per start, median generations {ctx}.")
    if verdict == "not testable at this scale":
        detail = f"{n} runs, fewer than the {st.MIN_RUNS} a sign test needs to show it: " + detail
    v = st.Verdict(cid, verdict, test, float(k), float(bt.pvalue), k / n, f"n={n}", detail)
    return claim_row(v, original_text(STUDY, cid), f"{k}/{n} runs > {limit} generations; median {_med(red)}")


def _log_ratio(a: pd.Series, b: pd.Series) -> tuple[float, tuple[float, float], bool]:
    """Ratio of typical seconds per generation a / b: exp of the Hodges-Lehmann shift of logs,
    its Moses CI, and whether that CI is finite (it is not for very small samples)."""
    shift, (lo, hi) = st.hodges_lehmann(np.log(a.dropna()), np.log(b.dropna()))
    return math.exp(shift), (math.exp(lo), math.exp(hi)), bool(np.isfinite(lo) and np.isfinite(hi))


def generation_times(runs: pd.DataFrame) -> tuple[dict, pd.DataFrame]:
    """500- to 4-input cost ratio per scheme and start vs the text's (3.5 / 5.3 / 6.5)."""
    cid, parts, rows = "generation_times", [], []
    secs = text_seconds()
    text_ratio = {s: secs[s, 500] / secs[s, 4] for s in ("random", "esn_combined", "esn_only")}
    for scheme, text in text_ratio.items():
        for ic in IC_ORDER:
            a = timing_cell(runs, scheme, 500, ic).s_per_generation.dropna()
            b = timing_cell(runs, scheme, 4, ic).s_per_generation.dropna()
            name = f"{scheme} {ic}"
            if not len(a) or not len(b):
                parts.append((name, st.not_testable(cid, "ratio", "no timing files")))
                continue
            r, (lo, hi), informative = _log_ratio(a, b)
            verdict, dev = st.number_rule(text, r, lo if informative else math.nan,
                                          hi if informative else math.nan, RATIO_TOL)
            parts.append((name, st.Verdict(cid, verdict, "ratio", r, math.nan, dev, f"n={len(a)} vs {len(b)}",
                                           f"ratio {r:.3g} " + (f"[95% CI {lo:.3g}, {hi:.3g}]" if informative
                                                                else "(too few runs for a CI)")
                                           + f" vs text {text:.3g} (deviation from the text {dev:+.0%})",
                                           effect_name=st.DEVIATION)))
            rows.append({"scheme": scheme, "initial_connection": ic, "s_per_gen_4": b.median(),
                         "s_per_gen_500": a.median(), "ratio_500_to_4": r, "ci_low": lo if informative else math.nan,
                         "ci_high": hi if informative else math.nan,
                         "text_ratio": text, "runs_4": len(b), "runs_500": len(a)})
    v = _combine(cid, parts, f"ratio of seconds per generation 500 vs 4 inputs (exp of the Hodges-Lehmann "
                             f"shift of log s/gen, Moses CI); replicated if the text's ratio is in the CI "
                             f"or within {RATIO_TOL:.0%}")
    v = dataclasses.replace(v, detail=(
        "Our 4-input generation is cheap (batched evaluation, ~0.1 s), so the fixed cost that dilutes the text's "
        "500-input cost is absent; with a full or partial start neat-python's reproduction of 250 genomes of "
        "250-500 connections dominates (bench). " + v.detail))
    tab = pd.DataFrame(rows)
    rep = "; ".join(f"{r.scheme} {r.initial_connection}: {r.s_per_gen_4:.3g} -> {r.s_per_gen_500:.3g} s "
                    f"(x{r.ratio_500_to_4:.3g})" for r in tab.itertuples())
    given = {s: "/".join(str(secs[s, n]) for n in (4, 100, 500)) for s in text_ratio}
    return claim_row(v, f"random {given['random']} s; combined {given['esn_combined']}; ESN-only "
                        f"{given['esn_only']} (other hardware)", rep), tab


def claim_rows(runs: pd.DataFrame, scale: str) -> tuple[list[dict], dict[str, pd.DataFrame]]:
    """Every claim row, plus the tables behind the claims (name -> DataFrame)."""
    rows = [random_slowdown(runs), unconnected_fewest(runs), combined_recovers(runs),
            combined_small(runs), esn_only_trend(runs), bipedal_order(runs, scale), reduction_fails(runs)]
    timing_row, ratio = generation_times(runs)
    rows.append(timing_row)
    cp = runs[runs.task == "cartpole"]
    per_cell = cp.groupby("condition").size()
    full = bool((cp.groupby("condition").size() >= 100).all()) and scale == "paper"
    rows.append({"claim_id": "setup", "original": "see quantity", "replicated": "as configured", "ci_95": "",
                 "n": f"{int(per_cell.min())}-{int(per_cell.max())} runs per CartPole condition",
                 "test": "configuration review", "p": math.nan, "effect": None,
                 "verdict": "replicated" if full else "partly",
                 "detail": "every value the text gives is in neat-cartpole.ini / neat-bipedal.ini; the keys it does "
                           "not give follow neat-python's example config (README.md); neat-python 2.0 instead of "
                           "0.92 (its crossover drops genes that would close a cycle); "
                           + ("100 runs per scenario." if full else
                              f"scale {scale}: fewer runs than the text's 100 per scenario (README.md).")})
    rows.append(figures_claim(STUDY, rows, "Figs 1-4", "figures/fig1_random_inputs, fig2_combined_inputs, "
                              "fig3_esn_only_inputs (+ fig3b_reservoir_sizes), fig4_bipedal (+ fig4b_bipedal_final)"))
    win = cp[cp.solved & (cp.scheme == "random")]
    test = (win.groupby(["n_inputs", "initial_connection"])
               .agg(winners=("seed", "size"), extra_inputs_used_mean=("extra_inputs_used", "mean"),
                    connections_mean=("connections", "mean"), test_mean=("test_mean", "mean"),
                    test_min=("test_mean", "min")).reset_index())
    return rows, {"generation_time_ratio": ratio, "test_of_winners": test}


def notes(runs: pd.DataFrame, scale: str) -> str:
    """The study's paragraph of the report."""
    cp = runs[runs.task == "cartpole"]
    return (f"Scale {scale}: {len(cp)} CartPole runs in {cp.condition.nunique()} conditions "
            f"({int(cp.censored.sum())} censored at their generation cap, counted at the cap in every "
            f"table, figure and rank test), {int((runs.task == 'bipedal').sum())} BipedalWalker runs. "
            f"Trials in which the neat-python spawn-count fix was needed: {int((runs.spawn_fixes > 0).sum())}; "
            f"complete extinctions (population reset): {int(runs.extinctions.sum())}. "
            "The BipedalWalker result at quick scale is a short-budget proxy (few runs, few generations, "
            "short episodes). Figures and tables: `paper/neat_esn_scaling/`. Assumptions, the equivalence "
            "margin and n per cell: `experiments/neat_esn_scaling/README.md`.")
