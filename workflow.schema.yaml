$schema: "https://json-schema.org/draft/2020-12/schema"
description: Knobs of the root workflow, set with `snakemake --config key=value`.
type: object
additionalProperties: false
properties:
  scale:
    enum: [smoke, quick, paper]
    default: quick
    description: budgets of every study (experiments/<study>/config.yaml)
  paper_dir:
    type: string
    description: where figures, tables and the report go (default results/<scale>/paper; the committed paper/ is updated by `snakemake publish`)
  slurm_partition:
    type: [string, integer]
    description: Slurm partition of every cluster job (replication/cluster.py; empty, the cluster's default)
  slurm_account:
    type: [string, integer]
    description: Slurm account of every cluster job (empty, the plugin guesses one)
  slurm_qos:
    type: [string, integer]
    description: Slurm QoS of every cluster job (empty, none)
  slurm_runtime_max:
    type: integer
    minimum: 0
    default: 0
    description: a ceiling (minutes) on every cluster job's runtime (0, none); a trial cut by it resumes in its next attempt
