"""File integrity of a trial's outputs: content digests, self-checking summaries, JSON decode
errors that name the file.

A trial records the sha256 of each deterministic file it writes (its log and the method's
artifacts) in its summary ``seed_<s>.json``; the summary carries the digest of its own
canonical JSON (every key but ``digest``), so a truncated or edited summary, log or artifact is
recognised: the trial reruns it (``replication.trial``), the analysis refuses it
(``replication.workflow``). This module is code of every trial (its fingerprint): what only the
analysis needs (CSV reading, manifests) is in ``replication.analysis.files``.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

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


#: the keys of a trial summary that say which trial it is (besides its seed)
IDENTITY_KEYS = ("study", "condition", "scale")


def chunk_problem(path: Path, identity: dict, seeds: list[int]) -> str | None:
    """Why the chunk file ``path`` of a job cannot be trusted, or ``None``: it must be a list of
    the summaries of exactly ``seeds``, each intact (:func:`summary_problem`) and of the trial
    ``identity`` (``study``, ``condition``, ``scale``, ...: a chunk copied from another
    condition or scale is found by its content, whatever its mtime says)."""
    try:
        summaries = read_json(path)
    except (IntegrityError, OSError) as exc:
        return str(exc)
    if not isinstance(summaries, list):
        return f"{path}: not a list of trial summaries"
    for i, summary in enumerate(summaries):
        seed = summary.get("seed", f"#{i}") if isinstance(summary, dict) else f"#{i}"
        problem = summary_problem(summary, Path(path).parent)
        if problem is None:
            problem = next((f"{key} is {summary.get(key)!r}, not {value!r}"
                            for key, value in identity.items() if summary.get(key) != value), None)
        if problem is not None:
            return f"{path}: seed {seed}: {problem}"
    found = [s.get("seed") for s in summaries]
    if found != list(seeds):
        return f"{path}: holds seeds {found}, the job has seeds {list(seeds)}"
    return None
