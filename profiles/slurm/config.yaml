# Paper scale on a Slurm cluster (README.md, "Running the paper scale on a cluster"):
#   pip install -e ".[cluster]" -c constraints.txt
#   snakemake --workflow-profile profiles/slurm --configfile site.yaml --config scale=paper
# Every trials job runs one chunk of seeds (seeds_per_job in experiments/<study>/config.yaml);
# the analysis, report and comparison run in the main snakemake process (localrule), not as jobs.
#
# Each job's size (runtime, mem_mb, cpus_per_task) is not set here but by the workflow, from
# profiles/slurm/resources.yaml, with the site's partition, account, QoS and runtime ceiling
# (config keys slurm_partition, slurm_account, slurm_qos, slurm_runtime_max; an example:
# profiles/site.example.yaml) on top. So a --set-resources RULE:KEY=VALUE on the command line
# changes that one rule's KEY and nothing else (Snakemake replaces a profile's whole
# set-resources by the command line's, which is why this file has none).
#
# A job that hits its time limit is killed by Slurm and retried (`retries`); the trial resumes
# from its last checkpoint and ends with the same bytes as an uninterrupted run.
executor: slurm
jobs: 200
keep-going: true
rerun-incomplete: true
latency-wait: 60
retries: 4
rerun-triggers: [mtime, params, input, code]
# the plugin's first status check (default 40 s) and the pause after a poll that found a job
# finished; later polls back off by 10 s up to 180 s while nothing finishes
slurm-init-seconds-before-status-checks: 20
# rules that resources.yaml does not list (none is submitted today: the other rules are local)
default-resources:
  mem_mb: 2000
  runtime: 60
  cpus_per_task: 1
