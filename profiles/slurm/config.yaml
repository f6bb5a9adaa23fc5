# Paper scale on a Slurm cluster:
#   pip install snakemake-executor-plugin-slurm
#   snakemake --config scale=paper --workflow-profile profiles/slurm
# Each trials job runs one chunk of seeds (seeds_per_job in experiments/<study>/config.yaml).
executor: slurm
jobs: 200
keep-going: true
rerun-incomplete: true
latency-wait: 60
default-resources:
  mem_mb: 4000
  runtime: 240
  cpus_per_task: 1
set-resources:
  neat_a1_trials:
    runtime: 1440
    mem_mb: 8000
  neat_a1_pipeline_check:
    runtime: 600
  neat_esn_scaling_trials:
    runtime: 1440
    mem_mb: 8000
