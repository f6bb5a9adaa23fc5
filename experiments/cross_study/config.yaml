study: cross_study
description: >
  Beyond the sources: every method of the package on every task where its network fits, at
  equal cost (the same budget of fitness evaluations for every method of a task). Condition
  names: <method>_<task>. SANE is absent on cartpole, xor and servoing: its sigmoid outputs in
  (0, 1) cannot express those tasks' signs (README.md). Findings of this package, not claims
  of a source.
conditions:
  neat_cartpole:
    description: "NEAT (neat-python 2.0, neat-cross.ini: neat-python's XOR example values, pop 50) on CartPole-v1, fitness = steps balanced (alpha 0)"
    method: neat
    method_params: {ini: neat-cross.ini, overrides: {DefaultGenome: {num_inputs: 4, num_outputs: 1}}}
    task: cartpole
    task_params: {alpha: 0.0}
    budget: cartpole
  neat_xor:
    description: "NEAT (neat-python 2.0, neat-cross.ini: neat-python's XOR example values, pop 50) on XOR, fitness = 1 - MSE / 4"
    method: neat
    method_params: {ini: neat-cross.ini, overrides: {DefaultGenome: {num_inputs: 2, num_outputs: 1}}}
    task: xor
    task_params: {}
    budget: xor
  neat_servoing:
    description: "NEAT (neat-python 2.0, neat-cross.ini: neat-python's XOR example values, pop 50) on visual servoing in one move, the 1023 training tasks"
    method: neat
    method_params: {ini: neat-cross.ini, overrides: {DefaultGenome: {num_inputs: 10, num_outputs: 3}}}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: servoing
  neat_robot_ball:
    description: "NEAT (neat-python 2.0, neat-cross.ini: neat-python's XOR example values, pop 50) on robot-ball, 3 snapshots per row"
    method: neat
    method_params: {ini: neat-cross.ini, overrides: {DefaultGenome: {num_inputs: 2, num_outputs: 2}}}
    task: robot_ball
    task_params: {snapshots: 3, n_balls: 4}
    budget: robot_ball
  neat_gathering:
    description: "NEAT (neat-python 2.0, neat-cross.ini: neat-python's XOR example values, pop 50) on gathering reduced: 2 robots, 3 m arena, 4 small resources, no trash"
    method: neat
    method_params: {ini: neat-cross.ini, overrides: {DefaultGenome: {num_inputs: 11, num_outputs: 2}}}
    task: gathering
    task_params: {objects: [4, 0, 0, 0, 0, 0], n_robots: 2, arena_size: 3.0, wait_steps: 30}
    budget: gathering
  eant2_cartpole:
    description: "EANT2 (population 5, 2 children, 1 CMA-ES run of at most 10 iterations per new network) on CartPole-v1, fitness = steps balanced (alpha 0)"
    method: eant2
    method_params: {population: 5, children: 2, cma_runs: 1, cma_max_iterations: 10, sigma0: 0.5}
    task: cartpole
    task_params: {alpha: 0.0}
    budget: cartpole
  eant2_xor:
    description: "EANT2 (population 5, 2 children, 1 CMA-ES run of at most 10 iterations per new network) on XOR, fitness = 1 - MSE / 4"
    method: eant2
    method_params: {population: 5, children: 2, cma_runs: 1, cma_max_iterations: 10, sigma0: 0.5}
    task: xor
    task_params: {}
    budget: xor
  eant2_servoing:
    description: "EANT2 (population 5, 2 children, 1 CMA-ES run of at most 10 iterations per new network) on visual servoing in one move, the 1023 training tasks"
    method: eant2
    method_params: {population: 5, children: 2, cma_runs: 1, cma_max_iterations: 10, sigma0: 0.5}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: servoing
  eant2_robot_ball:
    description: "EANT2 (population 5, 2 children, 1 CMA-ES run of at most 10 iterations per new network) on robot-ball, 3 snapshots per row"
    method: eant2
    method_params: {population: 5, children: 2, cma_runs: 1, cma_max_iterations: 10, sigma0: 0.5}
    task: robot_ball
    task_params: {snapshots: 3, n_balls: 4}
    budget: robot_ball
  eant2_gathering:
    description: "EANT2 (population 5, 2 children, 1 CMA-ES run of at most 10 iterations per new network) on gathering reduced: 2 robots, 3 m arena, 4 small resources, no trash"
    method: eant2
    method_params: {population: 5, children: 2, cma_runs: 1, cma_max_iterations: 10, sigma0: 0.5}
    task: gathering
    task_params: {objects: [4, 0, 0, 0, 0, 0], n_robots: 2, arena_size: 3.0, wait_steps: 30}
    budget: gathering
  sane_robot_ball:
    description: "hierarchical SANE (200 neurons, 20 blueprints, 8 hidden, sigmoid units) on robot-ball, 3 snapshots per row"
    method: sane
    method_params: {n_neurons: 200, n_blueprints: 20, hidden: 8, genes: 3}
    task: robot_ball
    task_params: {snapshots: 3, n_balls: 4}
    budget: robot_ball
  sane_gathering:
    description: "hierarchical SANE (200 neurons, 20 blueprints, 8 hidden, sigmoid units) on gathering reduced: 2 robots, 3 m arena, 4 small resources, no trash"
    method: sane
    method_params: {n_neurons: 200, n_blueprints: 20, hidden: 8}
    task: gathering
    task_params: {objects: [4, 0, 0, 0, 0, 0], n_robots: 2, arena_size: 3.0, wait_steps: 30}
    budget: gathering
  ga_cartpole:
    description: "GA on a fixed feed-forward net (5 tanh hidden), population 20 on CartPole-v1, fitness = steps balanced (alpha 0)"
    method: ga
    method_params: {network: feedforward, hidden: 5, pc: 0.5, pm: 0.1, elitism: 2, pop_size: 20}
    task: cartpole
    task_params: {alpha: 0.0}
    budget: cartpole
  ga_xor:
    description: "GA on a fixed feed-forward net (5 tanh hidden), population 20 on XOR, fitness = 1 - MSE / 4"
    method: ga
    method_params: {network: feedforward, hidden: 5, pc: 0.5, pm: 0.1, elitism: 2, pop_size: 20}
    task: xor
    task_params: {}
    budget: xor
  ga_servoing:
    description: "GA on a fixed feed-forward net (5 tanh hidden), population 20 on visual servoing in one move, the 1023 training tasks"
    method: ga
    method_params: {network: feedforward, hidden: 5, pc: 0.5, pm: 0.1, elitism: 2, pop_size: 20}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: servoing
  ga_robot_ball:
    description: "GA on a fixed feed-forward net (5 tanh hidden), population 20 on robot-ball, 3 snapshots per row"
    method: ga
    method_params: {network: feedforward, hidden: 5, pc: 0.5, pm: 0.1, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 3, n_balls: 4}
    budget: robot_ball
  ga_gathering:
    description: "GA on a fixed feed-forward net (5 tanh hidden), population 20 on gathering reduced: 2 robots, 3 m arena, 4 small resources, no trash"
    method: ga
    method_params: {network: feedforward, hidden: 5, pc: 0.5, pm: 0.1, elitism: 2, pop_size: 20}
    task: gathering
    task_params: {objects: [4, 0, 0, 0, 0, 0], n_robots: 2, arena_size: 3.0, wait_steps: 30}
    budget: gathering
  pso_cartpole:
    description: "PSO on a fixed feed-forward net (5 tanh hidden), swarm 20, constant inertia 0.729 on CartPole-v1, fitness = steps balanced (alpha 0)"
    method: pso
    method_params: {network: feedforward, hidden: 5, c1: 1.49445, c2: 1.49445, inertia: 0.729, pop_size: 20}
    task: cartpole
    task_params: {alpha: 0.0}
    budget: cartpole
  pso_xor:
    description: "PSO on a fixed feed-forward net (5 tanh hidden), swarm 20, constant inertia 0.729 on XOR, fitness = 1 - MSE / 4"
    method: pso
    method_params: {network: feedforward, hidden: 5, c1: 1.49445, c2: 1.49445, inertia: 0.729, pop_size: 20}
    task: xor
    task_params: {}
    budget: xor
  pso_servoing:
    description: "PSO on a fixed feed-forward net (5 tanh hidden), swarm 20, constant inertia 0.729 on visual servoing in one move, the 1023 training tasks"
    method: pso
    method_params: {network: feedforward, hidden: 5, c1: 1.49445, c2: 1.49445, inertia: 0.729, pop_size: 20}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: servoing
  pso_robot_ball:
    description: "PSO on a fixed feed-forward net (5 tanh hidden), swarm 20, constant inertia 0.729 on robot-ball, 3 snapshots per row"
    method: pso
    method_params: {network: feedforward, hidden: 5, c1: 1.49445, c2: 1.49445, inertia: 0.729, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 3, n_balls: 4}
    budget: robot_ball
  pso_gathering:
    description: "PSO on a fixed feed-forward net (5 tanh hidden), swarm 20, constant inertia 0.729 on gathering reduced: 2 robots, 3 m arena, 4 small resources, no trash"
    method: pso
    method_params: {network: feedforward, hidden: 5, c1: 1.49445, c2: 1.49445, inertia: 0.729, pop_size: 20}
    task: gathering
    task_params: {objects: [4, 0, 0, 0, 0, 0], n_robots: 2, arena_size: 3.0, wait_steps: 30}
    budget: gathering
  cmaes_cartpole:
    description: "CMA-ES (pycma) on a fixed net (5 tanh hidden, linear outputs), default population on CartPole-v1, fitness = steps balanced (alpha 0)"
    method: cmaes
    method_params: {hidden: 5, sigma0: 0.5, init: zeros, output_activation: identity}
    task: cartpole
    task_params: {alpha: 0.0}
    budget: cartpole
  cmaes_xor:
    description: "CMA-ES (pycma) on a fixed net (5 tanh hidden, linear outputs), default population on XOR, fitness = 1 - MSE / 4"
    method: cmaes
    method_params: {hidden: 5, sigma0: 0.5, init: zeros, output_activation: identity}
    task: xor
    task_params: {}
    budget: xor
  cmaes_servoing:
    description: "CMA-ES (pycma) on a fixed net (5 tanh hidden, linear outputs), default population on visual servoing in one move, the 1023 training tasks"
    method: cmaes
    method_params: {hidden: 5, sigma0: 0.5, init: zeros, output_activation: identity}
    task: servoing
    task_params: {split: train, penalty: 0.5, move_scale: 300.0}
    budget: servoing
  cmaes_robot_ball:
    description: "CMA-ES (pycma) on a fixed net (5 tanh hidden, linear outputs), default population on robot-ball, 3 snapshots per row"
    method: cmaes
    method_params: {hidden: 5, sigma0: 0.5, init: zeros, output_activation: identity}
    task: robot_ball
    task_params: {snapshots: 3, n_balls: 4}
    budget: robot_ball
  cmaes_gathering:
    description: "CMA-ES (pycma) on a fixed net (5 tanh hidden, linear outputs), default population on gathering reduced: 2 robots, 3 m arena, 4 small resources, no trash"
    method: cmaes
    method_params: {hidden: 5, sigma0: 0.5, init: zeros, output_activation: identity}
    task: gathering
    task_params: {objects: [4, 0, 0, 0, 0, 0], n_robots: 2, arena_size: 3.0, wait_steps: 30}
    budget: gathering
