"""Statistics used by every study's report: tests, effect sizes, CIs and claim verdicts.

Samples are 1-D array-likes; NaNs are dropped (except in the censored helpers). Randomness comes
only from an explicit ``numpy.random.Generator`` (or int seed). Empty samples raise a plain
``ValueError`` in the test functions; the ``verdict_*`` functions return "not testable at this scale".
Censored generations-to-solve: set unsolved runs to the cap and flag them. Mann-Whitney on such
data is conservative when both samples share the cap (the censored runs tie at the top and ties
only remove evidence); prefer :func:`logrank` when censoring is heavy or the caps differ.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats as st

ArrayLike = Sequence[float] | np.ndarray
Rng = np.random.Generator | int
VERDICTS = ("replicated", "partly", "not replicated", "differs by reconstruction",
            "not testable at this scale")
NOT_TESTABLE, DIFFERS = "not testable at this scale", "differs by reconstruction"
#: verdicts that say nothing for or against a claim: the run could not show it
UNDECIDED = (DIFFERS, NOT_TESTABLE)
#: names of the ``effect`` column's statistic (``Verdict.effect_name``, column ``effect_stat``)
DEVIATION = "relative deviation from the source, (replicated - original) / |original|"


def _sample(x: ArrayLike, name: str = "sample", allow_empty: bool = False) -> np.ndarray:
    arr = np.asarray(x, dtype=float).ravel()
    arr = arr[~np.isnan(arr)]
    if arr.size == 0 and not allow_empty:
        raise ValueError(f"{name} is empty (no non-NaN values)")
    return arr


def _rng(rng: Rng) -> np.random.Generator:
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, (int, np.integer)):
        return np.random.default_rng(int(rng))
    raise TypeError("rng must be a numpy Generator or an int seed")


def keyed_rng(seed: int, *key: str | int) -> np.random.Generator:
    """The generator of one named quantity of a report (a claim, a table cell, a part of a claim).

    ``seed`` is the study's report seed, ``key`` names the quantity, e.g.
    ``keyed_rng(2007, "start_error")`` or ``keyed_rng(20261212, "table_7_1", "pc=0.4")``. The
    generator is ``default_rng(SeedSequence(seed, spawn_key=words))``: a ``str`` part enters
    through a stable hash (the first 8 bytes of its sha256, little-endian, as
    ``trial.seed_sequence`` does; never Python's salted ``hash``), an ``int`` part (below 2**32) as
    itself. The key is a spawn key rather than more entropy words because ``SeedSequence([s, k])``
    equals ``SeedSequence([s, k, 0])``: a trailing 0 would not change the stream.

    Why: with one generator per quantity, a claim's resampling (bootstrap CI, permutation test,
    power simulation) depends only on its own data, not on how many draws the claims before it
    took, so a change to one claim's sample does not move the CIs of the others in the report.
    """
    def word(part: str | int) -> int:
        if isinstance(part, str):
            return int.from_bytes(hashlib.sha256(part.encode()).digest()[:8], "little")
        if isinstance(part, (int, np.integer)) and not isinstance(part, bool) and 0 <= part < 2**32:
            return int(part)
        raise TypeError(f"a key part must be a str or an int in [0, 2**32), got {part!r}")

    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise TypeError(f"the report seed must be a non-negative int, got {seed!r}")
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=tuple(map(word, key))))


# --------------------------------------------------------------------------- two samples
@dataclass(frozen=True)
class MWResult:
    u: float  # U1, the statistic of ``a``
    p: float
    a12: float
    n_a: int
    n_b: int


def a12(a: ArrayLike, b: ArrayLike) -> float:
    """Vargha-Delaney A12 = P(A > B) + 0.5 P(A = B) = U1 / (n_a n_b)."""
    x, y = _sample(a, "a"), _sample(b, "b")
    ranks = st.rankdata(np.concatenate([x, y]))
    u1 = ranks[: x.size].sum() - x.size * (x.size + 1) / 2
    return float(u1 / (x.size * y.size))


def mann_whitney(a: ArrayLike, b: ArrayLike, alternative: str = "two-sided") -> MWResult:
    """Mann-Whitney U (scipy) plus A12; ``"greater"`` means A > B; all-equal data give p = 1."""
    x, y = _sample(a, "a"), _sample(b, "b")
    res = st.mannwhitneyu(x, y, alternative=alternative)
    p = float(res.pvalue)
    if np.isnan(p) and np.ptp(np.concatenate([x, y])) == 0:
        p = 1.0
    return MWResult(float(res.statistic), p, a12(x, y), x.size, y.size)


def bootstrap_ci(x: ArrayLike, statistic: Callable = np.median, *, rng: Rng,
                 n_resamples: int = 9999, confidence: float = 0.95,
                 method: str = "BCa") -> tuple[float, float]:
    """Bootstrap CI of ``statistic`` via ``scipy.stats.bootstrap(..., rng=rng)``; never raises:
    n < 2 gives (nan, nan), all-equal gives (v, v), an undefined BCa falls back to percentile."""
    arr = _sample(x, allow_empty=True)
    if arr.size < 2:
        return (math.nan, math.nan)
    if np.ptp(arr) == 0:
        v = float(statistic(arr))
        return (v, v)
    gen = _rng(rng)
    for meth in dict.fromkeys([method, "percentile"]):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ci = st.bootstrap((arr,), statistic, n_resamples=n_resamples, rng=gen,
                              confidence_level=confidence, method=meth).confidence_interval
        if np.isfinite(ci.low) and np.isfinite(ci.high):
            break
    return (float(ci.low), float(ci.high))


def holm(pvalues: ArrayLike) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values, in input order; NaNs stay NaN and do not count in m."""
    p = np.asarray(pvalues, dtype=float).ravel()
    out = np.full(p.shape, np.nan)
    idx = np.flatnonzero(~np.isnan(p))
    order = idx[np.argsort(p[idx], kind="stable")]
    m = order.size
    adj = np.maximum.accumulate(p[order] * (m - np.arange(m)))
    out[order] = np.minimum(adj, 1.0)
    return out


