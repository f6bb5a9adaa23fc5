"""Analysis of ``neat_a1`` (Ono 2023): tables, figures and a verdict per source claim."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as sps

from replication.analysis import figures
from replication.analysis import stats as st
from replication.analysis.basis import diagnostics, diagnostics_table
from replication.analysis.report import claim_row, claims_table, original_number, original_values, write_table
from replication.atomic import atomic_write
from replication.config import EXPERIMENTS, read_study

STUDY = "neat_a1"
A1_CONDITIONS = ("a1_conservative", "a1_radical")
INPUT_NAMES = {-1: "cart position", -2: "cart velocity", -3: "pole angle", -4: "pole angular velocity"}
#: the budgets of the alpha sweep's conditions (this name, or it and a suffix): a calibration of the
#: unknown alpha, not a replication
CALIBRATION_BUDGET = "cartpole_calibration"
DESCRIBE = ["count", "mean", "std", "min", "25%", "50%", "75%", "max"]
REPORT_SEED = 20230310  # seeds the bootstrap CIs of the report, one generator per claim part (st.keyed_rng)
CALIBRATION_SEED = 20230311  # the alpha sweep's table: its own seed, one generator per cell


def source(claim_id: str, name: str) -> float:
    """A number the source gives in a row of original.csv (``original_numbers.csv``)."""
    return original_number(STUDY, claim_id, name)


def a1_hidden_claimed() -> int:
    """The source's best A1 networks have more than this many hidden nodes (Sec. 5.4)."""
    return int(source("a1_outcome", "hidden_more_than"))


def _output_bias(genome: dict) -> float:
    return next(n["bias"] for n in genome["nodes"] if n["key"] == 0)


def winners_table(trials: pd.DataFrame) -> pd.DataFrame:
    """Per trial: generations, nodes (num_n, as neat-python's genome.size), connections, bias."""
    return pd.DataFrame({
        "seed": trials.seed, "solved": trials.solved, "generations": trials.generations,
        "num_n": trials.nodes, "num_c": trials.connections,
        "bias": [_output_bias(c["genome"]) for c in trials.champion],
    })


def input_weights(trials: pd.DataFrame) -> pd.DataFrame:
    """Every enabled connection leaving an input pin in the winners (the source's Fig. 4 data)."""
    rows = [{"seed": t.seed, "input": c["in"], "input_name": INPUT_NAMES[c["in"]], "weight": c["weight"]}
            for t in trials.itertuples() for c in t.champion["genome"]["connections"]
            if c["enabled"] and c["in"] < 0]
    return pd.DataFrame(rows, columns=["seed", "input", "input_name", "weight"])


def describe(df: pd.DataFrame, cols: list[str], label: str) -> pd.DataFrame:
    """pandas ``describe`` as in the source's tables, one row per statistic."""
    out = df[cols].astype(float).describe().loc[DESCRIBE].reset_index(names="statistic")
    out.insert(0, "condition", label)
    return out


def _combine(claim_id: str, parts: list[st.Verdict]) -> st.Verdict:
    """One verdict from several numbers of one source row: all replicated -> replicated."""
    verdict = st.combine_verdicts([p.verdict for p in parts])
    detail = " / ".join(f"{p.test.split(':')[0]}: {p.verdict} ({p.detail})" for p in parts)
    return st.Verdict(claim_id, verdict, "; ".join(p.test for p in parts), float("nan"),
                      float("nan"), None, parts[0].n, detail)


def _ci(sample, rng: np.random.Generator, stat=np.mean) -> tuple[float, str]:
    lo, hi = st.bootstrap_ci(sample, stat, rng=rng)
    return float(stat(np.asarray(sample, float))), f"[{lo:.3g}, {hi:.3g}]"


#: the source's names of the four inputs, in its order (original_numbers.csv)
INPUT_KEYS = {-4: "pole_angular_velocity", -3: "pole_angle", -2: "cart_velocity", -1: "cart_position"}


def _input_connections(w: pd.DataFrame) -> dict[int, int]:
    """Connections from each input over all winners (one row of ``input_weights`` each)."""
    return {k: int((w.input == k).sum()) for k in INPUT_KEYS}


