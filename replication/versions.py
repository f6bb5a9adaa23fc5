"""Library versions: those installed, those the committed ``paper/`` was made with, and which
of them a study's code imports.

The same code gives the same bytes only with the same library builds (``README.md``, "Same
seed, same bytes"). ``paper/PROVENANCE.json`` records the versions of :data:`PACKAGES`;
``constraints.txt`` pins them for the README's reproduce command. When the installed versions
differ, ``snakemake`` says so when it starts, and the comparison with ``paper/`` names, for each
study whose outputs differ, the differing packages its code imports.
"""

from __future__ import annotations

import ast
import json
import platform
from functools import cache
from importlib import metadata
from pathlib import Path

from replication.codehash import PACKAGE_ROOT, module_closure, module_file
from replication.study import Study

#: the distributions that shape results, as PROVENANCE.json records them
PACKAGES = ("numpy", "scipy", "pandas", "matplotlib", "neat-python", "gymnasium", "mujoco",
            "cma", "pymunk", "pybullet", "snakemake", "box2d")


def cpu_model() -> str:
    """The processor's model name (the first of ``/proc/cpuinfo``), else ``platform``'s word
    for it: the machine a rates file or a provenance record was made on."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        text = ""
    names = [line.split(":", 1)[1].strip() for line in text.splitlines() if line.startswith("model name")]
    return names[0] if names else (platform.processor() or platform.machine())


def installed(packages: tuple[str, ...] = PACKAGES) -> dict[str, str | None]:
    """Installed version of each package (``None``: not installed)."""
    versions: dict[str, str | None] = {}
    for p in packages:
        try:
            versions[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            versions[p] = None
    return versions


def recorded(provenance: Path) -> dict[str, str | None]:
    """The versions a PROVENANCE.json records (empty if there is none)."""
    path = Path(provenance)
    if not path.is_file():
        return {}
    try:
        return dict(json.loads(path.read_text()).get("versions", {}))
    except (json.JSONDecodeError, AttributeError) as exc:
        raise ValueError(f"{path}: not a PROVENANCE.json ({exc})") from None


def changes(old: dict[str, str | None], new: dict[str, str | None]) -> dict[str, tuple]:
    """``package -> (old, new)`` for every package whose version differs."""
    return {p: (old.get(p), new.get(p)) for p in sorted(old.keys() | new.keys())
            if old.get(p) != new.get(p)}


def describe(diff: dict[str, tuple]) -> str:
    """``mujoco 4.0.1 -> 4.1.0, pymunk 7.3.1 -> 7.4.0``."""
    return ", ".join(f"{p} {a} -> {b}" for p, (a, b) in diff.items())


def startup_line(committed: Path) -> str | None:
    """The line ``snakemake`` prints at its start when the installed versions differ from
    those of the committed report; ``None`` when they agree."""
    diff = changes(recorded(committed), installed()) if Path(committed).is_file() else {}
    if not diff:
        return None
    return (f"versions differ from {committed}: {describe(diff)}; outputs may differ from the "
            f"committed report (pip install -e \".[test]\" -c constraints.txt installs its versions)")


@cache
def _third_party(path: Path) -> frozenset[str]:
    """Top-level names of the non-``replication`` modules a source file imports."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return frozenset(n for n in names if n != "replication")


def imported_packages(modules: list[str], root: Path = PACKAGE_ROOT) -> set[str]:
    """The distributions of :data:`PACKAGES` that the code of ``modules`` (their closure) imports."""
    dists = metadata.packages_distributions()
    found: set[str] = set()
    for name in module_closure(modules, root):
        for top in _third_party(module_file(name, root)):
            found.update(d.lower() for d in dists.get(top, ()))
    return {p for p in PACKAGES if p in found}


def study_packages(spec: Study) -> set[str]:
    """The distributions that a study's trials and analysis import."""
    from replication.config import conditions

    modules = {m for c in conditions(spec.name, "smoke") for m in c.code_modules}
    modules |= {spec.module_name(p) for p in ("analysis", "settings") if spec.has(p)}
    return imported_packages(sorted(modules))
