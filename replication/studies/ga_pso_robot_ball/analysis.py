"""Analysis of ``ga_pso_robot_ball`` (MSc thesis "Particle swarm optimization of artificial neural
networks for autonomous robots"): Tables 7.1-7.3, Figs 7.3-7.4 and a verdict per source claim.

A trial's score is its champion's fitness (best F ever evaluated, the thesis's "best fitness").
Cells of Tables 7.1/7.2 are summarised by the mean over runs with a bootstrap CI. The absolute
numbers are only comparable at the paper scale (the thesis's budget), so below it those two rows
are claims about the order of the cells: Spearman's rho between the thesis's cells and ours (a
one-sided permutation test) and the rank of the thesis's best cell among ours (study README).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from replication.analysis import figures
from replication.analysis import stats as st
from replication.analysis.basis import diagnostics, diagnostics_table
from replication.analysis.report import (
    claim_row,
    claims_table,
    figures_claim,
    original_table,
    original_text,
    write_table,
)
from replication.atomic import atomic_write

STUDY = "ga_pso_robot_ball"


def _source_table(name: str) -> tuple[list[tuple[str, ...]], list[str]]:
    """A tuning table of the thesis (``experiments/ga_pso_robot_ball/original_<name>.csv``): its
    rows (two setting labels, as written, then the cells as floats) and its column labels."""
    table = original_table(STUDY, name)
    return ([(a, b, *map(float, cells)) for a, b, *cells in table.itertuples(index=False)],
            list(table.columns[2:]))


#: Table 7.1: rows (Pc, Pm, best fitness at N = GA_N), as in the thesis
GA_ROWS, _ga_columns = _source_table("table7_1")
GA_N = tuple(int(n) for n in _ga_columns)
#: Table 7.2: (C1, C2) -> best fitness at w = PSO_W, as in the thesis
_pso_rows, _pso_columns = _source_table("table7_2")
PSO_ROWS = {(c1, c2): tuple(cells) for c1, c2, *cells in _pso_rows}
PSO_W = tuple(_pso_columns)
HIDDEN = (2, 5, 10, 20, 30)
BANDS = {"small (<100 connections)": (2, 5), "medium (100-500)": (10, 20), "large (>500)": (30,)}
EQUIV_REL_MARGIN = 0.10  # "no clear winner": equivalent within +-10% of PSO's median
MIN_RUNS = 10
ALPHA = 0.05
TOP_SHARE = 0.25  # "near the top": the thesis's best cell within our top quarter of cells
N_PERMUTATIONS = 9999  # random pairings of the one-sided permutation test of rho
N_BOOTSTRAP = 2000  # resamples of the runs within each cell (rank of the thesis's best cell)
POWER_RUNS = (10, 20, 40, 80)  # runs per cell at which the power of the order rule is estimated
POWER_REPS = 1000
REPORT_SEED = 20261212  # seeds the report's resampling: one generator per claim part / cell (st.keyed_rng)
PROXY_CLAIMS = ("best_pso_setting", "best_ga_mutation", "pso_small_nets", "ga_medium_nets", "large_nets")


def _tag(v: str) -> str:
    return v.replace("0.", "0").replace("1/N^2", "invn2").replace(".", "")


def ga_cell(pc: str, pm: str, n: int) -> str:
    return f"ga_pc{_tag(pc)}_pm{_tag(pm)}_n{n}"


def pso_cell(c1: str, c2: str, w: str) -> str:
    return f"pso_c{_tag(c1)}_c{_tag(c2)}_w{_tag(w)}"


def _fit(results: dict, cond: str) -> np.ndarray:
    if cond not in results:
        return np.array([])
    return results[cond][0]["fitness"].to_numpy(dtype=float)


def _cell_rng(claim_id: str, cell: str) -> np.random.Generator:
    """The generator of one cell of a tuning table (``claim_id`` the table's claim, ``cell`` the
    cell's condition): the table's CI and the paper-scale verdict of the cell share it."""
    return st.keyed_rng(REPORT_SEED, claim_id, cell)


def _cell_names(table: pd.DataFrame) -> list[str]:
    """The conditions of the rows of Table 7.1 or 7.2 (as :func:`table_7_1`, :func:`table_7_2`)."""
    if "pc" in table:
        return [ga_cell(r.pc, r.pm, r.N) for r in table.itertuples()]
    return [pso_cell(r.c1, r.c2, r.w) for r in table.itertuples()]


def _ci(x: np.ndarray, rng: np.random.Generator) -> str:
    if x.size < 2:
        return ""
    lo, hi = st.bootstrap_ci(x, np.mean, rng=rng)
    return f"[{lo:.3g}, {hi:.3g}]"


def _tuning_table(results: dict, claim: str, cells: Iterable[tuple[dict, str, float]]) -> pd.DataFrame:
    """A tuning table cell by cell: for each (setting columns, condition, original) of ``cells``,
    the original beside the replicated mean best fitness and its CI (claim ``claim``'s stream)."""
    rows = []
    for setting, cell, o in cells:
        x = _fit(results, cell)
        rows.append({**setting, "original": o, "runs": x.size,
                     "mean": float(x.mean()) if x.size else np.nan,
                     "ci_95": _ci(x, _cell_rng(claim, cell))})
    return pd.DataFrame(rows)


def table_7_1(results: dict) -> pd.DataFrame:
    """Table 7.1 cell by cell: original beside the replicated mean best fitness and its CI."""
    return _tuning_table(results, "ga_tuning", (({"pc": pc, "pm": pm, "N": n}, ga_cell(pc, pm, n), o)
                                                for pc, pm, *orig in GA_ROWS
                                                for n, o in zip(GA_N, orig)))


def table_7_2(results: dict) -> pd.DataFrame:
    """Table 7.2 cell by cell (5 hidden units)."""
    return _tuning_table(results, "pso_tuning", (({"c1": c1, "c2": c2, "w": w}, pso_cell(c1, c2, w), o)
                                                 for (c1, c2), orig in PSO_ROWS.items()
                                                 for w, o in zip(PSO_W, orig)))


def table_7_3(results: dict) -> pd.DataFrame:
    """The comparison settings as run: the config's method parameters beside the trials' sizes."""
    from replication.config import read_study

    conds = read_study(STUDY)["conditions"]
    rows = []
    for h in HIDDEN:
        for method in ("ga", "pso"):
            cond = f"cmp_{method}_h{h}"
            if cond not in results:
                continue
            t, mp = results[cond][0], conds[cond]["method_params"]
            keys = ("pc", "pm", "elitism") if method == "ga" else ("c1", "c2", "inertia", "w_generations")
            rows.append({"method": method, "hidden": h, "connections": int(t.connections.iloc[0]),
                         # as configured (every comparison condition sets it); empty where a
                         # config leaves the method's default (algorithms/params.py), not repeated here
                         "pop_size": mp.get("pop_size"),
                         "settings": ", ".join(f"{k}={mp[k]}" for k in keys if k in mp),
                         "runs": len(t), "generations": int(t.generations.max()),
                         "evaluations": int(t.evaluations.max())})
    return pd.DataFrame(rows)


def best_so_far(logs: pd.DataFrame) -> pd.DataFrame:
    """Per trial and generation, the best fitness found so far (running max of ``best``)."""
    df = logs[["condition", "seed", "generation", "best"]].copy()
    df["best_so_far"] = df.groupby(["condition", "seed"])["best"].cummax()
    return df


def _band_sample(results: dict, method: str, hs: tuple[int, ...]) -> np.ndarray:
    return np.concatenate([_fit(results, f"cmp_{method}_h{h}") for h in hs] + [np.array([])])


def _at_generation(results: dict, method: str, hs: tuple[int, ...], frac: float) -> np.ndarray:
    """Best-so-far of each trial at ``frac`` of the generations run."""
    out = []
    for h in hs:
        cond = f"cmp_{method}_h{h}"
        if cond not in results or results[cond][1].empty:
            continue
        b = best_so_far(results[cond][1])
        g = int(np.floor(frac * b.generation.max()))
        out.append(b[b.generation == g].best_so_far.to_numpy(float))
    return np.concatenate(out) if out else np.array([])


def _too_few(claim_id: str, test: str, *samples: np.ndarray) -> st.Verdict | None:
    n = "n=" + " vs ".join(str(s.size) for s in samples)
    if min(s.size for s in samples) < MIN_RUNS:
        return st.Verdict(claim_id, "not testable at this scale", test, np.nan, np.nan, None, n,
                          f"not testable at this scale: fewer than {MIN_RUNS} runs in a compared cell")
    return None


@dataclass(frozen=True)
class RankOrder:
    """The order of a tuning table's cells: ours (mean best fitness per cell) against the thesis's."""
    rho: float  # Spearman's rho of (thesis's values, our cell means)
    p: float  # one-sided permutation p of rho > 0
    tau: float  # Kendall's tau-b, for information
    cells: int
    best: int  # index of the thesis's best cell
    rank: int  # its rank among our cell means (1 = highest)
    top: int  # ranks 1..top are our top quarter
    rank_ci: tuple[float, float]  # bootstrap 95% percentile interval of ``rank``
    top_share: float  # share of bootstrap resamples in which ``rank <= top``


def _rho_rows(rx: np.ndarray, ry: np.ndarray) -> np.ndarray:
    """Spearman's rho of the rank vector ``rx`` with each row of ``ry`` (Pearson's r of ranks)."""
    a = rx - rx.mean()
    b = ry - ry.mean(axis=-1, keepdims=True)
    return (b @ a) / np.sqrt((a @ a) * np.einsum("...i,...i->...", b, b))


def spearman_greater(x: np.ndarray, y: np.ndarray, rng: np.random.Generator,
                     n_permutations: int = N_PERMUTATIONS) -> tuple[float, float]:
    """Spearman's rho of (x, y) and its one-sided permutation p-value (H0: the pairing is
    exchangeable): p = (1 + #{rho* >= rho}) / (1 + n_permutations). Valid with ties in x."""
    rx, ry = stats.rankdata(x), stats.rankdata(y)
    rho = float(_rho_rows(rx, ry))
    null = _rho_rows(rx, rng.permuted(np.tile(ry, (n_permutations, 1)), axis=1))
    return rho, float((1 + np.sum(null >= rho - 1e-12)) / (1 + n_permutations))


def _rank_of(means: np.ndarray, best: int) -> np.ndarray:
    """Rank (1 = highest) of cell ``best`` in each row of ``means``; ties count in its favour."""
    return 1 + np.sum(means > means[..., best:best + 1], axis=-1)


def _bootstrap_means(samples: list[np.ndarray], rng: np.random.Generator, reps: int) -> np.ndarray:
    """(reps, cells) cell means of the runs resampled with replacement within each cell."""
    return np.stack([x[rng.integers(0, x.size, (reps, x.size))].mean(axis=1) for x in samples], axis=1)


def rank_order(original: np.ndarray, samples: list[np.ndarray], rng: np.random.Generator) -> RankOrder:
    """The order test of a tuning table (study README): rho with its permutation p, and where
    the thesis's best cell ranks among our cell means, with its bootstrap uncertainty."""
    original = np.asarray(original, dtype=float)
    means = np.array([x.mean() for x in samples])
    perm_rng, boot_rng = rng.spawn(2)
    rho, p = spearman_greater(original, means, perm_rng)
    best = int(np.argmax(original))
    top = math.ceil(TOP_SHARE * len(means))
    boot = _rank_of(_bootstrap_means(samples, boot_rng, N_BOOTSTRAP), best)
    lo, hi = np.quantile(boot, [0.025, 0.975], method="inverted_cdf")
    return RankOrder(rho, p, float(stats.kendalltau(original, means).statistic), len(means), best,
                     int(_rank_of(means, best)), top, (float(lo), float(hi)), float(np.mean(boot <= top)))


def rank_rule(rho: float, p: float, rank: int, top: int, alpha: float = ALPHA) -> str:
    """The verdict of a table's order: both parts (rho > 0 with p < alpha; the thesis's best cell
    ranked within our top ``top``) -> replicated, one -> partly, none -> not replicated."""
    k = int(rho > 0 and p < alpha) + int(rank <= top)
    return ("not replicated", "partly", "replicated")[k]


def verdict_rank_order(claim_id: str, r: RankOrder, label: str, alpha: float = ALPHA) -> st.Verdict:
    """A table's order claim as a verdict; ``label`` names the thesis's best cell."""
    return st.Verdict(
        claim_id, rank_rule(r.rho, r.p, r.rank, r.top, alpha),
        f"Spearman rho, one-sided permutation test ({N_PERMUTATIONS}); rank of the thesis's best cell",
        r.rho, r.p, r.rho, f"{r.cells} cells",
        f"rho={r.rho:.2f}, p={r.p:.3g} ({'significant' if r.p < alpha else 'not significant'} at "
        f"alpha={alpha}; Kendall tau-b {r.tau:.2f}); the thesis's best cell {label} ranks {r.rank}/{r.cells} "
        f"among ours (bootstrap 95% interval {r.rank_ci[0]:.0f}-{r.rank_ci[1]:.0f}, in our top {r.top} in "
        f"{r.top_share:.0%} of resamples), {'within' if r.rank <= r.top else 'outside'} our top quarter.")


def rank_power(original: np.ndarray, samples: list[np.ndarray], rng: np.random.Generator,
               runs: tuple[int, ...] = POWER_RUNS, reps: int = POWER_REPS,
               alpha: float = ALPHA) -> pd.DataFrame:
    """Power of the order rule if our true cell means were linear in the thesis's values.

    The alternative: true means sigma_b * z (z: the thesis's values standardised; sigma_b^2 our
    cell means' variance minus the within-cell part, at least 0); a simulated cell mean at k
    runs adds the mean of k resampled pooled within-cell residuals. Per k: the share of
    simulated tables with rho significant, with the best cell in the top quarter, and both.
    The plug-in sigma_b is optimistic when the cells hardly differ (a chance spread counts as
    real), so ``attrs["kruskal_p"]`` says whether our cells differ at all (Kruskal-Wallis).
    """
    original = np.asarray(original, dtype=float)
    n = np.array([x.size for x in samples])
    means = np.array([x.mean() for x in samples])
    resid = np.concatenate([(x - x.mean()) * math.sqrt(x.size / (x.size - 1)) for x in samples])
    var_b = max(float(np.var(means, ddof=1) - np.mean([x.var(ddof=1) / x.size for x in samples])), 0.0)
    z = (original - original.mean()) / original.std(ddof=1)
    rx, best, top = stats.rankdata(original), int(np.argmax(original)), math.ceil(TOP_SHARE * len(means))
    null_rng, sim_rng = rng.spawn(2)
    null = np.sort(_rho_rows(rx, null_rng.permuted(np.tile(np.arange(1.0, len(means) + 1), (N_PERMUTATIONS, 1)),
                                                   axis=1)))
    rows = []
    for k in runs:
        sim = math.sqrt(var_b) * z + resid[sim_rng.integers(0, resid.size, (reps, len(means), k))].mean(axis=2)
        rho = _rho_rows(rx, stats.rankdata(sim, axis=1))
        p = (1 + null.size - np.searchsorted(null, rho - 1e-12)) / (1 + null.size)
        sig, in_top = p < alpha, _rank_of(sim, best) <= top
        rows.append({"runs_per_cell": k, "p_rho_significant": float(sig.mean()),
                     "p_best_in_top_quarter": float(in_top.mean()), "p_replicated": float((sig & in_top).mean())})
    out = pd.DataFrame(rows)
    out.attrs.update(sd_between=math.sqrt(var_b), sd_within=float(resid.std()), runs=int(n.min()),
                     kruskal_p=float(stats.kruskal(*samples).pvalue))  # do our cells differ at all?
    return out


def _order(claim_id: str, table: pd.DataFrame, samples: list[np.ndarray]) -> st.Verdict:
    """The order verdict of a tuning table, or "not testable" with fewer than MIN_RUNS runs in a
    cell or equal cell means; its permutations and bootstrap draw from the claim's "order" generator."""
    test = f"Spearman rho, one-sided permutation test ({N_PERMUTATIONS}); rank of the thesis's best cell"
    runs = [x.size for x in samples]
    if min(runs) < MIN_RUNS:
        return st.not_testable(claim_id, test, f"not testable at this scale: fewer than {MIN_RUNS} runs in a "
                               f"cell (min {min(runs)})", f"{sum(r > 0 for r in runs)} cells")
    if np.ptp([x.mean() for x in samples]) == 0:
        return st.not_testable(claim_id, test, "not testable at this scale: every cell mean is equal",
                               f"{len(runs)} cells")
    r = rank_order(table.original.to_numpy(float), samples, st.keyed_rng(REPORT_SEED, claim_id, "order"))
    cols = list(table.columns[:3])
    label = f"({', '.join(cols)}) = ({', '.join(str(table.iloc[r.best][c]) for c in cols)})"
    return verdict_rank_order(claim_id, r, label)


def _table_claim(claim_id: str, table: pd.DataFrame, samples: list[np.ndarray], scale: str) -> dict:
    """One verdict for a whole table: the order of its cells (study README); at the paper scale
    the per-cell values against the originals, the order in the detail."""
    done = table.dropna(subset=["mean"])
    cells = "; ".join(f"{r.mean:.2f}" for r in done.itertuples())
    order = _order(claim_id, table, samples)
    replicated = (f"rho={order.effect:.2f}; cell means: {cells}" if order.effect is not None
                  else cells or "no runs")
    if scale != "paper" or done.empty:
        return claim_row(order, "see quantity", replicated)
    names = _cell_names(table)
    parts = [st.verdict_number(claim_id, table.original.iloc[i], samples[i], _cell_rng(claim_id, names[i]),
                               statistic="mean") for i in done.index]
    verdict = st.combine_verdicts([p.verdict for p in parts])
    k = sum(p.verdict == "replicated" for p in parts)
    v = st.Verdict(claim_id, verdict, "bootstrap 95% CI of the mean per cell", float(k), np.nan, None,
                   f"{len(parts)} cells", f"{k}/{len(parts)} cells replicated (25% tolerance). Order: "
                   f"{order.verdict}, {order.detail}")
    return claim_row(v, "see quantity", replicated)


def cell_samples(results: dict) -> tuple[dict, dict]:
    """Best fitness per run of every Table 7.1 cell (Pc, Pm, N) and Table 7.2 cell (C1, C2, w)."""
    return ({(pc, pm, n): _fit(results, ga_cell(pc, pm, n)) for pc, pm, *_ in GA_ROWS for n in GA_N},
            {(c1, c2, w): _fit(results, pso_cell(c1, c2, w)) for c1, c2 in PSO_ROWS for w in PSO_W})


def claims(results: dict, scale: str) -> tuple[list[dict], pd.DataFrame, pd.DataFrame]:
    """Every claim row of original.csv, plus Tables 7.1 and 7.2."""
    t1, t2 = table_7_1(results), table_7_2(results)
    ga_s, pso_s = cell_samples(results)
    rows = [_table_claim("ga_tuning", t1, list(ga_s.values()), scale),
            _table_claim("pso_tuning", t2, list(pso_s.values()), scale)]

    # best PSO setting: (0.5, 0.5, decay) above the other cells; decay above the constant w
    best = pso_s[("0.5", "0.5", "decay")]
    others = np.concatenate([v for k, v in pso_s.items() if k != ("0.5", "0.5", "decay")])
    decay = np.concatenate([pso_s[(c1, c2, "decay")] for c1, c2 in PSO_ROWS])
    const = np.concatenate([pso_s[(c1, c2, w)] for c1, c2 in PSO_ROWS for w in PSO_W[:3]])
    v = _too_few("best_pso_setting", "Mann-Whitney U parts", best, others) or st.verdict_from_tests(
        "best_pso_setting",
        [("(0.5,0.5,decay) > other cells", st.mann_whitney(best, others, "greater").p, st.a12(best, others) > 0.5),
         ("decay > constant w", st.mann_whitney(decay, const, "greater").p, st.a12(decay, const) > 0.5)])
    means = t2.dropna(subset=["mean"])
    top = means.loc[means["mean"].idxmax()] if len(means) else None
    rows.append(claim_row(v, original_text(STUDY, "best_pso_setting"),
                          f"best cell C1={top.c1}, C2={top.c2}, w={top.w} ({top['mean']:.2f})" if top is not None else "no runs"))

    # best GA Pm = 0.05; small nets prefer larger Pc, large nets Pc = 0.1
    def ga_pool(pred) -> np.ndarray:
        return np.concatenate([v for (pc, pm, n), v in ga_s.items() if pred(pc, pm, n)] + [np.array([])])
    pm05 = ga_pool(lambda pc, pm, n: pm == "0.05")
    pm_other = ga_pool(lambda pc, pm, n: pm != "0.05")
    small_hi = ga_pool(lambda pc, pm, n: n == 2 and pc != "0.1")
    small_lo = ga_pool(lambda pc, pm, n: n == 2 and pc == "0.1")
    large_lo = ga_pool(lambda pc, pm, n: n == 30 and pc == "0.1")
    large_hi = ga_pool(lambda pc, pm, n: n == 30 and pc != "0.1")
    v = _too_few("best_ga_mutation", "Mann-Whitney U parts", pm05, pm_other, small_hi, large_lo) or \
        st.verdict_from_tests("best_ga_mutation", [
            ("Pm=0.05 > other Pm", st.mann_whitney(pm05, pm_other, "greater").p, st.a12(pm05, pm_other) > 0.5),
            ("N=2: Pc>=0.5 > Pc=0.1", st.mann_whitney(small_hi, small_lo, "greater").p, st.a12(small_hi, small_lo) > 0.5),
            ("N=30: Pc=0.1 > Pc>=0.5", st.mann_whitney(large_lo, large_hi, "greater").p, st.a12(large_lo, large_hi) > 0.5)])
    rows.append(claim_row(v, original_text(STUDY, "best_ga_mutation"),
                          f"mean {pm05.mean():.2f} (Pm=0.05) vs {pm_other.mean():.2f}"
                          if pm05.size and pm_other.size else "no runs"))

    # Fig. 7.3 claims
    ga_b, pso_b = _band_sample(results, "ga", (2, 5)), _band_sample(results, "pso", (2, 5))
    v = _too_few("pso_small_nets", "Mann-Whitney U (greater)", pso_b, ga_b) or \
        st.verdict_difference("pso_small_nets", pso_b, ga_b, "greater")
    rows.append(claim_row(v, original_text(STUDY, "pso_small_nets"), _means(pso_b, ga_b, "PSO", "GA")))
    ga_e, pso_e = _at_generation(results, "ga", (10, 20), 0.25), _at_generation(results, "pso", (10, 20), 0.25)
    ga_m, pso_m = _band_sample(results, "ga", (10, 20)), _band_sample(results, "pso", (10, 20))
    v = _too_few("ga_medium_nets", "MWU early + TOST end", ga_e, pso_e, ga_m, pso_m)
    if v is None:
        early = st.verdict_difference("ga_medium_nets", ga_e, pso_e, "greater")
        end = st.verdict_equivalence("ga_medium_nets", pso_m, ga_m, rel_margin=EQUIV_REL_MARGIN)
        v = st.Verdict("ga_medium_nets", st.combine_verdicts([early.verdict, end.verdict]),
                       f"{early.test} at 1/4 of the run; {end.test} at the end", np.nan, end.p, early.effect,
                       early.n, f"early (GA > PSO): {early.verdict}, {early.detail} End (PSO ~ GA, margin "
                       f"{EQUIV_REL_MARGIN:.0%} of GA's median): {end.verdict}, {end.detail}")
    rows.append(claim_row(v, original_text(STUDY, "ga_medium_nets"),
                          f"at 1/4: {_means(ga_e, pso_e, 'GA', 'PSO')}; end: {_means(ga_m, pso_m, 'GA', 'PSO')}"))
    ga_l, pso_l = _band_sample(results, "ga", (30,)), _band_sample(results, "pso", (30,))
    v = _too_few("large_nets", "rank TOST", ga_l, pso_l) or \
        st.verdict_equivalence("large_nets", ga_l, pso_l, rel_margin=EQUIV_REL_MARGIN)
    rows.append(claim_row(v, original_text(STUDY, "large_nets"), _means(ga_l, pso_l, "GA", "PSO")))
    # chapter 8: "the GA is better at optimising larger networks" (networks of 20 and 30 neurons)
    ga_b, pso_b = _band_sample(results, "ga", (20, 30)), _band_sample(results, "pso", (20, 30))
    v = _too_few("ga_better_large_nets", "Mann-Whitney U (greater)", ga_b, pso_b) or \
        st.verdict_difference("ga_better_large_nets", ga_b, pso_b, "greater")
    rows.append(claim_row(v, original_text(STUDY, "ga_better_large_nets"), _means(ga_b, pso_b, "GA", "PSO")))

    # XOR
    solved = {m: results[f"xor_{m}"][0].solved.astype(bool).to_numpy() if f"xor_{m}" in results else np.array([], bool)
              for m in ("ga", "pso")}
    n = f"n={solved['ga'].size} vs {solved['pso'].size}"
    if min(s.size for s in solved.values()) == 0:
        v = st.Verdict("xor_check", "not testable at this scale", "solved fraction", np.nan, np.nan, None, n, "no XOR runs")
    else:
        rate = {m: float(s.mean()) for m, s in solved.items()}
        verdict = ("replicated" if min(rate.values()) >= 0.9 else
                   "partly" if min(rate.values()) > 0 else "not replicated")
        v = st.Verdict("xor_check", verdict, "solved fraction (>= 90% of runs each)", min(rate.values()),
                       np.nan, None, n, f"GA solved {rate['ga']:.0%}, PSO {rate['pso']:.0%} of runs "
                       "(every |error| < 0.5 on the four +-1 patterns)")
    rows.append(claim_row(v, original_text(STUDY, "xor_check"),
                          f"GA {solved['ga'].mean():.0%}, PSO {solved['pso'].mean():.0%}"
                          if all(s.size for s in solved.values()) else "no runs"))
    if scale != "paper":  # the orderings are tested, on a budget far below the thesis's
        for r in rows:
            if r["claim_id"] in PROXY_CLAIMS and r["verdict"] != "not testable at this scale":
                r["detail"] += f" ({scale}-scale proxy: short runs, see notes.md)"
    rows.append(claim_row(st.Verdict(
        "setup", "partly", "configuration review", np.nan, np.nan, None, "",
        "Table 7.3 settings as given (population 20, roulette, elitism 2, Pc/Pm per size, C1=C2=0.5, "
        "w 1.4->0.4, CTRNN ranges, 4 balls, Eqs. 7.1-7.4); the simulator's unstated constants, the "
        "operators' distributions, n, m and the arena are choices (study README)"),
        "see quantity", "as configured"))
    rows.append(figures_claim(STUDY, rows, "see quantity", "figures/fig7_3_best_fitness, fig7_4_small, "
                              "fig7_4_medium, fig7_4_large; tables/table7_1_ga_tuning, table7_2_pso_tuning, table7_3_settings",
                              "the source's figure images are lost (captions only): each figure is judged "
                              "by the claim it shows; Tables 7.1-7.2 are the claims ga_tuning and "
                              "pso_tuning, Table 7.3 the setup"))
    return rows, t1, t2


def _means(a: np.ndarray, b: np.ndarray, la: str, lb: str) -> str:
    if not (a.size and b.size):
        return "no runs"
    return f"{la} {a.mean():.2f} vs {lb} {b.mean():.2f}"


def order_power(results: dict, t1: pd.DataFrame, t2: pd.DataFrame) -> pd.DataFrame:
    """:func:`rank_power` of Tables 7.1 and 7.2 (empty if a cell has fewer than 2 runs); each
    table's simulation draws from its claim's "order_power" generator."""
    ga_s, pso_s = cell_samples(results)
    parts = []
    for name, cid, table, samples in (("table7_1", "ga_tuning", t1, list(ga_s.values())),
                                      ("table7_2", "pso_tuning", t2, list(pso_s.values()))):
        if min(x.size for x in samples) < 2:
            continue
        pw = rank_power(table.original.to_numpy(float), samples, st.keyed_rng(REPORT_SEED, cid, "order_power"))
        parts.append(pw.assign(table=name, sd_between=pw.attrs["sd_between"], sd_within=pw.attrs["sd_within"],
                               measured_runs=pw.attrs["runs"], cells_differ_p=pw.attrs["kruskal_p"]))
    if not parts:
        return pd.DataFrame()
    out = pd.concat(parts, ignore_index=True)
    return out[["table", "runs_per_cell", "p_rho_significant", "p_best_in_top_quarter", "p_replicated",
                "sd_between", "sd_within", "measured_runs", "cells_differ_p"]]


def analyse(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, paper: Path,
            results_dir: Path | None = None) -> None:
    """Write tables, figures, claims and notes into ``paper/ga_pso_robot_ball``."""
    out = Path(paper) / STUDY
    rows, t1, t2 = claims(results, scale)
    write_table(t1, out / "tables" / "table7_1_ga_tuning")
    write_table(t2, out / "tables" / "table7_2_pso_tuning")
    write_table(table_7_3(results), out / "tables" / "table7_3_settings")
    power = order_power(results, t1, t2)
    if len(power):
        write_table(power, out / "tables" / "tuning_order_power")
    final = pd.concat([pd.DataFrame({"method": m, "hidden": h, "fitness": _fit(results, f"cmp_{m}_h{h}")})
                       for h in HIDDEN for m in ("ga", "pso")])
    final["group"] = final.method.str.upper() + "\nH=" + final.hidden.astype(str)
    if len(final):
        figures.save(figures.distributions(final, "group", "fitness",
                                           title="Fig. 7.3: best fitness of GA and PSO per network size",
                                           ylabel="best fitness F"), out / "figures" / "fig7_3_best_fitness")
    cmp_logs = [results[c][1] for c in results if c.startswith("cmp_") and not results[c][1].empty]
    if cmp_logs:
        curves = best_so_far(pd.concat(cmp_logs))
        curves["method"] = curves.condition.str.split("_").str[1].str.upper()
        curves["hidden"] = curves.condition.str.extract(r"_h(\d+)$")[0].astype(int)
        for band, hs in BANDS.items():
            part = curves[curves.hidden.isin(hs)]
            if len(part):
                figures.save(figures.curves(part, "generation", "best_so_far", "method",
                                            title=f"Fig. 7.4: best fitness during evolution, {band}",
                                            ylabel="best fitness so far"),
                             out / "figures" / f"fig7_4_{band.split()[0]}")
    if len(power):  # the order rule's power at this run's runs per cell (rank_power)
        at_n = power[power.runs_per_cell == power.measured_runs].set_index("table").p_replicated
        for row in rows:
            table = {"ga_tuning": "table7_1", "pso_tuning": "table7_2"}.get(row["claim_id"])
            if table in at_n.index:
                row["power"] = float(at_n[table])
    write_table(diagnostics_table(diagnostics(STUDY, {})), out / "tables" / "diagnostics")
    claims_df = claims_table(STUDY, rows, scale)
    write_table(claims_df, out / "claims")
    logged = [c for c in results if "failures" in results[c][0]]
    nan = (f"{sum(int(f.get('nonfinite', 0)) for c in logged for f in results[c][0].failures if isinstance(f, dict)):d}"
           if logged else "not in the trial summaries")
    runs = {c: len(results[c][0]) for c in results}
    notes = (f"Scale {scale}: {len(runs)} conditions, {sum(runs.values())} trials (min {min(runs.values(), default=0)} "
             f"runs per condition). Score of a trial: the best F its method evaluated (a fresh snapshot matrix "
             f"every generation, so it is an optimistic, noisy maximum). Non-finite worlds (scored 0): {nan}.\n\n"
             "Why results can differ from the source: the quick scale runs 10-20 generations with 2 rows "
             "of 200-step snapshots instead of 300 generations with 4 rows of 2000-step snapshots, so "
             "absolute fitness is far lower and only orderings are compared; the PSO inertia decays from "
             "1.4 to 0.4 over the trial's own budget of generations, so a short run decays it in fewer, "
             "larger steps than the thesis's 300 generations; Jarsim's unstated constants (arena, balls, "
             "IR rays, receivers, touch radius, m) are ARSim defaults or documented choices "
             "(experiments/ga_pso_robot_ball/README.md).")
    if len(power):
        per = {t: g for t, g in power.groupby("table", sort=False)}
        notes += ("\n\nOrder of the tuning tables (ga_tuning, pso_tuning; study README): do our cells differ at "
                  "all? Kruskal-Wallis over the cells' runs: " + ", ".join(
                      f"{t} p={g.cells_differ_p.iloc[0]:.3g}" for t, g in per.items()) + ". Power of the order "
                  "rule (share of simulated tables giving replicated) if our cells' measured spread followed "
                  "the thesis's order, at " + "/".join(str(k) for k in POWER_RUNS) + " runs per cell: " + "; ".join(
                      f"{t} " + "/".join(f"{x:.0%}" for x in g.p_replicated) + f" (between-cell sd "
                      f"{g.sd_between.iloc[0]:.3g}, run-to-run sd {g.sd_within.iloc[0]:.3g})" for t, g in per.items())
                  + " (tables/tuning_order_power.csv).")
    atomic_write(out / "notes.md", notes + "\n")