def discount_weights_claim(w_plain: pd.DataFrame, w_disc: pd.DataFrame, n_disc: int) -> dict:
    """Appendix E: with the cart-position discount the cart position gains weight (its share of
    the input connections rises over the plain fitness's: one-sided Fisher exact test of the
    connection counts), while both pole inputs keep larger mean weights than the cart position."""
    cid = "cartpole_discount_weights"
    plain, disc = _input_connections(w_plain), _input_connections(w_disc)
    table = [[disc[-1], sum(disc.values()) - disc[-1]], [plain[-1], sum(plain.values()) - plain[-1]]]
    p = float(sps.fisher_exact(table, alternative="greater").pvalue)
    means = w_disc.groupby("input").weight.mean()
    order_ok = bool(min(means.get(-4, np.nan), means.get(-3, np.nan)) > means.get(-1, np.nan))
    gained = p < 0.05
    verdict = "replicated" if gained and order_ok else "partly" if gained or order_ok else "not replicated"
    src = ", ".join(f"{source(cid, 'weight_' + k):g}" for k in INPUT_KEYS.values())
    src_c = " / ".join(f"{source(cid, 'connections_' + k):g}" for k in INPUT_KEYS.values())
    share = lambda c: c[-1] / max(sum(c.values()), 1)  # noqa: E731
    detail = (f"share of input connections from the cart position: discount {disc[-1]}/{sum(disc.values())} "
              f"({share(disc):.1%}) vs plain {plain[-1]}/{sum(plain.values())} ({share(plain):.1%}), one-sided "
              f"Fisher exact p={p:.3g}; mean weights in the discount's winners: "
              + ", ".join(f"{INPUT_NAMES[k]} {means.get(k, np.nan):.2f}" for k in INPUT_KEYS)
              + f"; both pole inputs above the cart position: {order_ok}.")
    return {"claim_id": cid, "original": f"mean weights {src}; connections {src_c}",
            "replicated": ", ".join(f"{means.get(k, np.nan):.2f}" for k in INPUT_KEYS) + "; connections "
                          + " / ".join(str(disc[k]) for k in INPUT_KEYS),
            "ci_95": "", "n": f"{n_disc} winners", "test": "one-sided Fisher exact test (cart-position share of connections)",
            "p": p, "effect": None, "verdict": verdict, "detail": detail}


