"""Compare a regenerated report folder with the committed ``paper/``: what is byte-identical,
what differs and by how much; wall-clock outputs shown beside, not compared.

Every study declares (``replication.study.Study``) its wall-clock outputs (globs relative to
its folder), the claim ids whose values are timings and the table columns of timings. Those
cannot be byte-reproducible: they are listed, never counted as differences. A Markdown table with a CSV twin is judged by the CSV.
The entry points hand every function here the registered studies (:class:`replication.study.Registry`).
"""

from __future__ import annotations

import difflib
import fnmatch
import json
from pathlib import Path

import numpy as np
import pandas as pd

from replication.analysis.files import read_csv
from replication.atomic import atomic_write, replace_dir
from replication.integrity import IntegrityError, read_json
from replication.study import Registry
from replication.versions import changes, describe, study_packages

IGNORED = (".snakemake_timestamp", "COMPARISON.md", "comparison.json")
PROVENANCE_VOLATILE = ("commit", "dirty", "trial_wall_seconds", "machine", "cpu")


def _study_attr(studies: Registry, study: str, name: str) -> tuple[str, ...]:
    """A study's wall-clock declaration ``name``; nothing for a folder that is no study."""
    return getattr(studies.get(study), name) if study in studies else ()


def _files(folder: Path) -> set[str]:
    """The report's files, relative; hidden ones (and those of hidden folders: a killed
    analysis's staging) and bookkeeping excluded."""
    rels = (p.relative_to(folder) for p in folder.rglob("*") if p.is_file())
    return {str(r) for r in rels
            if r.name not in IGNORED and not any(part.startswith(".") for part in r.parts)}


def is_wall_clock(rel: str, studies: Registry) -> bool:
    """Whether report file ``rel`` (``<study>/<file>``) is one its study declares wall-clock."""
    parts = rel.split("/", 1)
    if len(parts) < 2:
        return False
    return any(fnmatch.fnmatch(parts[1], g) for g in _study_attr(studies, parts[0], "wall_clock"))


#: a difference of at most this relative size is rounding (another CPU's or library's last bits)
ROUNDING = 1e-12
#: how a difference is told: the start of each entry of ``compare()``'s ``differ``
ROUNDED, LARGER = "within rounding", "larger than rounding"


def _csv_difference(a: Path, b: Path, skip_claims: tuple[str, ...],
                    skip_columns: tuple[str, ...] = ()) -> str:
    """How two tables differ: shape, differing cells, largest numeric difference, and whether
    every difference is within rounding (``ROUNDING`` relative: another CPU's last bits) or larger."""
    x, y = read_csv(a, keep_default_na=False), read_csv(b, keep_default_na=False)
    skipped = bool(skip_columns and set(skip_columns) & set(x.columns))
    x, y = (d.drop(columns=[c for c in skip_columns if c in d.columns]) for d in (x, y))
    if "claim_id" in x.columns and skip_claims:
        skipped = skipped or bool(x.claim_id.isin(skip_claims).any())
        x, y = (d[~d.claim_id.isin(skip_claims)].reset_index(drop=True) for d in (x, y))
    if list(x.columns) != list(y.columns) or x.shape != y.shape:
        return f"{LARGER}: shape or columns differ: {x.shape} vs {y.shape}"
    diff = x.astype(str).to_numpy() != y.astype(str).to_numpy()
    if not diff.any():
        return "same values apart from timings" if skipped else "same values (formatting differs)"
    xs = pd.DataFrame(x).apply(pd.to_numeric, errors="coerce").to_numpy(float)
    ys = pd.DataFrame(y).apply(pd.to_numeric, errors="coerce").to_numpy(float)
    num = diff & np.isfinite(xs) & np.isfinite(ys)
    close = num & (np.abs(xs - ys) <= ROUNDING * np.maximum(np.abs(xs), np.abs(ys)))
    kind = ROUNDED if (close == diff).all() else LARGER
    text = f"{kind}: {int(diff.sum())} of {diff.size} cells differ"
    if num.any():
        text += f"; largest numeric difference {np.max(np.abs(xs[num] - ys[num])):.4g}"
    cols = sorted({str(x.columns[j]) for j in np.nonzero(diff)[1]})
    return text + f" (columns: {', '.join(cols[:6])})"


def _png_difference(a: Path, b: Path) -> str:
    import matplotlib.image as mpimg

    x, y = mpimg.imread(a), mpimg.imread(b)
    if x.shape != y.shape:
        return f"image sizes differ: {x.shape} vs {y.shape}"
    changed = np.any(np.abs(x - y) > 1e-6, axis=-1) if x.ndim == 3 else np.abs(x - y) > 1e-6
    return f"{changed.mean():.2%} of pixels differ"


def _text_difference(a: Path, b: Path, skip_prefixes: tuple[str, ...]) -> str:
    la, lb = a.read_text().splitlines(), b.read_text().splitlines()
    keep = lambda lines: [line for line in lines if not line.startswith(skip_prefixes)]
    ka, kb = keep(la), keep(lb)
    if ka == kb:
        return "same apart from timing rows"
    n = sum(1 for d in difflib.ndiff(kb, ka) if d[:1] in "+-")
    return f"{n} lines added or removed (of {len(kb)} committed lines)"