# --------------------------------------------------------------------------- equivalence
@dataclass(frozen=True)
class TOSTResult:
    p: float  # max of the two one-sided p-values
    p_lower: float  # H0: shift <= -margin
    p_upper: float  # H0: shift >= +margin
    margin: float
    shift: float  # Hodges-Lehmann estimate of location(a) - location(b)
    ci: tuple[float, float]  # (1 - 2 alpha) CI of the shift, from the MWU inversion
    alpha: float
    equivalent: bool


def relative_margin(reference: ArrayLike, rel: float) -> float:
    """Equivalence margin relative to a reference sample: ``rel * median(reference)``."""
    m = rel * float(np.median(_sample(reference, "reference")))
    if not m > 0:
        raise ValueError(f"relative margin must be positive, got {m} (median 0 or rel <= 0?)")
    return m


def hodges_lehmann(a: ArrayLike, b: ArrayLike, confidence: float = 0.95
                   ) -> tuple[float, tuple[float, float]]:
    """HL shift (median of a_i - b_j) and its Moses CI (MWU inversion, normal approximation);
    the CI is (-inf, inf) when the samples are too small for the level."""
    x, y = _sample(a, "a"), _sample(b, "b")
    d = np.sort(np.subtract.outer(x, y).ravel())
    n = d.size
    z = st.norm.ppf(0.5 + confidence / 2)
    k = math.floor(n / 2 + 0.5 - z * math.sqrt(n * (x.size + y.size + 1) / 12))
    ci = (float(d[k - 1]), float(d[n - k])) if k >= 1 else (-math.inf, math.inf)
    return float(np.median(d)), ci