def cartpole_claims(plain: pd.DataFrame, disc: pd.DataFrame, w_plain: pd.DataFrame,
                    w_disc: pd.DataFrame) -> list[dict]:
    """Verdicts of the CartPole rows of the source. Each part (claim, column) draws its CI from its
    own generator, the same for the verdict and the CI column."""
    rows = []
    for cid, df in (("cartpole_plain", plain), ("cartpole_discount", disc)):
        orig = tuple(source(cid, f"{col}_mean") for col in ("generations", "num_n", "num_c"))
        parts = [st.verdict_number(cid, o, df[col], st.keyed_rng(REPORT_SEED, cid, col), statistic="mean")
                 for o, col in zip(orig, ("generations", "num_n", "num_c"))]
        parts = [st.Verdict(p.claim_id, p.verdict, f"{col} mean: " + p.test, p.statistic, p.p,
                            p.effect, p.n, p.detail) for p, col in zip(parts, ("generations", "num_n", "num_c"))]
        est = [_ci(df[c], st.keyed_rng(REPORT_SEED, cid, c)) for c in ("generations", "num_n", "num_c")]
        v = _combine(cid, parts)
        if parts[0].verdict == "not replicated":  # generations is the row's headline number
            v = st.Verdict(v.claim_id, "not replicated", v.test, v.statistic, v.p, v.effect, v.n,
                           "generations (the headline number) not replicated; " + v.detail)
        censored = int((~df.solved).sum())
        rep = "; ".join(f"{c} mean {e[0]:.3g}" for c, e in zip(("generations", "num_n", "num_c"), est))
        rows.append(claim_row(v, f"generations mean {orig[0]}, num_n {orig[1]}, num_c {orig[2]}",
                         rep + f" ({censored} of {len(df)} runs censored at the cap)",
                         "; ".join(e[1] for e in est)))
    # Fig. 4 / Appendix D: pole angular velocity and pole angle carry the largest mean weights;
    # the cart position is used by few connections: the Appendix's counts (173 / 121 / 88 / 10
    # for the four inputs over 150 winners) count connections, not winners
    counts = _input_connections(w_plain)
    src_counts = {k: int(source("cartpole_plain_weights", f"connections_{name}")) for k, name in INPUT_KEYS.items()}
    n_conn, src_conn = int(sum(counts.values())), sum(src_counts.values())
    n = len(plain)
    bt = sps.binomtest(counts[-1], n_conn, src_counts[-1] / src_conn)
    ci = bt.proportion_ci()
    means = w_plain.groupby("input").weight.mean()
    order_ok = bool(min(means.get(-4, np.nan), means.get(-3, np.nan)) >
                    max(means.get(-2, np.nan), means.get(-1, np.nan)))
    verdict = ("replicated" if bt.pvalue >= 0.05 and order_ok else
               "partly" if (bt.pvalue >= 0.05 or order_ok) else "not replicated")
    detail = ("mean input weights: " + ", ".join(f"{INPUT_NAMES[k]} {means.get(k, np.nan):.2f}" for k in (-4, -3, -2, -1))
              + f"; pole inputs above cart inputs: {order_ok}; connections from each input (pole angular "
              "velocity, pole angle, cart velocity, cart position) " + " / ".join(str(counts[k]) for k in INPUT_KEYS)
              + " vs the source's " + " / ".join(str(src_counts[k]) for k in INPUT_KEYS)
              + f"; share from the cart position {counts[-1]}/{n_conn} vs {src_counts[-1]}/{src_conn} "
              f"(binomial test p={bt.pvalue:.3g})")
    src_w = ", ".join(str(source("cartpole_plain_weights", f"weight_{k}")) for k in INPUT_KEYS.values())
    rows.append({"claim_id": "cartpole_plain_weights",
                 "original": f"{src_w}; cart position {src_counts[-1]} of {src_conn} input connections",
                 "replicated": f"{means.get(-4, np.nan):.2f}, {means.get(-3, np.nan):.2f}, {means.get(-2, np.nan):.2f}, "
                               f"{means.get(-1, np.nan):.2f}; cart position {counts[-1]} of {n_conn} input connections",
                 "ci_95": f"share [{ci.low:.3f}, {ci.high:.3f}]", "n": f"{n} winners", "test": "exact binomial test",
                 "p": bt.pvalue, "effect": None, "verdict": verdict, "detail": detail})
    rows.append(discount_weights_claim(w_plain, w_disc, len(disc)))
    # "far more generations" (212 vs 10): significant AND a large effect (A12 >= 0.71, the
    # Vargha-Delaney threshold of a large effect); significant but smaller -> partly
    v = st.verdict_difference("discount_harder", disc.generations, plain.generations, "greater")
    if v.verdict == "replicated" and v.effect is not None and v.effect < 0.71:
        v = st.Verdict(v.claim_id, "partly", v.test, v.statistic, v.p, v.effect, v.n,
                       v.detail + f" Effect below a large one (A12 {v.effect:.2f} < 0.71): "
                       "harder, but not 'far more generations'.")
    ratio = disc.generations.median() / plain.generations.median()
    src_d, src_p = source("cartpole_discount", "generations_mean"), source("cartpole_plain", "generations_mean")
    rows.append(claim_row(v, f"discount >> plain ({src_d:.0f} vs {src_p:.0f} generations, "
                             f"ratio {src_d / src_p:.0f})",
                     f"median {disc.generations.median():.3g} vs {plain.generations.median():.3g} (ratio {ratio:.2g})"))
    # minimal nets: most winners have no hidden node; cart position is the least used input
    no_hidden = int((plain.num_n == 1).sum())
    bt2 = sps.binomtest(no_hidden, n, 0.5, alternative="greater")
    use = w_plain.groupby("input").seed.nunique().reindex([-4, -3, -2, -1], fill_value=0)
    least = bool(use[-1] == use.min())
    verdict = ("replicated" if bt2.pvalue < 0.05 and least else
               "partly" if (bt2.pvalue < 0.05 or least) else "not replicated")
    rows.append({"claim_id": "cartpole_minimal", "original": "often no hidden nodes; cart position least used",
                 "replicated": f"{no_hidden}/{n} winners without hidden nodes; winners using each input: "
                               + ", ".join(f"{INPUT_NAMES[k]} {use[k]}" for k in use.index),
                 "ci_95": "", "n": str(n), "test": "one-sided binomial test (share without hidden > 0.5)",
                 "p": bt2.pvalue, "effect": None, "verdict": verdict,
                 "detail": f"cart position least used: {least}"})
    return rows


