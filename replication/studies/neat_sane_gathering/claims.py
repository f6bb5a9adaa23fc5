"""Verdicts of ``neat_sane_gathering``: one row per row of its ``original.csv``.

Tests fixed before the data were seen (README.md):

* ``<method>_env<k>`` (the best team's efficiency, a maximum over the source's 20 runs): the
  maximum over our runs with a bootstrap 95% CI of the maximum; "replicated" if the source's
  value is in the CI or within 25% of ours, "partly" within 50% (``stats.verdict_number``'s rule).
* ``neat_beats_sane``: one-sided Mann-Whitney U of the runs' best scores, NEAT > SANE, per
  environment; Holm over the 3 environments (``stats.verdict_from_tests``).
* ``neat_more_consistent``: NEAT's runs lie closer to their median than SANE's (one-sided
  Mann-Whitney U of |best - median| per run, NEAT < SANE), per environment; Holm over 3.
* ``neat_converges_faster``: the convergence fraction (``convergence_fraction``) NEAT < SANE,
  one-sided Mann-Whitney per environment; Holm over 3.
* ``difficulty_order``: Jonckheere-Terpstra for a decreasing efficiency over environments
  1, 2, 3, per method; Holm over 2.
A compared sample with fewer than ``MIN_RUNS`` runs makes its part "not testable at this scale".
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from replication.analysis import stats as st
from replication.analysis.report import claim_row, figures_claim, original_number

STUDY = "neat_sane_gathering"
MIN_RUNS = 10
REL_TOL = 0.25
#: the best-team efficiencies of the source (original.csv), by (method, environment)
NUMBER_CLAIMS = tuple((m, e) for e in (1, 2, 3) for m in ("neat", "sane"))
NOT_TESTABLE = "not testable at this scale"
REPORT_SEED = 20150926  # seeds the bootstrap CIs of the report, one generator per claim (st.keyed_rng)


def _sample(runs: pd.DataFrame, method: str, env: int, col: str) -> np.ndarray:
    x = runs.loc[(runs.method == method) & (runs.environment == env), col].to_numpy(dtype=float)
    return x[~np.isnan(x)]


def _too_few(*samples: np.ndarray) -> str | None:
    small = [len(s) for s in samples if len(s) < MIN_RUNS]
    if small:
        return (f"not testable at this scale: {min(small)} usable runs in a compared cell, "
                f"fewer than {MIN_RUNS}")
    return None


def source_generations() -> int:
    """The generations of the source's runs (original.csv's setup): an end-of-run value needs
    runs this long."""
    return int(original_number(STUDY, "setup", "generations"))


def best_of_runs(claim_id: str, original: float, sample: np.ndarray,
                 generations: int | None = None) -> st.Verdict:
    """The source's best-of-runs value vs our maximum over runs and its bootstrap CI (drawn from
    the claim's own generator, ``st.keyed_rng(REPORT_SEED, claim_id)``).

    The source's value is reached after 250 generations: runs of fewer generations measure
    an earlier point of the curve, so the verdict is "not testable at this scale" (the value
    and its CI are still reported)."""
    test = "bootstrap 95% CI of the maximum over runs"
    source = source_generations()
    generations = source if generations is None else generations
    why = _too_few(sample)
    if why:
        return st.Verdict(claim_id, NOT_TESTABLE, test, math.nan, math.nan, None, f"n={len(sample)}", why)
    est = float(np.max(sample))
    lo, hi = st.bootstrap_ci(sample, np.max, rng=st.keyed_rng(REPORT_SEED, claim_id))
    verdict, dev = st.number_rule(original, est, lo, hi, REL_TOL)
    detail = (f"original {original:g}% vs replicated maximum {est:.3g}% [95% CI {lo:.3g}, {hi:.3g}], "
              f"median {np.median(sample):.3g}%; deviation from the source "
              f"{'inf' if not math.isfinite(dev) else f'{dev:+.0%}'} (tolerance {REL_TOL:.0%}).")
    if generations < source:
        tested, verdict = verdict, NOT_TESTABLE
        detail = (f"not testable at this scale: runs of {generations} generations (the source's value "
                  f"is after {source}, with longer episodes); would be '{tested}' "
                  f"by the rule. " + detail)
    return st.Verdict(claim_id, verdict, test, est, math.nan, dev if math.isfinite(dev) else None,
                      f"n={len(sample)}", detail, effect_name=st.DEVIATION)


def _holm(claim_id: str, parts: list[tuple[str, np.ndarray, np.ndarray, str]]) -> st.Verdict:
    """Directional Mann-Whitney parts (description, a, b, alternative) under Holm; parts
    without enough runs or with all-equal values leave the family and are named."""
    kept, dropped = [], []
    for desc, a, b, alt in parts:
        why = _too_few(a, b)
        if why is None and np.ptp(np.concatenate([a, b])) == 0:
            why = "all values equal"
        if why:
            dropped.append(f"{desc}: {why}")
            continue
        r = st.mann_whitney(a, b, alt)
        kept.append((f"{desc} (n={len(a)} vs {len(b)}, A12={r.a12:.2f})", r.p,
                     r.a12 > 0.5 if alt == "greater" else r.a12 < 0.5))
    if not kept:
        return st.Verdict(claim_id, NOT_TESTABLE, "Holm over one-sided Mann-Whitney U", math.nan,
                          math.nan, None, f"{len(parts)} parts", "; ".join(dropped))
    v = st.verdict_from_tests(claim_id, kept)
    if dropped:
        v = st.Verdict(v.claim_id, v.verdict, v.test, v.statistic, v.p, v.effect, v.n,
                       v.detail + " Left out: " + "; ".join(dropped) + ".")
    return v


def number_claims(runs: pd.DataFrame) -> list[dict]:
    """The six best-team efficiencies beside the source's."""
    rows = []
    gens = int(runs.generations.max()) if len(runs) else 0
    for method, env in NUMBER_CLAIMS:
        orig = original_number(STUDY, f"{method}_env{env}")
        x = _sample(runs, method, env, "efficiency")
        v = best_of_runs(f"{method}_env{env}", orig, x, gens)
        rep = f"max {np.max(x):.3g}%, median {np.median(x):.3g}% over {len(x)} runs" if len(x) else "no runs"
        ci = v.detail.split("[95% CI ")[1].split("]")[0] if "[95% CI " in v.detail else ""
        rows.append(claim_row(v, f"{orig:g}%", rep, f"[{ci}]" if ci else ""))
    return rows


