study: neat_esn_scaling
description: >
  Villa, "Exploring NEAT: Convergence, Performance Analysis and Input Reduction with Echo State
  Networks", Sec. V: neat-python on CartPole-v1 with random extra inputs, ESN-derived inputs
  (combined with the observations or alone) and an ESN as input reduction, for three initial
  connections; BipedalWalker-v3 with four input schemes. Condition names:
  <scheme>[_r<reservoir>]_<n_inputs>_<initial connection: unc | full | part>. The 4-input
  plain CartPole is the shared baseline (random with 0 extras = plain). Budgets: README.md.
conditions:
  plain_4_unc:
    description: 4 observations only, unconnected start (baseline of Figs 1-2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "unconnected"}}}
    task: cartpole
    budget: baseline
    inputs: {scheme: plain, n_inputs: 4}
  plain_4_full:
    description: 4 observations only, fully connected start (baseline of Figs 1-2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "full_direct"}}}
    task: cartpole
    budget: baseline
    inputs: {scheme: plain, n_inputs: 4}
  plain_4_part:
    description: 4 observations only, partially connected start (0.5) (baseline of Figs 1-2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: baseline
    inputs: {scheme: plain, n_inputs: 4}
  random_50_unc:
    description: 4 observations + 46 U(-1, 1) random inputs, unconnected start (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "unconnected"}}}
    task: cartpole
    budget: random
    inputs: {scheme: random, n_inputs: 50}
  random_50_full:
    description: 4 observations + 46 U(-1, 1) random inputs, fully connected start (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "full_direct"}}}
    task: cartpole
    budget: random
    inputs: {scheme: random, n_inputs: 50}
  random_50_part:
    description: 4 observations + 46 U(-1, 1) random inputs, partially connected start (0.5) (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: random
    inputs: {scheme: random, n_inputs: 50}
  random_100_unc:
    description: 4 observations + 96 U(-1, 1) random inputs, unconnected start (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "unconnected"}}}
    task: cartpole
    budget: random
    inputs: {scheme: random, n_inputs: 100}
  random_100_full:
    description: 4 observations + 96 U(-1, 1) random inputs, fully connected start (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "full_direct"}}}
    task: cartpole
    budget: random
    inputs: {scheme: random, n_inputs: 100}
  random_100_part:
    description: 4 observations + 96 U(-1, 1) random inputs, partially connected start (0.5) (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: random
    inputs: {scheme: random, n_inputs: 100}
  random_500_unc:
    description: 4 observations + 496 U(-1, 1) random inputs, unconnected start (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "unconnected"}}}
    task: cartpole
    budget: random
    inputs: {scheme: random, n_inputs: 500}
  random_500_full:
    description: 4 observations + 496 U(-1, 1) random inputs, fully connected start (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "full_direct"}}}
    task: cartpole
    budget: random_heavy
    inputs: {scheme: random, n_inputs: 500}
  random_500_part:
    description: 4 observations + 496 U(-1, 1) random inputs, partially connected start (0.5) (Fig. 1)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: random_heavy
    inputs: {scheme: random, n_inputs: 500}
  combined_50_unc:
    description: 4 observations + 46 ESN read-outs (reservoir 10), unconnected start (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "unconnected"}}}
    task: cartpole
    budget: combined
    inputs: {scheme: esn_combined, n_inputs: 50, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_50_full:
    description: 4 observations + 46 ESN read-outs (reservoir 10), fully connected start (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "full_direct"}}}
    task: cartpole
    budget: combined
    inputs: {scheme: esn_combined, n_inputs: 50, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_50_part:
    description: 4 observations + 46 ESN read-outs (reservoir 10), partially connected start (0.5) (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: combined
    inputs: {scheme: esn_combined, n_inputs: 50, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_100_unc:
    description: 4 observations + 96 ESN read-outs (reservoir 10), unconnected start (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "unconnected"}}}
    task: cartpole
    budget: combined
    inputs: {scheme: esn_combined, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_100_full:
    description: 4 observations + 96 ESN read-outs (reservoir 10), fully connected start (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "full_direct"}}}
    task: cartpole
    budget: combined
    inputs: {scheme: esn_combined, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_100_part:
    description: 4 observations + 96 ESN read-outs (reservoir 10), partially connected start (0.5) (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: combined
    inputs: {scheme: esn_combined, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_500_unc:
    description: 4 observations + 496 ESN read-outs (reservoir 10), unconnected start (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "unconnected"}}}
    task: cartpole
    budget: combined
    inputs: {scheme: esn_combined, n_inputs: 500, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_500_full:
    description: 4 observations + 496 ESN read-outs (reservoir 10), fully connected start (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "full_direct"}}}
    task: cartpole
    budget: combined_heavy
    inputs: {scheme: esn_combined, n_inputs: 500, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  combined_500_part:
    description: 4 observations + 496 ESN read-outs (reservoir 10), partially connected start (0.5) (Fig. 2)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: combined_heavy
    inputs: {scheme: esn_combined, n_inputs: 500, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_4_unc:
    description: 4 ESN read-outs only (reservoir 10), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "unconnected"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_4_full:
    description: 4 ESN read-outs only (reservoir 10), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "full_direct"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_4_part:
    description: 4 ESN read-outs only (reservoir 10), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_50_unc:
    description: 50 ESN read-outs only (reservoir 10), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "unconnected"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_50_full:
    description: 50 ESN read-outs only (reservoir 10), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "full_direct"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_50_part:
    description: 50 ESN read-outs only (reservoir 10), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_100_unc:
    description: 100 ESN read-outs only (reservoir 10), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "unconnected"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_100_full:
    description: 100 ESN read-outs only (reservoir 10), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "full_direct"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_100_part:
    description: 100 ESN read-outs only (reservoir 10), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_500_unc:
    description: 500 ESN read-outs only (reservoir 10), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "unconnected"}}}
    task: cartpole
    budget: esn_only
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_500_full:
    description: 500 ESN read-outs only (reservoir 10), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "full_direct"}}}
    task: cartpole
    budget: esn_only_heavy
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r10_500_part:
    description: 500 ESN read-outs only (reservoir 10), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: esn_only_heavy
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_4_unc:
    description: 4 ESN read-outs only (reservoir 2), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_4_full:
    description: 4 ESN read-outs only (reservoir 2), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_4_part:
    description: 4 ESN read-outs only (reservoir 2), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_50_unc:
    description: 50 ESN read-outs only (reservoir 2), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_50_full:
    description: 50 ESN read-outs only (reservoir 2), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_50_part:
    description: 50 ESN read-outs only (reservoir 2), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_100_unc:
    description: 100 ESN read-outs only (reservoir 2), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_100_full:
    description: 100 ESN read-outs only (reservoir 2), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_100_part:
    description: 100 ESN read-outs only (reservoir 2), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_500_unc:
    description: 500 ESN read-outs only (reservoir 2), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_500_full:
    description: 500 ESN read-outs only (reservoir 2), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r2_500_part:
    description: 500 ESN read-outs only (reservoir 2), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 2, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_4_unc:
    description: 4 ESN read-outs only (reservoir 20), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_4_full:
    description: 4 ESN read-outs only (reservoir 20), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_4_part:
    description: 4 ESN read-outs only (reservoir 20), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 4, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir
    inputs: {scheme: esn_only, n_inputs: 4, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_50_unc:
    description: 50 ESN read-outs only (reservoir 20), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_50_full:
    description: 50 ESN read-outs only (reservoir 20), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_50_part:
    description: 50 ESN read-outs only (reservoir 20), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 50, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 50, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_100_unc:
    description: 100 ESN read-outs only (reservoir 20), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_100_full:
    description: 100 ESN read-outs only (reservoir 20), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_100_part:
    description: 100 ESN read-outs only (reservoir 20), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 100, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_500_unc:
    description: 500 ESN read-outs only (reservoir 20), unconnected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_500_full:
    description: 500 ESN read-outs only (reservoir 20), fully connected start (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  esnonly_r20_500_part:
    description: 500 ESN read-outs only (reservoir 20), partially connected start (0.5) (Fig. 3)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 500, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reservoir_side
    inputs: {scheme: esn_only, n_inputs: 500, reservoir: 20, spectral_radius: 0.9, connectivity: 0.1}
  reduction_20_unc:
    description: 4 observations + 96 random inputs -> ESN (reservoir 70) -> 20 signals, unconnected start
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 20, initial_connection: "unconnected"}}}
    task: cartpole
    budget: reduction
    inputs: {scheme: esn_reduction, n_inputs: 20, reservoir: 70, spectral_radius: 0.9, connectivity: 0.1}
  reduction_20_full:
    description: 4 observations + 96 random inputs -> ESN (reservoir 70) -> 20 signals, fully connected start
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 20, initial_connection: "full_direct"}}}
    task: cartpole
    budget: reduction
    inputs: {scheme: esn_reduction, n_inputs: 20, reservoir: 70, spectral_radius: 0.9, connectivity: 0.1}
  reduction_20_part:
    description: 4 observations + 96 random inputs -> ESN (reservoir 70) -> 20 signals, partially connected start (0.5)
    method: neat
    method_params: {ini: neat-cartpole.ini, overrides: {DefaultGenome: {num_inputs: 20, initial_connection: "partial_direct 0.5"}}}
    task: cartpole
    budget: reduction
    inputs: {scheme: esn_reduction, n_inputs: 20, reservoir: 70, spectral_radius: 0.9, connectivity: 0.1}
  bipedal_plain_24:
    description: BipedalWalker-v3, 24 observations only, partial 0.5 start (Fig. 4)
    method: neat
    method_params: {ini: neat-bipedal.ini, overrides: {DefaultGenome: {num_inputs: 24}}}
    task: bipedal
    budget: bipedal
    inputs: {scheme: plain, n_inputs: 24}
  bipedal_random_100:
    description: BipedalWalker-v3, 24 observations + 76 random inputs, partial 0.5 start (Fig. 4)
    method: neat
    method_params: {ini: neat-bipedal.ini, overrides: {DefaultGenome: {num_inputs: 100}}}
    task: bipedal
    budget: bipedal
    inputs: {scheme: random, n_inputs: 100}
  bipedal_esnonly_100:
    description: BipedalWalker-v3, 100 ESN read-outs only (reservoir 10), partial 0.5 start (Fig. 4)
    method: neat
    method_params: {ini: neat-bipedal.ini, overrides: {DefaultGenome: {num_inputs: 100}}}
    task: bipedal
    budget: bipedal
    inputs: {scheme: esn_only, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
  bipedal_combined_100:
    description: BipedalWalker-v3, 24 observations + 76 ESN read-outs (reservoir 10), partial 0.5 start (Fig. 4)
    method: neat
    method_params: {ini: neat-bipedal.ini, overrides: {DefaultGenome: {num_inputs: 100}}}
    task: bipedal
    budget: bipedal
    inputs: {scheme: esn_combined, n_inputs: 100, reservoir: 10, spectral_radius: 0.9, connectivity: 0.1}
budgets:
  # smoke: seconds-scale pipeline check; quick: the default `snakemake` (<= 15 min on 2 cores;
  # n per cell and the reasons in README.md); paper: the text's 100 runs per CartPole scenario and
  # 10 BipedalWalker runs. *_heavy: the 500-input cells with a full or partial start, whose
  # neat-python reproduction costs seconds per generation (README.md, "Cost").
  smoke:
    baseline: {runs: 2, max_generations: 5, seeds_per_job: 2, test_episodes: 5}
    random: {runs: 2, max_generations: 5, seeds_per_job: 2, test_episodes: 5}
    random_heavy: {runs: 1, max_generations: 1, seeds_per_job: 1, test_episodes: 5}
    combined: {runs: 2, max_generations: 5, seeds_per_job: 2, test_episodes: 5}
    combined_heavy: {runs: 1, max_generations: 1, seeds_per_job: 1, test_episodes: 5}
    esn_only: {runs: 2, max_generations: 5, seeds_per_job: 2, test_episodes: 5}
    esn_only_heavy: {runs: 1, max_generations: 1, seeds_per_job: 1, test_episodes: 5}
    reservoir: {runs: 2, max_generations: 5, seeds_per_job: 2, test_episodes: 5}
    reservoir_side: {runs: 1, max_generations: 1, seeds_per_job: 1, test_episodes: 5}
    reduction: {runs: 1, max_generations: 3, seeds_per_job: 1, test_episodes: 5}
    bipedal: {runs: 1, max_generations: 1, max_steps: 10, seeds_per_job: 1, test_episodes: 0}
  quick:
    baseline: {runs: 20, max_generations: 100, seeds_per_job: 20, test_episodes: 100}
    random: {runs: 10, max_generations: 500, seeds_per_job: 5, test_episodes: 100}
    random_heavy: {runs: 10, max_generations: 200, seeds_per_job: 2, test_episodes: 100}
    combined: {runs: 10, max_generations: 100, seeds_per_job: 5, test_episodes: 100}
    combined_heavy: {runs: 10, max_generations: 50, seeds_per_job: 2, test_episodes: 100}
    esn_only: {runs: 10, max_generations: 100, seeds_per_job: 5, test_episodes: 100}
    esn_only_heavy: {runs: 10, max_generations: 30, seeds_per_job: 2, test_episodes: 100}
    reservoir: {runs: 10, max_generations: 100, seeds_per_job: 5, test_episodes: 100}
    reservoir_side: {runs: 1, max_generations: 5, seeds_per_job: 1, test_episodes: 100}
    reduction: {runs: 4, max_generations: 101, seeds_per_job: 2, test_episodes: 100}
    bipedal: {runs: 2, max_generations: 3, max_steps: 25, seeds_per_job: 2, test_episodes: 0}
  paper:
    baseline: {runs: 100, max_generations: 500, seeds_per_job: 25, test_episodes: 100}
    random: {runs: 100, max_generations: 500, seeds_per_job: 25, test_episodes: 100}
    random_heavy: {runs: 100, max_generations: 500, seeds_per_job: 10, test_episodes: 100}
    combined: {runs: 100, max_generations: 500, seeds_per_job: 25, test_episodes: 100}
    combined_heavy: {runs: 100, max_generations: 500, seeds_per_job: 10, test_episodes: 100}
    esn_only: {runs: 100, max_generations: 500, seeds_per_job: 25, test_episodes: 100}
    esn_only_heavy: {runs: 100, max_generations: 500, seeds_per_job: 10, test_episodes: 100}
    reservoir: {runs: 100, max_generations: 500, seeds_per_job: 25, test_episodes: 100}
    reservoir_side: {runs: 100, max_generations: 500, seeds_per_job: 20, test_episodes: 100}
    reduction: {runs: 100, max_generations: 500, seeds_per_job: 20, test_episodes: 100}
    bipedal: {runs: 10, max_generations: 100, max_steps: 1600, seeds_per_job: 1, test_episodes: 0}
