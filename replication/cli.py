"""``python -m replication``: one seeded trial, a chunk of trials, analysis, report, benchmarks.

Snakemake rules call these subcommands (thin wrappers around importable functions). Every
user error (unknown study, condition or scale, bad config key or value, malformed INI, a seed
outside [0, 2**63), missing file, unwritable output place) ends with one line ``error: ...``
naming the problem and exit status 2. Output places are checked writable (a probe file written
and removed) before any work starts, and the config before that: a failure writes nothing.
"""

from __future__ import annotations

import argparse
import functools
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from replication.config import SCALES
from replication.places import check_writable, existing_dir
from replication.verify import DEFAULT_BUDGET, DEFAULT_SAMPLE

if TYPE_CHECKING:
    from replication.study import Command, Study


def _registered(study: str, data: bool = False) -> str:
    """``study`` if it is a registered study (``replication.studies.STUDIES``); with ``data``,
    its data tables' values are checked too (``replication.datafiles``)."""
    from replication.config import experiments_folder
    from replication.datafiles import check_study_data
    from replication.guard import check_name
    from replication.studies import STUDIES

    check_name("study", study, STUDIES)
    if data:
        check_study_data(experiments_folder() / study)
    return study


def _trial(args: argparse.Namespace) -> None:
    from replication.config import condition
    from replication.trial import SEED_LIMIT, run_trial

    if not 0 <= args.seed < SEED_LIMIT:
        raise ValueError(f"--seed must be a non-negative integer below 2**63, got {args.seed}")
    cond = condition(args.study, args.condition, args.scale)
    out = Path(args.out or f"results/{args.study}/{args.scale}/{args.condition}")
    check_writable(out, "--out")
    summary = run_trial(cond, args.seed, out)
    keep = {k: v for k, v in summary.items() if k not in ("genome", "test_returns")}
    print(json.dumps(keep, indent=1, sort_keys=True))


def _chunk(args: argparse.Namespace) -> None:
    from replication.config import condition
    from replication.jobs import run_chunk

    condition(args.study, args.condition, args.scale)  # a bad config fails before the probe
    check_writable(Path(args.out), "--out")
    run_chunk(args.study, args.condition, args.scale, args.chunk, Path(args.out))


def _analyse(args: argparse.Namespace) -> None:
    from replication.workflow import analyse

    _registered(args.study, data=True)
    check_writable(Path(args.paper), "--paper")
    existing_dir(args.results, "--results")
    analyse(args.study, args.scale, Path(args.results), Path(args.paper))


def _report(args: argparse.Namespace) -> None:
    from replication.analysis.report import write_report
    from replication.studies import STUDIES, get_study

    for study in args.studies:
        _registered(study, data=True)
    existing_dir(args.results, "--results")
    check_writable(Path(args.paper), "--paper")
    findings = [s for s in args.studies if s in STUDIES and get_study(s).findings]
    write_report(args.studies, args.scale, Path(args.paper), Path(args.results), findings)


def _bench(args: argparse.Namespace) -> None:
    from replication.studies import get_study, run_benchmark, with_bench

    if args.write_rates:
        from replication.costs import write_rates

        for study in ([args.study] if args.study else with_bench()):
            print(write_rates(get_study(study), quick=args.quick))
        return
    if not args.study:
        raise ValueError("bench needs a study (or --write-rates for every study)")
    run_benchmark(args.study, quick=args.quick)


def _compare(args: argparse.Namespace) -> None:
    from replication.analysis.compare import write_comparison
    from replication.guard import check_output
    from replication.studies import registry

    existing_dir(args.new, "--new")
    existing_dir(args.committed, "--committed")
    check_output(args.new, "--new")  # COMPARISON.md is written into it
    write_comparison(Path(args.new), Path(args.committed), registry())


def _publish(args: argparse.Namespace) -> None:
    from replication.analysis.compare import publish
    from replication.guard import check_publish_target
    from replication.studies import registry

    existing_dir(args.new, "--new")
    check_publish_target(args.new, args.committed)
    files = publish(Path(args.new), Path(args.committed), registry(), force=args.force)
    print(f"published {len(files)} files from {args.new} to {args.committed}")


def _costs(args: argparse.Namespace) -> None:
    from replication.atomic import atomic_write
    from replication.costs import (
        COST_BEGIN,
        cost_block,
        cost_rows,
        cost_table,
        readme_cost_block,
        write_scales,
    )
    from replication.studies import STUDIES, get_study, registry

    for study in [args.study] if args.study else STUDIES:
        _registered(study, data=True)
    studies = [get_study(args.study)] if args.study else list(registry())
    rows = cost_rows(studies)
    if not args.write:
        print(cost_table(rows))
        return
    if args.study:
        raise ValueError("budgets --cost --write writes the whole table: give no study")
    readme = Path(args.readme)
    old = readme_cost_block(readme)
    if old is None:
        raise ValueError(f"{readme}: no '{COST_BEGIN}' block to update")
    atomic_write(readme, readme.read_text().replace(old, cost_block(rows)))
    for path in write_scales(rows, studies):
        print(path)


