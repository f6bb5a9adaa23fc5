"""Figures: pure functions from tidy tables to matplotlib Figures, one shared style.

``save`` writes PNG and PDF without timestamps or version strings, so the same table gives the
same bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

STYLE = {
    "figure.figsize": (6.0, 3.6), "figure.dpi": 100, "savefig.dpi": 150, "font.size": 9,
    "axes.grid": True, "grid.alpha": 0.3, "axes.spines.top": False, "axes.spines.right": False,
    "legend.frameon": False, "svg.hashsalt": "replication", "pdf.compression": 6,
}
COLORS = plt.get_cmap("tab10").colors


def save(fig: plt.Figure, path: Path) -> list[Path]:
    """Write ``path.png`` and ``path.pdf`` (no timestamps); close the figure."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext, meta in ((".png", {"Software": None}), (".pdf", {"CreationDate": None, "Producer": None,
                                                             "Creator": None})):
        target = path.with_suffix(ext)
        fig.savefig(target, metadata=meta, bbox_inches="tight")
        out.append(target)
    plt.close(fig)
    return out


def distributions(df: pd.DataFrame, group: str, value: str, order: Sequence | None = None,
                  title: str = "", ylabel: str | None = None, log: bool = False,
                  reference: dict | None = None) -> plt.Figure:
    """Box plots with every data point of ``value`` per ``group``; optional reference marks."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        order = list(order) if order is not None else list(dict.fromkeys(df[group]))
        data = [df.loc[df[group] == g, value].to_numpy(dtype=float) for g in order]
        ax.boxplot(data, showfliers=False, widths=0.5)
        jitter = np.random.default_rng(0)  # fixed: the scatter is part of the figure's bytes
        for i, d in enumerate(data, start=1):
            ax.scatter(i + jitter.uniform(-0.15, 0.15, len(d)), d, s=6, alpha=0.5,
                       color=COLORS[(i - 1) % 10])
        if reference:
            for i, g in enumerate(order, start=1):
                if g in reference:
                    ax.scatter([i], [reference[g]], marker="D", color="black", zorder=5,
                               label="source" if i == 1 else None)
            ax.legend(loc="best")
        ax.set_xticks(range(1, len(order) + 1), [str(g) for g in order])
        ax.set_ylabel(ylabel or value)
        if log:
            ax.set_yscale("log")
        ax.set_title(title)
        return fig


def curves(df: pd.DataFrame, x: str, y: str, group: str, title: str = "",
           ylabel: str | None = None, xlabel: str | None = None, log: bool = False) -> plt.Figure:
    """Median of ``y`` over runs against ``x`` per ``group``, with the interquartile band."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        for i, (name, part) in enumerate(df.groupby(group, sort=False)):
            q = part.groupby(x)[y].quantile([0.25, 0.5, 0.75]).unstack()
            ax.plot(q.index, q[0.5], color=COLORS[i % 10], label=f"{name}", marker="o" if len(q) < 12 else None, ms=3)
            ax.fill_between(q.index, q[0.25], q[0.75], color=COLORS[i % 10], alpha=0.2, lw=0)
        ax.set_xlabel(xlabel or x)
        ax.set_ylabel(ylabel or y)
        if log:
            ax.set_yscale("log")
        ax.set_title(title)
        ax.legend(loc="best")
        return fig


def bars(df: pd.DataFrame, label: str, value: str, title: str = "", ylabel: str | None = None,
         log: bool = False) -> plt.Figure:
    """One bar per row (benchmark figures)."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        ax.bar(df[label].astype(str), df[value], color=[COLORS[i % 10] for i in range(len(df))])
        for i, v in enumerate(df[value]):
            ax.annotate(f"{v:.3g}", (i, v), ha="center", va="bottom", fontsize=8)
        ax.set_ylabel(ylabel or value)
        if log:
            ax.set_yscale("log")
        ax.set_title(title)
        return fig
