"""Multi-robot collective gathering in pymunk (Jang 2015): world and objects (world), sensors\n(sensors), the gymnasium env (env), the batched team evaluator (task)."""
