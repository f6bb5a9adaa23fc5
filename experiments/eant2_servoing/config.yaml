study: eant2_servoing
description: >
  Siebel & Sommer 2007 (Int. J. Hybrid Intelligent Systems 4(3)): EANT2 (linear genome,
  CMA-ES parameter optimisation, diversity-keeping selection) against NEAT (neat-python 2.0,
  the text's settings) and the Image Jacobian on one-move eye-in-hand visual servoing (1023
  fixed tasks, fitness = -RMS image error in mm + badness), compared at equal numbers of fitness
  evaluations.
conditions:
  eant2:
    description: EANT2 with the text's settings (Sec. 5.2), 15 structural generations at paper scale
    method: eant2
    method_params: {population: 30, children: 2, cma_runs: 2, cma_max_iterations: 500,
                    cma_min_std: 5.0e-5, sigma0: 0.5, max_eant_generations: 15}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 100.0}
    budget: main
  eant2_gen5:
    description: >
      the main EANT2 settings until structural generation 5 is complete; the generation-5
      rows take the main runs that complete generation 5 (at quick, 1.5 M evaluations,
      README.md) and these runs only where none does (at quick one run, that fallback)
    method: eant2
    method_params: {population: 30, children: 2, cma_runs: 2, cma_max_iterations: 500,
                    cma_min_std: 5.0e-5, sigma0: 0.5, max_eant_generations: 5}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 100.0}
    budget: gen5
  eant2_long:
    description: the one long EANT2 run (106 generations, Fig 7b); paper scale only in earnest
    method: eant2
    method_params: {population: 30, children: 2, cma_runs: 2, cma_max_iterations: 500,
                    cma_min_std: 5.0e-5, sigma0: 0.5, max_eant_generations: 106}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 100.0}
    budget: long
  neat_sparse_30:
    description: NEAT, sparse start, population 30 (Sec. 5.1.1)
    method: neat
    method_params: {ini: neat-servoing.ini}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: main
  neat_sparse_150:
    description: NEAT, sparse start, population 150 (Sec. 5.1.1)
    method: neat
    method_params: {ini: neat-servoing.ini, overrides: {NEAT: {pop_size: 150}}}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: main
  neat_dense_150:
    description: NEAT without the sparse option (fully connected start), population 150 (Sec. 5.3.2)
    method: neat
    method_params: {ini: neat-servoing.ini, overrides: {NEAT: {pop_size: 150},
                    DefaultGenome: {initial_connection: full_direct}}}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: dense
  cmaes_linear:
    description: >
      baseline beyond the source: CMA-ES on the 30 weights of a linear map inputs -> move,
      what a fixed minimal structure reaches on F (population 40: fewer, larger generations
      for the same evaluations)
    method: cmaes
    method_params: {hidden: 0, sigma0: 0.5, popsize: 40, init: zeros, output_activation: identity}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 100.0}
    budget: main
budgets:
  smoke:
    main: {runs: 2, max_generations: 3, max_evaluations: 3000, episodes: 1, seeds_per_job: 2, test_episodes: 0}
    gen5: {runs: 1, max_generations: 3, max_evaluations: 3000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    long: {runs: 1, max_generations: 3, max_evaluations: 3000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    dense: {runs: 2, max_generations: 3, max_evaluations: 3000, episodes: 1, seeds_per_job: 2, test_episodes: 0}
  quick:
    main: {runs: 5, max_generations: 100000, max_evaluations: 1500000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    gen5: {runs: 1, max_generations: 100000, max_evaluations: 3000000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    long: {runs: 1, max_generations: 100000, max_evaluations: 9000000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    dense: {runs: 5, max_generations: 3000, max_evaluations: 450000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
  paper:
    main: {runs: 5, max_generations: 100000, max_evaluations: 15000000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    gen5: {runs: 5, max_generations: 100000, max_evaluations: 3000000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    long: {runs: 1, max_generations: 1000000, max_evaluations: 100000000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
    dense: {runs: 5, max_generations: 3000, max_evaluations: 450000, episodes: 1, seeds_per_job: 1, test_episodes: 0}
