study: neat_sane_gathering
description: >
  Jang 2015: NEAT (neat-python) vs hierarchical SANE evolving one controller for a team of
  Khepera-like robots that gather resources (and avoid trash) needing 1, 2 or 3 pushers, in
  the three object mixes of Table 1; a compiled rigid-body world (Chipmunk 7's solver in numba, checked
  against pymunk), reduced in size (README.md).
conditions:
  neat_env1:
    description: NEAT, environment 1 (mostly small objects; Table 1)
    method: neat
    method_params: {ini: neat-gathering.ini, encog_threshold: {min_species: 2, max_species: 32, step: 0.01}}
    task: gathering
    task_params: {environment: 1, n_robots: 4, arena_size: 8.0, wait_steps: 30}
    budget: gathering
  neat_env2:
    description: NEAT, environment 2 (small, medium and large evenly; Table 1)
    method: neat
    method_params: {ini: neat-gathering.ini, encog_threshold: {min_species: 2, max_species: 32, step: 0.01}}
    task: gathering
    task_params: {environment: 2, n_robots: 4, arena_size: 8.0, wait_steps: 30}
    budget: gathering
  neat_env3:
    description: NEAT, environment 3 (medium and large objects; Table 1)
    method: neat
    method_params: {ini: neat-gathering.ini, encog_threshold: {min_species: 2, max_species: 32, step: 0.01}}
    task: gathering
    task_params: {environment: 3, n_robots: 4, arena_size: 8.0, wait_steps: 30}
    budget: gathering
  sane_env1:
    description: hierarchical SANE (Table 4), environment 1
    method: sane
    method_params: {n_neurons: 800, n_blueprints: 100, hidden: 8, genes: 9, breed: 0.25, elite: 0.5,
                    neuron_mutation: 0.1, tier1: 0.1, tier2: 0.5}
    task: gathering
    task_params: {environment: 1, n_robots: 4, arena_size: 8.0, wait_steps: 30}
    budget: gathering
  sane_env2:
    description: hierarchical SANE (Table 4), environment 2
    method: sane
    method_params: {n_neurons: 800, n_blueprints: 100, hidden: 8, genes: 9, breed: 0.25, elite: 0.5,
                    neuron_mutation: 0.1, tier1: 0.1, tier2: 0.5}
    task: gathering
    task_params: {environment: 2, n_robots: 4, arena_size: 8.0, wait_steps: 30}
    budget: gathering
  sane_env3:
    description: hierarchical SANE (Table 4), environment 3
    method: sane
    method_params: {n_neurons: 800, n_blueprints: 100, hidden: 8, genes: 9, breed: 0.25, elite: 0.5,
                    neuron_mutation: 0.1, tier1: 0.1, tier2: 0.5}
    task: gathering
    task_params: {environment: 3, n_robots: 4, arena_size: 8.0, wait_steps: 30}
    budget: gathering
budgets:
  smoke:
    gathering: {runs: 2, max_generations: 2, episodes: 1, max_steps: 20, seeds_per_job: 2}
  quick:
    gathering: {runs: 10, max_generations: 12, episodes: 1, max_steps: 150, seeds_per_job: 5}
  paper:
    gathering: {runs: 20, max_generations: 250, episodes: 5, max_steps: 10000, seeds_per_job: 1}
