# Reproduce every figure and table and the replication report: `snakemake` (quick scale, see
# profiles/default), `snakemake neat_a1` (one study), `snakemake --config scale=smoke|paper`.
# Outputs go to results/<scale>/paper/, never over the committed paper/; at the committed scale
# the run ends by comparing the two (results/<scale>/paper/COMPARISON.md). `snakemake publish`
# replaces the committed paper/ by the regenerated one.
import json
import os
import sys

# first: the numeric pin in os.environ, before anything loads numpy; every job inherits it
from replication import numeric

numeric.apply()
from replication.codehash import code_digest
from replication.paths import EXPERIMENTS
from replication.studies import STUDIES
from replication.versions import startup_line
from replication.snakecheck import validate_config

# the root knobs, checked (and defaulted) by the schema; an error is one line naming the key
validate_config(config, os.path.join(workflow.basedir, "workflow.schema.yaml"))
SCALE = config["scale"]
PAPER = config.get("paper_dir") or f"results/{SCALE}/paper"
# parse-time checks, each one line `error: ...` and exit 2 (replication.snakecheck): a repeated
# key in a --configfile, a report folder in the committed paper/ or the source tree
from pathlib import Path  # noqa: E402

from replication.analysis.compare import default_scale  # noqa: E402
from replication.snakecheck import check_configfiles, check_deployment, check_paper_dir, publish_guard  # noqa: E402

check_configfiles(workflow.configfiles)
# jobs run this Python (PY): a conda environment or container would be built for no job
check_deployment(workflow.deployment_settings.deployment_method if workflow.deployment_settings else ())
check_paper_dir(PAPER)
COMMITTED = "paper"
_prov = os.path.join(COMMITTED, "PROVENANCE.json")
COMMITTED_SCALE = json.load(open(_prov))["scale"] if os.path.isfile(_prov) else None
if (_versions := startup_line(_prov)) is not None:
    print(f"Note: {_versions}", file=sys.stderr)
if (_numeric := numeric.startup_line()) is not None:
    print(_numeric, file=sys.stderr)
PY = sys.executable
#: every study's episode animations (experiments/<study>/animations.csv; made by study.smk's rules)
from replication.animate import read_animations  # noqa: E402
from replication.snakecheck import checked  # noqa: E402

ANIMATION_FILES = [f"{PAPER}/{s}/animations/{a['name']}.gif" for s in STUDIES
                   for a in checked(read_animations, EXPERIMENTS / s)]


rule all:
    default_target: True
    input:
        f"{PAPER}/replication.md",
        lambda w: ANIMATION_FILES,
        f"{PAPER}/PROVENANCE.json",
        [f"{PAPER}/COMPARISON.md"] if SCALE == COMMITTED_SCALE and PAPER != COMMITTED else [],


# every study's rules (`<study>` target, `<study>_trials`, `<study>_analyse`, ...), in turn
for STUDY in STUDIES:

    include: f"experiments/{STUDY}/Snakefile"


# the report, the comparison and publishing run in the main snakemake process on a cluster too
localrules:
    all,
    report,
    compare,
    publish,


rule report:
    input:
        [f"{PAPER}/{s}/claims.csv" for s in STUDIES],
        # the summary's testable_at column reads every study's scales.csv
        [str(EXPERIMENTS / s / "scales.csv") for s in STUDIES],
    output:
        # kept (and restored) by Snakemake if the report fails: the previous report stays whole
        update(f"{PAPER}/replication.md"),
        update(f"{PAPER}/PROVENANCE.json"),
    log:
        f"results/logs/report_{SCALE}.log",
    params:
        py=PY,
        studies=" ".join(STUDIES),
        paper=lambda w, output: os.path.dirname(output[0]),
        scale=SCALE,
        code=code_digest(["replication.analysis.report"]),
    conda:
        "experiments/environment.yaml"
    shell:
        "{params.py} -m replication report {params.studies} --scale {params.scale}"
        " --paper {params.paper} --results results 2> {log}"


rule compare:
    input:
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",
        # the animations are part of the report compared (made after the studies' analyses)
        lambda w: ANIMATION_FILES,
        # it reads every file of the committed paper/: a publish reruns the comparison
        sorted(str(p) for p in Path(COMMITTED).rglob("*") if p.is_file() and not p.name.startswith(".")),
    output:
        f"{PAPER}/COMPARISON.md",
    log:
        f"results/logs/compare_{SCALE}.log",
    params:
        py=PY,
        new=lambda w, input: os.path.dirname(input[0]),
        committed=lambda w: COMMITTED,  # a function: Snakemake lints a path-like string param
        code=code_digest(["replication.analysis.compare"]),
    conda:
        "experiments/environment.yaml"
    shell:
        "{params.py} -m replication compare --new {params.new} --committed {params.committed}"
        " 2> {log} | tee -a {log}"


rule publish:
    input:
        # refused when the DAG is built, before any job runs, unless at the default scale
        publish_guard(SCALE, default_scale()),
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",
        lambda w: ANIMATION_FILES,
    log:
        f"results/logs/publish_{SCALE}.log",
    params:
        py=PY,
        new=lambda w, input: os.path.dirname(input[0]),
        committed=COMMITTED,
    conda:
        "experiments/environment.yaml"
    shell:
        # refused (exit 2, the reason shown) unless a complete report at the default scale
        "{params.py} -m replication publish --new {params.new} --committed {params.committed}"
        " 2> {log} || {{ cat {log} >&2; exit 2; }}"