def _budgets(args: argparse.Namespace) -> None:
    from replication.atomic import atomic_write
    from replication.config import BUDGET_BEGIN, EXPERIMENTS, budget_table, readme_budget_table

    if args.cost:
        _costs(args)
        return
    if not args.study:
        raise ValueError("budgets needs a study (or --cost for the cost table of every study)")
    table = budget_table(args.study)
    if not args.write:
        print(table)
        return
    readme = EXPERIMENTS / args.study / "README.md"
    old = readme_budget_table(readme)
    if old is None:
        raise ValueError(f"{readme}: no '{BUDGET_BEGIN}' block to update")
    atomic_write(readme, readme.read_text().replace(old, table))


def _summary(args: argparse.Namespace) -> None:
    from replication.analysis.report import SUMMARY_BEGIN, readme_summary_block, summary_block
    from replication.atomic import atomic_write

    block = summary_block(existing_dir(args.paper, "--paper"))
    if not args.write:
        print(block)
        return
    readme = Path(args.readme)
    old = readme_summary_block(readme)
    if old is None:
        raise ValueError(f"{readme}: no '{SUMMARY_BEGIN}' block to update")
    atomic_write(readme, readme.read_text().replace(old, block))


def _settings(args: argparse.Namespace) -> None:
    from replication.studies import write_settings

    _registered(args.study)
    check_writable(Path(args.out), "--out")
    write_settings(args.study, Path(args.out))


def _show(args: argparse.Namespace) -> None:
    from replication.animate import animate
    from replication.config import condition
    from replication.trial import SEED_LIMIT

    if not 0 <= args.seed < SEED_LIMIT:
        raise ValueError(f"--seed must be a non-negative integer below 2**63, got {args.seed}")
    cond = condition(args.study, args.condition, args.scale)
    results = Path(args.results or f"results/{args.study}/{args.scale}")
    out = Path(args.out or f"results/{args.scale}/show/{args.study}_{args.condition}_seed{args.seed}.gif")
    if out.suffix != ".gif":
        raise ValueError(f"--out {str(out)!r}: the animation is a GIF; name it <file>.gif")
    check_writable(out.parent, "--out")
    meta = animate(cond, args.seed, results, out)
    print(f"{out}: {cond.study}/{cond.name} seed {args.seed}, generation {meta['generation']}, "
          f"score {meta['score']!r}")