def _ini_int(ini: str, section: str, key: str) -> int:
    import configparser

    parser = configparser.ConfigParser(interpolation=None)
    parser.read(EXPERIMENTS / STUDY / ini)
    return int(parser.get(section, key))


def a1_generations_needed() -> tuple[int, str]:
    """The fewest generations in which the A1 claim's effects can appear at all, and why.

    Extinction of a stagnating species needs ``max_stagnation`` + 1 generations without
    improvement (neat-python's ``DefaultStagnation``); a genome gains at most one node per
    generation of descent (one add-node draw per ``mutate``), so > 30 hidden nodes needs > 30.
    """
    raw = read_study(STUDY)["conditions"]
    stag = max(_ini_int(raw[c]["method_params"]["ini"], "DefaultStagnation", "max_stagnation")
               for c in A1_CONDITIONS)
    hidden = a1_hidden_claimed()
    need = max(stag + 1, hidden + 1)
    return need, (f"extinction needs > max_stagnation = {stag} generations without improvement, and "
                  f"> {hidden} hidden nodes need > {hidden} generations (at most "
                  f"one new node per generation of descent)")


def a1_cost_table(results_dir: Path | None, scale: str) -> pd.DataFrame:
    """Measured seconds per A1 generation at this scale, and the paper scale's core-hours.

    The paper estimate scales the measured generation by the episode length (evaluation
    dominates): an upper bound, since reproduction does not grow with the episode.
    """
    raw = read_study(STUDY)
    rows = []
    for c in A1_CONDITIONS:
        here = raw["budgets"][scale][raw["conditions"][c]["budget"]]
        paper = raw["budgets"]["paper"][raw["conditions"][c]["budget"]]
        files = sorted((Path(results_dir) / c).glob("seed_*.timing.csv")) if results_dir else []
        secs = float(pd.concat([pd.read_csv(f) for f in files]).wall_seconds.mean()) if files else np.nan
        per_paper_gen = secs * paper["max_steps"] / here["max_steps"]
        rows.append({"condition": c, "scale": scale, "generations": here["max_generations"],
                     "max_steps": here["max_steps"], "s_per_generation": secs,
                     "paper_runs": paper["runs"], "paper_generations": paper["max_generations"],
                     "paper_max_steps": paper["max_steps"],
                     "paper_core_hours_at_most": paper["runs"] * paper["max_generations"] * per_paper_gen / 3600})
    return pd.DataFrame(rows)


def a1_claims(trials: dict[str, pd.DataFrame], logs: pd.DataFrame, scale: str) -> list[dict]:
    """Verdict of the A1 outcome: radical beats conservative; the size of the best nets.

    Below the generations the claim's effects need (``a1_generations_needed``) the runs cannot
    show them: "not testable at this scale", with the test's outcome in the detail.
    """
    cons, rad = trials["a1_conservative"], trials["a1_radical"]
    better = st.verdict_difference("a1_outcome", rad.fitness, cons.fitness, "greater")
    bigger = st.verdict_difference("a1_outcome", rad.hidden, cons.hidden, "greater")
    hidden = a1_hidden_claimed()
    c_lo, c_hi = (int(source("a1_outcome", f"connections_{k}")) for k in ("low", "high"))
    size_ok = bool((rad.hidden > hidden).any() and (rad.connections >= c_lo).any())
    parts = [better, bigger]
    verdict = _combine("a1_outcome", parts).verdict
    if verdict == "replicated" and not size_ok:
        verdict = "partly"
    detail = (f"best fitness radical vs conservative: {better.verdict} (p={better.p:.3g}, A12={better.effect}); "
              f"hidden nodes radical vs conservative: {bigger.verdict} (p={bigger.p:.3g}); "
              f"best nets >{hidden} hidden and >={c_lo} connections reached: {size_ok} "
              f"(max hidden {int(rad.hidden.max())}, max connections {int(rad.connections.max())}; "
              f"{int(logs.generation.max()) + 1} generations at scale {scale}); "
              f"extinctions conservative {int(cons.extinctions.sum())}, radical {int(rad.extinctions.sum())}")
    need, why = a1_generations_needed()
    ran = int(logs.generation.max()) + 1
    if ran < need:
        detail = (f"runs of {ran} generations cannot show it: {why}; measured seconds per generation and "
                  f"the paper scale's core-hours in tables/a1_cost. At this scale the test gave: {verdict}; "
                  + detail)
        verdict = "not testable at this scale"
    return [{"claim_id": "a1_outcome",
             "original": f"conservative fails; radical improves slowly; >{hidden} hidden, ~{c_lo}-{c_hi} connections",
             "replicated": f"best fitness median {rad.fitness.median():.3g} (radical) vs {cons.fitness.median():.3g} "
                           f"(conservative); hidden median {rad.hidden.median():.3g} vs {cons.hidden.median():.3g}",
             "ci_95": "", "n": f"{len(rad)} vs {len(cons)}", "test": "one-sided Mann-Whitney U (fitness; hidden nodes)",
             "p": better.p, "effect": better.effect, "verdict": verdict, "detail": detail}]


