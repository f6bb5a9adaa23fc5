"""neat_a1: K. Ono (2023), neat-python on CartPole (two fitness functions) and a MuJoCo Unitree A1.

Data and assumptions: ``experiments/neat_a1/``."""

from replication.study import Study

SPEC = Study("neat_a1",
             wall_clock=("tables/a1_cost.*",),
             analysis_inputs=("batched_vs_serial.csv",))
