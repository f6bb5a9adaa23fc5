"""Where nothing may write, and names that must be names: checks at every entry point.

The committed ``paper/`` and the source tree (``experiments/``, the package, the tests, ...)
are written only by a successful ``publish`` to the repository's own ``paper/``: every output
place a command or a workflow config names is checked here first (:func:`check_output`). A
study, condition, task or method name is a registry key, never a path (:func:`check_name`):
``../experiments/neat_a1`` or ``./neat_a1`` would otherwise read and write elsewhere, or seed
another stream (the seed stream hashes the name).
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path

from replication.paths import EXPERIMENTS, ROOT

#: folders of the repository no command writes into (``paper``: only ``publish``)
PROTECTED = ("paper", "experiments", "replication", "tests", "tools", "profiles", ".git", ".ci")
#: a registry key: lower-case letters, digits and underscores, starting with a letter
NAME = re.compile(r"[a-z][a-z0-9_]*")


def _resolved(path: Path | str) -> Path:
    return Path(path).expanduser().resolve()


def protected_place(path: Path | str) -> Path | None:
    """The protected folder (or the repository root itself) that ``path`` is or lies in, or
    ``None``: the places of :data:`PROTECTED`, the study folders and the repository root."""
    target = _resolved(path)
    root = _resolved(ROOT)
    places = [root / name for name in PROTECTED] + [_resolved(EXPERIMENTS)]
    for place in places:
        if target == place or place in target.parents:
            return place
    return root if target == root else None


def check_output(path: Path | str, what: str) -> None:
    """``ValueError`` naming ``what`` (the option or key) and the value if ``path`` is a
    protected place (:func:`protected_place`)."""
    place = protected_place(path)
    if place is not None:
        raise ValueError(f"{what} = {str(path)!r}: {place} is part of the repository (the committed "
                         "paper/ is written only by `publish`; the source tree never): choose a "
                         "folder under results/ or outside the repository")


def check_publish_target(new: Path | str, committed: Path | str) -> None:
    """``publish`` writes ``committed`` only: the repository's own ``paper/`` or a folder outside
    every protected place, never the folder it copies from; ``ValueError`` naming the option."""
    target = _resolved(committed)
    if target != _resolved(ROOT) / "paper":
        check_output(committed, "--committed")
    if target == _resolved(new) or target in _resolved(new).parents or _resolved(new) in target.parents:
        raise ValueError(f"--committed = {str(committed)!r}: the same folder as, or nested with, "
                         f"--new = {str(new)!r}")


def check_name_form(kind: str, name: str, known: Iterable[str]) -> str:
    """``name`` if it has the form of a registry key (:data:`NAME`; not a path); ``ValueError``
    naming the kind, the value and the ``known`` names otherwise."""
    if not isinstance(name, str) or NAME.fullmatch(name) is None:
        raise ValueError(f"{kind} {name!r} is not a name (lower-case letters, digits and "
                         f"underscores; not a path); known: {', '.join(known)}")
    return name


def check_name(kind: str, name: str, known: Iterable[str]) -> str:
    """``name`` if it is one of ``known`` (a registry's keys); ``ValueError`` naming the kind,
    the value and the known names otherwise (a path such as ``./neat_a1`` is not a name)."""
    known = list(known)
    check_name_form(kind, name, known)
    if name not in known:
        raise ValueError(f"unknown {kind} {name!r}; known: {', '.join(known)}")
    return name