def calibration_conditions() -> dict[str, float]:
    """The alpha sweep: condition name -> alpha, in config order (conditions of the
    CALIBRATION_BUDGET budgets)."""
    raw = read_study(STUDY)["conditions"]
    return {n: float(c["task_params"]["alpha"]) for n, c in raw.items()
            if c["budget"].startswith(CALIBRATION_BUDGET)}


def source_discount_mean() -> float:
    """The source's mean generations with the discount (original.csv, row cartpole_discount)."""
    orig = original_values(STUDY).set_index("claim_id")
    text = orig.loc["cartpole_discount", "quantity"]
    found = re.search(r"generations mean ([0-9.]+)", text)
    if found is None:
        raise ValueError(f"{EXPERIMENTS / STUDY / 'original.csv'}: cartpole_discount: no 'generations mean' "
                         f"in {text!r}")
    return float(found.group(1))


def calibration_table(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str) -> pd.DataFrame:
    """Generations to solve per alpha of the sweep, censored runs counted at the cap."""
    raw = read_study(STUDY)
    source = source_discount_mean()
    rows = []
    for name, alpha in calibration_conditions().items():
        cap = raw["budgets"][scale][raw["conditions"][name]["budget"]]["max_generations"]
        t = results[name][0]
        s = st.censored_summary(t.generations, ~t.solved.astype(bool), cap)
        gens = np.where(t.solved.astype(bool), t.generations, cap).astype(float)
        lo, hi = st.bootstrap_ci(gens, np.mean, rng=st.keyed_rng(CALIBRATION_SEED, name))
        rows.append({"condition": name, "alpha": alpha, "runs": s["n"], "censored": s["n_censored"],
                     "cap": cap, "generations_mean": s["mean"], "ci_95_low": lo, "ci_95_high": hi,
                     "median": s["median"], "q25": s["q25"], "q75": s["q75"], "max": s["max"],
                     "source_mean": source})
    return pd.DataFrame(rows)


def calibration_range(table: pd.DataFrame) -> str:
    """Which alphas would give the source's mean: CIs that hold it, else where the means cross it.

    A cell with censored runs has a mean that is a lower bound (runs counted at the cap)."""
    source = float(table.source_mean.iloc[0])
    t = table.sort_values("alpha").reset_index(drop=True)
    hold = t[(t.ci_95_low <= source) & (source <= t.ci_95_high)]
    if len(hold):
        return ("the source's mean lies inside the 95% CI of the mean at alpha = "
                + ", ".join(f"{a:g}" for a in hold.alpha))
    above = t.index[t.generations_mean > source]
    if len(above) and above[0] > 0:
        a0, a1 = t.alpha[above[0] - 1], t.alpha[above[0]]
        return f"alpha between {a0:g} and {a1:g} (the means cross the source's there)"
    if len(above):
        return (f"an alpha below {t.alpha[0]:g}: every alpha of the sweep needs more generations "
                f"(smallest mean {t.generations_mean.min():.3g})")
    capped = t.index[t.censored > 0]
    if len(capped):
        r = t.loc[capped[0]]
        return (f"none of the sweep's means reaches it; from alpha = {r.alpha:g} on, runs hit the cap "
                f"({int(r.censored)}/{int(r.runs)} censored at {int(r.cap)}), so the means there are lower "
                f"bounds: alpha >= {r.alpha:g} might, with a higher cap, or nothing here does")
    return (f"an alpha above {t.alpha.iloc[-1]:g}, if any: every alpha of the sweep needs fewer generations "
            f"(largest mean {t.generations_mean.max():.3g})")


