# pilot (stop 47): the hz5-batch pilot (5 Hz, gamma 0.99, 8,192 steps per update, minibatches of 256) for 3 M steps
# (600,000 s flown): its 1 M-step curve climbed 0.83 to 0.87 over the last 600,000 steps and had not levelled.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 3e6
  gamma: 0.99
  gae_lambda: 0.95
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: {norm_reward: false}
  n_steps: 2048
  batch_size: 256
  policy_kwargs: {log_std_init: -1.0}
  env_kwargs:
    reward: glide
    exclude_position: true
    control_hz: 5.0
    glide: {level: 1.0, episode_s: 120.0, score: false, launches: [LC1, LC2],
            conditions: [calm, random-wind+turbulence]}
