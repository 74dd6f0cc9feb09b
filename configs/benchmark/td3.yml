# glider-benchmark's TD3, in rl-zoo3's format (python -m rl_zoo3.train --algo td3 --env <id> --gym-packages glider_rl
# -conf configs/benchmark/td3.yml). SB3's defaults (Fujimoto et al. 2018's: lr 1e-3, batch 256, tau 0.005, gamma
# 0.99) with rl-zoo3's Gaussian exploration noise of 0.1, untuned, and VecNormalize: the raw observation saturates a tanh.
glider_rl/VTailGlider-Stabilise-v0:
  n_timesteps: !!float 3e4
  policy: 'MlpPolicy'
  normalize: true
  learning_starts: 1000
  buffer_size: 300000
  noise_type: 'normal'
  noise_std: 0.1

glider_rl/VTailGlider-Heading-v0:
  n_timesteps: !!float 3e4
  policy: 'MlpPolicy'
  normalize: true
  learning_starts: 1000
  buffer_size: 300000
  noise_type: 'normal'
  noise_std: 0.1

# The glide from scratch: starts anywhere along the optimal glide (curriculum level 1) in 120 s episodes that
# bootstrap at truncation; scored on the full glide from the launch.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 2e5
  policy: 'MlpPolicy'
  normalize: true
  learning_starts: 1000
  buffer_size: 300000
  noise_type: 'normal'
  noise_std: 0.1
  env_kwargs:
    glide: {level: 1.0, episode_s: 120.0, score: false}
