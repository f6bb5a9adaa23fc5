"""Supervised checks run through the same runner: XOR (the GA/PSO study's sanity check)."""
