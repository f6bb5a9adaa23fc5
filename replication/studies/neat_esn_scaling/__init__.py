"""neat_esn_scaling: V. Villa, NEAT with 4-500 inputs (random, ESN-combined, ESN-only extras) on
CartPole and BipedalWalker.

Data and assumptions: ``experiments/neat_esn_scaling/``."""

from replication.study import Study

SPEC = Study("neat_esn_scaling",
             wall_clock=("tables/generation_times.*", "tables/generation_time_ratio.*",
                         "figures/generation_times.*"),
             wall_clock_claims=("generation_times",), wall_clock_columns=("s_per_generation",))
