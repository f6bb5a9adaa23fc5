study: neat_a1
description: >
  Ono 2023 (BSc project): neat-python on CartPole-v1 with two fitness functions and on a MuJoCo
  Unitree A1 with conservative and radical NEAT settings.
pipeline_check: {smoke: 2, quick: 30, paper: 100}
conditions:
  cartpole_plain:
    description: fitness = reward (Sec. 5.2)
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole
    task_params: {alpha: 0.0}
  cartpole_discount:
    description: fitness = reward - alpha |x| per step (Eq. 2, Sec. 5.3); alpha not given, see README.md
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole_discount
    task_params: {alpha: 0.1}
  cartpole_discount_small:
    description: sensitivity of the discount claim to alpha (alpha ten times smaller)
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole_discount
    task_params: {alpha: 0.01}
  cartpole_cmaes:
    description: >
      baseline beyond the source: CMA-ES (pycma) on the 5 weights of a linear policy, fitness
      = reward as cartpole_plain, stopped at the same threshold (499.5) as the NEAT INI
    method: cmaes
    method_params: {hidden: 0, sigma0: 0.5, init: zeros, fitness_threshold: 499.5}
    task: cartpole
    budget: cartpole
    task_params: {alpha: 0.0}
  a1_conservative:
    description: Appendix F settings (Sec. 5.4)
    method: neat
    method_params: {ini: neat-a1-conservative.ini}
    task: a1
    budget: a1
    task_params: {alpha: 1.0, omega: 0.5}
  a1_radical:
    description: high add-node/connection and mutation rates, low delete rates (Sec. 5.4)
    method: neat
    method_params: {ini: neat-a1-radical.ini}
    task: a1
    budget: a1
    task_params: {alpha: 1.0, omega: 0.5}
  cartpole_alpha_0_01:
    description: calibration of the unknown alpha (not a replication; verdicts use cartpole_discount), alpha = 0.01
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole_calibration
    task_params: {alpha: 0.01}
  cartpole_alpha_0_03:
    description: calibration of the unknown alpha (not a replication; verdicts use cartpole_discount), alpha = 0.03
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole_calibration
    task_params: {alpha: 0.03}
  cartpole_alpha_0_1:
    description: calibration of the unknown alpha (not a replication; verdicts use cartpole_discount), alpha = 0.1
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole_calibration
    task_params: {alpha: 0.1}
  cartpole_alpha_0_3:
    description: calibration of the unknown alpha (not a replication; verdicts use cartpole_discount), alpha = 0.3
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole_calibration
    task_params: {alpha: 0.3}
  cartpole_alpha_1_0:
    description: calibration of the unknown alpha (not a replication; verdicts use cartpole_discount), alpha = 1.0
    method: neat
    method_params: {ini: neat-cartpole.ini}
    task: cartpole
    budget: cartpole_calibration_capped
    task_params: {alpha: 1.0}
budgets:
  smoke:
    cartpole: {runs: 4, max_generations: 30, seeds_per_job: 4}
    cartpole_discount: {runs: 4, max_generations: 30, seeds_per_job: 4}
    a1: {runs: 2, max_generations: 2, max_steps: 50, seeds_per_job: 2}
    cartpole_calibration: {runs: 2, max_generations: 30, seeds_per_job: 2}
    cartpole_calibration_capped: {runs: 2, max_generations: 30, seeds_per_job: 2}
  quick:
    cartpole: {runs: 150, max_generations: 1000, seeds_per_job: 50}
    cartpole_discount: {runs: 150, max_generations: 1000, seeds_per_job: 25}
    a1: {runs: 5, max_generations: 31, max_steps: 100, seeds_per_job: 1}
    cartpole_calibration: {runs: 30, max_generations: 500, seeds_per_job: 10}
    # alpha 1.0: all 30 runs of the quick run of 2026-12-17 hit the cap (12 core-minutes); 10 say as much
    cartpole_calibration_capped: {runs: 10, max_generations: 500, seeds_per_job: 5}
  paper:
    cartpole: {runs: 150, max_generations: 2000, seeds_per_job: 25}
    cartpole_discount: {runs: 150, max_generations: 2000, seeds_per_job: 25}
    a1: {runs: 10, max_generations: 300, max_steps: 1000, seeds_per_job: 1}
    cartpole_calibration: {runs: 150, max_generations: 2000, seeds_per_job: 25}
    cartpole_calibration_capped: {runs: 150, max_generations: 2000, seeds_per_job: 25}
