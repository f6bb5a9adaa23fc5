"""Digest of the code a trial runs: a finished trial is reused only if this code is unchanged.

The code of a trial is the closure of ``replication`` modules imported (statically, by
``import`` statements anywhere in a module) from its method's module, its task's module, the
input pipeline's module and the runner ``replication.trial``, with the package ``__init__``
of every module in it (importing a module runs them). A module enters the digest as its
normalised syntax tree (``ast.dump`` without docstrings, comments or line numbers), so an
edit to a docstring or a comment reruns nothing, and an edit to code reruns exactly the trials
whose closure holds the module. The two registries
(``replication.algorithms`` and ``replication.tasks`` package files) are left out: they map
names to modules, and the resolved module names enter the fingerprint instead, so registering a
new method reruns nothing. Analysis, figures, statistics and the report are never imported by
a trial, so changing them reruns no trial.
"""

from __future__ import annotations

import ast
import hashlib
from collections.abc import Iterable
from functools import cache, lru_cache
from pathlib import Path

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


def _parents(name: str) -> list[str]:
    """The packages whose ``__init__`` runs when ``name`` is imported (registries excepted)."""
    parts = name.split(".")
    return [p for p in (".".join(parts[:i]) for i in range(1, len(parts))) if p not in REGISTRIES]


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    """``tree`` without the docstrings of its module, classes and functions."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return tree


def _imported(tree: ast.AST) -> frozenset[str]:
    """``replication`` modules named by the import statements of one module's tree."""
    found: set[str] = set()
    todo: list[ast.AST] = [tree]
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
    return frozenset(found)


@lru_cache(maxsize=4096)
def _parsed(source: str) -> tuple[frozenset[str], str]:
    """(the modules a module imports, its normalised code) from one parse of its source (cached
    by source text: a workflow digests the same modules for every condition, and every trial
    job digests its closure once)."""
    tree = ast.parse(source)
    imports = _imported(tree)
    return imports, ast.dump(_strip_docstrings(tree), include_attributes=False)


def normalised_code(source: str) -> str:
    """The code of a module as its syntax tree: no docstrings, comments, layout or line numbers."""
    return _parsed(source)[1]


@cache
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
        todo.extend(_parsed(path.read_text())[0])  # the modules it imports
        todo.extend(_parents(name))
    return tuple(sorted(seen))


def module_closure(names: Iterable[str], root: Path = PACKAGE_ROOT) -> list[str]:
    """Every ``replication`` module the modules ``names`` depend on, themselves included."""
    return list(_closure(tuple(sorted(set(names))), Path(root)))


def code_digest(names: Iterable[str], root: Path = PACKAGE_ROOT) -> str:
    """sha256 over the names and normalised code of :func:`module_closure` (16 hex digits)."""
    h = hashlib.sha256()
    for name in module_closure(names, root):
        code = normalised_code(module_file(name, root).read_text())
        h.update(name.encode() + b"\0" + code.encode() + b"\0")
    return h.hexdigest()[:16]


def files_digest(paths: Iterable[Path]) -> str:
    """sha256 over the names and bytes of data files (16 hex digits); a missing file is an error."""
    h = hashlib.sha256()
    for path in paths:
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"data file {path} is missing")
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]
