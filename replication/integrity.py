"""File integrity: content digests, self-checking summaries, manifests, decode errors that name
the file.

A trial records the sha256 of each deterministic file it writes (its log and the method's
artifacts) in its summary ``seed_<s>.json``; the summary carries the digest of its own
canonical JSON (every key but ``digest``), so a truncated or edited summary, log or artifact is
recognised: the trial reruns it (``replication.trial``), the analysis refuses it
(``replication.workflow``). Files made by other rules are vouched for by a manifest in
``sha256sum`` format (``<hex>  <path>`` per line), e.g. ``test_scores.done``.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd

DIGEST_KEY = "digest"
FILES_KEY = "files"


class IntegrityError(ValueError):
    """A file does not match its recorded digest (or cannot be decoded); the message names it."""


def sha256_bytes(data: bytes) -> str:
    """Hex sha256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


def sha256_file(path: Path) -> str:
    """Hex sha256 of the file at ``path``."""
    return sha256_bytes(Path(path).read_bytes())


def summary_digest(summary: dict) -> str:
    """The digest of a summary's canonical JSON without its own ``digest`` key."""
    body = {k: v for k, v in summary.items() if k != DIGEST_KEY}
    return sha256_bytes(json.dumps(body, sort_keys=True).encode())


def sealed(summary: dict) -> dict:
    """``summary`` as JSON reads it back (tuples as lists, keys as strings), its ``digest`` set."""
    body = json.loads(json.dumps(summary))
    return {**body, DIGEST_KEY: summary_digest(body)}


def summary_problem(summary: object, folder: Path) -> str | None:
    """Why a trial summary cannot be trusted (its digest, or a recorded file of ``folder`` that
    is missing or differs), or ``None`` if it and every file it records are intact."""
    if not isinstance(summary, dict) or not isinstance(summary.get(FILES_KEY), dict):
        return "records no file digests (written by older code, or edited)"
    if summary.get(DIGEST_KEY) != summary_digest(summary):
        return "does not match its own digest (edited)"
    for name, digest in sorted(summary[FILES_KEY].items()):
        path = Path(folder) / name
        if not path.is_file():
            return f"{path} is missing"
        if sha256_file(path) != digest:
            return f"{path} does not match its recorded sha256 (truncated or edited)"
    return None


def read_json(path: Path) -> object:
    """The JSON value of a file; a decode error names the file."""
    path = Path(path)
    try:
        return json.loads(path.read_text())
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise IntegrityError(f"{path}: not valid JSON ({exc})") from None


def read_csv(path: Path, **kwargs) -> pd.DataFrame:
    """A CSV file as a table; a parse error (or an empty file) names the file."""
    import pandas as pd  # lazily: the runner imports this module, the analysis reads tables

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
