"""eant2_servoing: Siebel & Sommer (2007), EANT2 vs NEAT vs the Image Jacobian on eye-in-hand visual
servoing.

Data and assumptions: ``experiments/eant2_servoing/``."""

from replication.study import Argument, Command, Study

SPEC = Study("eant2_servoing",
             analysis_inputs=("eant2/test_scores.done", "eant2_long/test_scores.done"),
             commands=(Command("test-scores", "score every network of a condition's EANT2 runs on "
                               "the test tasks", "baselines", "test_scores",
                               (Argument("folder", help="results/eant2_servoing/<scale>/<condition>"),)),))
