# Reproduce every figure, table and the replication report: `snakemake` (quick scale, see
# profiles/default), `snakemake neat_a1` (one study), `snakemake --config scale=smoke|paper`.
# Outputs go to results/<scale>/paper/, never over the committed paper/; at the committed scale
# the run ends by comparing the two (results/<scale>/paper/COMPARISON.md). `snakemake publish`
# replaces the committed paper/ by the regenerated one.
import json
import os
import sys

from snakemake.utils import validate

from replication.codehash import code_digest


validate(config, "workflow.schema.yaml")
SCALE = config["scale"]
PAPER = config.get("paper_dir") or f"results/{SCALE}/paper"
COMMITTED = "paper"
_prov = os.path.join(COMMITTED, "PROVENANCE.json")
COMMITTED_SCALE = json.load(open(_prov))["scale"] if os.path.isfile(_prov) else None
STUDIES = ["neat_a1", "neat_esn_scaling", "eant2_servoing", "ga_pso_robot_ball", "neat_sane_gathering"]
PY = sys.executable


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


module eant2_servoing:
    snakefile:
        "experiments/eant2_servoing/Snakefile"
    config:
        config


use rule * from eant2_servoing as eant2_servoing_*


module ga_pso_robot_ball:
    snakefile:
        "experiments/ga_pso_robot_ball/Snakefile"
    config:
        config


use rule * from ga_pso_robot_ball as ga_pso_robot_ball_*


module neat_sane_gathering:
    snakefile:
        "experiments/neat_sane_gathering/Snakefile"
    config:
        config


use rule * from neat_sane_gathering as neat_sane_gathering_*


rule all:
    default_target: True
    input:
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",
        [f"{PAPER}/COMPARISON.md"] if SCALE == COMMITTED_SCALE and PAPER != COMMITTED else [],


rule neat_a1:
    input:
        f"{PAPER}/neat_a1/claims.csv",


rule neat_esn_scaling:
    input:
        f"{PAPER}/neat_esn_scaling/claims.csv",


rule eant2_servoing:
    input:
        f"{PAPER}/eant2_servoing/claims.csv",


rule ga_pso_robot_ball:
    input:
        f"{PAPER}/ga_pso_robot_ball/claims.csv",


rule neat_sane_gathering:
    input:
        f"{PAPER}/neat_sane_gathering/claims.csv",


# the report, the comparison and publishing run in the main snakemake process on a cluster too
localrules:
    all,
    neat_a1,
    neat_esn_scaling,
    eant2_servoing,
    ga_pso_robot_ball,
    neat_sane_gathering,
    report,
    compare,
    publish,


rule report:
    input:
        [f"{PAPER}/{s}/claims.csv" for s in STUDIES],
    output:
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",
    log:
        f"results/logs/report_{SCALE}.log",
    params:
        py=PY,
        studies=" ".join(STUDIES),
        paper=lambda w, output: os.path.dirname(output[0]),
        scale=SCALE,
        code=code_digest(["replication.report"]),
    conda:
        "experiments/environment.yaml"
    shell:
        "{params.py} -m replication report {params.studies} --scale {params.scale}"
        " --paper {params.paper} --results results 2> {log}"


rule compare:
    input:
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",
    output:
        f"{PAPER}/COMPARISON.md",
    log:
        f"results/logs/compare_{SCALE}.log",
    params:
        py=PY,
        new=lambda w, input: os.path.dirname(input[0]),
        committed=COMMITTED,
        code=code_digest(["replication.compare"]),
    conda:
        "experiments/environment.yaml"
    shell:
        "{params.py} -m replication compare --new {params.new} --committed {params.committed}"
        " 2> {log} | tee -a {log}"


rule publish:
    input:
        f"{PAPER}/replication.md",
        f"{PAPER}/PROVENANCE.json",
    log:
        f"results/logs/publish_{SCALE}.log",
    params:
        py=PY,
        new=lambda w, input: os.path.dirname(input[0]),
        committed=COMMITTED,
    conda:
        "experiments/environment.yaml"
    shell:
        "{params.py} -m replication publish --new {params.new} --committed {params.committed}"
        " 2> {log}"
