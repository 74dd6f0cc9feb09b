# rl-zoo3 hyperparameters for the glider (python -m rl_zoo3.train ... -conf configs/zoo/sac.yml; README, "rl-zoo3").
# SAC's zoo defaults, with what this env needs: VecNormalize (the raw observation, altitude 3.5e4 ft, saturates an
# actor's tanh: README, "Vector envs and SB3") and two subprocess envs (the 2-core development machine).
glider_rl/VTailGlider-v0:
  n_timesteps: !!float 2e5
  policy: 'MlpPolicy'
  n_envs: 2
  normalize: true
  learning_starts: 1000
  env_kwargs:
    launch: 'LC2'
    reward: 'range'