def tost_equivalence(a: ArrayLike, b: ArrayLike, margin: float | None = None, *,
                     rel_margin: float | None = None, alpha: float = 0.05) -> TOSTResult:
    """Rank TOST of |location(a) - location(b)| < margin on the original scale: one-sided MWUs
    of a + margin > b and a - margin < b, p = the larger one. Give ``margin`` (absolute) or
    ``rel_margin`` (margin = rel_margin * median(b), see :func:`relative_margin`)."""
    x, y = _sample(a, "a"), _sample(b, "b")
    if (margin is None) == (rel_margin is None):
        raise ValueError("give exactly one of margin or rel_margin")
    m = relative_margin(y, rel_margin) if margin is None else float(margin)
    if not m > 0:
        raise ValueError(f"margin must be positive, got {m}")
    p_lo = mann_whitney(x + m, y, "greater").p
    p_hi = mann_whitney(x - m, y, "less").p
    shift, ci = hodges_lehmann(x, y, 1 - 2 * alpha)
    p = max(p_lo, p_hi)
    return TOSTResult(p, p_lo, p_hi, m, shift, ci, alpha, p < alpha)


# --------------------------------------------------------------------------- trend
@dataclass(frozen=True)
class TrendResult:
    statistic: float  # Jonckheere-Terpstra J
    z: float
    p: float
    rho: float  # Spearman's rho of (x, values)
    tau: float  # Kendall's tau-b of (x, values)
    n: int
    method: str  # "exact" or "asymptotic"


def _jt_null_counts(sizes: Sequence[int]) -> np.ndarray:
    """Exact null counts of J (no ties): coefficients of the q-multinomial coefficient."""
    poly = np.array([1], dtype=object)
    m = 0
    for n in sizes:  # times q-binomial [m+n, n] = prod_i (1 - q^(m+i)) / (1 - q^i)
        for i in range(1, n + 1):
            new = np.concatenate([poly, np.zeros(m + i, dtype=object)])
            new[m + i:] -= poly
            for r in range(i):  # exact division by (1 - q^i)
                new[r::i] = np.cumsum(new[r::i])
            poly = new[: new.size - i]
        m += n
    return poly


def jonckheere_terpstra(groups: Sequence[ArrayLike], alternative: str = "increasing",
                        method: str = "auto") -> tuple[float, float, float, str]:
    """Jonckheere-Terpstra test over groups in the given order; returns (J, z, p, method).
    ``"auto"``: exact for untied data with N <= 100, else the normal approximation with the
    tie-corrected variance (Hollander & Wolfe), no continuity correction. Two-sided = 2 min p."""
    gs = [_sample(g, f"group {i}") for i, g in enumerate(groups)]
    if len(gs) < 2:
        raise ValueError("the trend test needs at least 2 groups")
    if alternative not in ("increasing", "decreasing", "two-sided"):
        raise ValueError(f"unknown alternative {alternative!r}")
    j = 0.0
    for i, gi in enumerate(gs):
        s = np.sort(gi)
        for gj in gs[i + 1:]:
            lt = np.searchsorted(s, gj, "left")
            j += lt.sum() + 0.5 * (np.searchsorted(s, gj, "right") - lt).sum()
    n = np.array([g.size for g in gs], dtype=float)
    pooled = np.concatenate(gs)
    t = np.unique(pooled, return_counts=True)[1].astype(float)
    N = n.sum()
    mean = (N**2 - (n**2).sum()) / 4
    var = (N * (N - 1) * (2 * N + 5) - (n * (n - 1) * (2 * n + 5)).sum()
           - (t * (t - 1) * (2 * t + 5)).sum()) / 72
    if N > 2:
        var += ((n * (n - 1) * (n - 2)).sum() * (t * (t - 1) * (t - 2)).sum()
                / (36 * N * (N - 1) * (N - 2)))
    var += (n * (n - 1)).sum() * (t * (t - 1)).sum() / (8 * N * (N - 1))
    z = (j - mean) / math.sqrt(var) if var > 0 else math.nan
    ties = bool((t > 1).any())
    if method == "auto":
        method = "exact" if not ties and N <= 100 else "asymptotic"
    if method == "exact":
        if ties:
            raise ValueError("the exact JT distribution is implemented for untied data only")
        counts = _jt_null_counts([int(k) for k in n])
        total = sum(counts)
        p_inc = float(sum(counts[int(round(j)):]) / total)
        p_dec = float(sum(counts[: int(round(j)) + 1]) / total)
    elif method == "asymptotic":
        p_inc, p_dec = (float(st.norm.sf(z)), float(st.norm.cdf(z))) if var > 0 else (1.0, 1.0)
    else:
        raise ValueError(f"unknown method {method!r}")
    p = {"increasing": p_inc, "decreasing": p_dec,
         "two-sided": min(1.0, 2 * min(p_inc, p_dec))}[alternative]
    return j, z, p, method


