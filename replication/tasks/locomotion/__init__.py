"""Legged locomotion: the MuJoCo Unitree A1 (pybullet_data's a1.urdf) and gymnasium's BipedalWalker-v3."""
