"""Two-wheeled robot among moving balls (Jarsim/ARSim): batched physics (physics), the gymnasium env\n(env), the batched evaluator (task). The pymunk reference lives in replication.references."""
