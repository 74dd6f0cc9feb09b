# pilot (stop 47): the hz5-batch pilot (5 Hz, 8,192 steps per update, minibatches of 256) with gamma 0.995, a 40 s
# horizon (200 steps), not 20 s: gamma 0.95 (4 s) scored 0.60 where 0.99 scored 0.84, and the hz5 policy loses
# 13 km of the optimum's 18 km float below 2,000 ft, a manoeuvre of about 100 s that a 20 s horizon barely sees.
glider_rl/VTailGlider-Glide-v0:
  n_timesteps: !!float 1e6
  gamma: 0.995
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