def compare(new: Path, committed: Path, registry: Registry) -> dict:
    """Compare every file of ``new`` with ``committed`` (the studies' declarations in
    ``registry``); returns a JSON-able summary."""
    new, committed = Path(new), Path(committed)
    a, b = _files(new), _files(committed)
    studies = sorted({f.split("/", 1)[0] for f in a | b if "/" in f})
    timing_claims = tuple(c for s in studies for c in _study_attr(registry, s, "wall_clock_claims"))
    prefixes = tuple(f"| {c} |" for c in timing_claims) + tuple(f"{c}," for c in timing_claims)
    timing_columns = tuple(c for s in studies for c in _study_attr(registry, s, "wall_clock_columns"))
    out: dict = {"versions": {}, "numeric": {}, "identical": [], "differ": {}, "wall_clock": [], "only_new": sorted(a - b),
                 "only_committed": sorted(b - a), "timing_claims": list(timing_claims)}
    for rel in sorted(a & b):
        x, y = new / rel, committed / rel
        if rel == "PROVENANCE.json":
            p, q = (read_json(f) for f in (x, y))
            out["versions"] = {k: list(v) for k, v in
                               changes(q.get("versions", {}), p.get("versions", {})).items()}
            # the numeric level is said at the head (markdown), not a difference of its own
            out["numeric"] = {"new": p.pop("numeric", None), "committed": q.pop("numeric", None)}
            for k in PROVENANCE_VOLATILE:
                p.pop(k, None), q.pop(k, None)
            out["wall_clock"].append(rel)
            if p != q:
                out["differ"][rel] = "versions, scale or studies differ: " + ", ".join(
                    sorted(k for k in p.keys() | q.keys() if p.get(k) != q.get(k)))
            continue
        if is_wall_clock(rel, registry):
            out["wall_clock"].append(rel)
            continue
        if x.read_bytes() == y.read_bytes():
            out["identical"].append(rel)
            continue
        suffix = x.suffix
        twin = Path(rel).with_suffix(".csv")
        if suffix == ".md" and (new / twin).is_file() and (committed / twin).is_file():
            x, y, suffix = new / twin, committed / twin, ".csv"  # a rendering of its CSV twin
        if suffix == ".csv":
            how = _csv_difference(x, y, timing_claims, timing_columns)
        elif suffix == ".png":
            how = _png_difference(x, y)
        elif suffix in (".md", ".txt", ".json"):
            how = _text_difference(x, y, prefixes)
        else:
            how = "bytes differ"
        if how.startswith("same"):
            out["wall_clock"].append(rel)
        else:
            out["differ"][rel] = how
    _mark_rounded_figures(out["differ"])
    out["explained"] = _explained(out, registry)
    return out


def _mark_rounded_figures(differ: dict[str, str]) -> None:
    """A differing figure of a study whose differing tables all differ by rounding only (and at
    least one does) is said to differ by rounding: its pixels moved with last bits of its data."""
    studies = {f.split("/", 1)[0] for f in differ if "/" in f}
    for study in studies:
        tables = [h for f, h in differ.items() if f.startswith(study + "/") and f.endswith(".csv")]
        if not tables or not all(h.startswith(ROUNDED) for h in tables):
            continue
        for f, how in differ.items():
            if f.startswith(study + "/") and f.endswith(".png") and not how.startswith(ROUNDED):
                differ[f] = f"{ROUNDED}: {how}; every differing table of {study} is within rounding"


def _numeric_lines(numeric: dict) -> list[str]:
    """Head lines of COMPARISON.md on the numeric level of the two runs, where it matters."""
    new, old = numeric.get("new"), numeric.get("committed")
    if not new:
        return []
    level = lambda p: p.get("level") or f"none ({p.get('not_pinned')})"
    lines = []
    if new.get("mode") == "native" or new.get("level") is None:
        lines.append(f"This run did not compute at the numeric pin: {level(new)}; numpy dispatch "
                     f"{' '.join(new.get('numpy_dispatch') or []) or 'baseline'}, OpenBLAS "
                     f"{new.get('openblas')}, numba {new.get('numba_cpu')}. Its bytes may differ "
                     "from the committed run's in the last bits and, through evolution, beyond.")
    if old and level(old) != level(new):
        lines.append(f"Numeric level: this run {level(new)}, the committed run {level(old)}.")
    return lines + [""] if lines else []


def _explained(result: dict, registry: Registry) -> dict[str, str]:
    """Per study whose outputs differ: the changed packages that its code imports."""
    if not result["versions"]:
        return {}
    changed = {p: tuple(v) for p, v in result["versions"].items()}
    found = {}
    for study in sorted({f.split("/", 1)[0] for f in result["differ"] if "/" in f} & set(registry.names)):
        used = study_packages(registry.get(study)) & set(changed)
        n = sum(1 for f in result["differ"] if f.startswith(study + "/"))
        found[study] = (f"{study}: {n} outputs differ; " + (
            "; ".join(f"{p} {changed[p][0]} -> {changed[p][1]} differs and the study's code imports {p}"
                      for p in sorted(used)) if used else "no changed package is imported by its code"))
    return found


