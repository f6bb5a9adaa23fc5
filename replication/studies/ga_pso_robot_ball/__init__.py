"""ga_pso_robot_ball: GA vs PSO tuning a CTRNN controller of a two-wheeled robot among moving balls
(MSc thesis, Chalmers 2008); XOR check.

Data and assumptions: ``experiments/ga_pso_robot_ball/``."""

from replication.study import Study

SPEC = Study("ga_pso_robot_ball")