def calibration(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, out: Path) -> None:
    """The alpha sweep: table, figure and ``calibration.md`` (a calibration, not a replication)."""
    table = calibration_table(results, scale)
    write_table(table, out / "tables" / "alpha_calibration")
    names = calibration_conditions()
    runs = pd.concat([results[n][0].assign(alpha=f"{a:g}") for n, a in names.items()])
    cap = int(table.cap.iloc[0])
    runs["generations"] = np.where(runs.solved.astype(bool), runs.generations, cap)
    source = float(table.source_mean.iloc[0])
    order = [f"{a:g}" for a in names.values()]
    fig = figures.distributions(runs, "alpha", "generations", order=order, log=True,
                                title="Calibration, not replication: generations to solve vs alpha "
                                      f"(cap {cap})",
                                ylabel="generations to solve")
    ax = fig.axes[0]
    ax.axhline(source, color="black", linestyle="--", linewidth=1, label=f"Ono 2023: mean {source:g}")
    ax.scatter(range(1, len(order) + 1), table.generations_mean, marker="D", color="black", s=12,
               zorder=5, label="mean here")
    for i, r in enumerate(table.itertuples(), start=1):
        if r.censored:
            ax.annotate(f"{r.censored}/{r.runs} cens.", (i, cap), ha="center", va="bottom", fontsize=6)
    ax.set_xlabel("alpha (weight of the cart-position discount)")
    ax.set_ylim(top=2 * max(source, cap))
    ax.legend(loc="upper left", fontsize=7)
    figures.save(fig, out / "figures" / "alpha_calibration")
    cells = "; ".join(f"alpha {r.alpha:g}: mean {r.generations_mean:.3g} [{r.ci_95_low:.3g}, {r.ci_95_high:.3g}], "
                      f"median {r.median:g}, {r.censored}/{r.runs} censored" for r in table.itertuples())
    n_runs = (f"{int(table.runs.iloc[0])} runs each" if table.runs.nunique() == 1 else
              "runs " + ", ".join(f"{int(n)}" for n in table.runs))
    text = (f"**Calibration of the unknown alpha (not a replication):** the source does not give the weight "
            f"alpha of its cart-position discount, and reports a mean of {source:g} generations. A sweep "
            f"of alpha ({', '.join(order)}; {n_runs}, cap {cap}, censored runs "
            f"counted at the cap) gives: {cells}. Which alpha would match the source's mean: "
            f"{calibration_range(table)}. The verdicts stay on the alpha set beforehand (0.1, with 0.01 as "
            "sensitivity). Table: `tables/alpha_calibration`; figure: `figures/alpha_calibration`.")
    atomic_write(out / "calibration.md", text + "\n")


def pipeline_figure(check: pd.DataFrame, out: Path) -> None:
    """Batched vs serial pipeline: generations to solve per seed, table and figure."""
    write_table(check, out / "tables" / "batched_vs_serial")
    figures.save(figures.distributions(check, "pipeline", "generations", order=["batched", "serial"],
                                       title="CartPole generations to solve: batched vs neat-python serial loop"),
                 out / "figures" / "batched_vs_serial")