def markdown(result: dict, new: Path, committed: Path) -> str:
    """The comparison as a short Markdown page."""
    lines = [f"# Regenerated `{new}` vs committed `{committed}`\n"]
    if result["versions"]:
        lines += ["Library versions differ from the committed run's (PROVENANCE.json): "
                  + describe({p: tuple(v) for p, v in result["versions"].items()}) + ".", ""]
        lines += [f"- {line}" for line in result["explained"].values()] + [""]
    lines += _numeric_lines(result.get("numeric", {}))
    rounded = sum(1 for how in result["differ"].values() if how.startswith(ROUNDED))
    lines += [f"- byte-identical: {len(result['identical'])} files",
              f"- differ: {len(result['differ'])} files: {rounded} within rounding (relative "
              f"{ROUNDING:g}; tables, and figures whose study's tables are), "
              f"{len(result['differ']) - rounded} larger or not told",
              f"- wall-clock (shown beside, not compared): {len(result['wall_clock'])} files"
              + (f"; timing claims: {', '.join(result['timing_claims'])}" if result["timing_claims"] else ""),
              f"- only in the regenerated folder: {len(result['only_new'])}; only in the committed: "
              f"{len(result['only_committed'])}\n"]
    if result["differ"]:
        lines += ["| file | how it differs |", "|---|---|"]
        lines += [f"| {f} | {how} |" for f, how in result["differ"].items()]
        lines.append("")
    for key, title in (("only_new", "Only in the regenerated folder"),
                       ("only_committed", "Only in the committed folder"),
                       ("wall_clock", "Wall-clock outputs (not compared)")):
        if result[key]:
            lines += [f"{title}:", ""] + [f"- {f}" for f in result[key]] + [""]
    return "\n".join(lines) + "\n"


def write_comparison(new: Path, committed: Path, registry: Registry) -> dict:
    """Compare, write ``COMPARISON.md`` and ``comparison.json`` into ``new``, print the summary."""
    result = compare(new, committed, registry)
    text = markdown(result, new, committed)
    atomic_write(Path(new) / "comparison.json", json.dumps(result, indent=1) + "\n")
    atomic_write(Path(new) / "COMPARISON.md", text)
    print(text)
    return result


def default_scale() -> str:
    """The workflow's default scale (``workflow.schema.yaml``): the scale ``paper/`` is kept at."""
    import yaml

    from replication.config import ROOT

    return yaml.safe_load((ROOT / "workflow.schema.yaml").read_text())["properties"]["scale"]["default"]


def publish_problem(new: Path, registry: Registry) -> str | None:
    """Why ``new`` is not a complete report to publish, or ``None``: it must hold
    ``replication.md`` and a ``PROVENANCE.json`` of the default scale listing every registered
    study in order, and every study's ``claims.csv``."""
    new = Path(new)
    for name in ("replication.md", "PROVENANCE.json"):
        if not (new / name).is_file():
            return f"{new / name} is missing (run `snakemake` first)"
    try:
        prov = read_json(new / "PROVENANCE.json")
    except IntegrityError as exc:
        return str(exc)
    if not isinstance(prov, dict):
        return f"{new / 'PROVENANCE.json'} is not a JSON object"
    scale = default_scale()
    if prov.get("scale") != scale:
        return (f"{new / 'PROVENANCE.json'}: scale {prov.get('scale')!r}, but paper/ holds the "
                f"default scale {scale!r}")
    if prov.get("studies") != list(registry.names):
        return (f"{new / 'PROVENANCE.json'}: studies {prov.get('studies')!r}, but paper/ holds "
                f"every registered study {list(registry.names)!r}")
    missing = [s for s in registry.names if not (new / s / "claims.csv").is_file()]
    if missing:
        return f"{new}: no claims.csv for {', '.join(missing)}"
    return None


def publish(new: Path, committed: Path, registry: Registry, force: bool = False) -> list[str]:
    """Replace the committed report folder by the regenerated one (outputs only).

    Refused (``ValueError`` with the reason) unless ``new`` is a complete report of every study
    at the default scale (:func:`publish_problem`), or ``force``. The copy is staged beside
    ``committed`` and swapped in: a failure leaves the committed folder whole.
    """
    import shutil

    new, committed = Path(new), Path(committed)
    problem = publish_problem(new, registry)
    if problem is not None and not force:
        raise ValueError(f"not published: {problem} (--force publishes anyway)")
    if not (new / "replication.md").is_file():
        raise FileNotFoundError(f"{new}/replication.md missing: run `snakemake` first")
    staging = committed.with_name(f".{committed.name}.publishing")
    shutil.rmtree(staging, ignore_errors=True)
    shutil.copytree(new, staging, ignore=shutil.ignore_patterns(*IGNORED, ".*"))
    replace_dir(staging, committed)
    return sorted(_files(committed))
