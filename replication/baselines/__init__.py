"""Learning-free baselines of the studies (what is reachable without evolution)."""
