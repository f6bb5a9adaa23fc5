"""Reading the analysis's inputs: tables whose parse errors name the file, and manifests.

Files that rules other than the trials write are vouched for by a manifest in ``sha256sum``
format (``<hex>  <file>`` per line, names relative to the manifest's folder), e.g. each EANT2
condition's ``test_scores.done``; the analysis checks it before reading them.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from replication.integrity import IntegrityError, sha256_file


def read_csv(path: Path, **kwargs) -> pd.DataFrame:
    """A CSV file as a table; a parse error (or an empty file) names the file."""
    path = Path(path)
    try:
        return pd.read_csv(path, **kwargs)
    except (UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise IntegrityError(f"{path}: not a readable CSV ({exc})") from None


def manifest(paths: list[Path], folder: Path) -> str:
    """``sha256sum``-format lines of ``paths``, named relative to ``folder`` (where the manifest
    lives: ``cd <folder> && sha256sum -c <manifest>`` checks them too)."""
    return "".join(f"{sha256_file(p)}  {Path(p).relative_to(folder)}\n" for p in paths)


def verify_manifest(path: Path) -> list[Path]:
    """Check every file a manifest lists (relative to its folder) against its digest; the
    listed paths."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"missing results file {path} (run its Snakemake job first)")
    out = []
    for i, line in enumerate(path.read_text().splitlines(), 1):
        digest, sep, name = line.partition("  ")
        if not sep or len(digest) != 64:
            raise IntegrityError(f"{path}: line {i} is not '<sha256>  <file>': {line!r} "
                                 "(written by older code?)")
        target = path.parent / name
        if not target.is_file():
            raise IntegrityError(f"{target} (listed in {path}) is missing")
        if sha256_file(target) != digest:
            raise IntegrityError(f"{target} does not match its sha256 in {path} (truncated or "
                                 "edited)")
        out.append(target)
    return out
