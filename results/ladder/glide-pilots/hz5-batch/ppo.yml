# pilot (stop 47): the hz5 pilot with 4 times the rollout (2,048 steps per env, 8,192 per update) and minibatches
# of 256: a quieter gradient, if the plateau is the noise of the update near an optimum whose per-step reward
# differs by metres.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 1e6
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
