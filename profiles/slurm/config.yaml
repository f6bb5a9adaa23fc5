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
# Many short trial jobs are grouped (README, "Limits"): one Slurm job of a grouped rule runs
# group-components of the rule's jobs one after another (the plugin's job step runs them with
# --jobs 1), on one job's cores and memory, for the sum of their runtimes (resources.yaml; at
# most 24 h here). `cores: 1` makes Snakemake size a group job so; without it, it would sum the
# members' cores and memory and take the longest runtime, as if they ran at once (checked on a
# one-node Slurm). It limits nothing else on Slurm: jobs are limited by `jobs`, local rules by
# --local-cores. Each group is named after its rule, so `--group-components <rule>=N` on the
# command line changes N. eant2_servoing (31 jobs; CI's Slurm checks) and the gathering trials
# (~10 h each) are one job each.
cores: 1
groups:
  - neat_a1_trials=neat_a1_trials
  - neat_esn_scaling_trials=neat_esn_scaling_trials
  - ga_pso_robot_ball_trials=ga_pso_robot_ball_trials
  - cross_study_trials=cross_study_trials
group-components:
  - neat_a1_trials=4
  - neat_esn_scaling_trials=4
  - ga_pso_robot_ball_trials=12
  - cross_study_trials=12
# rules that resources.yaml does not list (none is submitted today: the other rules are local)
default-resources:
  mem_mb: 2000
  runtime: 60
  cpus_per_task: 1
