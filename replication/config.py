"""Study configs: one frozen YAML per study, validated against its JSON schema and the registries.

``experiments/<study>/config.yaml`` lists the conditions (method and task with their
parameters, the same at every scale) and the budgets of the three scales (``smoke`` /
``quick`` / ``paper``). A scale changes budgets (runs, generations, evaluations, episodes,
steps), never the method: budgets and conditions live in separate blocks and the schema forbids
method keys in a budget. The study schema takes ``method:`` and ``task:`` from the registries
(``replication.algorithms.METHODS``, ``replication.tasks.TASKS``); each method and task then
validates its own parameters (``params_schema``, plus ``Algorithm.check``: a NEAT INI is parsed
here), so a bad value fails when the workflow is parsed, naming the file, key and value.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import jsonschema
import yaml

from replication.algorithms import METHODS, get_method, method_module
from replication.codehash import code_digest, files_digest
from replication.guard import check_name_form
from replication.paths import EXPERIMENTS, ROOT  # noqa: F401  (ROOT: re-exported)
from replication.tasks import TASKS, get_task, task_module

if TYPE_CHECKING:
    from replication.algorithms.base import Algorithm
    from replication.tasks.base import TaskSpec

SCHEMA = ROOT / "experiments" / "study.schema.yaml"
SCALES = ("smoke", "quick", "paper")
RUNNER_MODULE = "replication.trial"
INPUTS_MODULE = "replication.inputs"  # the same name as trial.INPUTS_MODULE (a test checks)


class StudyConfigError(ValueError):
    """A study config, scale or condition that does not exist or does not validate."""


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """PyYAML's safe loader, but a mapping with a repeated key is an error (PyYAML keeps the
    last value silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        first: dict = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                mark = first.get(key)
            except TypeError:  # an unhashable key: the base class names it
                break
            if mark is not None:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r} (first at line {mark.line + 1}; YAML would "
                    "keep the last value silently)", key_node.start_mark)
            first[key] = key_node.start_mark
        return super().construct_mapping(node, deep)


def _yaml_error(path: Path, exc: yaml.YAMLError) -> StudyConfigError:
    """One line naming the file, the line and the problem of a YAML error."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem_mark is not None:
        mark = exc.problem_mark
        return StudyConfigError(f"{path}: line {mark.line + 1}, column {mark.column + 1}: "
                                f"{exc.problem}")
    return StudyConfigError(f"{path}: malformed YAML: {exc}".replace("\n", " "))


def _non_finite(obj: Any, at: tuple[str, ...] = ()) -> tuple[tuple[str, ...], float] | None:
    """The path and value of the first non-finite float in ``obj`` (JSON schema's ``number``
    admits NaN and infinity, and ``minimum``/``maximum`` do not reject NaN)."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return at, obj
    items = obj.items() if isinstance(obj, dict) else enumerate(obj) if isinstance(obj, list) else ()
    for key, value in items:
        found = _non_finite(value, (*at, str(key)))
        if found:
            return found
    return None


def _read_text(path: Path) -> str:
    """A config file's text; ``StudyConfigError`` naming it if it is not UTF-8."""
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise StudyConfigError(f"{path}: not UTF-8 text (byte {exc.start}: "
                               f"{exc.object[exc.start:exc.start + 1]!r})") from None