def _verify(args: argparse.Namespace) -> None:
    from replication.studies import registry
    from replication.verify import main_exit, parse_sample, verify

    n = parse_sample(args.sample)
    if not args.budget > 0:
        raise ValueError(f"--budget must be a positive number of core-seconds, got {args.budget}")
    outcomes = verify(registry(), existing_dir(args.paper_dir, "--paper-dir"), args.scale, n,
                      args.seed, args.budget, out=lambda line: print(line, flush=True))
    if main_exit(outcomes):
        raise SystemExit(1)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m replication``."""
    p = argparse.ArgumentParser(prog="python -m replication", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    t = sub.add_parser("trial", help="run one seeded trial and print its summary")
    t.add_argument("study")
    t.add_argument("condition")
    t.add_argument("--seed", type=int, required=True)
    t.add_argument("--scale", choices=SCALES, default="quick")
    t.add_argument("--out", help="output folder (default results/<study>/<scale>/<condition>)")
    t.set_defaults(func=_trial)

    c = sub.add_parser("chunk", help="run one job's seeds of a condition (used by Snakemake)")
    c.add_argument("study")
    c.add_argument("condition")
    c.add_argument("--scale", choices=SCALES, required=True)
    c.add_argument("--chunk", type=int, required=True)
    c.add_argument("--out", required=True)
    c.set_defaults(func=_chunk)

    for name, what, nargs, func, help_ in (
            ("analyse", "study", None, _analyse, "tables, figures and claim verdicts of one study"),
            ("report", "studies", "+", _report, "assemble replication.md and PROVENANCE.json")):
        a = sub.add_parser(name, help=help_)
        a.add_argument(what, nargs=nargs)
        a.add_argument("--scale", choices=SCALES, required=True)
        a.add_argument("--results", required=True)
        a.add_argument("--paper", required=True)
        a.set_defaults(func=func)

    b = sub.add_parser("bench", help="print speed figures of a study's batched pipeline")
    b.add_argument("study", nargs="?")
    b.add_argument("--quick", action="store_true", help="fewer repetitions")
    b.add_argument("--write-rates", action="store_true",
                   help="measure only the work units' rates and write experiments/<study>/rates.csv "
                        "(every study if none is given)")
    b.set_defaults(func=_bench)
    e = sub.add_parser("settings", help="a study's settings-as-run tables (used by Snakemake)")
    e.add_argument("study")
    e.add_argument("--out", required=True)
    e.set_defaults(func=_settings)
    g = sub.add_parser("budgets", help="a study's budget table (as kept in its README); --cost: "
                                       "the cost table of every study and scale")
    g.add_argument("study", nargs="?")
    g.add_argument("--write", action="store_true",
                   help="update the table in the study README (with --cost: the cost block in "
                        "--readme and the core_hours of experiments/<study>/scales.csv)")
    g.add_argument("--cost", action="store_true",
                   help="trials, work units, measured rates and core-hours per study and scale")
    g.add_argument("--readme", default="README.md", help="README whose cost block --cost --write updates")
    g.set_defaults(func=_budgets)
    m = sub.add_parser("summary", help="the summary table of a report folder (as kept in README.md)")
    m.add_argument("--paper", default="paper", help="report folder (default: the committed paper/)")
    m.add_argument("--readme", default="README.md", help="README whose summary block --write updates")
    m.add_argument("--write", action="store_true", help="update the summary block in the README")
    m.set_defaults(func=_summary)
    k = sub.add_parser("compare", help="regenerated report folder vs the committed paper/")
    k.add_argument("--new", required=True)
    k.add_argument("--committed", default="paper")
    k.set_defaults(func=_compare)
    u = sub.add_parser("publish", help="replace the committed paper/ by a regenerated folder")
    u.add_argument("--new", required=True)
    u.add_argument("--committed", default="paper")
    u.add_argument("--force", action="store_true",
                   help="publish even a report that is not complete at the default scale")
    u.set_defaults(func=_publish)
    _study_commands(sub)
    w = sub.add_parser("show", help="animate a finished trial's champion on the episode it was "
                                    "scored on (a GIF)")
    w.add_argument("study")
    w.add_argument("condition")
    w.add_argument("--seed", type=int, required=True)
    w.add_argument("--scale", choices=SCALES, default="quick")
    w.add_argument("--results", help="the study's results folder (default results/<study>/<scale>)")
    w.add_argument("--out", help="the GIF to write (default results/<scale>/show/<study>_<condition>_seed<N>.gif)")
    w.set_defaults(func=_show)
    v = sub.add_parser("verify", help="rerun a seeded sample of the report's trials and compare "
                                      "the per-run values it holds (exit 1 on a difference)")
    v.add_argument("--sample", default=str(DEFAULT_SAMPLE),
                   help=f"trials to draw (default {DEFAULT_SAMPLE}), or 'all'")
    v.add_argument("--seed", type=int, default=0, help="seed of the draw (default 0)")
    v.add_argument("--scale", choices=SCALES, default="quick")
    v.add_argument("--paper-dir", default="paper", help="report folder (default: the committed paper/)")
    v.add_argument("--budget", type=float, default=DEFAULT_BUDGET,
                   help=f"estimated core-seconds the drawn sample may cost (default {DEFAULT_BUDGET:.0f})")
    v.set_defaults(func=_verify)
    return p


def _study_commands(sub: argparse._SubParsersAction) -> None:
    """The subcommands the studies declare (``Study.commands``), each dispatched to its study's
    function with the arguments by name: no study's command is written here."""
    from replication.studies import registry

    for study in registry():
        for cmd in study.commands:
            c = sub.add_parser(cmd.name, help=f"{study.name}: {cmd.help}")
            for arg in cmd.arguments:
                c.add_argument(arg.name, type=arg.type, help=arg.help,
                               **({"required": True} if arg.name.startswith("-") else {}))
            c.set_defaults(func=functools.partial(_study_command, study, cmd))


def _study_command(study: Study, cmd: Command, args: argparse.Namespace) -> None:
    study.command(cmd)(**{a.dest: getattr(args, a.dest) for a in cmd.arguments})


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    args = build_parser().parse_args(argv)
    from replication import numeric
    from replication.config import StudyConfigError

    if (line := numeric.check()) is not None:  # numpy loaded before the pin (replication.numeric)
        print(line, file=sys.stderr)

    try:
        args.func(args)
    except (StudyConfigError, ValueError, OSError, KeyError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        if isinstance(exc, OSError) and exc.strerror:  # the file and the reason, no errno
            msg = f"{exc.filename}: {exc.strerror}" if exc.filename else exc.strerror
        print(f"error: {msg}".replace("\n", " "), file=sys.stderr)
        return 2
    return 0
