# Rules of one study: trials in jobs of several seeds, the study's settings tables, its analysis.
# The including Snakefile (experiments/<study>/Snakefile) sets STUDY; the root Snakefile includes
# every study's Snakefile in turn, so each rule is named after its study (`<study>_trials`, ...)
# and binds its study's values when it is defined. Paths are relative to the working directory
# (the repository root). Each rule is a thin wrapper around `python -m replication ...`.
import os
import sys

from replication.analysis.report import figure_labels as _figure_labels
from replication.animate import animation_labels as _animation_labels, read_animations as _read_animations
from replication.cluster import LOCAL_EXECUTORS as _LOCAL_EXECUTORS, job_size as _job_size
from replication.cluster import group_members as _group_members, load_sizes as _load_sizes
from replication.cluster import site_resources as _site_resources
from replication.codehash import code_digest
from replication.config import conditions as _conditions
from replication.costs import job_seconds as _job_seconds
from replication.datafiles import check_study_data as _check_study_data, study_reads as _study_reads
from replication.paths import EXPERIMENTS as _EXPERIMENTS, ROOT as _ROOT
from replication.snakecheck import check_paper_dir as _check_paper_dir, checked as _checked
from replication.snakecheck import damage_param as _damage_param, mark_damaged_chunks as _mark_damaged_chunks
from replication.studies import STUDIES as _REGISTERED, Study as _Study, get_study as _get_study

SCALE = config.get("scale", "quick")
PAPER = config.get("paper_dir") or f"results/{SCALE}/paper"
_check_paper_dir(PAPER)  # never the committed paper/ or the source tree: one line, exit 2
RESULTS = f"results/{STUDY}/{SCALE}"
PY = sys.executable
SPEC = _get_study(STUDY) if STUDY in _REGISTERED else _Study(STUDY)  # tests' ad-hoc studies
# a config error ends the run in one line `error: ...` (exit 2), as on the command line
CONDITIONS = {c.name: c for c in _checked(_conditions, STUDY, SCALE)}
CHUNKS = [f"{RESULTS}/{c.name}/chunk_{k}.json" for c in CONDITIONS.values() for k in range(len(c.chunks))]
EXTRA_INPUTS = [f"{RESULTS}/{name}" for name in SPEC.analysis_inputs]
if SPEC.has("settings"):
    EXTRA_INPUTS.append(f"{RESULTS}/settings")
# the study's data tables the analysis reads (the source's values, the scales that would test a
# claim, the figure list): an edit to one reruns the analysis, never a stale report
# (rates.csv and units.csv only feed the cost table; the claims' testable_at reads run_costs.csv)
STUDY_DATA = sorted(str(p) for p in (_EXPERIMENTS / STUDY).glob("*.csv")
                    if p.name not in ("rates.csv", "units.csv", "animations.csv"))
# every file the settings, analysis and test-score rules may read (the study schema, the study
# folder's data files, its tasks' data files): each such rule lists them all as inputs, so an
# edited task set or INI reruns the tables computed from it (tests/test_rule_inputs.py traces it)
STUDY_READS = _study_reads(_EXPERIMENTS / STUDY,
                           sorted({str(f) for c in CONDITIONS.values() for f in c.task_spec.data_files}))
if STUDY in _REGISTERED:  # the data tables' values mean what they must (datafiles.py)
    _checked(_check_study_data, _EXPERIMENTS / STUDY)
# damage is found by content on every run, not by mtime or Snakemake's checksums: a damaged
# chunk is named, and the analysis's `params.damaged` reruns it to fail naming the file
# (replication.snakecheck)
# (in the main process only: a cluster job parses the workflow again and needs no check)
DAMAGED = _mark_damaged_chunks(CONDITIONS.values(), RESULTS) if workflow.is_main_process else []


# a Slurm job's size (profiles/slurm/resources.yaml) with the site's settings on top (config keys
# slurm_partition, slurm_account, slurm_qos, slurm_runtime_max; replication/cluster.py) are
# the resources of each job that may run on Slurm; tests' ad-hoc studies have no size (the
# profile's default-resources then).
SLURM_SIZES = _checked(_load_sizes, _ROOT / "profiles" / "slurm" / "resources.yaml")


