"""Training scripts: PPO on the hearth curriculum envs (need stable-baselines3 and sb3-contrib)
and E.T. by imitation on replayed demonstrations (``python -m hearth.train.et``, needs torch)."""
