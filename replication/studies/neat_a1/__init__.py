"""neat_a1: K. Ono (2023), neat-python on CartPole (two fitness functions) and a MuJoCo Unitree A1.

Data and assumptions: ``experiments/neat_a1/``."""

from replication.study import Argument, Command, Study

SPEC = Study("neat_a1",
             wall_clock=("tables/a1_cost.*",),
             analysis_inputs=("batched_vs_serial.csv",),
             commands=(Command("pipeline-check", "CartPole: batched trials vs neat-python + "
                               "gymnasium serial loop", "bench", "pipeline_check",
                               (Argument("--seeds", int), Argument("--out"))),))