def relation_claims(runs: pd.DataFrame) -> list[dict]:
    """NEAT > SANE, NEAT more consistent, NEAT faster, env1 > env2 > env3."""
    rows = []
    best = {(m, e): _sample(runs, m, e, "best") for m in ("neat", "sane") for e in (1, 2, 3)}
    v = _holm("neat_beats_sane", [(f"env{e} NEAT > SANE", best["neat", e], best["sane", e], "greater")
                                  for e in (1, 2, 3)])
    med = "; ".join(f"env{e} {np.median(best['neat', e]):.3g} vs {np.median(best['sane', e]):.3g}"
                    for e in (1, 2, 3) if len(best["neat", e]) and len(best["sane", e]))
    rows.append(claim_row(v, "NEAT > SANE in all three environments", f"median best NEAT vs SANE: {med}"))

    def spread(x: np.ndarray) -> np.ndarray:
        return np.abs(x - np.median(x)) if len(x) else x

    v = _holm("neat_more_consistent", [(f"env{e} |best - median| NEAT < SANE", spread(best["neat", e]),
                                        spread(best["sane", e]), "less") for e in (1, 2, 3)])
    gap = "; ".join(f"env{e} max-median NEAT {np.ptp([np.median(best['neat', e]), best['neat', e].max()]):.3g}, "
                    f"SANE {np.ptp([np.median(best['sane', e]), best['sane', e].max()]):.3g}"
                    for e in (1, 2, 3) if len(best["neat", e]) and len(best["sane", e]))
    rows.append(claim_row(v, "NEAT symmetric, small median-max gap; SANE positively skewed", gap))
    conv = {(m, e): _sample(runs, m, e, "convergence") for m in ("neat", "sane") for e in (1, 2, 3)}
    v = _holm("neat_converges_faster", [(f"env{e} convergence NEAT < SANE", conv["neat", e], conv["sane", e],
                                         "less") for e in (1, 2, 3)])
    cm = "; ".join(f"env{e} {np.median(conv['neat', e]):.2f} vs {np.median(conv['sane', e]):.2f}"
                   for e in (1, 2, 3) if len(conv["neat", e]) and len(conv["sane", e]))
    rows.append(claim_row(v, f"NEAT converges rapidly, SANE not by generation {source_generations()}",
                          f"median fraction of the run to reach 90% of the final best, NEAT vs SANE: {cm}"))
    rows.append(difficulty_claim(runs))
    return rows