def trend_test(groups: Sequence[ArrayLike], x: Sequence[float],
               alternative: str = "increasing", method: str = "auto") -> TrendResult:
    """Monotone trend over the levels ``x`` (one group per level, sorted by x): Jonckheere-
    Terpstra, with Spearman's rho and Kendall's tau of (x, value) as effect sizes."""
    xs = np.asarray(x, dtype=float)
    if alternative not in ("increasing", "decreasing", "two-sided"):
        raise ValueError(f"unknown alternative {alternative!r}")
    if xs.size != len(groups):
        raise ValueError(f"{len(groups)} groups but {xs.size} x values")
    if np.unique(xs).size != xs.size:
        raise ValueError("x values must be distinct (merge groups that share a level)")
    order = np.argsort(xs)
    gs = [_sample(groups[i], f"group at x={xs[i]:g}") for i in order]
    j, z, p, meth = jonckheere_terpstra(gs, alternative, method)
    xv = np.concatenate([np.full(g.size, xs[i]) for g, i in zip(gs, order)])
    vals = np.concatenate(gs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rho = float(st.spearmanr(xv, vals).statistic)
        tau = float(st.kendalltau(xv, vals).statistic)
    return TrendResult(j, z, p, rho, tau, int(vals.size), meth)


# --------------------------------------------------------------------------- censored data
def censored_summary(values: ArrayLike, censored: ArrayLike, cap: float | None = None) -> dict:
    """Summary with censored runs counted at the cap (``cap`` overwrites them if given);
    ``median_is_lower_bound`` is True when at least half of the runs are censored."""
    v = np.asarray(values, dtype=float).ravel().copy()
    c = np.asarray(censored, dtype=bool).ravel()
    if v.size != c.size:
        raise ValueError(f"{v.size} values but {c.size} censoring flags")
    if cap is not None:
        v[c] = cap
    n, nc = int(v.size), int(c.sum())
    out = {"n": n, "n_censored": nc, "censored": nc > 0, "median_is_lower_bound": 2 * nc >= n > 0}
    keys = ("mean", "std", "min", "q25", "median", "q75", "max")
    if n == 0:
        return out | dict.fromkeys(keys, math.nan)
    q = np.percentile(v, [0, 25, 50, 75, 100])
    std = float(np.std(v, ddof=1)) if n > 1 else math.nan
    return out | dict(zip(keys, [float(v.mean()), std, *map(float, q)]))


def logrank(a: ArrayLike, a_censored: ArrayLike, b: ArrayLike, b_censored: ArrayLike,
            alternative: str = "two-sided") -> tuple[float, float]:
    """Log-rank test (``scipy.stats.logrank``) of right-censored samples; returns (z, p). The
    event is "solved": ``"greater"`` means a's solving rate is higher (a solves faster)."""
    def cd(v: ArrayLike, c: ArrayLike) -> st.CensoredData:
        v, c = np.asarray(v, dtype=float).ravel(), np.asarray(c, dtype=bool).ravel()
        if v.size == 0 or v.size != c.size:
            raise ValueError("each sample needs values and as many censoring flags")
        return st.CensoredData(uncensored=v[~c], right=v[c])
    res = st.logrank(cd(a, a_censored), cd(b, b_censored), alternative=alternative)
    return float(res.statistic), float(res.pvalue)


# --------------------------------------------------------------------------- verdicts
@dataclass(frozen=True)
class Verdict:
    claim_id: str
    verdict: str  # one of VERDICTS
    test: str
    statistic: float
    p: float
    effect: float | None  # A12, rho, relative deviation ...
    n: str
    detail: str  # one sentence: why
    #: the 95% CI the verdict was decided on, where it was decided on one (``verdict_number``):
    #: a row that shows the CI beside the verdict shows this one, not a second bootstrap
    ci: tuple[float, float] | None = None
    #: what ``effect`` is (column ``effect_stat``): "A12", "Kendall tau", :data:`DEVIATION` ...
    effect_name: str = ""


_CONST = "all values are equal (no variation, e.g. every run hit the cap)"


def combine_verdicts(verdicts: Sequence[str]) -> str:
    """One verdict from the verdicts of a claim's parts (parts the run could not show, "not
    testable at this scale" or "differs by reconstruction", left out): all replicated ->
    replicated; some replicated or partly -> partly; else not replicated. With no part left:
    "differs by reconstruction" if a part did, else "not testable at this scale"."""
    tested = [v for v in verdicts if v not in UNDECIDED]
    if not tested:
        return DIFFERS if DIFFERS in verdicts else NOT_TESTABLE
    if all(v == "replicated" for v in tested):
        return "replicated"
    return "partly" if any(v in ("replicated", "partly") for v in tested) else "not replicated"


def not_testable(claim_id: str, test: str, why: str, n: str = "") -> Verdict:
    """The verdict "not testable at this scale" of ``test``, saying ``why`` (no runs, too few
    runs, a constant sample): the claim is reported, not decided."""
    return Verdict(claim_id, "not testable at this scale", test, math.nan, math.nan, None, n, why)


#: the least a compared cell needs before a failed test says anything: runs, share censored
MIN_RUNS, MAX_CENSORED = 10, 0.2


def underpowered(cells: Mapping[str, tuple[int, int]], min_runs: int = MIN_RUNS,
                 max_censored: float = MAX_CENSORED) -> str:
    """Why cells ``{label: (runs, censored runs)}`` cannot show an effect ("" if they can):
    fewer than ``min_runs`` runs, or more than ``max_censored`` of them censored at the cap."""
    bad = [f"{label} n={n}" + (f", {k} censored" if k else "")
           for label, (n, k) in cells.items() if n < min_runs or k > max_censored * n]
    if not bad:
        return ""
    return (f"cells below >= {min_runs} runs with <= {max_censored:.0%} censored: " + "; ".join(bad))


def power_gate(v: Verdict, cells: Mapping[str, tuple[int, int]], *, always: bool = False,
               min_runs: int = MIN_RUNS, max_censored: float = MAX_CENSORED) -> Verdict:
    """A verdict that underpowered cells could not have reached becomes "not testable at this scale".

    A significant directional result stands: censored runs count at the cap, which only
    removes evidence, so the test was conservative. A result that is not significant, from cells
    with too few runs or too many censored, says nothing about the claim: "not testable", the
    reason and the test's own outcome in the detail. ``always`` (equivalence tests, where runs
    tied at a common cap look alike) gates every outcome.
    """
    why = underpowered(cells, min_runs, max_censored)
    if not why or v.verdict == "not testable at this scale" or (v.verdict == "replicated" and not always):
        return v
    return dataclasses.replace(v, verdict="not testable at this scale",
                               detail=f"{why} (at this scale the test gave: {v.verdict}; {v.detail})")


def _directional(p: float, side: bool, alpha: float, two_sided: bool) -> str:
    if p < alpha:
        return "replicated"
    return "partly" if side and not two_sided else "not replicated"


def verdict_from_tests(claim_id: str, parts: Sequence[tuple], alpha: float = 0.05) -> Verdict:
    """Combine parts ``(description, p or NaN, direction_ok[, testable])`` of one claim.

    Only the parts actually tested enter (a finite p and ``testable`` not False: a part gated out
    by its study, e.g. too few runs, is neither corrected for nor counted); Holm over those. A
    part counts if its Holm p < alpha and its direction is as claimed. All -> "replicated";
    some -> "partly"; none significant but every tested part pointing the claimed way ->
    "partly" too (as ``verdict_difference`` reads one such test: the direction holds, the
    significance was not reached, which at low power is no evidence against the claim); else
    "not replicated". No part tested -> "not testable at this scale"."""
    test = f"Holm over {len(parts)} parts"
    tested = [i for i, part in enumerate(parts)
              if np.isfinite(float(part[1])) and (len(part) < 4 or bool(part[3]))]
    if not tested:
        return not_testable(claim_id, test, "no part yielded a p-value", f"{len(parts)} parts")
    adj = np.full(len(parts), np.nan)
    adj[tested] = holm([float(parts[i][1]) for i in tested])
    ok = [bool(adj[i] < alpha and parts[i][2]) for i in tested]
    k, m = sum(ok), len(tested)
    all_side = all(bool(parts[i][2]) for i in tested)
    verdict = ("replicated" if k == m else "partly" if k or all_side else "not replicated")
    if m < len(parts):
        test = f"Holm over the {m} tested of {len(parts)} parts"

    def said(i: int) -> str:
        s, _, d = parts[i][:3]
        if i not in tested:
            return f"{s} (not tested, left out of the correction)"
        return f"{s} (p_holm={adj[i]:.3g}{'' if d else ', wrong direction'})"

    detail = f"{k}/{m} tested parts significant: " + "; ".join(said(i) for i in range(len(parts))) + "."
    if not k and all_side:
        detail += " Every tested part points the claimed way, none significantly."
    return Verdict(claim_id, verdict, test, float(k), float(np.nanmax(adj)), None,
                   f"{len(parts)} parts", detail)


def relative_deviation(original: float, estimate: float) -> float:
    """(estimate - original) / |original|: signed, relative to the source's value (0 vs 0 is 0,
    anything else vs 0 is +-inf)."""
    if original:
        return (estimate - original) / abs(original)
    return 0.0 if estimate == original else math.copysign(math.inf, estimate - original)


def number_rule(original: float, estimate: float, lo: float = math.nan, hi: float = math.nan,
                rel_tol: float = 0.25) -> tuple[str, float]:
    """The rule of every reported-number claim: (verdict, signed relative deviation from the
    source, :func:`relative_deviation`). "replicated" if the original lies in the CI [lo, hi]
    (none: NaN) or the replicated value lies within ``rel_tol`` of the original (relative to
    the original's magnitude), "partly" if within ``2 * rel_tol``, else "not replicated"."""
    dev = relative_deviation(original, estimate)
    verdict = ("replicated" if lo <= original <= hi or abs(dev) <= rel_tol
               else "partly" if abs(dev) <= 2 * rel_tol else "not replicated")
    return verdict, dev


def verdict_number(claim_id: str, original: float, sample: ArrayLike, rng: Rng,
                   rel_tol: float = 0.25, statistic: str = "median") -> Verdict:
    """A reported number vs the replicated median (or mean) and its 95% bootstrap CI, by
    :func:`number_rule`; the effect is the signed relative deviation from the source."""
    test = f"bootstrap 95% CI of the {statistic}"
    x = _sample(sample, allow_empty=True)
    if x.size == 0:
        return not_testable(claim_id, test, "the replicated sample is empty", "n=0")
    if statistic not in ("median", "mean"):
        raise ValueError(f"statistic must be 'median' or 'mean', got {statistic!r}")
    fn = np.median if statistic == "median" else np.mean
    est = float(fn(x))
    lo, hi = bootstrap_ci(x, fn, rng=rng)
    verdict, dev = number_rule(original, est, lo, hi, rel_tol)
    detail = (f"original {original:.4g} vs replicated {statistic} {est:.4g} "
              f"[95% CI {lo:.4g}, {hi:.4g}], deviation from the source {dev:+.0%} "
              f"(tolerance {rel_tol:.0%}).")
    return Verdict(claim_id, verdict, test, est, math.nan,
                   dev if math.isfinite(dev) else None, f"n={x.size}", detail, ci=(lo, hi),
                   effect_name=DEVIATION)


def verdict_difference(claim_id: str, a: ArrayLike, b: ArrayLike, alternative: str = "greater",
                       alpha: float = 0.05) -> Verdict:
    """"A > B" ("greater"), "A < B" ("less"), "A != B" ("two-sided") via Mann-Whitney + A12.
    Significant -> "replicated"; A12 on the claimed side of 0.5 but p >= alpha -> "partly"
    (one-sided only); else "not replicated"; empty or all-equal data -> "not testable at this scale"."""
    test = f"Mann-Whitney U ({alternative})"
    x, y = _sample(a, allow_empty=True), _sample(b, allow_empty=True)
    n = f"n={x.size} vs {y.size}"
    if x.size == 0 or y.size == 0:
        return not_testable(claim_id, test, "a sample is empty", n)
    if np.ptp(np.concatenate([x, y])) == 0:
        return not_testable(claim_id, test, _CONST, n)
    r = mann_whitney(x, y, alternative)
    side = {"greater": r.a12 > 0.5, "less": r.a12 < 0.5, "two-sided": r.a12 != 0.5}[alternative]
    verdict = _directional(r.p, side, alpha, alternative == "two-sided")
    detail = (f"A12={r.a12:.2f}, p={r.p:.3g} ({'significant' if r.p < alpha else 'not significant'}"
              f" at alpha={alpha}), direction {'as' if side else 'not as'} claimed.")
    return Verdict(claim_id, verdict, test, r.u, r.p, r.a12, n, detail, effect_name="A12")


def verdict_equivalence(claim_id: str, a: ArrayLike, b: ArrayLike, margin: float | None = None,
                        alpha: float = 0.05, *, rel_margin: float | None = None) -> Verdict:
    """"A is comparable to B" via the rank TOST: equivalence shown -> "replicated"; neither
    equivalent nor different (two-sided MWU p >= alpha) -> "partly"; else "not replicated"."""
    test = "rank TOST"
    x, y = _sample(a, allow_empty=True), _sample(b, allow_empty=True)
    n = f"n={x.size} vs {y.size}"
    if x.size == 0 or y.size == 0:
        return not_testable(claim_id, test, "a sample is empty", n)
    t = tost_equivalence(x, y, margin, rel_margin=rel_margin, alpha=alpha)
    mw = mann_whitney(x, y)
    verdict, why = (("replicated", "equivalence shown") if t.equivalent else
                    ("partly", "no significant difference, but equivalence not shown")
                    if mw.p >= alpha else
                    ("not replicated", f"significantly different (MWU p={mw.p:.3g})"))
    detail = (f"{why}: HL shift {t.shift:.4g} [{1 - 2 * alpha:.0%} CI {t.ci[0]:.4g}, "
              f"{t.ci[1]:.4g}] vs margin +/-{t.margin:.4g}, TOST p={t.p:.3g}, A12={mw.a12:.2f}.")
    return Verdict(claim_id, verdict, test, t.shift, t.p, mw.a12, n, detail, effect_name="A12")


def verdict_trend(claim_id: str, groups: Sequence[ArrayLike], x: Sequence[float],
                  alternative: str = "increasing", alpha: float = 0.05) -> Verdict:
    """Monotone-trend claim via Jonckheere-Terpstra (effect: Kendall's tau). Significant ->
    "replicated"; tau in the claimed direction but p >= alpha -> "partly" (one-sided only);
    else "not replicated"; < 2 non-empty groups or all-equal values -> "not testable at this scale"."""
    test = f"Jonckheere-Terpstra ({alternative})"
    gs = [_sample(g, allow_empty=True) for g in groups]
    n = "n=" + "/".join(str(g.size) for g in gs)
    keep = [i for i, g in enumerate(gs) if g.size]
    if len(keep) < 2:
        return not_testable(claim_id, test, "fewer than 2 non-empty groups", n)
    if np.ptp(np.concatenate(gs)) == 0:
        return not_testable(claim_id, test, _CONST, n)
    r = trend_test([gs[i] for i in keep], [x[i] for i in keep], alternative)
    side = {"increasing": r.tau > 0, "decreasing": r.tau < 0, "two-sided": r.tau != 0}[alternative]
    verdict = _directional(r.p, side, alpha, alternative == "two-sided")
    detail = (f"J={r.statistic:g}, p={r.p:.3g} ({r.method}), Kendall tau={r.tau:.2f}, "
              f"Spearman rho={r.rho:.2f}; trend {'as' if side else 'not as'} claimed.")
    return Verdict(claim_id, verdict, test, r.statistic, r.p, r.tau, n, detail,
                   effect_name="Kendall tau")
