"""Digest of the code a trial runs: a finished trial is reused only if this code is unchanged.

The code of a trial is the closure of ``replication`` modules imported (statically, by
``import`` statements anywhere in a module) from its method's module, its task's module, the
input pipeline's module and the runner ``replication.trial``. The two registries
(``replication.algorithms`` and ``replication.tasks`` package files) are left out: they map
names to modules, and the resolved module names enter the fingerprint instead, so registering a
new method reruns nothing. Analysis, figures, statistics and the report are never imported by
a trial, so changing them reruns no trial.
"""

from __future__ import annotations

import ast
import hashlib
from functools import lru_cache
from pathlib import Path
from typing import Iterable

PACKAGE_ROOT = Path(__file__).resolve().parent.parent  # the folder holding ``replication/``
REGISTRIES = frozenset({"replication", "replication.algorithms", "replication.tasks"})


def module_file(name: str, root: Path = PACKAGE_ROOT) -> Path:
    """Source file of module ``name`` (a package's ``__init__.py``) under ``root``."""
    base = root.joinpath(*name.split("."))
    return base / "__init__.py" if base.is_dir() else base.with_suffix(".py")


def _is_type_checking(node: ast.AST) -> bool:
    """``if TYPE_CHECKING:`` (imports for annotations only: not code the module runs)."""
    test = getattr(node, "test", None)
    return isinstance(node, ast.If) and (
        isinstance(test, ast.Name) and test.id == "TYPE_CHECKING"
        or isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(name: str, source: str) -> set[str]:
    """``replication`` modules named by the import statements of one module."""
    found: set[str] = set()
    todo: list[ast.AST] = [ast.parse(source)]
    while todo:
        node = todo.pop()
        if _is_type_checking(node):
            todo.extend(node.orelse)
            continue
        todo.extend(ast.iter_child_nodes(node))
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("replication"))
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0 \
                and node.module.startswith("replication"):
            found.add(node.module)
            found.update(f"{node.module}.{a.name}" for a in node.names)  # submodules imported by name
    return found


@lru_cache(maxsize=None)
def _closure(names: tuple[str, ...], root: Path) -> tuple[str, ...]:
    seen: set[str] = set()
    todo = list(names)
    while todo:
        name = todo.pop()
        if name in seen or name in REGISTRIES and name not in names:
            continue
        path = module_file(name, root)
        if not path.is_file():  # ``from pkg import function``: not a module
            continue
        seen.add(name)
        todo.extend(_imports(name, path.read_text()))
    return tuple(sorted(seen))


def module_closure(names: Iterable[str], root: Path = PACKAGE_ROOT) -> list[str]:
    """Every ``replication`` module the modules ``names`` depend on, themselves included."""
    return list(_closure(tuple(sorted(set(names))), Path(root)))


def code_digest(names: Iterable[str], root: Path = PACKAGE_ROOT) -> str:
    """sha256 over the names and sources of :func:`module_closure` (16 hex digits)."""
    h = hashlib.sha256()
    for name in module_closure(names, root):
        h.update(name.encode() + b"\0" + module_file(name, root).read_bytes() + b"\0")
    return h.hexdigest()[:16]