def difficulty_claim(runs: pd.DataFrame) -> dict:
    """Efficiency decreasing over environments 1, 2, 3 for each method (JT, Holm over 2)."""
    parts, dropped, rep = [], [], []
    for m in ("neat", "sane"):
        groups = [_sample(runs, m, e, "efficiency") for e in (1, 2, 3)]
        why = _too_few(*groups)
        if why is None and np.ptp(np.concatenate(groups)) == 0:
            why = "all values equal"
        if why:
            dropped.append(f"{m}: {why}")
            continue
        r = st.trend_test(groups, [1, 2, 3], "decreasing")
        parts.append((f"{m} decreasing (tau={r.tau:.2f})", r.p, r.tau < 0))
        rep.append(f"{m} medians " + " > ".join(f"{np.median(g):.3g}" for g in groups))
    if parts:
        v = st.verdict_from_tests("difficulty_order", parts)
        if dropped:
            v = st.Verdict(v.claim_id, v.verdict, v.test, v.statistic, v.p, v.effect, v.n,
                           v.detail + " Left out: " + "; ".join(dropped) + ".")
    else:
        v = st.Verdict("difficulty_order", NOT_TESTABLE, "Jonckheere-Terpstra, Holm over methods",
                       math.nan, math.nan, None, "2 parts", "; ".join(dropped))
    return claim_row(v, "env1 > env2 > env3 for both methods", "; ".join(rep))


def setup_row() -> dict:
    """The configuration row (reviewed, not tested)."""
    return {"claim_id": "setup", "original": "see quantity", "replicated": "as configured (tables 1-4)",
            "ci_95": "", "n": "", "test": "configuration review", "p": float("nan"), "effect": None,
            "verdict": "partly",
            "detail": "objects, sensors, network sizes, NEAT (Table 3 mapped onto neat-python) and SANE "
                      "(Table 4) as given; the world is smaller (8 m arena, 4 robots) and episodes shorter "
                      "than the source's (its team size and episode length are not stated); neat-python "
                      "cannot express Encog's one-operator-per-child scheme or a 30% elite fraction "
                      "(README.md)"}


def figures_row(rows: list[dict], scale: str, runs: pd.DataFrame) -> dict:
    """The figures row: the verdicts of the claims Figs 10-11 show (Tables 1-4 are the setup)."""
    gens = int(runs.generations.max()) if len(runs) else 0
    return figures_claim(STUDY, rows, "Fig 10, Fig 11, Tables 1-4",
                         "fig10_convergence_env1, fig11_best, fig11_final_mean, tables table1-table4",
                         f"drawn at scale {scale} ({gens} generations per run, not {source_generations()}); "
                         "Fig. 10 shows the median and IQR over runs (the source does not say whether its "
                         "curves are one run or a mean); Tables 1-4 are the setup")


def all_claims(runs: pd.DataFrame, scale: str) -> list[dict]:
    """Every claim row of the study."""
    rows = number_claims(runs) + relation_claims(runs) + [setup_row()]
    return rows + [figures_row(rows, scale, runs)]