def slurm_resources(rule):
    """The resources of a rule's jobs other than cpus_per_task: its size and the site's. A rule
    whose jobs are grouped (the Slurm profile's groups, or --groups / --group-components) gets
    its share of the site's runtime ceiling, since a group job's members run one after another:
    so the runtime is read when a job is planned (the group settings are not known yet while
    the Snakefile is parsed)."""
    size = _checked(_job_size, SLURM_SIZES, rule, config) if STUDY in _REGISTERED else {}
    out = {k: v for k, v in size.items() if k != "cpus_per_task"} | _site_resources(config)
    if "runtime" in out:

        def runtime(wildcards):
            groups = workflow.group_settings
            members = _group_members(rule, groups.overwrite_groups, groups.group_components) if groups else 1
            return _job_size(SLURM_SIZES, rule, config, members)["runtime"]

        out["runtime"] = runtime
    return out


def slurm_cpus(rule):
    """cpus_per_task of a rule's jobs: the job's threads when the local executor runs it, its
    size otherwise (Slurm, the job step inside a Slurm job, and a dry run, which cannot tell for
    which executor it plans); it is the trial's worker pool (REPLICATION_WORKERS)."""
    cpus = SLURM_SIZES.get(rule, {}).get("cpus_per_task") if STUDY in _REGISTERED else None

    def cpus_per_task(wildcards, threads):
        plugin = workflow.executor_plugin
        local = plugin is None or plugin.name in _LOCAL_EXECUTORS
        return threads if local or cpus is None else cpus

    return cpus_per_task


def _fingerprint(conds):
    return lambda w: conds[w.condition].fingerprint


def _seeds(conds):
    return lambda w: ",".join(map(str, conds[w.condition].chunks[int(w.chunk)]))


def _priority(study, scale):
    """A trial job's estimated core-seconds (the cost table's rates): with fewer cores than
    jobs the longest start first, so one long job does not run alone at the end."""
    seconds = {}
    if study in _REGISTERED:
        try:
            seconds = _job_seconds(_get_study(study), scale)
        except ValueError:  # no rates file yet (`bench --write-rates`): no order
            seconds = {}
    return lambda w: int(seconds.get(w.condition, 0))


rule:
    name:
        STUDY
    localrule: True
    input:
        f"{PAPER}/{STUDY}/claims.csv",
        [f"{PAPER}/{STUDY}/animations/{a['name']}.gif" for a in _checked(_read_animations, _EXPERIMENTS / STUDY)],


# A trial job reruns when its condition's fingerprint (budget, parameters, the files its method
# and task read, and the code of the modules it runs) changes: `params.fingerprint`.
rule:
    name:
        f"{STUDY}_trials"
    output:
        f"{RESULTS}/{{condition}}/chunk_{{chunk}}.json",
    log:
        f"{RESULTS}/logs/{{condition}}_chunk_{{chunk}}.log",
    wildcard_constraints:
        condition=r"[a-z0-9_]+",
        chunk=r"\d+",
    params:
        py=PY,
        study=STUDY,
        scale=SCALE,
        out=lambda w, output: os.path.dirname(output[0]),
        fingerprint=_fingerprint(CONDITIONS),
        # the job's seeds: a change of runs or seeds_per_job rewrites the chunk files (the
        # trials themselves are reused: their fingerprint does not include the chunking)
        seeds=_seeds(CONDITIONS),
    threads: 1
    priority: _priority(STUDY, SCALE)
    # the job's cores (on Slurm profiles/slurm/resources.yaml or `--set-resources
    # <study>_trials:cpus_per_task=n`, locally the threads) are the gathering task's worker pool:
    # REPLICATION_WORKERS changes speed, never bytes
    resources:
        cpus_per_task=slurm_cpus(f"{STUDY}_trials"),
        **slurm_resources(f"{STUDY}_trials"),
    conda:
        "../environment.yaml"
    shell:
        "REPLICATION_WORKERS={resources.cpus_per_task}"
        " {params.py} -m replication chunk {params.study} {wildcards.condition} --scale {params.scale}"
        " --chunk {wildcards.chunk} --out {params.out} 2> {log}"


if SPEC.has("settings"):

    rule:
        name:
            f"{STUDY}_settings"
        localrule: True
        input:
            STUDY_READS,
        output:
            directory(f"{RESULTS}/settings"),
        log:
            f"{RESULTS}/logs/settings.log",
        params:
            py=PY,
            study=STUDY,
            code=code_digest([SPEC.module_name("settings")]),
        conda:
            "../environment.yaml"
        shell:
            "{params.py} -m replication settings {params.study} --out {output} 2> {log}"


