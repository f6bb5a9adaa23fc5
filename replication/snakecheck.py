"""Checks the workflow runs when it is parsed: one line ``error: ...`` and exit status 2, as the
command line does, before any job starts.

- :func:`checked` turns a config error (a bad study config, INI or data table) into that line
  instead of Snakemake's report with stack frames;
- :func:`check_configfiles`: a ``--configfile`` with a repeated key (YAML keeps the last value
  silently) is refused;
- :func:`check_paper_dir`: the workflow never writes into the committed ``paper/`` or the source
  tree (``replication.guard``);
- :func:`publish_guard`: ``snakemake publish`` of a scale the committed ``paper/`` is not kept at
  is refused before its jobs are built, not after they have run;
- :func:`mark_damaged_chunks`: every existing chunk file is checked by content on every run; a
  damaged one (edited, copied from another condition, its trials' files changed) is named in a
  warning, and :func:`damage_param` gives the analysis rule a parameter that differs from any
  recorded one, so the analysis reruns and fails naming it on every run. (Neither mtime nor
  Snakemake's input checksums can: a failed ``update()`` job records the damaged input's
  checksum, and the next run says "Nothing to be done".)
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, NoReturn

from replication.config import Condition, StudyConfigError, read_yaml_unique
from replication.guard import check_output
from replication.integrity import chunk_problem

ERRORS = (StudyConfigError, ValueError, OSError, KeyError)


def one_line(exc: BaseException) -> str:
    """The message of ``exc`` as the command line prints it (``error: ...``, one line)."""
    msg: object = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
    if isinstance(exc, OSError) and exc.strerror:
        msg = f"{exc.filename}: {exc.strerror}" if exc.filename else exc.strerror
    return f"error: {msg}".replace("\n", " ")


def fail(message: str) -> NoReturn:
    """Print ``message`` (one line, ``error: `` prefixed) and exit with status 2."""
    text = message if message.startswith("error: ") else f"error: {message}"
    print(text.replace("\n", " "), file=sys.stderr, flush=True)
    sys.exit(2)


def checked(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``fn(*args, **kwargs)``; a user error (:data:`ERRORS`) ends the workflow in one line."""
    try:
        return fn(*args, **kwargs)
    except ERRORS as exc:
        fail(one_line(exc))


def validate_config(config: dict, schema_path: str | Path) -> None:
    """Snakemake's ``validate`` (which also fills the schema's defaults), its multi-line report
    turned into one line naming the schema file, the key and the value."""
    import jsonschema
    import yaml
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    try:
        validate(config, str(schema_path))
    except WorkflowError:
        schema = yaml.safe_load(Path(schema_path).read_text())
        error = jsonschema.exceptions.best_match(
            jsonschema.validators.validator_for(schema)(schema).iter_errors(config))
        if error is None:
            raise
        key = ".".join(str(k) for k in error.absolute_path) or "(top level)"
        value = error.instance if error.absolute_path else ""
        name = Path(schema_path).name  # the root workflow's schema, beside the Snakefile
        fail(f"{name}: --config {key} = {value!r}: {error.message}"
             if error.absolute_path else f"{name}: --config: {error.message}")


def check_configfiles(paths: Iterable[str | Path]) -> None:
    """Each ``--configfile`` read again with repeated keys refused (Snakemake keeps the last)."""
    for path in paths:
        checked(read_yaml_unique, Path(path))


def check_deployment(methods: Iterable[object]) -> None:
    """No software deployment method (``--software-deployment-method conda|apptainer|env-modules``):
    every job runs the Python that runs snakemake, by its absolute path (the same environment on
    a shared filesystem), so an environment Snakemake would build or load would be used by no
    job. The rules' ``conda:`` directive names the package's own environment file for
    ``snakemake --lint`` only."""
    names = sorted(str(getattr(m, "name", m)).lower() for m in methods)
    if names:
        fail(f"--software-deployment-method {' '.join(names)}: not supported; the jobs run the"
             f" Python that runs snakemake ({sys.executable}); install the package there"
             " (README, Running the paper scale on a cluster)")


def check_paper_dir(paper: str) -> None:
    """The report folder (``paper_dir``) is no place of the repository (``replication.guard``)."""
    checked(check_output, paper, "paper_dir")


def publish_guard(scale: str, default: str) -> Callable[[object], list[str]]:
    """An input function of the publish rule: ``[]``, or the refusal (one line) when ``scale``
    is not the committed ``paper/``'s scale ``default``, before any job of the run is built."""
    def guard(wildcards: object) -> list[str]:
        if scale != default:
            fail(f"publish: scale = {scale!r}, but the committed paper/ holds the default scale "
                 f"{default!r} (not published; `snakemake publish` at the default scale, or "
                 "`python -m replication publish --force`)")
        return []
    return guard


def mark_damaged_chunks(conditions: Iterable[Condition], results: str | Path) -> list[str]:
    """Check every existing chunk file of ``conditions`` under ``results`` by its content; warn
    in one line about each damaged one; the problems (for :func:`damage_param`)."""
    from replication.workflow import chunk_identity, rerun_hint

    problems = []
    for cond in conditions:
        for k, seeds in enumerate(cond.chunks):
            path = Path(results) / cond.name / f"chunk_{k}.json"
            if not path.is_file():
                continue
            problem = chunk_problem(path, chunk_identity(cond), seeds)
            if problem is not None:
                print(f"warning: {problem} (found by content; to rerun its job: "
                      f"{rerun_hint(cond.study, cond.scale, path)})", file=sys.stderr, flush=True)
                problems.append(problem)
    return problems


def damage_param(problems: list[str]) -> str:
    """A parameter of the analysis rule: empty while every chunk is intact, else the problems
    and this run's time, so that it never equals the value a failed run recorded (Snakemake's
    ``params`` trigger reruns the analysis, which fails naming the file, on every run). After
    the damaged job is rerun, the analysis runs once more (its recorded value was not empty)."""
    return "; ".join(problems) + f" (seen at {time.time_ns()})" if problems else ""
