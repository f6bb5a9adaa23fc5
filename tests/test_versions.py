"""The reproduce command installs the versions paper/ was made with; a version change is named."""

from __future__ import annotations

import json
import re
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from replication import versions
from replication.analysis.compare import compare, markdown
from replication.studies import registry

ROOT = Path(__file__).resolve().parents[1]


def _pins() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, version = line.split("==")
            pins[canonicalize_name(name)] = version
    return pins


def _requirements() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = list(project["dependencies"])
    for extra in project.get("optional-dependencies", {}).values():
        reqs += extra
    return [Requirement(r) for r in reqs]


def test_constraints_pin_every_dependency_inside_its_range():
    pins = _pins()
    for req in _requirements():
        name = canonicalize_name(req.name)
        assert name in pins, f"constraints.txt does not pin {req.name}"
        assert req.specifier.contains(pins[name], prereleases=True), \
            f"constraints.txt pins {req.name}=={pins[name]}, outside pyproject's {req.specifier}"
        for extra in req.extras:  # gymnasium[box2d]: its extra's packages are pinned too
            assert extra != "box2d" or "box2d" in pins


def test_constraints_equal_the_committed_provenance():
    pins = _pins()
    recorded = versions.recorded(ROOT / "paper" / "PROVENANCE.json")
    assert set(recorded) == set(versions.PACKAGES)
    for package, version in recorded.items():
        assert pins.get(canonicalize_name(package)) == version, package


def test_readme_reproduce_command_installs_the_constraints():
    readme = (ROOT / "README.md").read_text()
    assert re.search(r'pip install -e "\.\[test\]" -c constraints\.txt && snakemake', readme)


def _report(folder: Path, versions_: dict, a1_value: str) -> Path:
    (folder / "neat_a1" / "tables").mkdir(parents=True)
    (folder / "neat_a1" / "tables" / "a1_winners.csv").write_text(f"x\n{a1_value}\n")
    (folder / "neat_sane_gathering").mkdir()
    (folder / "neat_sane_gathering" / "claims.csv").write_text("claim_id\na\n")
    (folder / "PROVENANCE.json").write_text(json.dumps({"scale": "quick", "versions": versions_}))
    return folder


def test_comparison_heads_with_version_changes_and_names_the_imported_package(tmp_path):
    old = {"mujoco": "4.0.1", "pymunk": "7.3.1", "numpy": "2.4.6"}
    new = {"mujoco": "4.1.0", "pymunk": "7.4.0", "numpy": "2.4.6"}
    committed = _report(tmp_path / "committed", old, "1.0")
    regenerated = _report(tmp_path / "new", new, "2.0")
    result = compare(regenerated, committed, registry())
    assert result["versions"] == {"mujoco": ["4.0.1", "4.1.0"], "pymunk": ["7.3.1", "7.4.0"]}
    assert list(result["explained"]) == ["neat_a1"]  # the gathering outputs are identical
    assert "mujoco 4.0.1 -> 4.1.0 differs and the study's code imports mujoco" in result["explained"]["neat_a1"]
    assert "pymunk" not in result["explained"]["neat_a1"]  # neat_a1 imports no pymunk
    text = markdown(result, regenerated, committed)
    assert text.index("mujoco 4.0.1 -> 4.1.0, pymunk 7.3.1 -> 7.4.0") < text.index("byte-identical")


def test_startup_line_names_each_changed_package(tmp_path):
    prov = tmp_path / "PROVENANCE.json"
    prov.write_text(json.dumps({"versions": {**versions.installed(), "mujoco": "0.0.1"}}))
    line = versions.startup_line(prov)
    assert line is not None and f"mujoco 0.0.1 -> {versions.installed()['mujoco']}" in line
    prov.write_text(json.dumps({"versions": versions.installed()}))
    assert versions.startup_line(prov) is None