def analyse(results: dict[str, tuple[pd.DataFrame, pd.DataFrame]], scale: str, paper: Path,
            results_dir: Path | None = None) -> None:
    """Write tables, figures and claims of the study into ``paper/neat_a1``."""
    out = Path(paper) / STUDY
    check = None if results_dir is None else Path(results_dir) / "batched_vs_serial.csv"
    if check is not None and check.is_file():
        pipeline_figure(pd.read_csv(check, keep_default_na=False), out)
    plain = winners_table(results["cartpole_plain"][0])
    disc = winners_table(results["cartpole_discount"][0])
    disc_small = winners_table(results["cartpole_discount_small"][0])
    w_plain = input_weights(results["cartpole_plain"][0])
    w_disc = input_weights(results["cartpole_discount"][0])
    w_small = input_weights(results["cartpole_discount_small"][0])
    per_trial = pd.concat([
        t.assign(condition=c, uses_cart_position=t.seed.isin(w.loc[w.input == -1, "seed"]))
        for c, t, w in (("cartpole_plain", plain, w_plain), ("cartpole_discount", disc, w_disc),
                        ("cartpole_discount_small", disc_small, w_small))])
    write_table(per_trial[["condition", "seed", "solved", "generations", "num_n", "num_c", "bias",
                           "uses_cart_position"]], out / "tables" / "cartpole_trials")
    cols = ["generations", "num_n", "num_c", "bias"]
    write_table(pd.concat([describe(plain, cols, "cartpole_plain"), describe(disc, cols, "cartpole_discount"),
                           describe(disc_small, cols, "cartpole_discount_small")]),
                out / "tables" / "cartpole_winners")
    wt = []
    for label, w in (("cartpole_plain", w_plain), ("cartpole_discount", w_disc)):
        piv = w.pivot_table(index=w.index, columns="input", values="weight")
        d = piv.describe().loc[DESCRIBE].reset_index(names="statistic")
        d.insert(0, "condition", label)
        wt.append(d)
    write_table(pd.concat(wt).rename(columns=lambda c: str(c)), out / "tables" / "cartpole_input_weights")
    uses = pd.DataFrame([{"condition": lab, "input": k, "input_name": INPUT_NAMES[k],
                          "winners_using": int(w.loc[w.input == k, "seed"].nunique()), "winners": len(df)}
                         for lab, w, df in (("cartpole_plain", w_plain, plain), ("cartpole_discount", w_disc, disc))
                         for k in (-4, -3, -2, -1)])
    write_table(uses, out / "tables" / "cartpole_input_use")
    for label, w in (("plain", w_plain), ("discount", w_disc)):
        fig = figures.distributions(w, "input_name", "weight", order=[INPUT_NAMES[k] for k in (-4, -3, -2, -1)],
                                    title=f"Fig. 4{'' if label == 'plain' else ' / 6'}: winners' input weights ({label})",
                                    ylabel="connection weight")
        figures.save(fig, out / "figures" / f"fig4_input_weights_{label}")
    both = pd.concat([plain.assign(condition="plain"), disc.assign(condition="discount"),
                      disc_small.assign(condition="discount (alpha/10)")])
    figures.save(figures.distributions(both, "condition", "generations", log=True,
                                       reference={k: source(f"cartpole_{k}", "generations_mean")
                                                  for k in ("plain", "discount")},
                                       title="CartPole: generations to solve (source means as diamonds)"),
                 out / "figures" / "cartpole_generations")
    a1_trials = {k: results[k][0] for k in ("a1_conservative", "a1_radical")}
    a1_logs = pd.concat([results[k][1] for k in a1_trials])
    write_table(pd.concat([t[["condition", "seed", "fitness", "hidden", "connections", "generations",
                              "extinctions", "spawn_fixes"]] for t in a1_trials.values()]),
                out / "tables" / "a1_winners")
    figures.save(figures.curves(a1_logs, "generation", "best", "condition",
                                title="A1: best fitness per generation (median, IQR over runs)",
                                ylabel="best fitness"), out / "figures" / "a1_best_fitness")
    figures.save(figures.curves(a1_logs, "generation", "best_connections", "condition",
                                title="A1: size of the generation's best network",
                                ylabel="enabled connections"), out / "figures" / "a1_winner_size")
    write_table(a1_cost_table(results_dir, scale), out / "tables" / "a1_cost")
    rows = cartpole_claims(plain, disc, w_plain, w_disc) + a1_claims(a1_trials, a1_logs, scale)
    rows.append({"claim_id": "setup", "original": "see quantity", "replicated": "as configured",
                 "ci_95": "", "n": "", "test": "configuration review", "p": float("nan"), "effect": None,
                 "verdict": "partly",
                 "detail": "CartPole and NEAT settings as given (INI files); A1 from pybullet_data's a1.urdf "
                           "compiled by MuJoCo instead of mujoco_menagerie's MJCF (not downloadable here); "
                           "reward weights, episode length and the radical settings are not given (README.md)"})
    calibrated = calibration_conditions()
    if calibrated and all(n in results for n in calibrated):
        calibration(results, scale, out)
    fixes = sum(int(results[k][0].spawn_fixes.gt(0).sum()) for k in results
                if "spawn_fixes" in results[k][0] and k not in calibrated)
    write_table(diagnostics_table(diagnostics(STUDY, {})), out / "tables" / "diagnostics")
    claims = claims_table(STUDY, rows, scale)
    write_table(claims, out / "claims")
    pipeline = ""
    if check is not None and check.is_file():
        c = pd.read_csv(check)
        b, s = c[c.pipeline == "batched"].set_index("seed"), c[c.pipeline == "serial"].set_index("seed")
        same = int((b.generations == s.generations).sum())
        pipeline = (f" Batched vs serial neat-python pipeline (same seeds, common random numbers): "
                    f"{same} of {len(b)} seeds solve in the same generation; medians {b.generations.median():g} "
                    f"vs {s.generations.median():g}.")
    sens = st.mann_whitney(disc_small.generations, plain.generations, "greater")
    pipeline += (f" Sensitivity to the unknown alpha: with alpha = 0.01 the discount needs median "
                 f"{disc_small.generations.median():g} generations (vs plain: one-sided Mann-Whitney "
                 f"p = {sens.p:.3g}, A12 = {sens.a12:.2f}).")
    notes = (f"Runs: CartPole plain {len(plain)}, discount {len(disc)} (alpha = 0.1) and {len(disc_small)} (alpha = 0.01), A1 {len(a1_trials['a1_radical'])} "
             f"per setting. Trials in which the neat-python spawn-count fix was needed: {fixes}.{pipeline} "
             "Figures and tables: `paper/neat_a1/`. Assumptions: `experiments/neat_a1/README.md`.\n\n"
             "Why results can differ from the source: the discount weight alpha is not given (two values "
             "are run, and the threshold 499.5 is kept for both); the A1 runs at this scale are a short "
             f"budget ({int(a1_logs.generation.max()) + 1} generations, episodes of the configured length) "
             "against the source's unspecified 'many generations', on pybullet's A1 URDF instead of "
             "mujoco_menagerie's model, with reward weights the source does not give; neat-python 2.0 "
             "(innovation numbers, deterministic speciation order, the spawn-count fix) replaces 0.92.")
    if "cartpole_cmaes" in results:
        notes += "\n\n" + cmaes_baseline(results["cartpole_cmaes"][0], results["cartpole_plain"][0], out)
    atomic_write(out / "notes.md", notes + "\n")


