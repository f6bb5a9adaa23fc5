"""The package's imports point one way, read from the source with ``ast``.

Every import of every module of ``replication/`` counts, module-level or inside a function
(``TYPE_CHECKING`` blocks excepted: they import nothing at run time), and the registry
``replication.studies`` counts as importing every module of the studies (it loads their parts by
name). Two rules:

- no import loop between modules (a strongly connected component of more than one module);
- only the entry points (:data:`ENTRY_POINTS`) and the studies themselves import
  ``replication.studies``.

:data:`KNOWN` lists the exceptions that are being removed; delete an entry once its import is
gone (the test fails on an entry that no longer applies, so the list cannot go stale).
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = "replication"
STUDIES = "replication.studies"
#: modules that know the studies and hand them to the framework (the Snakefiles are not modules)
ENTRY_POINTS = frozenset({"replication.cli", "replication.workflow", "replication.__main__"})
#: KNOWN EXCEPTIONS, to be removed (delete an entry once its import is gone; the last test fails
#: on an entry that no longer applies). A loop is excused if one of its modules is listed here.
KNOWN: dict[str, str] = {
}

def module_name(path: Path) -> str:
    """The dotted module name of a file of the package."""
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imported(tree: ast.AST, name: str, is_package: bool) -> set[str]:
    """Every module name imported anywhere in ``tree`` (``from a import b`` yields ``a`` and,
    where ``a.b`` is a module, ``a.b``: resolved later against the package's modules)."""
    out: set[str] = set()
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and _type_checking(node):
            skip.update(id(n) for n in ast.walk(node))
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_package else name.split(".")[:-1]
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
    return out


def import_graph() -> dict[str, set[str]]:
    """Module -> the package's modules it imports (a package's ``__init__`` counts as the package)."""
    files = {module_name(p): p for p in (ROOT / PACKAGE).rglob("*.py")}
    graph = {}
    for name, path in files.items():
        tree = ast.parse(path.read_text(), str(path))
        found = _imported(tree, name, path.name == "__init__.py")
        graph[name] = {m for m in found if m in files and m != name}
    graph[STUDIES] |= {m for m in files if m.startswith(STUDIES + ".")}
    return graph

def loops(graph: dict[str, set[str]]) -> list[tuple[str, ...]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[tuple[str, ...]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(tuple(sorted(comp)))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def study_importers(graph: dict[str, set[str]]) -> set[str]:
    """Modules outside the studies and the entry points that import ``replication.studies``."""
    return {m for m, deps in graph.items()
            if not (m == STUDIES or m.startswith(STUDIES + ".")) and m not in ENTRY_POINTS
            and any(d == STUDIES or d.startswith(STUDIES + ".") for d in deps)}


def _problems(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    """Each problem (a loop, an import of the studies from below) -> the modules it involves."""
    found = {f"loop: {' <-> '.join(c)}": set(c) for c in loops(graph)}
    found |= {f"{m} imports {STUDIES}": {m} for m in study_importers(graph)}
    return found


def test_no_import_loops_and_only_entry_points_import_the_studies() -> None:
    bad = [p for p, mods in _problems(import_graph()).items() if not mods & KNOWN.keys()]
    assert not bad, "\n".join(bad)


def test_known_exceptions_still_apply() -> None:
    """An exception whose import is gone must leave :data:`KNOWN` (delete its entry)."""
    involved = set().union(*_problems(import_graph()).values())
    assert not KNOWN.keys() - involved, f"remove from KNOWN: {sorted(KNOWN.keys() - involved)}"


def test_the_reader_sees_function_level_and_relative_imports() -> None:
    tree = ast.parse("def f():\n    from replication.studies import get_study\n"
                     "from .base import Setup\n")
    found = _imported(tree, "replication.algorithms.ga", False)
    assert {"replication.studies", "replication.algorithms.base"} <= found


def test_a_loop_is_found() -> None:
    assert loops({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [("a", "b", "c")]