@dataclass(frozen=True)
class Condition:
    """One condition of a study at one scale: method, task and budget, all frozen.

    The method's class and the task's spec are resolved from the registries once, when the
    condition is loaded (``method_class``, ``task_spec``), and travel with it to the runner.
    """

    study: str
    name: str
    scale: str
    base_dir: Path
    method: str
    method_params: Mapping[str, Any]
    task: str
    task_params: Mapping[str, Any]
    inputs: Mapping[str, Any] | None
    runs: int
    max_generations: int
    max_evaluations: int | None
    episodes: int
    max_steps: int | None
    seeds_per_job: int
    test_episodes: int
    method_class: type[Algorithm] = field(repr=False, compare=False)
    task_spec: TaskSpec = field(repr=False, compare=False)

    @property
    def code_modules(self) -> list[str]:
        """The modules whose code the trial runs (their import closure is digested)."""
        mods = [RUNNER_MODULE, method_module(self.method), task_module(self.task)]
        return mods + ([INPUTS_MODULE] if self.inputs else [])

    @cached_property
    def fingerprint(self) -> str:
        """Digest of all that determines a trial but the seed: budget, method, task, their files
        (an INI's text) and the code of the modules the trial runs."""
        skip = ("runs", "seeds_per_job", "base_dir", "method_class", "task_spec", "fingerprint")
        fields = {k: _thaw(v) for k, v in self.__dict__.items() if k not in skip}
        blob = (json.dumps(fields, sort_keys=True, default=str)
                + self.method_class.fingerprint_data(self.method_params, self.base_dir)
                + files_digest(self.task_spec.data_files)
                + json.dumps(self.code_modules) + code_digest(self.code_modules))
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


@lru_cache(maxsize=1)
def study_schema() -> dict:
    """The study schema with ``method`` and ``task`` restricted to the registered names."""
    schema = copy.deepcopy(yaml.safe_load(SCHEMA.read_text()))
    props = schema["properties"]["conditions"]["additionalProperties"]["properties"]
    props["method"] = {"enum": sorted(METHODS)}
    props["task"] = {"enum": sorted(TASKS)}
    return schema


@lru_cache(maxsize=256)
def _validator(schema_json: str) -> jsonschema.protocols.Validator:
    """A checked validator of one schema (``jsonschema.validate`` checks the schema each call)."""
    schema = json.loads(schema_json)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


def _validate(instance: Any, schema: dict, where: str) -> None:
    """``StudyConfigError`` at ``where`` + the failing key's path (``where`` ending in a space:
    the path follows it, else it follows a ``/``)."""
    try:
        error = jsonschema.exceptions.best_match(
            _validator(json.dumps(schema, sort_keys=True)).iter_errors(instance))
        if error is not None:
            raise error
    except jsonschema.ValidationError as exc:
        at = "/".join(str(p) for p in exc.absolute_path)
        sep = "" if where.endswith(" ") else "/"
        place = f"{where}{sep}{at}" if at else where.rstrip()
        raise StudyConfigError(f"{place}: {exc.message}") from None


def _check_condition(path: Path, name: str, cond: dict) -> None:
    """The method's and task's own parameter checks, and their input/output sizes agree."""
    where = f"{path}: conditions/{name}"
    method, task = get_method(cond["method"]), get_task(cond["task"])
    params = cond.get("method_params", {})
    _validate(params, method.params_schema, f"{where}/method_params")
    _validate(cond.get("task_params", {}), task.params_schema, f"{where}/task_params")
    for data_file in task.data_files:
        try:
            _check_data_file(Path(data_file), task.check_data)
        except ValueError as exc:
            raise StudyConfigError(f"{where}: task {cond['task']!r}: {exc}") from None
    try:
        method.check(params, path.parent)
        sizes = method.io_sizes(params, path.parent)
    except (ValueError, OSError) as exc:
        raise StudyConfigError(f"{where}/method_params: {exc}") from None
    n_in, source = task.n_obs, f"task {cond['task']!r}"
    if cond.get("inputs"):
        from replication.inputs import check_input_scheme

        spec = dict(cond["inputs"])
        try:
            check_input_scheme(spec.pop("scheme"), task.n_obs, spec.pop("n_inputs"), **spec)
        except (TypeError, ValueError) as exc:
            raise StudyConfigError(f"{where}/inputs: {exc}") from None
        n_in, source = cond["inputs"]["n_inputs"], f"the input scheme {cond['inputs']['scheme']!r}"
    if sizes is not None and tuple(sizes) != (n_in, task.n_out):
        raise StudyConfigError(
            f"{where}: method_params give {sizes[0]} inputs / {sizes[1]} outputs, but {source} "
            f"gives {n_in} inputs and task {cond['task']!r} takes {task.n_out} outputs")


def _check_data_file(path: Path, check: Callable[[Path], None] | None) -> None:
    """A task's data file exists and (with the task's ``check_data``) loads; once per file state."""
    if not path.is_file():
        raise ValueError(f"data file {path} is missing")
    stat = path.stat()
    _checked_data_file(str(path), stat.st_mtime_ns, stat.st_size, check)


