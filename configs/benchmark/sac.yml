# glider-benchmark's SAC, in rl-zoo3's format (python -m rl_zoo3.train --algo sac --env <id> --gym-packages glider_rl
# -conf configs/benchmark/sac.yml). SB3's defaults (Haarnoja et al. 2018's: lr 3e-4, batch 256, tau 0.005, gamma 0.99,
# one update per step), untuned, with VecNormalize: the raw observation (altitude 3.5e4 ft) saturates a tanh.
glider_rl/VTailGlider-Stabilise-v0:
  n_timesteps: !!float 3e4
  policy: 'MlpPolicy'
  normalize: true
  learning_starts: 1000
  buffer_size: 300000

glider_rl/VTailGlider-Heading-v0:
  n_timesteps: !!float 3e4
  policy: 'MlpPolicy'
  normalize: true
  learning_starts: 1000
  buffer_size: 300000

# The glide from scratch: starts anywhere along the optimal glide (curriculum level 1) in 120 s episodes that
# bootstrap at truncation; scored on the full glide from the launch.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 2e5
  policy: 'MlpPolicy'
  normalize: true
  learning_starts: 1000
  buffer_size: 300000
  env_kwargs:
    glide: {level: 1.0, episode_s: 120.0, score: false}
