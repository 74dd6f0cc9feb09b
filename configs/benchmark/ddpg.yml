# The paper's DDPG (Din et al. 2022, Sec. 2.3) as SB3's DDPG, in rl-zoo3's format: actor and critic 400-300 with ReLU
# and a tanh output, Adam 1e-3, a buffer of 1e6, batch 64, gamma 0.95, tau 0.005, Gaussian exploration sigma 0.25.
# The paper's chunked feeding ("data ... fed to the neural nets in chunks", glider-train's chunk_size 1000) as SB3
# does it: 1000 env steps collected, then one update for each. SB3 has no batch normalisation; VecNormalize stands in.
# The rung's own reward on the Stabilise and the Heading; the paper's reward (eqs. 7-8) on the Glide, the one rung it
# was written for.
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
  train_freq: 1000
  gradient_steps: -1
  policy_kwargs: {net_arch: [400, 300]}

glider_rl/VTailGlider-Heading-v0: *paper

glider_rl/VTailGlider-Glide-v0:
  <<: *paper
  n_timesteps: !!float 5e4
  env_kwargs:
    reward: paper
    glide: {level: 1.0, episode_s: 120.0, score: false}