@lru_cache(maxsize=64)
def _checked_data_file(path: str, mtime_ns: int, size: int,
                       check: Callable[[Path], None] | None) -> None:
    if check is not None:
        check(Path(path))


def experiments_folder() -> Path:
    """The study folders now (:data:`EXPERIMENTS`, read at call time: the tests point it elsewhere)."""
    return EXPERIMENTS


def read_yaml_unique(path: Path) -> Any:
    """A YAML file's value, a repeated key refused; ``StudyConfigError`` naming the file, the
    line and the key (PyYAML, and Snakemake's ``--configfile``, keep the last value silently)."""
    try:
        return yaml.load(_read_text(Path(path)), Loader=_UniqueKeyLoader)
    except yaml.YAMLError as exc:
        raise _yaml_error(Path(path), exc) from None


def _experiments(experiments: Path | None) -> Path:
    """The study folders: ``experiments``, else :data:`EXPERIMENTS` (read at call time)."""
    return EXPERIMENTS if experiments is None else Path(experiments)


def _path(study: str, experiments: Path) -> Path:
    """The config of ``study``: a name of a study folder (never a path: ``./neat_a1`` would
    seed another stream, ``../x/neat_a1`` read and write elsewhere)."""
    known = sorted(p.parent.name for p in experiments.glob("*/config.yaml"))
    try:
        check_name_form("study", study, known)
    except ValueError as exc:
        raise StudyConfigError(str(exc)) from None
    path = experiments / study / "config.yaml"
    if not path.is_file():
        raise StudyConfigError(f"unknown study {study!r} (no {path}); known: {', '.join(known)}")
    return path


def read_study(study: str, experiments: Path | None = None) -> dict:
    """The study config checked against the study schema only (imports no method or task).

    For the analysis, which reads a study's conditions as data; :func:`load_study` also runs
    every method's and task's own checks."""
    experiments = _experiments(experiments)
    path = _path(study, experiments)
    return copy.deepcopy(_read(str(path), _read_text(path)))


def load_study(study: str, experiments: Path | None = None, only: str | None = None) -> dict:
    """Load and validate ``experiments/<study>/config.yaml``; errors name the file and key.

    ``only``: run the method's and task's own checks of that one condition (the schema check
    is always the whole file's). A trial job loads its own condition so, importing only its
    method and task (pycma, MuJoCo, ... cost seconds to import); the workflow, which loads
    every condition to build its jobs, checks them all before any job starts."""
    experiments = _experiments(experiments)
    path = _path(study, experiments)
    text, digest = _read_text(path), _study_files_digest(path.parent)
    if only is None:
        return copy.deepcopy(_load_validated(str(path), text, digest))
    return copy.deepcopy(_load_validated_one(str(path), text, digest, only))


def _study_files_digest(folder: Path) -> str:
    """Digest of the files a condition may name (INIs): the cache key of a validated config."""
    h = hashlib.sha256()
    for f in sorted(folder.glob("*.ini")):
        h.update(f.name.encode() + f.read_bytes())
    return h.hexdigest()


@lru_cache(maxsize=32)
def _read(path_str: str, text: str) -> dict:
    path = Path(path_str)
    try:
        raw = yaml.load(text, Loader=_UniqueKeyLoader)
    except yaml.YAMLError as exc:
        raise _yaml_error(path, exc) from None
    found = _non_finite(raw)
    if found:
        raise StudyConfigError(f"{path}: at {'/'.join(found[0])}: {found[1]!r} is not a finite number")
    _validate(raw, study_schema(), f"{path}: at ")
    if raw["study"] != path.parent.name:
        raise StudyConfigError(f"{path}: study is {raw['study']!r}, expected {path.parent.name!r}")
    for name, cond in raw["conditions"].items():
        for scale in SCALES:
            if cond["budget"] not in raw["budgets"][scale]:
                raise StudyConfigError(
                    f"{path}: conditions/{name}/budget: {cond['budget']!r} missing in budgets/{scale}")
    return raw


