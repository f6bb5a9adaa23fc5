# Reproduce every figure, table and the replication report: `snakemake` (quick scale, see
# profiles/default), `snakemake neat_a1` (one study), `snakemake --config scale=smoke|paper`.
import os
import sys

from snakemake.utils import validate


validate(config, "workflow.schema.yaml")
SCALE = config["scale"]
PAPER = config.get("paper_dir") or ("paper" if SCALE != "smoke" else f"results/{SCALE}/paper")
STUDIES = ["neat_a1", "neat_esn_scaling"]


module neat_a1:
    snakefile:
        "experiments/neat_a1/Snakefile"
    config:
        config


use rule * from neat_a1 as neat_a1_*


module neat_esn_scaling:
    snakefile:
        "experiments/neat_esn_scaling/Snakefile"
    config:
        config


use rule * from neat_esn_scaling as neat_esn_scaling_*


rule all:
    default_target: True
    input:
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",


rule neat_a1:
    input:
        f"{PAPER}/neat_a1/claims.csv",


rule neat_esn_scaling:
    input:
        f"{PAPER}/neat_esn_scaling/claims.csv",


rule report:
    input:
        [f"{PAPER}/{s}/claims.csv" for s in STUDIES],
    output:
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",
    log:
        f"results/logs/report_{SCALE}.log",
    params:
        py=sys.executable,
        studies=" ".join(STUDIES),
        paper=lambda w, output: os.path.dirname(output[0]),
        scale=SCALE,
    conda:
        "experiments/environment.yaml"
    shell:
        "{params.py} -m replication report {params.studies} --scale {params.scale}"
        " --paper {params.paper} --results results 2> {log}"
