"""Eye-in-hand visual servoing (Siebel & Sommer 2007): camera model and task data (data), the\npybullet arm (arm), the batched evaluator, gymnasium env and Image Jacobian (task)."""
