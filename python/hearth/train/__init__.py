"""Training scripts on the hearth curriculum envs (need stable-baselines3 and sb3-contrib)."""
