# Rules shared by every study: trials in jobs of several seeds, then the study's analysis.
# The including Snakefile sets STUDY; all paths are relative to the working directory (the
# repository root). Each rule is a thin wrapper around `python -m replication ...`.
import importlib.util
import os
import sys

from replication.codehash import code_digest
from replication.config import conditions as _conditions

SCALE = config.get("scale", "quick")
PAPER = config.get("paper_dir") or f"results/{SCALE}/paper"
RESULTS = f"results/{STUDY}/{SCALE}"
CONDITIONS = _conditions(STUDY, SCALE)
CHUNKS = [f"{RESULTS}/{c.name}/chunk_{k}.json" for c in CONDITIONS for k in range(len(c.chunks))]
PY = sys.executable
EXTRA_INPUTS = [f"{RESULTS}/{name}" for name in globals().get("ANALYSE_EXTRA", [])]
# a study with replication/settings/<study>.py gets its settings-as-run tables written by a rule
HAS_SETTINGS = importlib.util.find_spec(f"replication.settings.{STUDY}") is not None
if HAS_SETTINGS:
    EXTRA_INPUTS.append(f"{RESULTS}/settings")


rule all:
    input:
        f"{PAPER}/{STUDY}/claims.csv",


_BY_NAME = {c.name: c for c in CONDITIONS}


# A trial job reruns when its condition's fingerprint (budget, parameters, the method's files
# such as a NEAT INI, and the code of the modules it runs) changes: `params.fingerprint`.
rule trials:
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
        fingerprint=lambda w: _BY_NAME[w.condition].fingerprint,
        # the job's seeds: a change of runs or seeds_per_job rewrites the chunk files (the
        # trials themselves are reused: their fingerprint does not include the chunking)
        seeds=lambda w: ",".join(map(str, _BY_NAME[w.condition].chunks[int(w.chunk)])),
    threads: 1
    # the job's cores (on Slurm `--set-resources <study>_trials:cpus_per_task=n`, locally the
    # threads) are the gathering task's worker pool: REPLICATION_WORKERS changes speed, never bytes
    resources:
        cpus_per_task=lambda wildcards, threads: threads,
    conda:
        "../environment.yaml"
    shell:
        "REPLICATION_WORKERS={resources.cpus_per_task}"
        " {params.py} -m replication chunk {params.study} {wildcards.condition} --scale {params.scale}"
        " --chunk {wildcards.chunk} --out {params.out} 2> {log}"


if HAS_SETTINGS:

    rule settings:
        localrule: True
        output:
            directory(f"{RESULTS}/settings"),
        log:
            f"{RESULTS}/logs/settings.log",
        params:
            py=PY,
            study=STUDY,
            code=code_digest([f"replication.settings.{STUDY}"]),
        conda:
            "../environment.yaml"
        shell:
            "{params.py} -m replication settings {params.study} --out {output} 2> {log}"


# analysis jobs are short: on a cluster they run in the main snakemake process, not as jobs
rule analyse:
    localrule: True
    input:
        CHUNKS,
        EXTRA_INPUTS,
    output:
        claims=f"{PAPER}/{STUDY}/claims.csv",
        notes=f"{PAPER}/{STUDY}/notes.md",
        figures=directory(f"{PAPER}/{STUDY}/figures"),
        tables=directory(f"{PAPER}/{STUDY}/tables"),
    log:
        f"{RESULTS}/logs/analyse.log",
    params:
        py=PY,
        study=STUDY,
        scale=SCALE,
        results=lambda w, input: os.path.dirname(os.path.dirname(input[0])),
        paper=lambda w, output: os.path.dirname(os.path.dirname(output.claims)),
        # reruns the analysis (never a trial) when the study's analysis code changes
        code=code_digest([f"replication.studies.{STUDY}"]),
    conda:
        "../environment.yaml"
    shell:
        "{params.py} -m replication analyse {params.study} --scale {params.scale}"
        " --results {params.results} --paper {params.paper} 2> {log}"