@lru_cache(maxsize=32)
def _load_validated(path_str: str, text: str, files_digest: str) -> dict:
    raw = _read(path_str, text)
    for name, cond in raw["conditions"].items():
        _check_condition(Path(path_str), name, cond)
    return raw


@lru_cache(maxsize=256)
def _load_validated_one(path_str: str, text: str, files_digest: str, name: str) -> dict:
    raw = _read(path_str, text)
    if name in raw["conditions"]:  # an unknown name: :func:`condition` names the known ones
        _check_condition(Path(path_str), name, raw["conditions"][name])
    return raw


def condition(study: str, name: str, scale: str, experiments: Path | None = None,
              raw: dict | None = None) -> Condition:
    """The frozen :class:`Condition` ``name`` of ``study`` at ``scale`` (``raw``: a loaded config)."""
    experiments = _experiments(experiments)
    if scale not in SCALES:
        raise StudyConfigError(f"unknown scale {scale!r}; choose one of {', '.join(SCALES)}")
    raw = load_study(study, experiments, only=name) if raw is None else raw
    if name not in raw["conditions"]:
        raise StudyConfigError(
            f"unknown condition {name!r} of {study}; known: {', '.join(raw['conditions'])}")
    cond = raw["conditions"][name]
    budget = raw["budgets"][scale][cond["budget"]]
    return Condition(
        study=study, name=name, scale=scale, base_dir=experiments / study,
        method=cond["method"], method_params=_freeze(cond.get("method_params", {})),
        task=cond["task"], task_params=_freeze(cond.get("task_params", {})),
        inputs=_freeze(cond.get("inputs")), runs=budget["runs"],
        max_generations=budget["max_generations"], max_evaluations=budget.get("max_evaluations"),
        episodes=budget.get("episodes", 1), max_steps=budget.get("max_steps"),
        seeds_per_job=budget.get("seeds_per_job", 1), test_episodes=budget.get("test_episodes", 0),
        method_class=get_method(cond["method"]), task_spec=get_task(cond["task"]),
    )


def conditions(study: str, scale: str, experiments: Path | None = None) -> list[Condition]:
    """Every condition of ``study`` at ``scale``, in config order."""
    experiments = _experiments(experiments)
    raw = load_study(study, experiments)
    return [condition(study, n, scale, experiments, raw) for n in raw["conditions"]]


BUDGET_KEYS = ("runs", "max_generations", "max_evaluations", "episodes", "max_steps",
               "seeds_per_job", "test_episodes")
BUDGET_BEGIN, BUDGET_END = "<!-- budgets: generated from config.yaml -->", "<!-- /budgets -->"


def budget_table(study: str, experiments: Path | None = None) -> str:
    """The budgets of every scale as a Markdown table (kept in the study README; a test checks it).

    One row per budget; a cell lists the keys the budget sets, ``-`` for keys it leaves unset."""
    experiments = _experiments(experiments)
    raw = read_study(study, experiments)
    used = {n: c["budget"] for n, c in raw["conditions"].items()}
    keys = [k for k in BUDGET_KEYS if any(k in b for s in SCALES for b in raw["budgets"][s].values())]
    lines = [BUDGET_BEGIN, "", f"Cells: {' / '.join(keys)}.", "",
             "| budget | conditions | " + " | ".join(SCALES) + " |", "|---|---|" + "---|" * len(SCALES)]
    for name in raw["budgets"]["smoke"]:
        conds = [n for n, b in used.items() if b == name]
        cells = [" / ".join(str(raw["budgets"][s][name].get(k, "-")) for k in keys) for s in SCALES]
        lines.append(f"| `{name}` | {len(conds)} | " + " | ".join(cells) + " |")
    return "\n".join(lines + ["", BUDGET_END])


def readme_budget_table(readme: Path) -> str | None:
    """The generated budget table inside a README, or ``None`` if it has none."""
    text = Path(readme).read_text()
    if BUDGET_BEGIN not in text or BUDGET_END not in text:
        return None
    return text[text.index(BUDGET_BEGIN):text.index(BUDGET_END) + len(BUDGET_END)]
