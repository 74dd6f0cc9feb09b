# The paper's DDPG (Din et al. 2022, Sec. 2.3) as SB3's DDPG, in rl-zoo3's format: actor and critic 400-300 with ReLU
# and a tanh output, Adam 1e-3, a buffer of 1e6, batch 64, gamma 0.95, tau 0.005, Gaussian exploration sigma 0.25.
# SB3 has neither the paper's batch normalisation nor its chunked feeding; VecNormalize stands in for the first.
# One update per env step (SB3's default) and the rung's own reward: the paper's reward applies to the glide only.
glider_rl/VTailGlider-Stabilise-v0: &paper
  n_timesteps: !!float 3e4
  policy: 'MlpPolicy'
  normalize: true
  learning_rate: !!float 1e-3
  buffer_size: 1000000
  batch_size: 64
  gamma: 0.95
  tau: 0.005
  learning_starts: 1000
  noise_type: 'normal'
  noise_std: 0.25
  policy_kwargs: {net_arch: [400, 300]}

glider_rl/VTailGlider-Heading-v0: *paper

glider_rl/VTailGlider-Glide-v0:
  <<: *paper
  n_timesteps: !!float 2e5
  env_kwargs:
    glide: {level: 1.0, episode_s: 120.0, score: false}
