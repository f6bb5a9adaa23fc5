# The size of each Slurm job, per rule: runtime (minutes), mem_mb, cpus_per_task. Read by the
# workflow (replication/cluster.py), which gives every rule that runs as a Slurm job these
# resources with the site's settings (partition, account, QoS, runtime ceiling: README,
# "Running the paper scale on a cluster") on top. Locally only cpus_per_task differs: there a
# trial's worker pool is its job's threads.
#
# Runtimes (minutes, one core) cover the longest job of the study's trials rule, about twice its
# wall time estimated from measured costs (experiments/<study>/README.md; Snakemake 9.27 parses a
# runtime as a time span, so it cannot depend on the condition) and, where a trial needs longer
# than a usual queue allows, capped: a job that hits its time limit is killed by Slurm and retried
# (`retries` in config.yaml); the trial resumes from its last checkpoint (at most
# REPLICATION_CHECKPOINT_SECONDS, default 10 s, old) and ends with the same bytes as an
# uninterrupted run. Each attempt is a new job of the same size.

# CartPole: most runs solve in tens of generations (a job of 5-25 seeds: minutes); A1: at most
# ~2.5 h per run (README: <= 25 core-hours per setting of 10 runs, 1000-step episodes)
neat_a1_trials:
  runtime: 300
  mem_mb: 2000
  cpus_per_task: 1
neat_a1_pipeline_check:
  runtime: 60
  mem_mb: 2000
  cpus_per_task: 1
# CartPole cells: <= 500 generations of 0.02-0.4 s (paper/neat_esn_scaling/tables/
# generation_times.csv) per seed, 1-25 seeds per job; BipedalWalker: 35 CPU-s per generation of
# 1600-step episodes measured at generations 0-1 (100 generations: ~1 h, longer as walkers
# learn to stay up)
neat_esn_scaling_trials:
  runtime: 360
  mem_mb: 2000
  cpus_per_task: 1
# README: EANT2 0.5-0.8 h per run, the long run ~5 h, NEAT 2.8 h per run, dense NEAT 0.5 h,
# CMA-ES 0.6 h (15 M evaluations each); about 40 core-hours in all
eant2_servoing_trials:
  runtime: 360
  mem_mb: 2000
  cpus_per_task: 1
# at most 5.3e10 robot steps for 1100 runs (cost table: ~55 core-hours at ~2.4e5 robot-steps
# per core-second): a job of 10 seeds in lockstep, at most 4.8e8 steps, ~0.6 h (rows end at
# their first collision, so most jobs take less; touches add snapshots); 2 h a job, resumed
# over the retries
ga_pso_robot_ball_trials:
  runtime: 120
  mem_mb: 2000
  cpus_per_task: 1
# one trial: 250 generations x 100 teams x 5 episodes x 10 000 steps = 1.25e9 world-steps, at
# the cost table's 29 us each ~10 core-hours. Two cores (REPLICATION_WORKERS = cpus_per_task)
# and 12 h a job; give it more cores where nodes have them
neat_sane_gathering_trials:
  runtime: 720
  mem_mb: 2000
  cpus_per_task: 2
# cross_study (paper budgets, experiments/cross_study/README.md): the longest job is a
# gathering cell, 5 seeds x 2000 evaluations x 1000 steps (~170x a quick trial of ~3 CPU-s:
# ~8 min per seed, ~45 min per job); the other cells take minutes
cross_study_trials:
  runtime: 120
  mem_mb: 2000
  cpus_per_task: 1