# The analysis writes into a staging folder and swaps it in whole; `update()` keeps Snakemake
# from deleting the previous outputs before the job and restores them if it fails, so a failed
# analysis leaves the previous paper/<study>/ whole (claims.md included).
# Analysis jobs are short: on a cluster they run in the main snakemake process, not as jobs
rule:
    name:
        f"{STUDY}_analyse"
    localrule: True
    input:
        CHUNKS,
        EXTRA_INPUTS,
        STUDY_DATA,
        STUDY_READS,
    # report(): the items of `snakemake --report report.html`, a section (category) per study;
    # a figure's labels (source figure, claim, verdict) are read when the report is built
    output:
        claims=update(report(f"{PAPER}/{STUDY}/claims.csv", caption="report/claims.rst",
                             category=STUDY, subcategory="claims", labels={"table": "claims"})),
        notes=update(f"{PAPER}/{STUDY}/notes.md"),
        figures=update(report(directory(f"{PAPER}/{STUDY}/figures"), patterns=["{name}.png"],
                              caption="report/figure.rst", category=STUDY, subcategory="figures",
                              labels=_checked(_figure_labels, STUDY))),
        tables=update(report(directory(f"{PAPER}/{STUDY}/tables"), patterns=["{name}.csv"],
                             caption="report/table.rst", category=STUDY, subcategory="tables",
                             labels={"table": "{name}"})),
    log:
        f"{RESULTS}/logs/analyse.log",
    params:
        py=PY,
        study=STUDY,
        scale=SCALE,
        results=lambda w, input: os.path.dirname(os.path.dirname(input[0])),
        paper=lambda w, output: os.path.dirname(os.path.dirname(output.claims)),
        # reruns the analysis (never a trial) when the study's analysis code changes
        code=code_digest([SPEC.module_name("analysis")]) if SPEC.has("analysis") else "",
        # a damaged chunk found by content: a value no run recorded, so the analysis reruns
        damaged=_damage_param(DAMAGED),
    conda:
        "../environment.yaml"
    shell:
        "{params.py} -m replication analyse {params.study} --scale {params.scale}"
        " --results {params.results} --paper {params.paper} 2> {log}"


# Episode animations (experiments/<study>/animations.csv: a named seed of a named condition): the
# stored champion on the episode it was scored on, from the finished trial's files (its chunk
# file is the declared input, so Snakemake runs the trial first). Into animations/, not figures/:
# the analysis owns figures/ as a directory output. The analysis swaps paper/<study>/ in whole,
# so the study's claims.csv is an input too: an animation is made after the analysis, and again
# after an analysis that reran (it reads nothing of it). A local rule, as the analysis is.
ANIMATIONS = {a["name"]: a for a in _checked(_read_animations, _EXPERIMENTS / STUDY)}


def _animation_chunk(conds, animations, results):
    def chunk(w):
        a = animations[w.name]
        c = conds[a["condition"]]
        k = next(i for i, seeds in enumerate(c.chunks) if a["seed"] in seeds)
        return f"{results}/{c.name}/chunk_{k}.json"

    return chunk


if ANIMATIONS:

    rule:
        name:
            f"{STUDY}_animation"
        localrule: True  # seconds of work: in the main process, as the analysis (no Slurm job)
        input:
            chunk=_animation_chunk(CONDITIONS, ANIMATIONS, RESULTS),
            after=f"{PAPER}/{STUDY}/claims.csv",
        output:
            gif=report(f"{PAPER}/{STUDY}/animations/{{name}}.gif", caption="report/animation.rst",
                       category=STUDY, subcategory="animations", labels=_animation_labels),
            meta=f"{PAPER}/{STUDY}/animations/{{name}}.json",
        log:
            f"{RESULTS}/logs/animation_{{name}}.log",
        wildcard_constraints:
            name="|".join(ANIMATIONS),
        params:
            py=PY,
            study=STUDY,
            scale=SCALE,
            results=RESULTS,
            condition=(lambda a: lambda w: a[w.name]["condition"])(ANIMATIONS),
            seed=(lambda a: lambda w: a[w.name]["seed"])(ANIMATIONS),
            code=code_digest(["replication.animate"]),
        conda:
            "../environment.yaml"
        shell:
            "{params.py} -m replication show {params.study} {params.condition} --seed {params.seed}"
            " --scale {params.scale} --results {params.results} --out {output.gif} 2> {log}"