budgets:
  # max_evaluations: the budget of a task, equal for every method (a run stops at the first
  # generation that reaches it; a method's last generation can overshoot by less than one
  # generation, logged and reported as `evaluations`). max_generations only caps a runaway.
  smoke:
    cartpole: {runs: 2, max_generations: 1000, max_evaluations: 60, episodes: 1, seeds_per_job: 2, test_episodes: 0}
    xor: {runs: 2, max_generations: 1000, max_evaluations: 60, episodes: 1, seeds_per_job: 2, test_episodes: 0}
    servoing: {runs: 2, max_generations: 1000, max_evaluations: 60, episodes: 1, seeds_per_job: 2, test_episodes: 0}
    robot_ball: {runs: 2, max_generations: 1000, max_evaluations: 60, episodes: 1, max_steps: 20, seeds_per_job: 2, test_episodes: 0}
    gathering: {runs: 2, max_generations: 1000, max_evaluations: 60, episodes: 1, max_steps: 10, seeds_per_job: 2, test_episodes: 0}
  # quick (issue 36): runs 20 where 10 fall short of power 0.8 for a 0.1 difference and 20
  # suffice (cartpole, robot_ball, gathering; README "Runs per cell"); xor runs 8000 evaluations
  # to show whether a longer budget moves EANT2 and NEAT; the gathering gets 200 steps and 300
  # evaluations, off the one-resource floor of 80 steps (README "Budgets that discriminate")
  quick:
    cartpole: {runs: 20, max_generations: 100000, max_evaluations: 600, episodes: 1, seeds_per_job: 10, test_episodes: 0}
    xor: {runs: 10, max_generations: 100000, max_evaluations: 8000, episodes: 1, seeds_per_job: 10, test_episodes: 0}
    servoing: {runs: 10, max_generations: 100000, max_evaluations: 2000, episodes: 1, seeds_per_job: 10, test_episodes: 0}
    robot_ball: {runs: 20, max_generations: 100000, max_evaluations: 400, episodes: 2, max_steps: 100, seeds_per_job: 10, test_episodes: 0}
    gathering: {runs: 20, max_generations: 100000, max_evaluations: 300, episodes: 1, max_steps: 200, seeds_per_job: 10, test_episodes: 0}
  paper:
    cartpole: {runs: 30, max_generations: 1000000, max_evaluations: 20000, episodes: 1, seeds_per_job: 10, test_episodes: 0}
    xor: {runs: 30, max_generations: 1000000, max_evaluations: 20000, episodes: 1, seeds_per_job: 10, test_episodes: 0}
    servoing: {runs: 30, max_generations: 1000000, max_evaluations: 20000, episodes: 1, seeds_per_job: 10, test_episodes: 0}
    robot_ball: {runs: 30, max_generations: 1000000, max_evaluations: 6000, episodes: 2, max_steps: 2000, seeds_per_job: 10, test_episodes: 0}
    gathering: {runs: 30, max_generations: 1000000, max_evaluations: 2000, episodes: 1, max_steps: 1000, seeds_per_job: 5, test_episodes: 0}