def cmaes_baseline(cmaes: pd.DataFrame, plain: pd.DataFrame, out: Path) -> str:
    """Baseline beyond the source: CMA-ES on a linear policy vs NEAT at equal fitness evaluations."""
    both = pd.concat([plain.assign(method="neat"), cmaes.assign(method="cmaes")])
    table = both[["method", "seed", "solved", "generations", "evaluations", "connections"]]
    write_table(table, out / "tables" / "cartpole_cmaes_baseline")
    ok = {m: table[(table.method == m) & table.solved].evaluations for m in ("neat", "cmaes")}
    text = (f"**Baseline beyond the source (not in Ono 2023):** CMA-ES (pycma) on the 5 weights of "
            f"a linear CartPole policy, same fitness and threshold as `cartpole_plain`: "
            f"{len(ok['cmaes'])} of {int((table.method == 'cmaes').sum())} runs solve, median "
            f"{ok['cmaes'].median():g} fitness evaluations (NEAT: {len(ok['neat'])} of "
            f"{int((table.method == 'neat').sum())}, median {ok['neat'].median():g})")
    if len(ok["cmaes"]) >= 2 and len(ok["neat"]) >= 2:
        r = st.mann_whitney(ok["cmaes"], ok["neat"])
        text += f"; two-sided Mann-Whitney on evaluations of solved runs p = {r.p:.3g}, A12 = {r.a12:.2f}"
    return text + ". Table: `tables/cartpole_cmaes_baseline`."
