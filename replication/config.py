"""Study configs: one frozen YAML per study, validated against its JSON schema.

``experiments/<study>/config.yaml`` lists the conditions (method and task, scale-invariant) and
the budgets of the three scales (``smoke`` / ``quick`` / ``paper``). A scale changes budgets
(runs, generations, episodes, steps), never the method: budgets and conditions live in separate
blocks and the schema forbids method keys in a budget.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, Mapping

import jsonschema
import yaml

ROOT = Path(__file__).resolve().parents[1]
#: the study folders; ``REPLICATION_EXPERIMENTS`` points elsewhere (tests of bad configs do)
EXPERIMENTS = Path(os.environ.get("REPLICATION_EXPERIMENTS", ROOT / "experiments"))
SCHEMA = ROOT / "experiments" / "study.schema.yaml"
SCALES = ("smoke", "quick", "paper")


class StudyConfigError(ValueError):
    """A study config, scale or condition that does not exist or does not validate."""


@dataclass(frozen=True)
class Condition:
    """One condition of a study at one scale: method, task and budget, all frozen."""

    study: str
    name: str
    scale: str
    ini: Path
    task: str
    task_params: Mapping[str, Any]
    inputs: Mapping[str, Any] | None
    neat: Mapping[str, Mapping[str, Any]]
    runs: int
    max_generations: int
    episodes: int
    max_steps: int | None
    seeds_per_job: int
    test_episodes: int

    @property
    def fingerprint(self) -> str:
        """Digest of everything that determines a trial but the seed: budget, task, INI text."""
        fields = {k: _thaw(v) for k, v in self.__dict__.items() if k not in ("runs", "seeds_per_job", "ini")}
        blob = json.dumps(fields, sort_keys=True, default=str) + self.ini.read_text()
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    @property
    def seeds(self) -> list[int]:
        """The trial seeds of this condition: 0 .. runs-1."""
        return list(range(self.runs))

    @property
    def chunks(self) -> list[list[int]]:
        """Seeds grouped into jobs of ``seeds_per_job``."""
        s, k = self.seeds, self.seeds_per_job
        return [s[i:i + k] for i in range(0, len(s), k)]


def _thaw(obj: Any) -> Any:
    if isinstance(obj, MappingProxyType):
        return {k: _thaw(v) for k, v in obj.items()}
    if isinstance(obj, tuple):
        return [_thaw(v) for v in obj]
    return obj


def _freeze(obj: Any) -> Any:
    if isinstance(obj, dict):
        return MappingProxyType({k: _freeze(v) for k, v in obj.items()})
    if isinstance(obj, list):
        return tuple(_freeze(v) for v in obj)
    return obj


def load_study(study: str, experiments: Path = EXPERIMENTS) -> dict:
    """Load and validate ``experiments/<study>/config.yaml``; errors name the file and key."""
    path = experiments / study / "config.yaml"
    if not path.is_file():
        known = sorted(p.parent.name for p in experiments.glob("*/config.yaml"))
        raise StudyConfigError(f"unknown study {study!r} (no {path}); known: {', '.join(known)}")
    try:
        raw = yaml.load(path.read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError as exc:
        raise StudyConfigError(f"{path}: malformed YAML: {exc}") from exc
    schema = yaml.safe_load(SCHEMA.read_text())
    try:
        jsonschema.validate(raw, schema)
    except jsonschema.ValidationError as exc:
        where = "/".join(str(p) for p in exc.absolute_path) or "(top level)"
        raise StudyConfigError(f"{path}: at {where}: {exc.message}") from exc
    if raw["study"] != study:
        raise StudyConfigError(f"{path}: study is {raw['study']!r}, expected {study!r}")
    for name, cond in raw["conditions"].items():
        if not (path.parent / cond["ini"]).is_file():
            raise StudyConfigError(f"{path}: conditions/{name}/ini: file {cond['ini']!r} not found")
        for scale in SCALES:
            if cond["budget"] not in raw["budgets"][scale]:
                raise StudyConfigError(
                    f"{path}: conditions/{name}/budget: {cond['budget']!r} missing in budgets/{scale}")
    return raw


def condition(study: str, name: str, scale: str, experiments: Path = EXPERIMENTS,
              raw: dict | None = None) -> Condition:
    """The frozen :class:`Condition` ``name`` of ``study`` at ``scale`` (``raw``: a loaded config)."""
    if scale not in SCALES:
        raise StudyConfigError(f"unknown scale {scale!r}; choose one of {', '.join(SCALES)}")
    raw = load_study(study, experiments) if raw is None else raw
    if name not in raw["conditions"]:
        raise StudyConfigError(
            f"unknown condition {name!r} of {study}; known: {', '.join(raw['conditions'])}")
    cond = raw["conditions"][name]
    budget = raw["budgets"][scale][cond["budget"]]
    return Condition(
        study=study, name=name, scale=scale, ini=experiments / study / cond["ini"],
        task=cond["task"], task_params=_freeze(cond.get("task_params", {})),
        inputs=_freeze(cond.get("inputs")), neat=_freeze(cond.get("neat", {})), runs=budget["runs"],
        max_generations=budget["max_generations"], episodes=budget.get("episodes", 1),
        max_steps=budget.get("max_steps"), seeds_per_job=budget.get("seeds_per_job", 1),
        test_episodes=budget.get("test_episodes", 0),
    )


def conditions(study: str, scale: str, experiments: Path = EXPERIMENTS) -> list[Condition]:
    """Every condition of ``study`` at ``scale``, in config order."""
    raw = load_study(study, experiments)
    return [condition(study, n, scale, experiments, raw) for n in raw["conditions"]]
